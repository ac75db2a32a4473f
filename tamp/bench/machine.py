"""The machine a benchmark ran on, in one line of its report: the cores, and the load
averages as it finished. Other jobs on the machine inflate wall times; this line lets the
reader of a committed table see whether they did."""

from __future__ import annotations

import os
import platform


def machine_line() -> str:
    """E.g. ``x86_64, 2 cores, load average 1.9 / 2.0 / 1.8 (1 / 5 / 15 min) at the end``."""
    one, five, fifteen = os.getloadavg()
    return (
        f"{platform.machine()}, {os.cpu_count()} cores, load average "
        f"{one:.1f} / {five:.1f} / {fifteen:.1f} (1 / 5 / 15 min) at the end"
    )

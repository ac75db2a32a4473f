"""`make bench`: the standard planner comparison, resumable.

    python bench/compare.py                 # bench/suites/standard.yaml -> bench/results/standard
    python bench/compare.py SUITE [OPTIONS] # any 'tamp compare' arguments instead

Without arguments it runs the standard suite with two parallel runs and --resume, so a
second call finishes an interrupted run (or just rewrites the report).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from tamp.cli import main

ROOT = Path(__file__).resolve().parents[1]
STANDARD = [
    "bench/suites/standard.yaml",
    "--jobs",
    "2",
    "-o",
    "bench/results/standard",
    "--resume",
]

if __name__ == "__main__":
    args = sys.argv[1:]
    if not args:
        os.chdir(ROOT)  # the report names the suite by its path from the repository root
    raise SystemExit(main(["compare", *(args or STANDARD)]))

"""Allow ``python -m tamp.bench SUITE ...`` (the ``tamp compare`` command)."""

from tamp.bench.cli import main_compare

raise SystemExit(main_compare())

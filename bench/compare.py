"""`make bench`: the standard planner comparison, measured afresh.

    python bench/compare.py                 # bench/suites/standard.yaml -> bench/results/standard
    python bench/compare.py --resume        # the same, going on with an interrupted run
    python bench/compare.py SUITE [OPTIONS] # any 'tamp compare' arguments instead

Without arguments it runs the standard suite with two parallel runs and --force, so the
committed results always come from the code at hand; --resume keeps the runs already in
bench/results/standard/runs.jsonl and runs only what it lacks.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from tamp.cli import main

ROOT = Path(__file__).resolve().parents[1]
STANDARD = ["bench/suites/standard.yaml", "--jobs", "2", "-o", "bench/results/standard"]

if __name__ == "__main__":
    args = sys.argv[1:]
    if args in ([], ["--resume"]):
        os.chdir(ROOT)  # the report names the suite by its path from the repository root
        args = [*STANDARD, *(args or ["--force"])]
    raise SystemExit(main(["compare", *args]))

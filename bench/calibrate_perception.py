"""Fit the generator's similarity and noise model to the perception pipeline.

    .venv/bin/python bench/calibrate_perception.py [--layouts 60] [--shows 150] [--seed 0]

Writes tamp/data/similarity_model.json (``tamp.perception.calibrate``), which
``tamp generate --noise-model measured`` reads.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

from tamp.perception.calibrate import MODEL_PATH, calibrate, write_model
from tamp.sim.models import offline_environment


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Calibrate the generator's perception model.")
    p.add_argument("--layouts", type=int, default=60, help="table layouts (default 60)")
    p.add_argument("--shows", type=int, default=150, help="SHOW poses (default 150)")
    p.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    p.add_argument("-o", "--output", type=Path, default=MODEL_PATH, help="where to write")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as cache:
        os.environ.update(offline_environment(Path(cache)))
        model = calibrate(args.layouts, args.shows, args.seed)
    print(f"wrote {write_model(model, args.output)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

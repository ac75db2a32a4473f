"""``tamp view``: the station in Meshcat with joint sliders for both arms and the gripper.

The pieces are welded at their scenario poses, so the sliders move only the arms and the
fingers. Runs until Ctrl-C, or for ``--duration`` seconds. pydrake is imported only when
the command runs, so building the CLI parser stays cheap.
"""

from __future__ import annotations

import argparse
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from tamp.errors import TampError

FRAME_PERIOD = 1.0 / 30.0


def add_view_parser(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser],
) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "view",
        help="show the Drake scene in Meshcat with joint sliders",
        description="Build the station of a scenario (YAML, or an instance JSON whose truth "
        "places the pieces; default: the ten-piece scenario), serve it with Meshcat and move "
        "both arms with sliders. Runs until Ctrl-C.",
    )
    _add_arguments(p)
    return p


def _add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", nargs="?", type=Path, default=None, help="scenario YAML or JSON")
    p.add_argument(
        "--host", default=None, help="interface Meshcat listens on (default localhost; '*': all)"
    )
    p.add_argument("--port", type=int, default=None, help="port (default: first free from 7000)")
    p.add_argument(
        "--duration", type=float, default=None, help="stop after S seconds (default: Ctrl-C)"
    )


def run_view(args: argparse.Namespace) -> int:
    try:
        view(args.scenario, args.host, args.port, args.duration)
    except KeyboardInterrupt:
        print("stopped", flush=True)
    return 0


def view(
    scenario_path: Path | None,
    host: str | None = None,
    port: int | None = None,
    duration: float | None = None,
    stop: threading.Event | None = None,
    on_ready: Callable[[str], None] | None = None,
) -> str:
    """Serve the scene until ``duration`` passes or ``stop`` is set; returns the URL."""
    from pydrake.geometry import Meshcat, MeshcatParams
    from pydrake.multibody.meshcat import JointSliders

    from tamp.sim.scenario import scenario_from_path
    from tamp.sim.station import build_station

    scenario = scenario_from_path(scenario_path)
    config = replace(
        scenario.meshcat,
        host=host if host is not None else scenario.meshcat.host,
        port=port if port is not None else scenario.meshcat.port,
    )
    scenario = replace(scenario, camera=replace(scenario.camera, enabled=False), visualise=True)
    try:
        meshcat = Meshcat(MeshcatParams(host=config.host, port=config.port))
    except RuntimeError as e:
        raise TampError(f"cannot start Meshcat on {config.host}:{config.port}: {e}") from None
    station = build_station(scenario, meshcat=meshcat, weld_pieces=True)
    plant = station.plant
    context = station.diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    sliders = JointSliders(meshcat, plant)
    slider_context = sliders.CreateDefaultContext()
    url = meshcat.web_url()
    print(f"meshcat: {url}  (Ctrl-C to stop)", flush=True)
    if on_ready is not None:
        on_ready(url)
    deadline = None if duration is None else time.monotonic() + duration
    try:
        while not (stop is not None and stop.is_set()):
            if deadline is not None and time.monotonic() >= deadline:
                break
            q: Any = np.asarray(sliders.get_output_port().Eval(slider_context), dtype=float)
            plant.SetPositions(plant_context, q)
            station.diagram.ForcedPublish(context)
            time.sleep(FRAME_PERIOD)
    finally:
        sliders.Delete()
    return str(url)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m tamp.sim.view``: the same as ``tamp view``."""
    p = argparse.ArgumentParser(prog="tamp view", description="Show the scene in Meshcat.")
    _add_arguments(p)
    args = p.parse_args(argv)
    try:
        return run_view(args)
    except TampError as e:
        print(f"tamp view: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())

"""The station in Meshcat with joint sliders for both arms and the gripper (``tamp view``).

The pieces are welded at their scenario poses, so the sliders move only the arms and the
fingers. Runs until stopped, or for a given duration. pydrake is imported only when
``view`` runs.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from tamp.errors import TampError

FRAME_PERIOD = 1.0 / 30.0


def view(
    scenario_path: Path | None,
    host: str | None = None,
    port: int | None = None,
    duration: float | None = None,
    stop: threading.Event | None = None,
    on_ready: Callable[[str], None] | None = None,
) -> str:
    """Serve the scene until ``duration`` passes or ``stop`` is set; returns the URL.
    ``on_ready`` is called with the URL once Meshcat serves (this module prints nothing)."""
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
    if on_ready is not None:  # the caller says where to look (tamp view prints it)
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

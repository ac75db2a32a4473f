"""``tamp render``: the Kinect's colour image of a scenario's station, written as a PNG.

The camera renders with VTK through EGL (headless, no display needed). pydrake and OpenCV
are imported only when the command runs.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from tamp.errors import TampError

if TYPE_CHECKING:
    from tamp.sim.scenario import Scenario
    from tamp.sim.station import Station


@dataclass(frozen=True)
class CameraImages:
    """One camera frame: RGB (H, W, 3) uint8, depth (H, W) float32 metres (non-finite out of
    range) and label (H, W) int16 (the body index of what each pixel shows)."""

    rgb: npt.NDArray[np.uint8]
    depth: npt.NDArray[np.float32]
    label: npt.NDArray[np.int16]


def render_station(station: Station) -> CameraImages:
    """Render the camera in the station's default state (arms neutral, pieces on the table)."""
    if station.camera is None:
        raise TampError("the scenario's camera is disabled (camera.enabled: false)")
    context = station.diagram.CreateDefaultContext()

    def image(name: str) -> npt.NDArray[Any]:
        value: Any = station.diagram.GetOutputPort(name).Eval(context)
        return np.array(value.data, copy=True)

    rgba, depth, label = image("rgb_image"), image("depth_image"), image("label_image")
    return CameraImages(rgba[:, :, :3], depth[:, :, 0], label[:, :, 0])


def render_scenario(scenario: Scenario) -> CameraImages:
    from tamp.sim.station import build_station

    scenario = replace(scenario, camera=replace(scenario.camera, enabled=True), visualise=False)
    return render_station(build_station(scenario))


def write_png(rgb: npt.NDArray[np.uint8], path: Path) -> None:
    import cv2

    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
        raise TampError(f"cannot write {path}")


def add_render_parser(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser],
) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "render",
        help="render the camera's colour image of a scene to PNG",
        description="Build the station of a scenario (YAML, or an instance JSON whose truth "
        "places the pieces; default: the ten-piece scenario) and write what the Kinect sees, "
        "arms in their neutral poses, as a PNG.",
    )
    _add_arguments(p)
    return p


def _add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", nargs="?", type=Path, default=None, help="scenario YAML or JSON")
    p.add_argument("-o", "--output", type=Path, required=True, help="PNG file to write")


def run_render(args: argparse.Namespace) -> int:
    from tamp.sim.scenario import scenario_from_path

    images = render_scenario(scenario_from_path(args.scenario))
    write_png(images.rgb, args.output)
    h, w = images.rgb.shape[:2]
    print(f"wrote {args.output} ({w}x{h})")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m tamp.sim.render``: the same as ``tamp render``."""
    p = argparse.ArgumentParser(prog="tamp render", description="Render the camera image.")
    _add_arguments(p)
    args = p.parse_args(argv)
    try:
        return run_render(args)
    except TampError as e:
        print(f"tamp render: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())

"""``tamp view`` (the Drake scene in Meshcat) and ``tamp render`` (a camera image as PNG).

pydrake and OpenCV are imported only when a command runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tamp.cli.common import EXIT_OK, SubParsers, output_path, port, seconds
from tamp.errors import TampError


def add_parsers(sub: SubParsers) -> None:
    from tamp.sim.cameras import CAMERAS, OVERVIEW_EYE_W
    from tamp.sim.poses import ARM_POSES

    v = sub.add_parser(
        "view",
        help="show the Drake scene in Meshcat with joint sliders",
        description="Build the station of a scenario (YAML, or an instance JSON whose truth "
        "places the pieces; default: the ten-piece scenario), serve it with Meshcat and move "
        "both arms with sliders. Runs until Ctrl-C.",
    )
    v.add_argument("scenario", nargs="?", type=Path, default=None, help="scenario YAML or JSON")
    v.add_argument(
        "--host", default=None,
        help="interface Meshcat listens on (default localhost); any other than loopback "
        "('*': every interface) needs --allow-remote",
    )  # fmt: skip
    v.add_argument(
        "--allow-remote", action="store_true",
        help="let Meshcat listen beyond loopback: anyone who reaches this machine sees the "
        "scene and moves the arms",
    )  # fmt: skip
    v.add_argument(
        "--port", type=port, default=None, help="port, 1024..65535 (default: first free from 7000)"
    )
    v.add_argument(
        "--duration", type=seconds, default=None, help="stop after S seconds (default: Ctrl-C)"
    )
    v.set_defaults(run=run_view)

    r = sub.add_parser(
        "render",
        help="render a camera's colour image of a scene to PNG",
        description="Build the station of a scenario (YAML, or an instance JSON whose truth "
        "places the pieces; default: the ten-piece scenario) and write what a camera sees "
        "(default: the Kinect), both arms in a named pose (default: present), as a PNG.",
    )
    r.add_argument("scenario", nargs="?", type=Path, default=None, help="scenario YAML or JSON")
    r.add_argument(
        "-o", "--output", type=output_path, required=True,
        help="PNG file to write (replaced whole, or left as it was if anything fails)",
    )  # fmt: skip
    r.add_argument(
        "--pose",
        choices=tuple(ARM_POSES),
        default="present",
        help="arm configuration: present (default; the picker reaches towards the sphere "
        "the catcher holds in the insertion region, every piece still in view) or neutral "
        "(the start pose, no arm in the Kinect's view)",
    )
    r.add_argument(
        "--camera",
        choices=CAMERAS,
        default="kinect",
        help="kinect (default; the robot's camera above the table) or overview (a virtual "
        f"camera at {OVERVIEW_EYE_W} that sees the whole scene)",
    )
    r.set_defaults(run=run_render)


def run_view(args: argparse.Namespace) -> int:
    from tamp.sim.scenario import scenario_from_path
    from tamp.sim.view import view

    host = args.host if args.host is not None else scenario_from_path(args.scenario).meshcat.host
    if not _loopback(host):
        if not args.allow_remote:
            raise TampError(
                f"Meshcat host {host!r} listens beyond this machine; pass --allow-remote to "
                "mean it, or use localhost"
            )
        where = "every interface" if host in ("*", "0.0.0.0", "::") else repr(host)
        print(f"warning: Meshcat listens on {where}: anyone who reaches it sees the scene and "
              "moves the arms", flush=True)  # fmt: skip
    try:
        view(args.scenario, args.host, args.port, args.duration, on_ready=_print_url)
    except KeyboardInterrupt:  # the normal way to stop the viewer
        print("stopped", flush=True)
    return EXIT_OK


def _print_url(url: str) -> None:
    print(f"meshcat: {url}  (Ctrl-C to stop)", flush=True)


def _loopback(host: str) -> bool:
    import ipaddress

    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def run_render(args: argparse.Namespace) -> int:
    from tamp.io import check_writable

    check_writable(args.output)  # before pydrake loads and the scene renders

    from tamp.sim.render import render_scenario, write_png
    from tamp.sim.scenario import scenario_from_path

    images = render_scenario(scenario_from_path(args.scenario), args.pose, args.camera)
    write_png(images.rgb, args.output)
    h, w = images.rgb.shape[:2]
    print(f"wrote {args.output} ({w}x{h}, camera {args.camera}, pose {args.pose})")
    return EXIT_OK

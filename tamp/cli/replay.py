"""``tamp replay``: the replay page of a saved episode log (either world)."""

from __future__ import annotations

import argparse
from pathlib import Path

from tamp.cli.common import EXIT_OK, SubParsers


def add_parsers(sub: SubParsers) -> None:
    r = sub.add_parser(
        "replay",
        help="build the replay page of a saved episode log",
        description="Write one self-contained HTML page (no server, no remote address) that "
        "plays an episode: the plan with its running action, the belief per blob and the "
        "events on one timeline, beside the Meshcat animation of the arms when --scene names "
        "the episode's recording (tamp run --world drake --record). An abstract-world log "
        "gives the panel alone. Open it with #step=N to land on action N. Exit code 0: "
        "written; 2: the log or scene is missing, empty, truncated or not one.",
    )
    r.add_argument("log", type=Path, help="the episode log (tamp run --log)")
    r.add_argument("-o", "--output", type=Path, required=True, help="the page to write (HTML)")
    r.add_argument(
        "--scene", type=Path, default=None,
        help="the episode's Meshcat replay (tamp run --world drake --record; a page built "
        "before is fine: its old panel is replaced)",
    )  # fmt: skip
    r.set_defaults(run=run_replay)


def run_replay(args: argparse.Namespace) -> int:
    from tamp.io import check_writable
    from tamp.replay.page import replay_from_log

    check_writable(args.output)
    page = replay_from_log(args.log, args.output, args.scene)
    what = "beside the arms" if page.scene else "alone (no 3-D view)"
    print(f"wrote {page.path} ({page.size / 1e6:.1f} MB): the panel {what}")
    return EXIT_OK

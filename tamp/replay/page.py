"""The replay page: the panel joined to a Meshcat replay, or alone.

The panel (``assets/panel.html``, ``panel.css``, ``panel.js``) and the episode's model
(JSON in a ``<script type="application/json">``) go in just before the Meshcat page's
``</body>``, between two marker comments, so a page can be rebuilt from itself (the old
panel is cut out first). Like Meshcat's page it names no remote address and loads
nothing: one file that plays from disk.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path
from typing import Any

from tamp.errors import TampError
from tamp.io import write_atomic
from tamp.replay.model import build_model, read_log

BEGIN = "<!-- tamp replay panel -->"
END = "<!-- /tamp replay panel -->"
_MESHCAT_VIEWER = "new MeshCat.Viewer("
_SCENE_COMMAND = 'fetch("data:application/octet-binary;base64,'
_STANDALONE = """<!DOCTYPE html>
<html>
<head>
  <meta charset=utf-8>
  <title>tamp replay: {title}</title>
</head>
<body class="tamp-alone">
</body>
</html>
"""


@dataclass(frozen=True)
class PageFile:
    path: Path
    size: int
    """Bytes."""
    scene: bool
    """Whether the page carries a Meshcat scene (the arms) beside the panel."""


def _asset(name: str) -> str:
    return files("tamp.replay").joinpath("assets", name).read_text()


def _script_json(data: Any) -> str:
    """JSON safe inside a <script> element (no ``</script>``, no ``<!--``)."""
    return json.dumps(data, separators=(",", ":")).replace("</", "<\\/").replace("<!--", "<\\!--")


def strip_panel(html: str) -> str:
    """``html`` without a panel an earlier build put in."""
    start = html.find(BEGIN)
    if start < 0:
        return html
    end = html.find(END, start)
    if end < 0:
        raise TampError("the page has a replay panel's start but not its end: damaged")
    end += len(END) + (html[end + len(END) : end + len(END) + 1] == "\n")  # compose's newline
    return html[:start] + html[end:]


def panel_block(model: dict[str, Any], scene_commands: int) -> str:
    """The panel's markup, style, data and script, between the markers."""
    markup = _asset("panel.html").replace(
        '<div id="tamp-panel"', f'<div id="tamp-panel" data-scene-commands="{scene_commands}"', 1
    )
    note = (
        ""
        if scene_commands
        else '<p id="tamp-alone-note">No 3-D view: '
        + (
            "the page was built without the episode's Meshcat replay (tamp replay --scene)."
            if model["clock"]
            else "an abstract-world episode has no arms to show."
        )
        + "</p>"
    )
    return "\n".join(
        [
            BEGIN,
            f"<style>\n{_asset('panel.css')}</style>",
            markup.replace('<section id="tamp-now">', note + '<section id="tamp-now">', 1),
            f'<script type="application/json" id="tamp-episode">{_script_json(model)}</script>',
            f"<script>\n{_asset('panel.js')}</script>",
            END,
        ]
    )


def compose(model: dict[str, Any], scene: str | None, scene_name: str = "scene") -> str:
    """The page: ``model``'s panel beside the Meshcat page ``scene``, or alone."""
    if scene is None:
        page = _STANDALONE.format(title=model["summary"]["instance"])
        commands = 0
    else:
        page = strip_panel(scene)
        if _MESHCAT_VIEWER not in page or "</body>" not in page:
            raise TampError(
                f"{scene_name}: not a Meshcat replay page (tamp run --record writes one)"
            )
        if not model["clock"]:
            raise TampError(
                f"{model['source'] or 'the log'}: no simulated times (a log of the abstract "
                "world, or written before they were logged): it cannot play beside a scene"
            )
        commands = page.count(_SCENE_COMMAND)
    at = page.rfind("</body>")
    return page[:at] + panel_block(model, commands) + "\n" + page[at:]


def write_page(
    out: Path, log: dict[str, Any], scene: Path | None = None, source: str = ""
) -> PageFile:
    """Write the replay page of the checked episode log ``log`` to ``out`` (atomically),
    beside the Meshcat replay in ``scene`` when given (``out`` may be ``scene`` itself)."""
    model = build_model(log, source)
    html = None
    if scene is not None:
        try:
            html = scene.read_text()
        except OSError as e:
            raise TampError(f"{scene}: cannot read the scene: {e.strerror or e}") from None
    page = compose(model, html, str(scene))
    write_atomic(out, page)
    return PageFile(out, len(page.encode()), html is not None)


def replay_from_log(log_path: Path, out: Path, scene: Path | None = None) -> PageFile:
    """``tamp replay``: the page of the saved log ``log_path``."""
    return write_page(out, read_log(log_path), scene, source=str(log_path))

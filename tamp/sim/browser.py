"""Headless Chromium for checking a replay: the scene tree Meshcat built, and a screenshot.

Meshcat's page lists its scene tree as nested folders of its control panel (``Scene`` >
``drake`` > ``visualizer`` > ``picker`` > ``wam_link1`` ...), so the DOM Chromium dumps
after the page's scripts ran shows which objects the browser actually created. WebGL
renders in software (SwiftShader), with no GPU and no display. Chromium runs with a fresh
profile, no network features and ``--timeout`` (the page's own animation loop never lets a
virtual-time budget expire before a screenshot); each call starts it in its own process
group and kills that group if it overruns.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import tempfile
from html.parser import HTMLParser
from pathlib import Path

from tamp.errors import TampError

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
)
PAGE_TIME_MS = 8000
"""How long the page runs before Chromium dumps or shoots it."""
HARD_TIMEOUT = 120.0
"""s after which the whole Chromium process group is killed."""


def chromium() -> str | None:
    """The Chromium executable (Debian's ``chromium``), or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _run(args: list[str], timeout: float) -> bytes:
    exe = chromium()
    if exe is None:
        raise TampError("chromium is not installed (Debian: apt-get install chromium)")
    with tempfile.TemporaryDirectory(prefix="tamp-chromium-") as profile:
        command = [exe, *FLAGS, f"--user-data-dir={profile}", *args]
        proc = subprocess.Popen(
            command,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            raise TampError(f"chromium did not finish within {timeout:.0f} s") from None
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        if proc.returncode != 0:
            raise TampError(f"chromium exited with status {proc.returncode}")
        return out


def dump_dom(page: Path, page_time_ms: int = PAGE_TIME_MS, timeout: float = HARD_TIMEOUT) -> str:
    """The page's DOM after its scripts ran for ``page_time_ms``."""
    url = page.resolve().as_uri()
    return _run([f"--timeout={page_time_ms}", "--dump-dom", url], timeout).decode()


def screenshot(
    page: Path,
    png: Path,
    size: tuple[int, int] = (1280, 800),
    page_time_ms: int = PAGE_TIME_MS,
    timeout: float = HARD_TIMEOUT,
) -> Path:
    """A PNG of the page after ``page_time_ms``."""
    png.parent.mkdir(parents=True, exist_ok=True)
    url = page.resolve().as_uri()
    args = [f"--timeout={page_time_ms}", f"--window-size={size[0]},{size[1]}"]
    _run([*args, f"--screenshot={png.resolve()}", url], timeout)
    if not png.is_file():
        raise TampError(f"chromium wrote no screenshot to {png}")
    return png


class _SceneTree(HTMLParser):
    """Folder paths of Meshcat's control panel (``li.folder`` > ``li.title``)."""

    def __init__(self) -> None:
        super().__init__()
        self.paths: set[str] = set()
        self._open: list[tuple[str, bool]] = []
        self._folders: list[str | None] = []
        self._title = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        cls = dict(attrs).get("class")
        folder = tag == "li" and cls == "folder"
        if folder:
            self._folders.append(None)
        self._title = tag == "li" and cls == "title"
        self._open.append((tag, folder))

    def handle_endtag(self, tag: str) -> None:
        while self._open:
            name, folder = self._open.pop()
            if folder:
                self._folders.pop()
            if name == tag:
                break

    def handle_data(self, data: str) -> None:
        if self._title and self._folders:
            self._title = False
            self._folders[-1] = data
            self.paths.add("/".join(f for f in self._folders if f))


def scene_tree(dom: str) -> set[str]:
    """Every folder path of Meshcat's scene panel in ``dom``, e.g.
    ``Scene/drake/visualizer/picker/wam_link3``."""
    parser = _SceneTree()
    parser.feed(dom)
    return parser.paths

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

import contextlib
import fcntl
import os
import shutil
import signal
import subprocess
import tempfile
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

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


def page_url(page: Path, fragment: str = "") -> str:
    """The file:// address of ``page``, with ``#fragment`` when given (the replay page
    opens at the moment its fragment names)."""
    return page.resolve().as_uri() + (f"#{fragment}" if fragment else "")


def dump_dom(
    page: Path,
    page_time_ms: int = PAGE_TIME_MS,
    timeout: float = HARD_TIMEOUT,
    fragment: str = "",
) -> str:
    """The page's DOM after its scripts ran for ``page_time_ms``."""
    url = page_url(page, fragment)
    return _run([f"--timeout={page_time_ms}", "--dump-dom", url], timeout).decode()


def screenshot(
    page: Path,
    png: Path,
    size: tuple[int, int] = (1280, 800),
    page_time_ms: int = PAGE_TIME_MS,
    timeout: float = HARD_TIMEOUT,
    fragment: str = "",
) -> Path:
    """A PNG of the page after ``page_time_ms``."""
    png.parent.mkdir(parents=True, exist_ok=True)
    url = page_url(page, fragment)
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


class Browser:
    """Headless Chromium driven over its DevTools pipe: open a page, run JavaScript in it,
    wait for what it shows, take a screenshot, all in one browser. A context manager:
    leaving it closes Chromium (its process group is killed if it lingers).

    The pipe (``--remote-debugging-pipe``: commands on the child's fd 3, replies on fd 4,
    each message JSON ended by a NUL byte) needs no port and no extra package.
    """

    def __init__(self, size: tuple[int, int] = (1280, 800), timeout: float = HARD_TIMEOUT):
        exe = chromium()
        if exe is None:
            raise TampError("chromium is not installed (Debian: apt-get install chromium)")
        self.timeout = timeout
        self._profile = tempfile.TemporaryDirectory(prefix="tamp-chromium-")
        cmd_r, self._cmd_w = os.pipe()
        self._res_r, res_w = os.pipe()

        def pipes() -> None:  # in the child: the two ends where Chromium looks for them
            high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (cmd_r, res_w)]
            os.dup2(high[0], 3)  # first moved clear of 3 and 4, which they may hold
            os.dup2(high[1], 4)

        command = [exe, *FLAGS, f"--user-data-dir={self._profile.name}"]
        command += ["--remote-debugging-pipe", f"--window-size={size[0]},{size[1]}"]
        self._proc = subprocess.Popen(
            [*command, "about:blank"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            close_fds=False,
            preexec_fn=pipes,  # only dup2 runs in the child before exec
        )
        os.close(cmd_r)
        os.close(res_w)
        self._buffer = b""
        self._id = 0
        self._session = ""
        try:
            target = self._call("Target.createTarget", {"url": "about:blank"})["targetId"]
            attached = self._call("Target.attachToTarget", {"targetId": target, "flatten": True})
            self._session = attached["sessionId"]
            metrics = {"width": size[0], "height": size[1], "deviceScaleFactor": 1, "mobile": False}
            self._call("Emulation.setDeviceMetricsOverride", metrics)
        except BaseException:
            self.close()
            raise

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self._proc.pid, signal.SIGKILL)
        self._proc.wait()
        for fd in (self._cmd_w, self._res_r):
            with contextlib.suppress(OSError):
                os.close(fd)
        self._profile.cleanup()

    def _call(self, method: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        import json
        import select
        import time

        self._id += 1
        message: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if self._session and not method.startswith(("Target.", "Browser.")):
            message["sessionId"] = self._session
        os.write(self._cmd_w, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while True:
            while b"\0" in self._buffer:
                raw, self._buffer = self._buffer.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self._id:
                    if "error" in reply:
                        raise TampError(f"chromium: {method}: {reply['error'].get('message')}")
                    return reply.get("result", {})  # type: ignore[no-any-return]
            left = deadline - time.monotonic()
            ready, _, _ = select.select([self._res_r], [], [], max(0.0, left))
            if not ready:
                raise TampError(f"chromium did not answer {method} within {self.timeout:.0f} s")
            chunk = os.read(self._res_r, 1 << 20)
            if not chunk:
                raise TampError(f"chromium exited while answering {method}")
            self._buffer += chunk

    def cpu_seconds(self) -> float:
        """CPU time (user + system) used so far by Chromium, all its processes together."""
        import psutil

        total = 0.0
        try:
            root = psutil.Process(self._proc.pid)
            for proc in (root, *root.children(recursive=True)):
                with contextlib.suppress(psutil.Error):
                    times = proc.cpu_times()
                    total += times.user + times.system
        except psutil.Error:
            pass
        return total

    def open(self, page: Path, fragment: str = "") -> None:
        """Navigate to ``page`` (a file), at ``#fragment`` when given."""
        self._call("Page.navigate", {"url": page_url(page, fragment)})

    def evaluate(self, expression: str) -> Any:
        """The value of the JavaScript ``expression`` in the page (JSON-like values)."""
        result = self._call("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        if "exceptionDetails" in result:
            detail = result["exceptionDetails"]
            text = detail.get("exception", {}).get("description") or detail.get("text")
            raise TampError(f"chromium: {expression[:60]!r} raised {text}")
        return result["result"].get("value")

    def wait_for(self, expression: str, timeout: float) -> Any:
        """Poll ``expression`` every 50 ms until it is truthy; its value."""
        import time

        deadline = time.monotonic() + timeout
        while True:
            value = self.evaluate(expression)
            if value:
                return value
            if time.monotonic() > deadline:
                raise TampError(f"the page never made {expression!r} true in {timeout:.0f} s")
            time.sleep(0.05)

    def screenshot(self, png: Path) -> Path:
        """A PNG of the page as it is now."""
        import base64

        data = self._call("Page.captureScreenshot", {"format": "png"})["data"]
        png.parent.mkdir(parents=True, exist_ok=True)
        png.write_bytes(base64.b64decode(data))
        return png

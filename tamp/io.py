"""Reading untrusted input files and writing output files atomically.

Reading: ``read_text`` refuses anything that is not a regular file (a FIFO would block,
a character device never ends) by checking it before and after a non-blocking open,
bounds the size and decodes strict UTF-8; ``load_json`` also bounds nesting depth and
integer length, so a hostile file is one ``InputError`` and never a traceback or a hang.

Writing: ``write_atomic`` writes a temporary file created exclusively (``O_EXCL``, so a
planted symlink is never followed) under an unpredictable name beside the target,
fsyncs it and renames it into place; ``atomic_directory`` builds a set of files in a
temporary directory and swaps it with the target directory in one rename, so readers
see all the old files or all the new ones. ``check_writable`` proves an output location
writable before any work starts.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import json
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from tamp.errors import InputError, TampError

MAX_INPUT_BYTES = 16 * 1024 * 1024
"""The largest input file read (instances, suites, scenarios are kilobytes)."""
MAX_NESTING = 64
"""The deepest JSON nesting accepted (an instance nests four levels)."""
MAX_INT_DIGITS = 30
"""The longest integer literal accepted in JSON input."""


class OutputError(TampError):
    """An output location cannot be written; raised before the work starts where possible."""

    def __init__(self, target: str, message: str) -> None:
        self.target = target
        super().__init__(f"{target}: {message}")


# ----------------------------------------------------------------------------- reading


def read_text(path: str | Path, limit: int = MAX_INPUT_BYTES) -> str:
    """The UTF-8 text of the regular file ``path``, at most ``limit`` bytes."""
    source = str(path)
    try:
        before = os.stat(path)
    except OSError as e:
        raise InputError(None, f"cannot read: {e.strerror}", source) from None
    _regular(before, source)
    if before.st_size > limit:
        raise InputError(None, f"file is {before.st_size} bytes, more than {limit}", source)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise InputError(None, f"cannot read: {e.strerror}", source) from None
    try:
        after = os.fstat(fd)
        _regular(after, source)  # it may have been swapped between stat and open
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(limit + 1)
    except OSError as e:
        raise InputError(None, f"cannot read: {e.strerror}", source) from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise InputError(None, f"file is more than {limit} bytes", source)
    try:
        return data.decode("utf-8", errors="strict")
    except UnicodeDecodeError as e:
        raise InputError(None, f"not UTF-8 text (byte {e.start}: {e.reason})", source) from None


def _regular(st: os.stat_result, source: str) -> None:
    if stat.S_ISDIR(st.st_mode):
        raise InputError(None, "is a directory, not a file", source)
    if not stat.S_ISREG(st.st_mode):
        raise InputError(None, f"is not a regular file ({_kind(st.st_mode)})", source)


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return name
    return "not a plain file"


_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')
_BRACKET = re.compile(r"[\[\]{}]")


def check_nesting(text: str, source: str, limit: int = MAX_NESTING) -> None:
    """Refuse brackets nested deeper than ``limit`` (outside strings), before parsing."""
    depth = 0
    for m in _BRACKET.finditer(_STRING.sub("", text)):
        depth += 1 if m.group() in "[{" else -1
        if depth > limit:
            raise InputError(None, f"nested more than {limit} levels deep", source)


def _bounded_int(literal: str) -> int:
    digits = literal.lstrip("-")
    if len(digits) > MAX_INT_DIGITS:
        raise ValueError(f"an integer of {len(digits)} digits (at most {MAX_INT_DIGITS})")
    return int(literal)


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def _unique(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"key {key[:40]!r} appears twice in one object")
        out[key] = value
    return out


def parse_json(text: str, source: str) -> Any:
    """Parse JSON text strictly: bounded nesting and integers, no NaN or Infinity literals,
    no key twice in one object."""
    check_nesting(text, source)
    try:
        return json.loads(
            text, parse_int=_bounded_int, parse_constant=_no_constant, object_pairs_hook=_unique
        )
    except json.JSONDecodeError as e:
        raise InputError(None, f"invalid JSON at line {e.lineno}: {e.msg}", source) from None
    except (ValueError, RecursionError) as e:
        raise InputError(None, f"invalid JSON: {e}", source) from None


def load_json(path: str | Path, limit: int = MAX_INPUT_BYTES) -> Any:
    """``parse_json`` of ``read_text(path)``."""
    return parse_json(read_text(path, limit), str(path))


MAX_YAML_NODES = 100_000
"""The most YAML nodes a document may hold with every alias expanded (a scenario holds
about a hundred): an alias bomb is refused before anything walks it."""


def parse_yaml(text: str, source: str, limit: int = MAX_YAML_NODES) -> Any:
    """Parse YAML text safely and boundedly: the safe loader (no tags run code), no key
    twice in one mapping, bounded flow nesting and block depth, and at most ``limit`` nodes
    with aliases expanded; any problem is one ``InputError``."""
    import yaml

    from tamp.yaml_loader import StrictLoader, expanded_size

    check_nesting(text, source)
    try:
        loader = StrictLoader(text)  # its reader refuses control characters here
    except yaml.YAMLError as e:
        raise InputError(None, f"invalid YAML: {_yaml_why(e)}", source) from None
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if expanded_size(node, limit) > limit:
            raise InputError(None, f"more than {limit} YAML nodes with aliases expanded", source)
        return loader.construct_document(node)
    except yaml.YAMLError as e:
        raise InputError(None, f"invalid YAML: {_yaml_why(e)}", source) from None
    except RecursionError:
        raise InputError(None, "invalid YAML: nested too deep", source) from None
    except (ValueError, TypeError, OverflowError) as e:  # an absurd literal, a bad key
        raise InputError(None, f"invalid YAML: {e}", source) from None
    finally:
        loader.dispose()  # type: ignore[no-untyped-call]


def _yaml_why(e: Exception) -> str:
    """PyYAML's complaint in a few words and where (its own text spans several lines)."""
    problem = getattr(e, "problem", None)
    mark = getattr(e, "problem_mark", None)
    if problem is None:
        return " ".join(str(e).split())
    context = getattr(e, "context", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"{context + ': ' if context else ''}{problem}{where}"


def load_yaml(path: str | Path, limit: int = MAX_INPUT_BYTES) -> Any:
    """``parse_yaml`` of ``read_text(path)``: a regular file, at most ``limit`` bytes, UTF-8."""
    return parse_yaml(read_text(path, limit), str(path))


# ----------------------------------------------------------------------------- writing


def fsync_path(path: Path) -> None:
    """Make a file's bytes, or a directory's entries (a new or renamed file in it), durable;
    best effort, as some filesystems refuse to fsync a directory."""
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _umask() -> int:
    """The process's umask. Linux reports it in /proc; elsewhere it is read by setting it,
    which for an instant would give another thread's new files the wrong mode."""
    with contextlib.suppress(OSError, ValueError, IndexError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomic(path: str | Path, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` so that it holds the old bytes or the new, never a mix.

    The temporary file is created exclusively under a random name in the same directory
    (``tempfile.mkstemp``: ``O_CREAT | O_EXCL``, so a planted symlink is refused, not
    followed), given the mode ``open`` would have (mkstemp makes it private), fsynced,
    then renamed over ``path``, which must be absent or a regular file (a device, FIFO or
    socket named as the output is refused, never replaced).
    """
    target = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as e:
        raise OutputError(str(target), f"cannot write: {e.strerror}") from None
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        _check_kind(target, directory=False)  # a rename would replace a device node
        os.replace(tmp, target)
    except BaseException as e:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(e, OSError):
            raise OutputError(str(target), f"cannot write: {e.strerror}") from None
        raise
    fsync_path(target.parent)
    return target


_RENAME_EXCHANGE = 2


def _exchange(a: Path, b: Path) -> bool:
    """Swap two directories in one step (Linux renameat2); False where unsupported."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd = -100
    rc = renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP):
        return False
    raise OSError(err, os.strerror(err), str(b))


@contextlib.contextmanager
def atomic_directory(path: str | Path, allowed: frozenset[str] | None = None) -> Iterator[Path]:
    """Yield an empty temporary directory; on a normal exit it replaces ``path`` whole.

    ``path`` must not exist, be empty, or hold only names in ``allowed`` (the files this
    writer makes): anything else is refused before any work, so no user file is lost.
    On an exception the temporary directory is removed and ``path`` is untouched.
    """
    target = Path(path)
    check_replaceable(target, allowed)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    except OSError as e:
        raise OutputError(str(target), f"cannot write: {e.strerror}") from None
    try:
        tmp.chmod(0o777 & ~_umask())  # mkdtemp makes it private; mkdir would not
        yield tmp
        for child in tmp.iterdir():
            fsync_path(child)
        fsync_path(tmp)
        if not target.exists():
            os.rename(tmp, target)
        elif _exchange(tmp, target):
            shutil.rmtree(tmp, ignore_errors=True)  # now the old contents
        else:  # no atomic swap here: move the old one aside first, then the new one in
            aside = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
            os.rename(target, aside / "old")
            os.rename(tmp, target)
            shutil.rmtree(aside, ignore_errors=True)
        fsync_path(target.parent)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputError(str(target), f"cannot write: {e.strerror}") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def check_replaceable(target: Path, allowed: frozenset[str] | None) -> None:
    """Refuse a target directory that holds files this writer did not make."""
    try:
        _check_kind(target, directory=True)
        others = sorted(
            p.name
            for p in (target.iterdir() if target.is_dir() else ())
            if allowed is None or p.name not in allowed
        )
    except OSError as e:
        raise OutputError(str(target), f"cannot write there: {e.strerror}") from None
    if others:
        raise OutputError(
            str(target),
            f"holds other files ({', '.join(others[:3])}); choose a new or empty directory",
        )
    check_writable(target, directory=True)


def check_output_dir(path: str | Path, force: bool = False, flag: str = "--force") -> None:
    """An output folder for a new result: absent or empty (or ``force``), and writable."""
    target = Path(path)
    if target.is_dir() and any(target.iterdir()) and not force:
        raise OutputError(
            str(target), f"is not empty: pass {flag} to write into it, or choose another folder"
        )
    check_writable(target, directory=True)


def check_writable(path: str | Path, directory: bool = False) -> None:
    """Prove that ``path`` (a file, or with ``directory`` a folder) can be written, now.

    A file must be absent or a regular file (never a device, FIFO or socket, which a
    rename would replace), a folder absent or a folder; the nearest existing ancestor must
    be a writable directory on a real filesystem: a probe file is created there and removed
    (a full disk fails here, not at the end of the work). An error names the location and
    the reason.
    """
    target = Path(path)
    try:
        _check_kind(target, directory)
        probe_dir = target if directory and target.is_dir() else target.parent
        while not probe_dir.exists() and probe_dir.parent != probe_dir:
            probe_dir = probe_dir.parent
        if not probe_dir.is_dir():
            raise OutputError(str(target), f"{probe_dir} is not a directory")
        if _pseudo(probe_dir):
            raise OutputError(str(target), f"{probe_dir} is on a pseudo filesystem")
        fd, probe = tempfile.mkstemp(prefix=".tamp-probe.", dir=probe_dir)
    except OSError as e:
        raise OutputError(str(target), f"cannot write there: {e.strerror}") from None
    try:
        try:
            os.write(fd, b"\0" * 4096)
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError as e:
        raise OutputError(str(target), f"cannot write there: {e.strerror}") from None
    finally:
        with contextlib.suppress(OSError):
            os.unlink(probe)


def _check_kind(target: Path, directory: bool) -> None:
    """An existing output must be what will replace it: a regular file, or a folder."""
    try:
        st = os.stat(target)
    except FileNotFoundError:
        return
    if directory:
        if not stat.S_ISDIR(st.st_mode):
            raise OutputError(str(target), "exists and is not a directory")
    elif stat.S_ISDIR(st.st_mode):
        raise OutputError(str(target), "is a directory")
    elif not stat.S_ISREG(st.st_mode):
        raise OutputError(str(target), f"is not a regular file ({_kind(st.st_mode)})")


def _pseudo(path: Path) -> bool:
    """/proc, /sys, /dev: writes there are not files (or not where files belong)."""
    try:
        resolved = path.resolve()
    except OSError:
        return False
    return any(
        resolved == Path(p) or Path(p) in resolved.parents for p in ("/proc", "/sys", "/dev")
    )

"""Run one function over many items, locally or on a Dask cluster, as results finish.

``map_unordered`` yields each result as soon as it is ready (not in input order):
jobs = 1 runs in this process, jobs > 1 in a ``ProcessPoolExecutor`` of forked
workers, and ``scheduler="tcp://HOST:PORT"`` submits to a running Dask scheduler.
Each planning call already runs in a private directory of its own (the runner's
child), so workers may share one.
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, TypeVar

from tqdm import tqdm

from tamp.errors import TampError

T = TypeVar("T")
R = TypeVar("R")


def _call_allowed_to_fork(fn: Callable[[T], R], item: T) -> R:
    """A Dask task. Dask workers run as daemons, which may not start children, but the
    planner runner forks one per call (and kills that child's process group itself)."""
    mp.current_process()._config["daemon"] = False  # type: ignore[attr-defined]
    return fn(item)


def map_unordered(
    fn: Callable[[T], R],
    items: Sequence[T],
    jobs: int = 1,
    scheduler: str | None = None,
    progress_desc: str | None = None,
) -> Iterator[R]:
    """Yield ``fn(item)`` for every item, in the order they finish.

    ``fn`` and the items must pickle (a module-level function and plain data) unless
    jobs = 1. A progress bar with counts is shown when ``progress_desc`` is given.
    """
    if jobs < 1:
        raise TampError(f"--jobs must be at least 1, got {jobs}")
    bar = tqdm(total=len(items), desc=progress_desc, unit="ep", disable=progress_desc is None)
    try:
        if scheduler is not None:
            results = _dask(fn, items, scheduler)
        elif jobs == 1 or len(items) <= 1:
            results = (fn(item) for item in items)
        else:
            results = _pool(fn, items, jobs)
        for r in results:
            bar.update(1)
            yield r
    finally:
        bar.close()


def _pool(fn: Callable[[T], R], items: Sequence[T], jobs: int) -> Iterator[R]:
    # fork: workers inherit the loaded modules, and the planner runner forks from them.
    with ProcessPoolExecutor(
        max_workers=min(jobs, len(items)),
        mp_context=mp.get_context("fork"),
    ) as pool:
        futures = [pool.submit(fn, item) for item in items]
        try:
            for f in as_completed(futures):
                yield f.result()
        finally:
            for f in futures:
                f.cancel()


def _dask(fn: Callable[[T], R], items: Sequence[T], scheduler: str) -> Iterator[R]:
    if not scheduler.startswith("tcp://"):
        raise TampError(f"--scheduler must look like tcp://HOST:PORT, got {scheduler!r}")
    from distributed import Client
    from distributed import as_completed as dask_completed

    try:
        client = Client(scheduler, timeout=30)
    except OSError as e:
        raise TampError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
    try:
        futures: Any = client.map(_call_allowed_to_fork, [fn] * len(items), items, pure=False)
        for f in dask_completed(futures):
            yield f.result()
    finally:
        client.close()

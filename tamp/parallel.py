"""Run one function over many items, locally or on a Dask cluster, as results finish.

A thin layer over ``tamp.bench.executors`` (the comparison harness's executor), adding
a progress bar and plain results: ``map_unordered`` yields each ``fn(item)`` as soon as
it is ready (not in input order); jobs = 1 runs in this process, jobs > 1 in a pool of
worker processes, and ``scheduler="tcp://HOST:PORT"`` submits to a running Dask
scheduler. A task that could not execute raises ``TampError``.
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

from tqdm import tqdm

from tamp.bench import executors
from tamp.errors import TampError

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class _AllowedToFork(Generic[T, R]):
    """A Dask task. Dask workers run as daemons, which may not start children, but the
    planner runner forks one per call (and kills that child's process group itself)."""

    fn: Callable[[T], R]

    def __call__(self, item: T) -> R:
        mp.current_process()._config["daemon"] = False  # type: ignore[attr-defined]
        return self.fn(item)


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
    if scheduler is not None and not scheduler.startswith("tcp://"):
        raise TampError(f"--scheduler must look like tcp://HOST:PORT, got {scheduler!r}")
    work: Callable[[T], R] = fn if scheduler is None else _AllowedToFork(fn)
    bar = tqdm(total=len(items), desc=progress_desc, unit="ep", disable=progress_desc is None)
    try:
        for done in executors.map_unordered(work, items, jobs, scheduler):
            if done.error is not None:
                raise TampError(f"a task could not execute: {done.error}")
            bar.update(1)
            yield done.value  # type: ignore[misc]
    finally:
        bar.close()

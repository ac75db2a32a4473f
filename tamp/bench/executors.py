"""Where the runs execute: a local process pool, or a Dask distributed cluster.

Both yield ``Done`` items in completion order, so the caller can record each run the
moment it finishes and keep live counts. A task that fails to execute at all (a worker
process killed under it, a lost Dask worker) comes back with ``error`` set instead of a
value: it is not a planner outcome, so the caller does not record it and a resumed
experiment runs it again.
"""

from __future__ import annotations

import itertools
import multiprocessing as mp
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from tqdm import tqdm

from tamp.errors import TampError
from tamp.processes import die_with_parent

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class Done(Generic[T, R]):
    item: T
    value: R | None
    error: str | None = None


def map_unordered(
    fn: Callable[[Any], R],
    items: Iterable[T],
    jobs: int,
    scheduler: str | None = None,
    arg: Callable[[T], Any] | None = None,
) -> Iterator[Done[T, R]]:
    """Apply ``fn`` (a picklable top-level function) to every item, yielding as they finish.

    ``fn`` gets ``arg(item)`` (the item itself by default): what travels to the workers
    can be lighter than what the caller keeps.

    ``jobs``: how many run at once (1: in this process; more: a pool of spawned
    processes; with a scheduler, the most tasks in flight, 0 for no cap).
    ``scheduler``: a Dask scheduler address such as ``tcp://host:8786``.
    """
    todo = list(items)
    to_arg: Callable[[T], Any] = arg or (lambda item: item)
    if scheduler is not None:
        yield from _dask(fn, todo, to_arg, jobs, scheduler)
    elif jobs <= 1 or len(todo) <= 1:
        yield from _inline(fn, todo, to_arg)
    else:
        yield from _local(fn, todo, to_arg, jobs)


def _inline(fn: Callable[[Any], R], todo: list[T], arg: Callable[[T], Any]) -> Iterator[Done[T, R]]:
    """One at a time in this process (``fn`` isolates each run in a child of its own)."""
    for item in todo:
        try:
            yield Done(item, fn(arg(item)))
        except Exception as e:
            yield Done(item, None, f"{type(e).__name__}: {e}")


def _local(
    fn: Callable[[Any], R], todo: list[T], arg: Callable[[T], Any], jobs: int
) -> Iterator[Done[T, R]]:
    # Spawned, not forked: the workers themselves fork the isolated planner processes.
    # Each worker dies with this process (a SIGKILL of the caller leaves none behind).
    ctx = mp.get_context("spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=die_with_parent) as pool:
        pending: dict[Future[R], T] = {}
        queue = iter(todo)
        try:
            for item in queue:
                pending[pool.submit(fn, arg(item))] = item
                if len(pending) >= jobs:
                    break
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    item = pending.pop(fut)
                    yield _done(item, fut)
                    nxt = next(queue, None)
                    if nxt is not None:
                        pending[pool.submit(fn, arg(nxt))] = nxt
        finally:
            for fut in pending:
                fut.cancel()


def _dask(
    fn: Callable[[Any], R], todo: list[T], arg: Callable[[T], Any], jobs: int, scheduler: str
) -> Iterator[Done[T, R]]:
    from distributed import Client, as_completed

    try:
        client = Client(scheduler, timeout=30, set_as_default=False)
    except OSError as e:
        raise TampError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
    with client:
        queue = iter(todo)
        cap = len(todo) if jobs <= 0 else jobs
        futures = {
            client.submit(fn, arg(item), pure=False): item for item in itertools.islice(queue, cap)
        }
        ac = as_completed(list(futures), loop=client.loop)
        try:
            for fut in ac:
                item = futures.pop(fut)
                yield _done(item, fut)
                nxt = next(queue, None)
                if nxt is not None:
                    new = client.submit(fn, arg(nxt), pure=False)
                    futures[new] = nxt
                    ac.add(new)
        finally:
            for fut in futures:
                fut.cancel()


def _done(item: T, fut: Any) -> Done[T, Any]:
    try:
        return Done(item, fut.result())
    except Exception as e:  # the task could not execute; the run itself never raises
        return Done(item, None, f"{type(e).__name__}: {e}")


@dataclass(frozen=True)
class AllowedToFork(Generic[T, R]):
    """A Dask task. Dask workers run as daemons, which may not start children, but the
    planner runner forks one per call (and kills that child's process group itself)."""

    fn: Callable[[T], R]

    def __call__(self, item: T) -> R:
        mp.current_process()._config["daemon"] = False  # type: ignore[attr-defined]
        return self.fn(item)


def check_executors(jobs: int, scheduler: str | None) -> None:
    """The executor options of ``tamp evaluate``, checked before any work starts."""
    if jobs < 1:
        raise TampError(f"--jobs must be at least 1, got {jobs}")
    if scheduler is not None and not scheduler.startswith("tcp://"):
        raise TampError(f"--scheduler must look like tcp://HOST:PORT, got {scheduler!r}")


def map_values(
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
    check_executors(jobs, scheduler)
    work: Callable[[T], R] = fn if scheduler is None else AllowedToFork(fn)
    bar = tqdm(total=len(items), desc=progress_desc, unit="ep", disable=progress_desc is None)
    try:
        for done in map_unordered(work, items, jobs, scheduler):
            if done.error is not None:
                raise TampError(f"a task could not execute: {done.error}")
            bar.update(1)
            yield done.value  # type: ignore[misc]
    finally:
        bar.close()

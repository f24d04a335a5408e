"""The CLI's worker pools: ``batch --jobs N`` (one pool per batch, forked where the platform
allows it, one BLAS thread per worker, the costliest configs first, the reports in order) and
the steady runs of ``simulate --rpm LO:HI`` (:func:`speed_mapper`: Dask, a forked pool, or
here). The library takes the mapper it is given and never starts a pool itself."""

from __future__ import annotations

import gc
import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ..errors import OptionError
from ..studies.mappers import chunk_mapper

#: the variables BLAS libraries read their thread count from when they load
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _start_worker() -> None:
    """One BLAS thread per worker: two BLAS threads in each of two workers on two cores only
    fight over them (a batch's matrices are small). threadpoolctl sets every BLAS already
    loaded (numpy's, imported before the fork); the environment sets those loaded later
    (scipy's, imported by a worker whose config needs it)."""
    from threadpoolctl import threadpool_limits

    for name in BLAS_THREADS:
        os.environ[name] = "1"
    threadpool_limits(1, user_api="blas")


def _run(task: tuple[int, Callable[[str], Any], str]) -> tuple[int, Any]:
    index, work, path = task
    return index, work(path)


def cost(path: str) -> int:
    """A guess at a config's run time: its size in bytes (0 when it cannot be read)."""
    try:
        return os.path.getsize(path)
    except OSError:
        return 0


def schedule(paths: list[str], workers: int) -> tuple[list[int], int]:
    """The order the paths go out in, and the chunk size (paths per task).

    Costliest first (longest-processing-time scheduling, so the batch does not end waiting on
    one long config), but only within windows of ``8 * workers`` chunks taken in the given
    order: the results held back for the ordered output stay about one window, not the batch.
    Chunks of 1 to 8 paths, about 16 per worker, amortise a task's round trip.
    """
    chunk = max(1, min(8, len(paths) // (16 * workers)))
    window = 8 * workers * chunk
    order = [
        k
        for start in range(0, len(paths), window)
        for k in sorted(
            range(start, min(start + window, len(paths))), key=lambda k: -cost(paths[k])
        )
    ]
    return order, chunk


def pool_map(
    work: Callable[[str], Any], paths: list[str], workers: int, preload: Callable[[], None]
) -> Iterator[Any]:
    """``work(path)`` for each of ``paths`` on ``workers`` processes, yielded in the order of
    ``paths``.

    Forked where the platform allows it (not macOS, where fork is unsafe), after ``preload``
    has imported what every path needs, so the workers start warm, each with one BLAS thread.
    The paths go out as :func:`schedule` orders them, and each result is held back until every
    earlier path's result is in.
    """
    fork = "fork" in multiprocessing.get_all_start_methods() and sys.platform != "darwin"
    if fork:
        preload()
        gc.freeze()  # the parent's objects stay out of the workers' collections (no copies)
    context = multiprocessing.get_context("fork" if fork else "spawn")
    order, chunk = schedule(paths, workers)
    tasks = [(k, work, paths[k]) for k in order]
    done: dict[int, Any] = {}
    next_index = 0
    try:
        with context.Pool(workers, initializer=_start_worker) as pool:
            for index, result in pool.imap_unordered(_run, tasks, chunksize=chunk):
                done[index] = result
                while next_index in done:
                    yield done.pop(next_index)
                    next_index += 1
    finally:
        if fork:
            gc.unfreeze()


@contextmanager
def speed_mapper(jobs: int | None, dask: str | None, runs: int) -> Iterator[Any]:
    """How the steady runs of a sweep are mapped: Dask at ``dask``, else the process pool that
    ``batch`` uses (forked workers, results in order; ``--jobs`` as batch's), else here."""
    if jobs is not None and jobs < 1:
        raise OptionError(f"--jobs must be >= 1, got {jobs}")
    if dask:
        with chunk_mapper(dask) as mapper:
            yield mapper
        return
    from .batch import default_jobs

    workers = min(default_jobs(runs, jobs), runs)
    if workers <= 1:
        yield None
        return
    import multiprocessing

    with multiprocessing.get_context("fork").Pool(workers) as pool:
        yield lambda task, items: pool.map(task, items, chunksize=1)

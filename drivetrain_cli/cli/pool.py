"""The local worker pool of ``batch --jobs N``: one pool per batch, forked where the platform
allows it, one BLAS thread per worker, the costliest configs first, the reports in order."""

from __future__ import annotations

import ctypes
import gc
import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

#: OpenBLAS's setter of its thread count, as the builds name it (system, numpy's and scipy's
#: wheels); each takes a C int
_SETTERS = (
    "openblas_set_num_threads",
    "scipy_openblas_set_num_threads64_",
    "scipy_openblas_set_num_threads",
)


def blas_libraries() -> list[str]:
    """The OpenBLAS libraries loaded in this process (read from /proc/self/maps: Linux only,
    elsewhere none)."""
    try:
        maps = Path("/proc/self/maps").read_text()
    except OSError:
        return []
    found = []
    for line in maps.splitlines():
        fields = line.split(maxsplit=5)
        path = fields[5] if len(fields) == 6 else ""
        if "openblas" in os.path.basename(path).lower() and path not in found:
            found.append(path)
    return found


def limit_blas_threads(threads: int) -> int:
    """Set every loaded OpenBLAS to ``threads`` threads; returns how many libraries took it.

    Two BLAS threads in each of two workers on two cores only fight over them (the batch's
    matrices are small); the environment variables come too late, numpy being imported before
    the workers fork.
    """
    done = 0
    for path in blas_libraries():
        try:
            library = ctypes.CDLL(path)
        except OSError:
            continue
        for name in _SETTERS:
            setter = getattr(library, name, None)
            if setter is not None:
                setter.argtypes = [ctypes.c_int]
                setter.restype = None
                setter(threads)
                done += 1
                break
    return done


def _start_worker() -> None:
    limit_blas_threads(1)


def _run(task: tuple[int, Callable[[str], Any], str]) -> tuple[int, Any]:
    index, work, path = task
    return index, work(path)


def cost(path: str) -> int:
    """A guess at a config's run time: its size in bytes (0 when it cannot be read)."""
    try:
        return os.path.getsize(path)
    except OSError:
        return 0


def pool_map(
    work: Callable[[str], Any], paths: list[str], workers: int, preload: Callable[[], None]
) -> Iterator[Any]:
    """``work(path)`` for each of ``paths`` on ``workers`` processes, yielded in the order of
    ``paths``.

    Forked where the platform allows it (not macOS, where fork is unsafe), after ``preload``
    has imported what every path needs, so the workers start warm. The paths go out the
    costliest first (see :func:`cost`), in chunks small enough to balance the load, and the
    results are held back until every earlier path's result is in.
    """
    fork = "fork" in multiprocessing.get_all_start_methods() and sys.platform != "darwin"
    if fork:
        preload()
        gc.freeze()  # the parent's objects stay out of the workers' collections (no copies)
    context = multiprocessing.get_context("fork" if fork else "spawn")
    order = sorted(range(len(paths)), key=lambda k: -cost(paths[k]))
    tasks = [(k, work, paths[k]) for k in order]
    chunk = max(1, len(paths) // (16 * workers))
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

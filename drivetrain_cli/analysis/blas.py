"""The BLAS thread policy of the dense solvers: one thread, unless the user chose otherwise.

A driveline's matrices are small for a BLAS (tens to a few thousand rows). On a busy machine the
threads of a multi-threaded BLAS spin on cores that other processes hold:
``benchmarks/bench_blas.py`` measured on this project's 2-core machine under load (load average
12) ``numpy.linalg.eigh`` of 50×50 at 0.49 ms with one thread against 104 ms with two, and
``eig`` of 400×400 at 1.2 s against 18 s; no size up to 800 was faster with two (the bench
prints the crossover of the machine it runs on, busy and idle). So every call this module wraps
runs single-threaded when its matrix has at least :data:`SINGLE_THREAD_FROM` rows; below that the
BLAS computes in the calling thread anyway, and finding the BLAS (once a process, 10-40 ms)
is not worth it.

A user's own ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS``, ``MKL_NUM_THREADS``,
``BLIS_NUM_THREADS`` or ``DRIVETRAIN_BLAS_THREADS`` (a number, or ``default`` for the BLAS's
own choice) always wins: nothing is limited then.
"""

from __future__ import annotations

import functools
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from typing import Any

SINGLE_THREAD_FROM = 32
"""Matrices with at least this many rows are solved with one BLAS thread (see the module)."""

USER_SETTINGS = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "DRIVETRAIN_BLAS_THREADS",
)


def user_chose() -> bool:
    """Whether the environment sets the BLAS's thread count (then it is never changed)."""
    return any(os.environ.get(name) for name in USER_SETTINGS)


def blas_threads(rows: int) -> Any:
    """A context in which a dense solve of a matrix with ``rows`` rows runs: one BLAS thread
    from :data:`SINGLE_THREAD_FROM` rows on, unless the user set a thread count."""
    if rows < SINGLE_THREAD_FROM or user_chose():
        return nullcontext()
    return _one_thread()


def one_thread() -> Any:
    """A context in which a whole serial run (a batch's configs one after another) has one BLAS
    thread, as each pool worker has (:mod:`..studies.mappers`), unless the user set a thread
    count. Below :data:`SINGLE_THREAD_FROM` rows a solve is not limited, but a product of a
    small model's matrices with thousands of frequency columns is threaded by the BLAS:
    ``batch --jobs 1`` of 112 small configs took 7.9 s with two threads against 3.2 s with one
    (benchmarks/bench_all.py)."""
    return nullcontext() if user_chose() else _one_thread()


def _controller() -> Any:
    """The process's threadpoolctl controller, made at the first large solve (numpy's BLAS is
    loaded by then) and again after an import (a BLAS loaded since, scipy's, is limited too);
    a limit through it costs about 2 µs, finding the BLAS 1-3 ms."""
    return _controller_for(len(sys.modules))


@functools.lru_cache(maxsize=1)
def _controller_for(modules: int) -> Any:
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextmanager
def _one_thread() -> Iterator[None]:
    with _controller().limit(limits=1, user_api="blas"):
        yield

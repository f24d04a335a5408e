"""The BLAS thread policy of the dense solvers (analysis/blas.py): one thread for a large enough
matrix, the user's own thread setting always winning, and the same numbers either way."""

from __future__ import annotations

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from drivetrain_cli.analysis import blas
from drivetrain_cli.analysis.eigensolve import eigenpairs
from drivetrain_cli.model import Inertia, Network, Shaft, assemble


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


@pytest.fixture
def no_user_setting(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in blas.USER_SETTINGS:
        monkeypatch.delenv(name, raising=False)


def test_large_solves_run_one_thread(no_user_setting: None) -> None:
    with blas.blas_threads(blas.SINGLE_THREAD_FROM):
        assert set(_blas_threads()) == {1}


def test_small_solves_are_left_alone(no_user_setting: None) -> None:
    before = _blas_threads()
    with blas.blas_threads(blas.SINGLE_THREAD_FROM - 1):
        assert _blas_threads() == before


@pytest.mark.parametrize("name", blas.USER_SETTINGS)
def test_the_users_setting_wins(name: str, no_user_setting: None, monkeypatch) -> None:
    monkeypatch.setenv(name, "2")
    before = _blas_threads()
    with blas.blas_threads(10_000):
        assert _blas_threads() == before


def test_limited_solve_is_the_same_solve(no_user_setting: None, monkeypatch) -> None:
    """A 60-DOF chain: the limited eigen-solution equals the unlimited one (to rounding: the
    kernels block differently)."""
    n = 60
    net = Network(
        "chain",
        tuple(Inertia(f"j{i}", 0.01 * (1 + i % 7)) for i in range(n)),
        tuple(Shaft(f"s{i}", f"j{i}", f"j{i + 1}", 1e4 * (1 + i % 3)) for i in range(n - 1)),
    )
    system = assemble(net)
    lam, X, _ = eigenpairs(system)
    monkeypatch.setenv("DRIVETRAIN_BLAS_THREADS", "default")
    lam0, X0, _ = eigenpairs(system)
    np.testing.assert_allclose(lam, lam0, rtol=1e-12, atol=1e-6)
    assert np.all(np.abs(np.abs(np.sum(X * X0 * system.M.diagonal()[:, None], axis=0)) - 1) < 1e-9)


def test_a_blas_loaded_after_the_first_limit_is_limited_too() -> None:
    """scipy's OpenBLAS, loaded after a serial batch's first config (numpy's alone then), runs
    one thread under the next limit as numpy's does (a fresh process: scipy not loaded yet)."""
    import json
    import os
    import subprocess
    import sys

    code = (
        "import json\n"
        "from threadpoolctl import threadpool_info\n"
        "from drivetrain_cli.analysis import blas\n"
        "with blas.one_thread(): pass\n"
        "import scipy.linalg\n"
        "with blas.one_thread():\n"
        "    print(json.dumps([i['num_threads'] for i in threadpool_info()"
        " if i['user_api'] == 'blas']))\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in blas.USER_SETTINGS}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    threads = json.loads(out.stdout)
    assert len(threads) >= 2 and set(threads) == {1}, threads

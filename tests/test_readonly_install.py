"""The compiled kernel caches in the user's cache folder: a read-only install runs `simulate`."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("numba")

ROOT = Path(__file__).resolve().parents[1]
NOTICE = "compiling the time-domain kernel (first run only)"


def _read_only_copy(site: Path) -> Path:
    """The package copied into ``site`` (no caches), every file and folder without write bits."""
    package = site / "drivetrain_cli"
    shutil.copytree(ROOT / "drivetrain_cli", package, ignore=shutil.ignore_patterns("__pycache__"))
    for folder, dirs, files in os.walk(site):
        for name in [*dirs, *files]:
            path = Path(folder, name)
            path.chmod(path.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    site.chmod(site.stat().st_mode & ~stat.S_IWUSR)
    return package


def _files(folder: Path) -> set[Path]:
    return {p for p in folder.rglob("*") if p.is_file()}


def _numbers(text: str) -> object:
    """The ``--json`` payload without its wall-clock figures (real-time factors, timings)."""

    def strip(value: object) -> object:
        if isinstance(value, dict):
            wall = ("time_factor", "timing_s")
            return {k: strip(v) for k, v in value.items() if not any(w in k for w in wall)}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value

    return strip(json.loads(text))


def _simulate(site: Path, cache: Path, out: Path) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k.startswith(("OPENBLAS", "OMP", "MKL", "PATH"))}
    env |= {"PYTHONPATH": str(site), "XDG_CACHE_HOME": str(cache), "HOME": str(cache / "home")}
    env |= {"PYTHONDONTWRITEBYTECODE": "1", "MPLBACKEND": "Agg", "COLUMNS": "200"}
    command = [sys.executable, "-m", "drivetrain_cli", "simulate"]
    args = [str(ROOT / "configs/paper_engine.yaml"), "--rpm", "1800", "--duration", "0.25"]
    return subprocess.run(
        [*command, *args, "--no-plots", "--json", "--out", str(out)],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.mark.slow
def test_read_only_install_runs_simulate_and_caches_in_the_user_folder(tmp_path: Path) -> None:
    site, cache = tmp_path / "site", tmp_path / "cache"
    package = _read_only_copy(site)
    before = _files(package)
    try:
        first = _simulate(site, cache, tmp_path / "out1")
        assert first.returncode == 0, first.stderr
        assert NOTICE in first.stderr
        kernels = list((cache / "drivetrain" / "numba").rglob("jit.integrate-*.nbi"))
        assert kernels, "the compiled kernel is cached in $XDG_CACHE_HOME/drivetrain/numba"
        assert _files(package) == before, "nothing is written beside the installed package"
        second = _simulate(site, cache, tmp_path / "out2")
        assert second.returncode == 0, second.stderr
        assert NOTICE not in second.stderr  # the cache is used: no compile, no notice
        # the same numbers from the cached kernel (the wall-clock speed aside)
        assert _numbers(second.stdout) == _numbers(first.stdout)
    finally:
        for folder, dirs, _ in os.walk(site):
            for name in dirs:
                Path(folder, name).chmod(0o755)
        site.chmod(0o755)


def test_numba_cache_dir_wins(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from drivetrain_cli.analysis.time.jit_cache import cache_dir

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert cache_dir() == tmp_path / "mine"


def test_user_cache_folder_follows_xdg(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from drivetrain_cli.analysis.time import jit_cache

    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(jit_cache.sys, "platform", "linux")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert jit_cache.cache_dir() == tmp_path / "xdg" / "drivetrain" / "numba"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")  # the spec: relative paths are invalid
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert jit_cache.cache_dir() == tmp_path / "home" / ".cache" / "drivetrain" / "numba"


def test_another_copys_kernel_is_not_this_ones(tmp_path: Path, monkeypatch) -> None:
    """The first-run notice asks for this copy's kernel: another checkout's or install's in
    the same cache, or an index older than the source (an edit, an upgrade), means a compile."""
    import hashlib
    import os

    from drivetrain_cli.analysis.time import jit_cache

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    other = tmp_path / f"time_{hashlib.sha1(b'/elsewhere/time').hexdigest()}"
    other.mkdir()
    (other / "jit.integrate-150.py311.nbi").write_bytes(b"")
    assert not jit_cache.compiled()
    source = os.path.abspath(Path(jit_cache.__file__).with_name("jit.py"))
    where = os.path.dirname(source)
    mine = tmp_path / f"time_{hashlib.sha1(where.encode()).hexdigest()}"
    mine.mkdir()
    index = mine / "jit.integrate-150.py311.nbi"
    index.write_bytes(b"")
    assert jit_cache.compiled()
    os.utime(index, (os.stat(source).st_mtime - 10.0,) * 2)
    assert not jit_cache.compiled()

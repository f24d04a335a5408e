"""Where numba caches the compiled time-domain kernel: the user's cache folder, never the package.

numba's own default writes ``__pycache__`` beside the source, which fails in a read-only install
(system site-packages, containers) and leaves binary files in a source checkout. This module
points numba at one folder per user before :mod:`.jit` is compiled:

- ``NUMBA_CACHE_DIR`` when the user set it (numba reads it itself; it always wins);
- else the platform's user cache folder (XDG Base Directory Specification 0.8 on Linux and other
  Unix: ``$XDG_CACHE_HOME`` or ``~/.cache``; ``~/Library/Caches`` on macOS; ``%LOCALAPPDATA%``
  on Windows), sub-folder ``drivetrain/numba``;
- else, when that folder cannot be created (a read-only home), a per-user folder in the system
  temporary directory.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

SUBDIR = ("drivetrain", "numba")
KERNEL = "jit.integrate-*.nbi"  # numba's index file of the compiled integration loop


def user_cache_root() -> Path:
    """The platform's per-user cache folder (not created)."""
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or str(Path.home() / "AppData" / "Local")
        return Path(base)
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches"
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    return Path(xdg) if os.path.isabs(xdg) else Path.home() / ".cache"  # XDG: relative is invalid


def cache_dir() -> Path:
    """The folder numba caches drivetrain's kernels in (``NUMBA_CACHE_DIR`` wins), created."""
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if chosen:
        return Path(chosen)
    user = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    for folder in (
        user_cache_root().joinpath(*SUBDIR),
        Path(tempfile.gettempdir()) / f"drivetrain-numba-{user}",
    ):
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(folder, os.W_OK):
            return folder
    return folder  # numba then warns that it cannot cache, and compiles every run


def configure() -> None:
    """Point numba's cache at :func:`cache_dir`; call before :mod:`.jit` is first imported."""
    import numba

    if not os.environ.get("NUMBA_CACHE_DIR"):
        numba.config.CACHE_DIR = str(cache_dir())


def compiled() -> bool:
    """True if the cache already holds the compiled integration loop of this copy of the
    package (so no compile this run): numba keeps it in a sub-folder named after the source's
    folder and the SHA-1 of that folder's path (numba.core.caching's cache locator), and
    compiles again when the source is newer than its index (an edit, an upgrade). Another
    install's or checkout's kernel in the same cache does not count."""
    source = os.path.abspath(Path(__file__).with_name("jit.py"))
    where = os.path.dirname(source)
    sub = f"{os.path.basename(where)}_{hashlib.sha1(where.encode()).hexdigest()}"
    folder = cache_dir() / sub
    if not folder.is_dir():
        return False
    stamp = os.stat(source).st_mtime
    return any(index.stat().st_mtime >= stamp for index in folder.glob(KERNEL))

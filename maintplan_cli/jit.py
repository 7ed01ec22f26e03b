"""numba's on-disk cache: where it lives, and whether a first run compiles the kernels.

numba keys a cached kernel to its own source file only: a kernel that calls one from another
module (every planner calls ``kernels_robot``) keeps its stale machine code when only that
module changes, and silently runs the old callee. :func:`configure_cache` therefore points
numba at a cache directory named after a hash of every kernel source file, so any change
to any of them starts a fresh cache (installed packages never change, so theirs stays).
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

KEEP = 3  # cache directories kept (several checkouts or versions on one machine)


def kernel_sources(root: Path | None = None) -> list[Path]:
    """The package's numba kernel modules: by convention every njit function lives in a
    ``*kernel*.py`` module of a stage package (two globs, not a walk of the whole tree:
    this runs at every start, 0.6 ms against 3 ms)."""
    root = root or Path(__file__).resolve().parent
    return sorted([*root.glob("*kernel*.py"), *root.glob("*/*kernel*.py")])


def cache_dir(root: Path | None = None, base: Path | None = None) -> Path:
    """``$XDG_CACHE_HOME/maintplan/numba-<hash of the kernel sources>`` (~/.cache by default)."""
    root = root or Path(__file__).resolve().parent
    h = hashlib.blake2b(digest_size=8)
    for p in kernel_sources(root):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    base = base or Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "maintplan"
    return base / f"numba-{h.hexdigest()}"


def configure_cache(root: Path | None = None, base: Path | None = None, environ=None) -> None:
    """Set NUMBA_CACHE_DIR (unless the user did) before numba is imported; keep the newest
    KEEP directories. Where the directory cannot be made, numba's default stays."""
    environ = os.environ if environ is None else environ
    if "NUMBA_CACHE_DIR" in environ:
        return
    try:
        d = cache_dir(root, base)
        if not d.is_dir():
            d.mkdir(parents=True, exist_ok=True)
            old = sorted((p for p in d.parent.glob("numba-*") if p != d), key=lambda p: p.stat().st_mtime)
            for p in old[: max(len(old) - (KEEP - 1), 0)]:
                shutil.rmtree(p, ignore_errors=True)
        if not os.access(d, os.W_OK):
            return
    except OSError:
        return
    environ["NUMBA_CACHE_DIR"] = str(d)


def uncached(*dispatchers) -> bool:
    """True when some ``@njit(cache=True)`` dispatcher has no cache index on disk yet.

    That is a fresh install (or kernels changed since): its first call compiles, which takes
    seconds to tens of seconds. The index path is numba's private API, so any surprise
    there counts as cached (no message rather than a wrong one).
    """
    for d in dispatchers:
        try:
            if not os.path.exists(d._cache._cache_file._index_path):
                return True
        except AttributeError:
            return False
    return False

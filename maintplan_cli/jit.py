"""The kernel registry, and numba's on-disk cache: where it lives, keyed by the kernel sources.

:data:`KERNELS` lists every module of compiled (numba) kernels, each a ``kernels_<topic>.py``
of its stage, with the warm-up job that compiles it (:mod:`maintplan_cli.warmup`). The cache
key and the warm-up find kernels through it, not through a file-name glob; a test checks
that every module that imports numba is registered.

numba keys a cached kernel to its own source file only: a kernel that calls one from another
module (every planner calls ``kernels_robot``) keeps its stale machine code when only that
module changes, and silently runs the old callee. :func:`configure_cache` therefore points
numba at a cache directory named after a hash of every registered source, so any change to
any of them starts a fresh cache (installed packages never change, so theirs stays).

The cache directory is set when numba is first imported (:func:`install_import_hook`), not
when ``maintplan_cli`` is: a command that runs no kernel neither hashes the sources nor
imports numba (0.3 s of CPU).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

KEEP = 3  # cache directories kept (several checkouts or versions on one machine)

# (module under maintplan_cli, the warm-up jobs that compile its kernels); ``codes`` holds the
# constants the kernels compile in (no job: nothing of its own to compile)
KERNELS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("codes", ()),
    ("sequence.kernels_nn", ("stages",)),
    ("sequence.kernels_dp", ("stages",)),
    ("sequence.kernels_ls", ("stages",)),
    ("sequence.kernels_astar", ("stages",)),
    ("fuse.kernels_bayes", ("stages",)),
    ("mapping.kernels_raycast", ("stages",)),
    ("asd.kernels_division", ("stages",)),
    ("robots.kernels_ik", ("robot",)),
    ("robots.kernels_robot", ("robot",)),
    ("robots.kernels_primitives", ("exact",)),
    ("pathplan.kernels_connect", ("exact",)),
    ("pathplan.kernels_lattice", ("lattice",)),
    ("pathplan.kernels_rrt", ("rrt", "birrt")),
)
KERNEL_MODULES = tuple(f"maintplan_cli.{m}" for m, _ in KERNELS)


def kernel_jobs() -> list[str]:
    """The warm-up jobs of the registered kernel modules, in registry order."""
    return list(dict.fromkeys(j for _, jobs in KERNELS for j in jobs))
_ROOT = Path(__file__).resolve().parent


def kernel_sources(root: Path | None = None, modules=None) -> list[Path]:
    """The registered kernel modules' files (``modules``: dotted names under the package root,
    default :data:`KERNELS`); those missing under ``root`` are left out."""
    root = root or _ROOT
    names = [m for m, _ in KERNELS] if modules is None else list(modules)
    paths = (root.joinpath(*m.split(".")).with_suffix(".py") for m in names)
    return sorted(p for p in paths if p.is_file())


def cache_dir(root: Path | None = None, base: Path | None = None, modules=None) -> Path:
    """``$XDG_CACHE_HOME/maintplan/numba-<hash of the kernel sources>`` (~/.cache by default)."""
    import hashlib

    root = root or _ROOT
    h = hashlib.blake2b(digest_size=8)
    for p in kernel_sources(root, modules):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    base = base or Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "maintplan"
    return base / f"numba-{h.hexdigest()}"


def configure_cache(root: Path | None = None, base: Path | None = None, environ=None, modules=None) -> None:
    """Set NUMBA_CACHE_DIR (unless the user did) before numba is imported; keep the newest
    KEEP directories. Where the directory cannot be made, numba's default stays."""
    import shutil

    environ = os.environ if environ is None else environ
    if "NUMBA_CACHE_DIR" in environ:
        return
    try:
        d = cache_dir(root, base, modules)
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


class _NumbaHook:
    """A meta-path finder that configures the cache the first time ``numba`` is imported, by
    whichever module, then steps aside (it finds nothing itself)."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name == "numba":
            uninstall_import_hook()
            configure_cache()
        return None


def install_import_hook() -> None:
    """Configure the cache at numba's first import (at once if numba is imported already)."""
    if "numba" in sys.modules:
        configure_cache()  # (too late for this process; its children inherit the variable)
        return
    if not any(isinstance(f, _NumbaHook) for f in sys.meta_path):
        sys.meta_path.insert(0, _NumbaHook())


def uninstall_import_hook() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if not isinstance(f, _NumbaHook)]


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

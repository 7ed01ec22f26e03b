"""The kernel registry and numba's cache directory (maintplan_cli.jit)."""

from __future__ import annotations

import importlib
import os
import re
import subprocess
import sys
from pathlib import Path

from maintplan_cli import jit

PKG = Path(jit.__file__).resolve().parent


def test_every_module_that_imports_numba_is_a_registered_kernel_module():
    uses = set()
    for p in PKG.rglob("*.py"):
        if re.search(r"^\s*(from numba\b|import numba\b)", p.read_text(), re.M):
            uses.add(".".join(p.relative_to(PKG).with_suffix("").parts))
    registered = {m for m, _ in jit.KERNELS}
    assert uses <= registered, sorted(uses - registered)
    for m in registered - {"codes"}:
        assert re.fullmatch(r"[a-z_]+\.kernels_[a-z]+", m), m  # kernels_<topic>.py inside its stage
    assert len(jit.kernel_sources()) == len(jit.KERNELS)  # every registered file exists


def test_every_registered_job_is_a_warmup_job():
    from maintplan_cli.warmup import JOBS

    assert set(jit.kernel_jobs()) == set(JOBS)  # every job compiles some registered module


def test_uncached_is_true_until_the_first_compile(tmp_path, monkeypatch):
    """The first-run notice rests on numba's cache index: missing before the first call of a
    cache=True kernel, written by it."""
    (tmp_path / "mp_jit_probe.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef add1(x):\n    return x + 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    mod = importlib.import_module("mp_jit_probe")
    assert jit.uncached(mod.add1)
    assert mod.add1(1) == 2
    assert not jit.uncached(mod.add1)


def test_cache_dir_follows_every_registered_source_and_nothing_else(tmp_path):
    """numba keys a cached kernel to its own file only; the cache directory is named after all
    registered sources, so editing a callee's module moves every kernel to a fresh cache."""
    pkg = tmp_path / "pkg"
    (pkg / "pathplan").mkdir(parents=True)
    (pkg / "pathplan" / "kernels_robot.py").write_text("A = 1\n")
    (pkg / "pathplan" / "kernels_rrt.py").write_text("B = 1\n")
    (pkg / "pathplan" / "kernels_old.py").write_text("D = 1\n")  # named like one, not registered
    (pkg / "pathplan" / "planner.py").write_text("C = 1\n")
    mods = ["pathplan.kernels_robot", "pathplan.kernels_rrt"]
    assert [p.name for p in jit.kernel_sources(pkg, mods)] == ["kernels_robot.py", "kernels_rrt.py"]
    first = jit.cache_dir(pkg, tmp_path / "cache", mods)
    (pkg / "pathplan" / "planner.py").write_text("C = 2\n")
    (pkg / "pathplan" / "kernels_old.py").write_text("D = 2\n")
    assert jit.cache_dir(pkg, tmp_path / "cache", mods) == first
    (pkg / "pathplan" / "kernels_robot.py").write_text("A = 2\n")
    assert jit.cache_dir(pkg, tmp_path / "cache", mods) != first
    assert jit.cache_dir(pkg, tmp_path / "cache", mods).parent == tmp_path / "cache"


def test_kernel_caches_of_old_sources_are_pruned(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    made = []
    for v in range(jit.KEEP + 2):
        (pkg / "kernels_x.py").write_text(f"V = {v}\n")
        env = {}
        jit.configure_cache(pkg, tmp_path / "cache", env, modules=["kernels_x"])
        made.append(env["NUMBA_CACHE_DIR"])
        os.utime(made[-1], (1e9 + v, 1e9 + v))  # the age order, whatever the file system's mtime resolution
    left = sorted(str(p) for p in (tmp_path / "cache").iterdir())
    assert left == sorted(made[-jit.KEEP:])  # the newest KEEP, the current one included


def _probe(env, code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          check=True).stdout.split()


def test_the_cache_is_set_when_numba_is_first_imported_not_before(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    code = ("import os, sys, maintplan_cli; a = os.environ.get('NUMBA_CACHE_DIR'); "
            "from maintplan_cli.sequence import kernels_nn; import numba; "
            "print(a, os.environ.get('NUMBA_CACHE_DIR'), numba.config.CACHE_DIR)")
    before, after, numba_dir = _probe(env, code)
    assert before == "None"  # importing the package hashes nothing
    assert after == numba_dir == str(jit.cache_dir(base=tmp_path / "maintplan"))
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")  # the user's own choice wins
    assert _probe(env, code)[1:] == [str(tmp_path / "mine")] * 2

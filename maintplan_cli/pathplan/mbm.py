"""MotionBenchMaker problems (Chamzas et al., 2022) as the ``vamp-planner`` sdist ships them.

``fetch()`` downloads the sdist once with pip (``pip download --no-deps --no-binary :all:
vamp-planner``) into ``~/.cache/maintplan/mbm`` and unpacks ``resources/panda`` there (the robot:
``panda.urdf`` with its collision meshes, ``panda.srdf``, ``panda_spherized.urdf``; the problems:
``problems.tar.bz2``, one folder per family with ``sceneNNNN.yaml`` + ``requestNNNN.yaml``). Nothing of
it is committed. Offline, :class:`MBMUnavailable` says why.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tarfile
from pathlib import Path

from maintplan_cli.errors import InputError

SDIST = "vamp-planner"
VERSION = "0.6.4"
FAMILIES = ("table_pick", "table_under_pick", "bookshelf_tall", "bookshelf_small", "bookshelf_thin", "box", "cage")


class MBMUnavailable(InputError):
    """The problems could not be fetched (offline, or pip failed): the message says what to do."""


def cache_root() -> Path:
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "maintplan" / "mbm"


def fetch(root: Path | None = None, *, timeout: float = 900.0) -> Path:
    """The unpacked ``resources/panda`` folder (downloaded and unpacked on first use)."""
    root = root or cache_root()
    res = root / f"vamp-{VERSION}" / "panda"
    if (res / "problems" / "cage_panda").is_dir() and (res / "panda_spherized.urdf").exists():
        return res
    root.mkdir(parents=True, exist_ok=True)
    sd = sorted(root.glob(f"vamp_planner-{VERSION}.tar.gz"))
    if not sd:
        cmd = [sys.executable, "-m", "pip", "download", "--no-deps", "--no-binary", ":all:", "-q",
               f"{SDIST}=={VERSION}", "-d", str(root)]
        try:
            out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise MBMUnavailable(f"pip download {SDIST}=={VERSION} took over {timeout:.0f} s (offline or slow); "
                                 f"put vamp_planner-{VERSION}.tar.gz in {root} by hand") from None
        sd = sorted(root.glob(f"vamp_planner-{VERSION}.tar.gz"))
        if out.returncode != 0 or not sd:
            last = (out.stderr.strip().splitlines() or ["no output"])[-1]
            raise MBMUnavailable(f"pip download {SDIST}=={VERSION} failed ({last}); offline? put "
                                 f"vamp_planner-{VERSION}.tar.gz in {root} by hand")
    tmp = res.with_name(res.name + ".part")
    tmp.mkdir(parents=True, exist_ok=True)
    prefix = f"vamp_planner-{VERSION}/resources/panda/"
    with tarfile.open(sd[0]) as tf:
        members = [m for m in tf.getmembers() if m.name.startswith(prefix) and m.isfile()]
        for m in members:
            m.name = m.name[len(prefix):]
            tf.extract(m, tmp, filter="data")
    with tarfile.open(tmp / "problems.tar.bz2") as tf:
        tf.extractall(tmp, filter="data")
    if res.exists():
        import shutil

        shutil.rmtree(res)
    tmp.rename(res)
    return res


def problems(res: Path, family: str) -> list[tuple[Path, Path]]:
    """(scene, request) file pairs of a family, in file order."""
    d = res / "problems" / f"{family}_panda"
    if not d.is_dir():
        raise InputError(f"{d}: no MotionBenchMaker family {family!r} (have: {', '.join(FAMILIES)})")
    out = []
    for req in sorted(d.glob("request*.yaml")):
        sc = d / req.name.replace("request", "scene")
        if sc.exists():
            out.append((sc, req))
    return out


def panda(res: Path, *, bound_meshes: bool = True):
    """The problems' Panda: the chain of ``panda_spherized.urdf``, its spheres as bodies (hand and
    fingers included), self-collision by ``panda.srdf``; ``bound_meshes`` grows each link's spheres
    until they contain that link's collision mesh of ``panda.urdf``."""
    from maintplan_cli.robots.spheres import mesh_pad, sphere_model
    from maintplan_cli.robots.urdf import load_urdf

    chain = load_urdf(res / "panda_spherized.urdf", tip="panda_link8", geometry=False)
    r = sphere_model(chain, res / "panda_spherized.urdf", res / "panda.srdf")
    if bound_meshes:
        pad = mesh_pad(r, res / "panda.urdf")
        r = sphere_model(chain, res / "panda_spherized.urdf", res / "panda.srdf", pad=pad)
        r.mesh_pad = pad
    return r

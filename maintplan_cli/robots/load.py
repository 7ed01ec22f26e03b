"""``load_robot(spec)``: a robot from its command-line spelling.

``sphere:R`` (a point robot of radius R), ``ur5`` / ``panda`` (built-in DH models), a DH
table ``.yaml`` or a ``.urdf``. Kept apart from :mod:`robot` so that the loaders (dh, urdf)
import the model and nothing imports back (no import circle).
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.errors import InputError, UsageError, did_you_mean
from maintplan_cli.robots import dh
from maintplan_cli.robots.robot import Robot, point_robot
from maintplan_cli.robots.urdf import load_urdf


def check_robot_spec(spec: str) -> None:
    """Raise UsageError (exit 2) unless ``spec`` is spelt as one of the robots :func:`load_robot` knows.

    For a command that only writes the robot's name (compile-dsl's header): the spelling is
    checked here, the robot itself (radius, file) by :func:`load_robot`.
    """
    s = str(spec).strip()
    if s.startswith("sphere:") or s.lower() in dh.BUILTIN or s.lower().endswith((".yaml", ".yml", ".urdf")):
        return
    raise UsageError(f"--robot {s}: not a known robot (known: {', '.join(dh.BUILTIN)}, sphere:R, "
                     f"a DH table .yaml or a .urdf file){did_you_mean(s, dh.BUILTIN)}")


def load_robot(spec: str, *, base: np.ndarray | None = None) -> Robot:
    """``sphere:R`` | ``ur5`` | ``panda`` | a DH table (.yaml/.yml) | a URDF (.urdf)."""
    s = str(spec).strip()
    if s.startswith("sphere:"):
        try:
            return point_robot(float(s.split(":", 1)[1]))
        except ValueError:
            raise InputError(f"--robot {s}: expected sphere:R with R a radius in m, e.g. sphere:0.03") from None

    if s.lower() in dh.BUILTIN:
        r = dh.builtin(s.lower())
    elif s.lower().endswith((".yaml", ".yml")):
        r = dh.load_dh_yaml(s)
    elif s.lower().endswith(".urdf"):
        r = load_urdf(s)
    else:
        raise InputError(f"--robot {s}: use sphere:R, ur5, panda, a DH table .yaml or a .urdf file")
    if base is not None:
        r.base = np.asarray(base, dtype=float)
    return r

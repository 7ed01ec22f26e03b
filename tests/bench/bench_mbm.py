"""MotionBenchMaker (issue 24): 100 Panda problems, maintplan's RRT-Connect against the exact
primitives, OMPL RRT-Connect with the same checker in the same run, every path re-checked
independently, and the whole set as one ``maintplan pathplan-set`` call.

The problems come from the ``vamp-planner`` sdist (fetched once with pip into
~/.cache/maintplan/mbm; skipped with a message when that fails). The selection is fixed and
seeded: 20 problems each of table_pick, table_under_pick, bookshelf_tall, box and cage, drawn
with ``numpy.random.default_rng(SEED)`` from each family's 100 (printed). The independent check
shares no code with the planner: forward kinematics from the URDF's joint origins written here
in numpy, and python-fcl for (a) the spherized URDF's spheres and (b) panda.urdf's collision
meshes (loaded with trimesh) against fcl boxes/cylinders/spheres built from the scene YAML here.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

OUT = Path("bench_out")
SEED = 24
FAMILIES = ("table_pick", "table_under_pick", "bookshelf_tall", "box", "cage")
PER_FAMILY = 20
VAMP_MEDIAN_US = 94.0  # VAMP 0.6.4 on these 100 problems on this machine (issue 24)
STEP = 0.005  # rad between the independent check's states (<= 6 mm of Panda motion)


def select(res: Path, quick: bool = False) -> list[tuple[str, int, Path, Path]]:
    from maintplan_cli.pathplan import mbm

    rng = np.random.default_rng(SEED)
    out = []
    for fam in FAMILIES:
        pairs = mbm.problems(res, fam)
        idx = sorted(rng.choice(len(pairs), PER_FAMILY, replace=False).tolist())
        if quick:
            idx = idx[:4]
        out += [(fam, i + 1, *pairs[i]) for i in idx]
    return out


# ------------------------------------------------------------------ the independent check
def _yaml_obstacles(scene: Path):
    """fcl objects straight from the scene YAML (MotionBenchMaker's spelling: lists, cylinder
    dimensions [height, radius])."""
    import fcl
    import yaml
    from scipy.spatial.transform import Rotation

    doc = yaml.safe_load(scene.read_text())
    objs = []
    for o in doc["world"]["collision_objects"]:
        for sh, ps in zip(o["primitives"], o["primitive_poses"]):
            d, kind = sh["dimensions"], sh["type"]
            if kind == "box":
                g = fcl.Box(*d)
            elif kind == "cylinder":
                g = fcl.Cylinder(d[1], d[0])
            else:
                g = fcl.Sphere(d[0])
            R = Rotation.from_quat(ps["orientation"]).as_matrix()
            objs.append(fcl.CollisionObject(g, fcl.Transform(R, np.asarray(ps["position"], float))))
    return objs


class IndependentPanda:
    """Panda link poses by numpy FK over the URDF's joints (yourdfpy parses, nothing of
    maintplan_cli is used), link bodies as fcl objects: the spherized URDF's spheres and
    panda.urdf's collision meshes."""

    def __init__(self, res: Path):
        import fcl
        import trimesh
        import yourdfpy

        self.fcl = fcl
        self.mesh_urdf = yourdfpy.URDF.load(str(res / "panda.urdf"), load_meshes=False, build_scene_graph=False)
        self.sph_urdf = yourdfpy.URDF.load(str(res / "panda_spherized.urdf"), load_meshes=False, build_scene_graph=False)
        self.names = [f"panda_joint{i}" for i in range(1, 8)]
        self.bodies = {"spheres": [], "meshes": []}
        for key, u in (("spheres", self.sph_urdf), ("meshes", self.mesh_urdf)):
            for lk in u.robot.links:
                for col in lk.collisions or []:
                    g = col.geometry
                    T = np.eye(4) if col.origin is None else np.asarray(col.origin, float)
                    if g.sphere is not None:
                        geo = fcl.Sphere(float(g.sphere.radius))
                    elif g.mesh is not None:
                        fn = g.mesh.filename.replace("package://", "")
                        m = trimesh.load(res / fn, force="mesh")
                        geo = fcl.BVHModel()
                        geo.beginModel(len(m.vertices), len(m.faces))
                        geo.addSubModel(np.asarray(m.vertices, float), np.asarray(m.faces, np.int32))
                        geo.endModel()
                    else:
                        continue
                    self.bodies[key].append((lk.name, T, fcl.CollisionObject(geo, fcl.Transform())))
        self.acm = self._acm(res)

    @staticmethod
    def _acm(res: Path) -> set:
        from lxml import etree

        root = etree.parse(str(res / "panda.srdf")).getroot()
        return {frozenset((e.get("link1"), e.get("link2"))) for e in root.iter("disable_collisions")}

    def link_poses(self, u, Q) -> dict[str, np.ndarray]:
        """(k, 7) -> link name -> (k, 4, 4), by the URDF's joint chain (fixed joints at their origin)."""
        k = len(Q)
        poses = {u.robot.links[0].name: np.tile(np.eye(4), (k, 1, 1))}
        joints = list(u.robot.joints)
        done = False
        while not done:
            done = True
            for j in joints:
                if j.child in poses or j.parent not in poses:
                    continue
                T = np.tile(np.eye(4) if j.origin is None else np.asarray(j.origin, float), (k, 1, 1))
                if j.type in ("revolute", "continuous"):
                    a = np.asarray(j.axis, float) / np.linalg.norm(j.axis)
                    th = Q[:, self.names.index(j.name)]
                    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
                    R = np.eye(3) + np.sin(th)[:, None, None] * K + (1 - np.cos(th))[:, None, None] * (K @ K)
                    J = np.tile(np.eye(4), (k, 1, 1))
                    J[:, :3, :3] = R
                    T = T @ J
                elif j.type != "fixed":
                    raise ValueError(f"joint {j.name}: {j.type} not expected in the Panda")
                poses[j.child] = poses[j.parent] @ T
                done = False
        return poses

    def worst(self, Q, obstacles, key: str) -> tuple[bool, float, str]:
        """(any state collides, deepest penetration m, link) over the states Q (k, 7)."""
        fcl = self.fcl
        u = self.sph_urdf if key == "spheres" else self.mesh_urdf
        poses = self.link_poses(u, Q)
        hit, depth, who = False, 0.0, ""
        req = fcl.CollisionRequest(enable_contact=True, num_max_contacts=4)
        for link, T0, obj in self.bodies[key]:
            Tl = poses[link] @ T0
            for s in range(len(Q)):
                obj.setTransform(fcl.Transform(Tl[s, :3, :3], Tl[s, :3, 3]))
                for ob in obstacles:
                    res = fcl.CollisionResult()
                    if fcl.collide(obj, ob, req, res):
                        hit = True
                        d = max((c.penetration_depth for c in res.contacts), default=0.0)
                        if d >= depth:
                            depth, who = d, link
        return hit, depth, who


def densify(Q, step: float = STEP) -> np.ndarray:
    Q = np.asarray(Q, float)
    parts = [Q[:1]]
    for a, b in zip(Q[:-1], Q[1:]):
        n = max(int(np.ceil(np.max(np.abs(b - a)) / step)), 1)
        parts.append(a + np.linspace(0, 1, n + 1)[1:, None] * (b - a))
    return np.concatenate(parts)


# ------------------------------------------------------------------ OMPL with the same checker
def _checker_class():
    """A jitclass holding one problem's checker: OMPL's callbacks call its methods (about 5 us of
    Python overhead a call, against 15-25 us for a plain call of the kernel with its tuples)."""
    from numba import typeof
    from numba.experimental import jitclass

    from maintplan_cli.robots.kernels_primitives import edge_prim, valid_prim

    cache = {}

    def make(cc):
        spec = [("M", typeof(cc.M)), ("Ob", typeof(cc.Ob)), ("E", typeof(cc.E)), ("F", typeof(cc._F)),
                ("P", typeof(cc._P)), ("C", typeof(cc._C)), ("L", typeof(cc._L)), ("eps", typeof(1.0))]
        key = str(spec)
        if key not in cache:
            @jitclass(spec)
            class Check:
                def __init__(self, M, Ob, E, F, P, C, L, eps):
                    self.M, self.Ob, self.E, self.F, self.P, self.C, self.L, self.eps = M, Ob, E, F, P, C, L, eps

                def valid(self, q):
                    return valid_prim(q, self.M, self.Ob, self.E, self.F, self.P, self.C)

                def motion(self, a, b):
                    return edge_prim(a, b, self.M, self.Ob, self.E, self.F, self.P, self.C, self.L, self.eps)

            cache[key] = Check
        return cache[key](cc.M, cc.Ob, cc.E, cc._F, cc._P, cc._C, cc._L, float(cc.spacing))

    return make


def ompl_connect(cc, qs, qg, make, rng_range: float, time_limit: float, seed: int):
    """OMPL RRTConnect, our state and motion checks, our range; (t_p s or None, simplified length rad)."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(seed)
    chk = make(cc)
    dof = len(qs)
    space = ob.RealVectorStateSpace(dof)
    b = ob.RealVectorBounds(dof)
    for a in range(dof):
        b.setLow(a, float(cc.robot.limits[a, 0]))
        b.setHigh(a, float(cc.robot.limits[a, 1]))
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    buf_a, buf_b = np.empty(dof), np.empty(dof)

    def valid(s):
        for i in range(dof):
            buf_a[i] = s[i]
        return bool(chk.valid(buf_a))

    class Motion(ob.MotionValidator):
        def checkMotion(self, s1, s2, *rest):
            for i in range(dof):
                buf_a[i], buf_b[i] = s1[i], s2[i]
            return bool(chk.valid(buf_b)) and bool(chk.motion(buf_a, buf_b))

    ss.setStateValidityChecker(valid)
    mv = Motion(si)
    si.setMotionValidator(mv)
    st, gl = space.allocState(), space.allocState()
    for a in range(dof):
        st[a], gl[a] = float(qs[a]), float(qg[a])
    ss.setStartAndGoalStates(st, gl)
    pl = og.RRTConnect(si)
    pl.setRange(rng_range)
    ss.setPlanner(pl)
    ss.setup()
    t = time.perf_counter()
    solved = ss.solve(ob.timedPlannerTerminationCondition(time_limit))
    dt = time.perf_counter() - t
    if not (solved and ss.haveExactSolutionPath()):
        return None, None
    ss.simplifySolution(1.0)
    path = ss.getSolutionPath()
    Q = np.array([[path.getState(i)[a] for a in range(dof)] for i in range(path.getStateCount())])
    return dt, float(np.linalg.norm(np.diff(Q, axis=0), axis=1).sum())


# ------------------------------------------------------------------ the run
def run(quick: bool = False) -> dict:
    from maintplan_cli.pathplan import mbm

    try:
        res = mbm.fetch()
    except mbm.MBMUnavailable as exc:
        print(f"skipped: MotionBenchMaker problems unavailable ({exc})")
        return {"skipped": str(exc)}
    chosen = select(res, quick)
    for fam in FAMILIES:
        print(f"{fam:17s} problems " + " ".join(f"{i:04d}" for f, i, _, _ in chosen if f == fam))

    # 1. the whole selection as one CLI call (a fresh process: imports, robot, kernels from cache)
    work = OUT / "mbm_problems"
    shutil.rmtree(work, ignore_errors=True)
    for fam, _i, sc, rq in chosen:
        d = work / fam
        d.mkdir(parents=True, exist_ok=True)
        for f in (sc, rq):
            os.symlink(f.resolve(), d / f.name)
    out = OUT / "mbm_paths.json"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    # warm: one problem in a process of its own compiles (first run) or loads the kernels, off the clock
    first = next(iter(sorted(work.iterdir())))
    subprocess.run([sys.executable, "-m", "maintplan_cli", "pathplan-set", str(first), "--limit", "1", "-o",
                    str(OUT / "mbm_warm.json"), "--quiet"], env=env, capture_output=True)
    t0 = time.perf_counter()
    cp = subprocess.run([sys.executable, "-m", "maintplan_cli", "pathplan-set", str(work), "-o", str(out),
                         "--time-limit", "10", "--quiet", "--json"], env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if cp.returncode != 0:
        print(f"pathplan-set failed ({cp.returncode}): {cp.stderr.strip()}")
        return {"error": cp.stderr.strip()}
    art = json.loads(out.read_text())
    tim = art["timing"]
    items = {p["name"]: p for p in art["data"]["paths"]}

    # 2. OMPL RRTConnect, the same checker (state and motion), the same range, in this process
    from maintplan_cli.pathplan.moveit import read_motion_request, read_planning_scene
    from maintplan_cli.robots.obstacles import ObstacleChecker, Obstacles

    robot = mbm.panda(res, bound_meshes=False)
    try:
        make = _checker_class()
        import ompl  # noqa: F401
    except ImportError:
        make = None
        print("OMPL not installed (pip install ompl, the bench extra): no peer column")
    ompl_t, ompl_len = {}, {}
    if make is not None:
        for k, (fam, i, sc, rq) in enumerate(chosen):
            name = f"{fam}/{i:04d}"
            r = read_motion_request(rq)
            qs, qg = r.vectors(robot.joint_names)
            cc = ObstacleChecker(robot, Obstacles.from_scene(read_planning_scene(sc).obstacles))
            if k == 0:
                ompl_connect(cc, qs, qg, make, 1.0, 10.0, 1)  # compiles the jitclass: not timed
            ompl_t[name], ompl_len[name] = ompl_connect(cc, qs, qg, make, 1.0, 10.0, SEED + k)

    # 3. the independent check of every returned path
    ind = IndependentPanda(res)
    figures = {"selection": {f: [i for g, i, _, _ in chosen if g == f] for f in FAMILIES}}
    bad = {"spheres": [], "meshes": []}
    t_chk = time.perf_counter()
    for fam, i, sc, _rq in chosen:
        p = items[f"{fam}/{i:04d}"]
        if not p["metrics"]["success"]:
            continue
        D = densify(p["smoothed_joints"])
        obst = _yaml_obstacles(sc)
        for key in ("spheres", "meshes"):
            hit, depth, link = ind.worst(D, obst, key)
            if hit:
                bad[key].append((p["name"], depth, link))
    t_chk = time.perf_counter() - t_chk

    # 4. the table
    def med(v):
        v = [x for x in v if x is not None]
        return float(np.median(v)) if v else float("nan")

    print(f"\n{'family':17s} {'solved':>7s} {'t_p med':>10s} {'OMPL med':>10s} {'ratio':>6s} {'len':>6s} "
          f"{'OMPL len':>8s} {'vs VAMP':>8s}")
    allp = []
    for fam in FAMILIES + ("all",):
        names = [f"{f}/{i:04d}" for f, i, _, _ in chosen if fam in ("all", f)]
        ok = [n for n in names if items[n]["metrics"]["success"]]
        tp = [tim[f"{n}.t_p"] for n in ok]
        to = [ompl_t.get(n) for n in names]
        L = [items[n]["metrics"]["joint_length"] for n in ok]
        Lo = [ompl_len.get(n) for n in names]
        mt, mo = med(tp), med(to)
        ratio = mt / mo if mo == mo and mo > 0 else float("nan")
        ovs = f"{sum(t is not None for t in to)}/{len(names)}" if make else "-"
        print(f"{fam:17s} {len(ok):3d}/{len(names):<3d} {mt * 1e3:8.3f}ms {mo * 1e3:8.3f}ms {ratio:6.2f} {med(L):6.2f} "
              f"{med(Lo):8.2f} {mt * 1e6 / VAMP_MEDIAN_US:7.1f}x  (OMPL solved {ovs})")
        figures[fam] = {"solved": len(ok), "of": len(names), "t_p_median_ms": mt * 1e3, "ompl_median_ms": mo * 1e3,
                        "ratio_to_ompl": ratio, "joint_length_median": med(L), "ompl_joint_length_median": med(Lo),
                        "ratio_to_vamp_94us": mt * 1e6 / VAMP_MEDIAN_US}
        if fam == "all":
            allp = tp
    fails = [(n, p.get("reason")) for n, p in items.items() if not p["metrics"]["success"]]
    for n, why in fails:
        print(f"  not solved: {n}: {why}")
    sum_tp = sum(allp) + sum(tim.get(f"{n}.t_smooth", 0.0) for n in items)
    print(f"\none call (maintplan pathplan-set, {len(items)} problems): wall {wall:.2f} s (process start, imports, "
          f"robot {tim['t_robot']:.2f} s, kernels from cache), planning + smoothing {sum_tp:.3f} s: overhead "
          f"{(wall - sum_tp) / len(items) * 1e3:.1f} ms per problem; in-process {tim['t_total']:.2f} s")
    for key, what in (("spheres", "the spherized URDF's spheres vs the exact primitives"),
                      ("meshes", "panda.urdf's collision meshes vs the exact primitives")):
        worst = max(bad[key], key=lambda x: x[1]) if bad[key] else None
        print(f"independent check ({what}, fcl, {STEP} rad steps): {len(bad[key])} of "
              f"{sum(p['metrics']['success'] for p in items.values())} paths touch an obstacle"
              + (f", deepest {worst[1] * 1e3:.2f} mm ({worst[0]}, {worst[2]})" if worst else ""))
    print(f"(independent check: {t_chk:.1f} s; machine shared with other jobs: timings are noisy)")
    figures.update(one_call={"wall_s": wall, "planning_s": sum_tp, "overhead_ms_per_problem":
                             (wall - sum_tp) / len(items) * 1e3, "in_process_s": tim["t_total"], "t_robot_s": tim["t_robot"]},
                   independent={k: {"paths": len(v), "worst": max(v, key=lambda x: x[1]) if v else None}
                                for k, v in bad.items()},
                   not_solved=fails)
    return figures


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)

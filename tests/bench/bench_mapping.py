"""Benchmarks of voxelize and asd (issue 7): ray-cast fusion vs OctoMap, ASD, artifact I/O, point queries.

Run with ``python -m tests.bench.run mapping`` (``--quick`` for fewer repetitions).
OctoMap is measured through ``pyoctomap`` (``pip install '.[octomap]'``) in the same run,
on the same float32 points, with lazy evaluation; the voxel states are compared exactly.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
SCENE1 = REPO / "sample_assemblies" / "scenes" / "scenario1_bin.yaml"
SCENE2 = REPO / "sample_assemblies" / "scenes" / "scenario2_occupied.yaml"


def _median(fn, n: int, cpu: list | None = None) -> tuple[float, object]:
    """Median wall time of ``n`` calls; with ``cpu`` also appends the median CPU time (the
    machine is shared, so CPU time shows what the code costs when wall time is inflated)."""
    times, cpus, out = [], [], None
    for _ in range(n):
        c = time.process_time()
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    if cpu is not None:
        cpu.append(statistics.median(cpus))
    return statistics.median(times), out


def depth_frame_points():
    """A 640 x 480 synthetic depth frame of scenario 1 (bin on a table) from its overhead camera."""
    import trimesh

    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.mapping.depth_camera import render_depth
    from maintplan_cli.mapping.fusion import depth_to_points

    scene = read_artifact(SCENE1, Scene)
    from maintplan_cli.mapping.scene_map import scene_meshes

    world = trimesh.util.concatenate([m for _, m in scene_meshes(scene, SCENE1)])
    cam = scene.data.cameras[0]
    T = cam.pose.matrix()
    depth = render_depth(world, T, width=640, height=480, fov_deg=cam.fov_deg, max_range=cam.max_range,
                         noise=0.002, rng=np.random.default_rng(0))
    pts, _ = depth_to_points(depth, cam.fov_deg, T)
    # OctoMap works in float32: give both the same float32 coordinates
    return pts.astype(np.float32).astype(np.float64), T[:3, 3].astype(np.float32).astype(np.float64), scene


def bench_fusion(quick: bool) -> dict:
    from maintplan_cli.mapping.fusion import integrate_points
    from maintplan_cli.mapping.grid import VoxelGrid

    pts, origin, scene = depth_frame_points()
    ws = scene.data.workspace
    max_range = 2.0

    def ours():
        g = VoxelGrid.empty(ws.min, ws.max, 0.01)
        integrate_points(g, pts, origin, max_range=max_range)
        return g

    ours()  # compile / load the cached kernel
    cpu = []
    t_ours, grid = _median(ours, 3 if quick else 7, cpu)
    out = {"points": len(pts), "ours_s": t_ours, "ours_cpu_s": cpu[0], "ours_points_per_s": len(pts) / t_ours}
    try:
        import pyoctomap
    except ImportError:
        out["octomap"] = "pyoctomap not installed (pip install '.[octomap]'): no peer ratio"
        return out

    def octo():
        tree = pyoctomap.OcTree(0.01)
        tree.insertPointCloud(pts, origin, max_range, True, False)
        return tree

    t_oct, tree = _median(octo, 1 if quick else 3, cpu)
    k0 = np.round(grid.origin / grid.resolution).astype(int)
    seen = np.zeros(grid.shape, bool)
    mismatch = 0
    for leaf in tree.begin_leafs():
        idx = np.floor(np.asarray(leaf.getCoordinate()) / 0.01).astype(int) - k0
        if np.all(idx >= 0) and np.all(idx < grid.shape):
            seen[tuple(idx)] = True
            mismatch += int(grid.log_odds[tuple(idx)] != np.float32(leaf.current_node.getLogOdds()))
    out.update({"octomap_s": t_oct, "octomap_cpu_s": cpu[1], "cpu_ratio": cpu[1] / cpu[0],
                "octomap_points_per_s": len(pts) / t_oct, "ratio": t_oct / t_ours,
                "voxels_compared": int(seen.sum()), "state_mismatches": mismatch + int((seen != grid.known).sum())})
    return out


def box_map(n: int):
    """Scenario 2 (slab with tunnels on a table) rasterised at n^3 by index ranges."""
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.scene import Scene
    from maintplan_cli.mapping.grid import VoxelGrid

    d = read_artifact(SCENE2, Scene).data
    res = (d.workspace.max[0] - d.workspace.min[0]) / n
    occ = np.zeros((n, n, n), bool)
    lo_ws = np.asarray(d.workspace.min)
    for sm in d.static:
        c, e = np.asarray(sm.pose.position), np.asarray(sm.box)
        a = np.floor((c - e / 2 - lo_ws) / res + 1e-9).astype(int)
        b = np.ceil((c + e / 2 - lo_ws) / res - 1e-9).astype(int)
        occ[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = True
    rng = np.random.default_rng(1)  # some clutter on the table
    for _ in range(60):
        p = rng.integers(0, n - n // 16, 3)
        p[2] = n // 12
        s = rng.integers(1, n // 20, 3)
        occ[p[0]:p[0] + s[0], p[1]:p[1] + s[1], p[2]:p[2] + s[2]] = True
    return VoxelGrid.from_occupancy(occ, lo_ws, res)


def bench_asd(quick: bool) -> dict:
    from maintplan_cli.asd.division import divide_grid

    out = {}
    reps = 3 if quick else 7
    for n, depth in ((256, 3), (256, 6), (512, 3)):
        g = box_map(n)

        def run(g=g, depth=depth):  # from the loaded map, defaults for s_max and rho_limit
            return divide_grid(g, max_depth=depth)

        run()
        cpu = []
        t, res = _median(run, reps, cpu)
        out[f"{n}^3 depth {depth}"] = {"s": t, "cpu_s": cpu[0], "leaves": res.n_leaves}
        if n == 256 and depth == 3:
            pts = g.origin + np.random.default_rng(2).random((5_000_000, 3)) * np.asarray(g.shape) * g.resolution
            res.step_at(pts[:1000])
            tq, _ = _median(lambda res=res, pts=pts: res.step_at(pts), reps)
            out["queries_per_s"] = len(pts) / tq
            out["bytes_per_voxel"] = g.nbytes() / np.prod(g.shape)
    return out


def bench_io(quick: bool) -> dict:
    from maintplan_cli.artifacts.io import write_artifact
    from maintplan_cli.mapping.grid import VoxelGrid

    g = box_map(256)
    g.known[:, :, 200:] = False  # an unseen region, as after fusion
    g.log_odds[:, :, 200:] = 0
    reps = 3 if quick else 5
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "map.json"
        cpu = []
        tw, _ = _median(lambda: write_artifact(f, g.to_artifact()), reps, cpu)
        tr, back = _median(lambda: VoxelGrid.load(f), reps, cpu)
        size = f.stat().st_size
    assert np.array_equal(back.log_odds, g.log_odds) and np.array_equal(back.known, g.known)
    return {"write_s": tw, "read_s": tr, "write_cpu_s": cpu[0], "read_cpu_s": cpu[1], "file_mb": size / 1e6}


def run(quick: bool = False) -> dict:
    fusion = bench_fusion(quick)
    asd = bench_asd(quick)
    io = bench_io(quick)
    print("\nray-cast fusion, 640x480 depth frame of scenario 1 at 1 cm (median)")
    print(f"  ours (numba DDA)    {fusion['ours_s']:.3f} s (cpu {fusion['ours_cpu_s']:.3f} s) "
          f"{fusion['ours_points_per_s'] / 1e3:8.1f} k points/s")
    if "octomap_s" in fusion:
        print(f"  OctoMap (pyoctomap) {fusion['octomap_s']:.3f} s (cpu {fusion['octomap_cpu_s']:.3f} s) "
              f"{fusion['octomap_points_per_s'] / 1e3:8.1f} k points/s")
        print(f"  ratio {fusion['ratio']:.2f}x wall, {fusion['cpu_ratio']:.2f}x cpu (target >= 2x); "
              f"{fusion['voxels_compared']} voxels compared, {fusion['state_mismatches']} state mismatches")
    else:
        print(f"  {fusion['octomap']}")
    print("\nasd in-process (occupancy + Algorithm 2 + lookup grid, median)")
    targets = {"256^3 depth 3": 0.06, "256^3 depth 6": 0.2, "512^3 depth 3": 0.3}
    for k, v in asd.items():
        if isinstance(v, dict):
            print(f"  {k:14s} {v['s'] * 1e3:8.1f} ms (cpu {v['cpu_s'] * 1e3:6.1f} ms; {v['leaves']} leaves; "
                  f"target <= {targets[k] * 1e3:.0f} ms)")
    print(f"  point queries      {asd['queries_per_s'] / 1e6:8.1f} M/s (target >= 5 M/s)")
    print(f"  dense storage      {asd['bytes_per_voxel']:.1f} bytes/voxel (target <= 5)")
    print("\nvoxelmap artifact 256^3 (median)")
    print(f"  write {io['write_s']:.3f} s (cpu {io['write_cpu_s']:.3f}), read {io['read_s']:.3f} s "
          f"(cpu {io['read_cpu_s']:.3f}) (target <= 0.5 s each), {io['file_mb']:.2f} MB")
    return {"fusion": fusion, "asd": asd, "io": io}


if __name__ == "__main__":
    run()

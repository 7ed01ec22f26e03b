"""``maintplan fuse MPSET DETECTIONS -o beliefs.json``: Bayes fusion, MP_vis and MP_acc (§III.B)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import (
    FormatOpt,
    JsonOpt,
    OutputOpt,
    QuietOpt,
    SeedOpt,
    check_format,
    emit_summary,
    info,
    user_errors,
    warn,
)


def register(app: typer.Typer) -> None:
    @app.command("fuse")
    def fuse_cmd(
        mpset: Annotated[Path, typer.Argument(help="Manipulation primitives (maintplan.mpset, from mp-plan).")],
        detections: Annotated[Path, typer.Argument(help="Detection frames (maintplan.detections; camera or simulate-detections).")],
        output: OutputOpt,
        assembly: Annotated[Optional[Path], typer.Option("--assembly", help="Assembly model (default: found through the mpset's inputs).")] = None,
        scene: Annotated[Optional[Path], typer.Option("--scene", help="Scene: robot for IK reachability, assembly placement, camera.")] = None,
        kb: Annotated[Optional[Path], typer.Option("--kb", help="Knowledge base with the tool envelopes (default: the packaged one).")] = None,
        p_trust: Annotated[float, typer.Option("--p-trust", help="Accept a component once its belief reaches this (per component in the file).")] = 0.9,
        p_reject: Annotated[float, typer.Option("--p-reject", help="Reject a component once its belief falls to this.")] = 0.15,
        clamp: Annotated[str, typer.Option("--clamp", help="Clamping bounds min,max of the belief (OctoMap's defaults).")] = "0.1192,0.9707",
        no_clamp: Annotated[bool, typer.Option("--no-clamp", help="Unbounded filter (exact odds product, Eq. 6).")] = False,
        latch: Annotated[bool, typer.Option("--latch/--no-latch", help="States with hysteresis (last threshold reached) or from the final belief.")] = True,
        p_miss: Annotated[float, typer.Option("--p-miss", help="P(C|z) of a visible component without a detection (unless the file sets it).")] = 0.3,
        prior: Annotated[float, typer.Option("--prior", help="bel(C^-) where neither the file nor the component's attributes give one.")] = 0.5,
        min_visible: Annotated[float, typer.Option("--min-visible", help="Fraction of a component's camera-facing samples that must be unhidden.")] = 0.1,
        pose_tol: Annotated[float, typer.Option("--pose-tol", help="Fused pose replaces CAD beyond this distance, m.")] = 2e-3,
        angle_tol_deg: Annotated[float, typer.Option("--angle-tol-deg", help="... or beyond this angle, degrees.")] = 2.0,
        camera: Annotated[Optional[str], typer.Option("--camera", help="Scene camera name (default: the detections' camera, else the scene's first).")] = None,
        allow_excluded: Annotated[bool, typer.Option("--allow-excluded", help="Write the beliefs (exit 0) even when a primitive stays excluded.")] = False,
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Fuse CAD with vision detections (binary Bayes filter, Eq. 6-7) and keep the primitives the robot can see and reach."""
        with user_errors(quiet):
            import math
            import time

            from maintplan_cli.artifacts.beliefs import Beliefs
            from maintplan_cli.artifacts.detections import read_detection_columns
            from maintplan_cli.artifacts.io import check_inputs, display, read_artifact, refs
            from maintplan_cli.artifacts.mpset import MPSet
            from maintplan_cli.errors import InputError, NoSolution
            from maintplan_cli.fuse import FilterOptions, FuseOptions, fuse_beliefs
            from maintplan_cli.fuse.inputs import find_assembly, load_geometry, parse_vec, scene_camera, scene_obstacles
            from maintplan_cli.fuse.output import write_beliefs

            check_format(fmt)
            t0 = time.perf_counter()
            mp = read_artifact(mpset, MPSet)
            det, columns = read_detection_columns(detections)
            t_read = time.perf_counter() - t0
            scene_art = None
            if scene is not None:
                from maintplan_cli.artifacts.scene import Scene

                scene_art = read_artifact(scene, Scene)
            if assembly is None:
                check_inputs(mpset, mp.inputs)
                assembly_path = find_assembly(mpset, mp.inputs)
                if assembly_path is None and scene_art is not None and scene_art.data.assembly is not None:
                    assembly_path = Path(scene).resolve().parent / scene_art.data.assembly.model
                if assembly_path is None:
                    raise InputError(f"{display(mpset)}: names no assembly model in its inputs (give --assembly)")
            else:
                assembly_path = assembly
            geo = load_geometry(assembly_path)
            from maintplan_cli.mp_plan.kb import load_kb

            knowledge = load_kb(kb)
            cam = None
            if scene_art is not None and (camera is not None or det.data.camera is None):
                cam = scene_camera(scene_art.data, camera)
            reach = None
            placement = None
            obstacles = scene_obstacles(scene_art.data, scene) if scene_art is not None else None
            if scene_art is not None:
                from maintplan_cli.fuse.reach import reach_checker

                reach = reach_checker(scene_art.data)
                placement = scene_art.data.assembly.pose if scene_art.data.assembly is not None else None
            bounds = None if no_clamp else tuple(float(v) for v in parse_vec(clamp, 2, "--clamp"))
            opts = FuseOptions(
                filter=FilterOptions(p_trust=p_trust, p_reject=p_reject, clamp=bounds, latch=latch),
                p_miss=p_miss, prior=prior, min_visible=min_visible, pose_tol_position=pose_tol,
                pose_tol_angle=math.radians(angle_tol_deg),
            )
            t1 = time.perf_counter()
            res = fuse_beliefs(
                mp.data, det.data, components=geo.ids, cad_poses=geo.cad_poses, meshes=geo.meshes,
                attributes=geo.attributes, camera=cam, kb=knowledge, reach=reach, placement=placement, options=opts,
                columns=columns, obstacles=obstacles,
            )
            t_fuse = time.perf_counter() - t1
            for w in res.warnings:
                warn(w)
            if res.unresolved and not allow_excluded:
                e = res.unresolved[0]
                more = f" (+{len(res.unresolved) - 1} more)" if len(res.unresolved) > 1 else ""
                who = f" by {', '.join(e.blockers)}" if e.blockers else ""
                raise NoSolution(
                    f"{e.primitive}: {e.reason.replace('_', ' ')}{who}: {e.detail}{more}; the plan cannot free "
                    f"{mp.data.target} as it stands (fix the scene or plan, or --allow-excluded to write the beliefs)"
                )
            params = {
                "seed": seed, "p_trust": p_trust, "p_reject": p_reject, "clamp": list(bounds) if bounds else None, "latch": latch,
                "p_miss": det.data.p_miss if det.data.p_miss is not None else p_miss, "prior": prior,
                "min_visible": min_visible, "pose_tol": pose_tol, "angle_tol_deg": angle_tol_deg,
                "camera": camera, "kb": display(kb) if kb else "default", "allow_excluded": allow_excluded,
            }
            art = Beliefs(
                data=res.data,
                inputs=refs(output, mpset, detections, assembly_path, scene, kb,
                            roles=["mpset", "detections", "assembly", "scene", "kb"]),
                params=params,
                timing={"read_s": t_read, "fuse_s": t_fuse},
            )
            write_beliefs(output, art, fmt=fmt)
            d = res.data
            counts = {s: sum(1 for b in d.components if b.state == s) for s in ("accepted", "uncertain", "rejected")}
            info(
                f"[green]fused[/] {len(d.times)} frames x {len(d.components)} components "
                f"({counts['accepted']} accepted, {counts['uncertain']} uncertain, {counts['rejected']} rejected); "
                f"MP {len(mp.data.primitives)} -> visible {len(d.visible)} -> accessible {len(d.accessible)}, "
                f"{len(d.precedences)} extra precedence(s) -> {display(output)}"
            )
            emit_summary(json_, {
                "output": display(output), "frames": len(d.times), "components": counts,
                "primitives": len(mp.data.primitives), "visible": d.visible, "accessible": d.accessible,
                "precedences": [[p.before, p.after] for p in d.precedences],
                "excluded": [e.primitive for e in d.excluded], "freed": [e.primitive for e in d.freed],
                "unknown_detections": sum(d.unknown_components.values()),
            }, output)

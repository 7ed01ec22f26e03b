"""``maintplan fuse MPSET DETECTIONS -o beliefs.json``: Bayes fusion, MP_vis and MP_acc (§III.B)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import OutputOpt, stage_command


def register(app: typer.Typer) -> None:
    @stage_command(app, "fuse", "fuse.run:run_fuse", "fuse.request:FuseRequest")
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
        admit_unseen: Annotated[bool, typer.Option("--admit-unseen", help="Judge a component no frame saw on its CAD pose (default: excluded as unseen).")] = False,
        allow_excluded: Annotated[bool, typer.Option("--allow-excluded", help="Write the beliefs (exit 0) even when a primitive stays excluded.")] = False,
    ) -> None:
        """Fuse CAD with vision detections (binary Bayes filter, Eq. 6-7) and keep the primitives the robot can see and reach."""

"""``maintplan simulate-detections MODEL -o detections.json``: seeded camera frames for fuse."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import OutputOpt, stage_command


def register(app: typer.Typer) -> None:
    @stage_command(app, "simulate-detections", "fuse.run:run_simulate_detections", "fuse.request:SimulateRequest")
    def simulate_cmd(
        model: Annotated[Path, typer.Argument(help="Assembly model (assembly.yaml) or an mpset/relgraph that names it.")],
        output: OutputOpt,
        frames: Annotated[int, typer.Option("--frames", min=0, help="Number of frames.")] = 30,
        dt: Annotated[float, typer.Option("--dt", help="Time between frames, s.")] = 0.1,
        eye: Annotated[Optional[str], typer.Option("--eye", help="Camera position x,y,z in the assembly frame, m (default: above and to the side).")] = None,
        look_at: Annotated[Optional[str], typer.Option("--look-at", help="Point the camera looks at, x,y,z (default: the assembly's centre).")] = None,
        fov_deg: Annotated[float, typer.Option("--fov", "--fov-deg", help="Full opening angle of the view cone, degrees "
                                                                "(--fov-deg: the old spelling).")] = 60.0,
        scene: Annotated[Optional[Path], typer.Option("--scene", help="Take the camera from this scene (world frame, via the assembly placement).")] = None,
        camera: Annotated[Optional[str], typer.Option("--camera", help="Scene camera name (default: the first).")] = None,
        p_hit: Annotated[float, typer.Option("--p-hit", help="Mean P(C|z) a true detection reports.")] = 0.85,
        p_jitter: Annotated[float, typer.Option("--p-jitter", help="Standard deviation of the reported P(C|z).")] = 0.05,
        miss_rate: Annotated[float, typer.Option("--miss-rate", help="Probability that a visible component is not detected.")] = 0.1,
        fp_rate: Annotated[float, typer.Option("--fp-rate", help="Probability per frame of a false detection of a hidden or absent component.")] = 0.02,
        p_miss: Annotated[float, typer.Option("--p-miss", help="P(C|z) that fuse applies to a miss (written into the file).")] = 0.3,
        pose_noise: Annotated[float, typer.Option("--pose-noise", help="Position noise (standard deviation), m.")] = 1e-3,
        angle_noise_deg: Annotated[float, typer.Option("--angle-noise-deg", help="Rotation noise (standard deviation), degrees.")] = 0.5,
        absent: Annotated[Optional[str], typer.Option("--absent", help="Comma-separated components that are not really there.")] = None,
        table: Annotated[bool, typer.Option("--table", help="Write the frames as columns (data.table): compact, fast to read.")] = False,
        displace: Annotated[Optional[list[str]], typer.Option("--displace", help="COMP:dx,dy,dz - component really sits shifted by this, m (repeatable).")] = None,
    ) -> None:
        """Simulate a camera: ray-cast which components it sees, write noisy detection frames (seeded)."""

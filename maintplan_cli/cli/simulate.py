"""``maintplan simulate-detections MODEL -o detections.json``: seeded camera frames for fuse."""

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
)


def register(app: typer.Typer) -> None:
    @app.command("simulate-detections")
    def simulate_cmd(
        model: Annotated[Path, typer.Argument(help="Assembly model (assembly.yaml) or an mpset/relgraph that names it.")],
        output: OutputOpt,
        frames: Annotated[int, typer.Option("--frames", min=0, help="Number of frames.")] = 30,
        dt: Annotated[float, typer.Option("--dt", help="Time between frames, s.")] = 0.1,
        eye: Annotated[Optional[str], typer.Option("--eye", help="Camera position x,y,z in the assembly frame, m (default: above and to the side).")] = None,
        look_at: Annotated[Optional[str], typer.Option("--look-at", help="Point the camera looks at, x,y,z (default: the assembly's centre).")] = None,
        fov_deg: Annotated[float, typer.Option("--fov-deg", help="Full opening angle of the view cone, degrees.")] = 60.0,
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
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Simulate a camera: ray-cast which components it sees, write noisy detection frames (seeded)."""
        with user_errors(quiet):
            import numpy as np

            from maintplan_cli.artifacts.detections import Detections
            from maintplan_cli.artifacts.io import display, read_artifact, refs, write_artifact
            from maintplan_cli.errors import InputError
            from maintplan_cli.fuse.inputs import (
                _kind_of,
                find_assembly,
                load_geometry,
                parse_vec,
                scene_camera,
                scene_obstacles,
            )
            from maintplan_cli.fuse.simulate import SimOptions, default_camera, simulate_detections
            from maintplan_cli.fuse.simulate import look_at as make_camera

            check_format(fmt)
            for name, v in (("--p-hit", p_hit), ("--p-miss", p_miss)):
                if not 0.0 < v < 1.0:
                    raise InputError(f"{name} {v}: must lie in (0, 1)")
            for name, v in (("--miss-rate", miss_rate), ("--fp-rate", fp_rate)):
                if not 0.0 <= v <= 1.0:
                    raise InputError(f"{name} {v}: must lie between 0 and 1")
            for name, v in (("--p-jitter", p_jitter), ("--pose-noise", pose_noise), ("--angle-noise-deg", angle_noise_deg), ("--dt", dt)):
                if not (np.isfinite(v) and v >= 0):
                    raise InputError(f"{name} {v}: must be a finite number >= 0")
            model_path = model
            if _kind_of(Path(model)) not in (None, "maintplan.assembly"):
                found = find_assembly(model, read_artifact(model).inputs)
                if found is None:
                    raise InputError(f"{display(model)}: names no assembly model in its inputs (give the assembly.yaml)")
                model_path = found
            geo = load_geometry(model_path)
            ids = geo.ids
            gone = [c.strip() for c in (absent or "").split(",") if c.strip()]
            for c in gone:
                if c not in ids:
                    raise InputError(f"--absent {c}: not a component of {display(model_path)}")
            moved = {}
            for item in displace or []:
                comp, _, vec = item.partition(":")
                if comp not in ids:
                    raise InputError(f"--displace {item}: {comp!r} is not a component of {display(model_path)}")
                T = np.eye(4)
                T[:3, 3] = parse_vec(vec, 3, "--displace")
                moved[comp] = T
            occluders = None
            if scene is not None:
                from maintplan_cli.artifacts.scene import Scene

                scene_data = read_artifact(scene, Scene).data
                cam = scene_camera(scene_data, camera)
                occluders = scene_obstacles(scene_data, scene)
                if cam is None:
                    raise InputError(f"{display(scene)}: data.cameras is empty (add a camera or use --eye)")
            elif eye is not None:
                target = parse_vec(look_at, 3, "--look-at") if look_at else _centre(geo.meshes)
                cam = make_camera(parse_vec(eye, 3, "--eye"), target, fov_deg)
            else:
                cam = default_camera(geo.meshes, fov_deg)
            opts = SimOptions(
                frames=frames, dt=dt, p_hit=p_hit, p_jitter=p_jitter, miss_rate=miss_rate,
                false_positive_rate=fp_rate, p_miss=p_miss, position_noise=pose_noise,
                angle_noise=float(np.radians(angle_noise_deg)), absent=frozenset(gone), displaced=moved,
            )
            rng = np.random.default_rng(seed)
            data, seen = simulate_detections(geo.meshes, ids, cam, rng, opts, geo.cad_poses, occluders)
            if table:
                from maintplan_cli.artifacts.detection_table import make_table

                data = data.model_copy(update={"frames": [], "table": make_table(data.frames)})
            params = {
                "seed": seed, "frames": frames, "dt": dt, "fov_deg": fov_deg, "eye": eye, "look_at": look_at,
                "camera": camera, "p_hit": p_hit, "p_jitter": p_jitter, "miss_rate": miss_rate, "fp_rate": fp_rate,
                "p_miss": p_miss, "pose_noise": pose_noise, "angle_noise_deg": angle_noise_deg, "absent": gone,
                "displace": list(displace or []), "table": table,
            }
            art = Detections(data=data, inputs=refs(output, model_path, scene, roles=["assembly", "scene"]),
                             params=params)
            write_artifact(output, art, fmt=fmt)
            hidden = [c for c in ids if c not in seen]
            info(f"[green]simulated[/] {frames} frames; camera sees {len(seen)}/{len(ids)} components"
                 + (f" (hidden: {', '.join(hidden)})" if hidden else "") + f" -> {display(output)}")
            emit_summary(json_, {"output": display(output), "frames": frames, "visible": seen, "hidden": hidden}, output)


def _centre(meshes):
    import numpy as np

    b = np.array([m.bounds for m in meshes.values()])
    return 0.5 * (b[:, 0].min(axis=0) + b[:, 1].max(axis=0))

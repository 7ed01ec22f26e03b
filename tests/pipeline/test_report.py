"""report.html: every section filled from the artifacts, self-contained, rendered by headless Chromium."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from maintplan_cli.artifacts.io import write_artifact
from maintplan_cli.pipeline.report import SECTIONS, write_outputs
from maintplan_cli.pipeline.stages import STAGE_BY_NAME, RunContext
from tests.artifacts.examples import EXAMPLES
from tests.pipeline.conftest import FLAGS

KIND_OF_STAGE = {"relgraph": "maintplan.relgraph", "mp-plan": "maintplan.mpset", "simulate": "maintplan.detections",
                 "fuse": "maintplan.beliefs", "sequence": "maintplan.sequence", "voxelize": "maintplan.voxelmap",
                 "asd": "maintplan.asdmap", "pathplan": "maintplan.paths"}
PROGRAM = 'program peg;\ntarget peg;\ntool gr.2f;\npull peg with gr.2f; // free(peg) <= pull[gr.2f, fits(peg)]\n'


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run")
    write_artifact(out / "assembly.yaml", EXAMPLES["maintplan.assembly"]())
    write_artifact(out / "scene.yaml", EXAMPLES["maintplan.scene"]())
    for stage, kind in KIND_OF_STAGE.items():
        write_artifact(out / STAGE_BY_NAME[stage].output, EXAMPLES[kind]())
    (out / "program.mpl").write_text(PROGRAM)
    from maintplan_cli.artifacts.runconfig import RunConfigData

    data = RunConfigData(name="peg <demo>", assembly="assembly.yaml", target="peg", scene="scene.yaml")
    ctx = RunContext(config_file=out / "run.yaml", data=data, outdir=out)
    counts = write_outputs(ctx, html=True, glb=True)
    assert counts["artifacts"] == 9 and counts["glb_nodes"] == 2  # the static table and one path (no meshes)
    return out / "report.html"


def test_sections_filled_and_self_contained(report):
    html = report.read_text()
    for sid in SECTIONS:
        m = re.search(rf'<section id="{sid}">(.*?)</section>', html, re.S)
        assert m, f"section {sid} missing"
        assert "not produced in this run" not in m.group(1), f"section {sid} is empty"
    assert html.count("data:image/png;base64,") >= 4  # graph, beliefs, ASD, paths
    assert "peg &lt;demo&gt;" in html  # escaped
    assert "free(peg) &lt;= pull[gr.2f, fits(peg)]" in html
    assert not re.search(r'(src|href)="(https?:|//)', html), "the page must not load anything from elsewhere"


def test_glb_reads_back(report):
    import trimesh

    scene = trimesh.load(report.parent / "scene.glb", file_type="glb")
    names = set(scene.geometry)
    assert "static:table" in names and any(n.startswith("path:") for n in names)


def test_chromium_renders_report(report, chromium, tmp_path):
    base = [chromium, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}"]
    url = report.resolve().as_uri()
    dom = subprocess.run([*base, "--enable-logging=stderr", "--v=0", "--dump-dom", url], capture_output=True,
                         text=True, timeout=120)
    assert dom.returncode == 0, dom.stderr[-2000:]
    for sid in SECTIONS:
        assert f'<section id="{sid}">' in dom.stdout, f"Chromium did not render section {sid}"
    errors = [ln for ln in dom.stderr.splitlines() if "CONSOLE" in ln or "Uncaught" in ln]
    assert not errors, errors
    shot = tmp_path / "report.png"
    res = subprocess.run([*base, f"--screenshot={shot}", "--window-size=1000,1400", url], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0 and shot.exists(), res.stderr[-2000:]
    import numpy as np
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("L"), dtype=float)
    assert pixels.std() > 5, "the screenshot is blank"


def test_path_metrics_mean_something():
    """Duration from the trajectory, t_p from the timing, |Δp*| only where the path's ends differ
    (an out-and-back primitive gave 4e7)."""
    import numpy as np

    from maintplan_cli.pathplan.trajectory import trajectory_for
    from maintplan_cli.pipeline.report import metrics_section
    from maintplan_cli.robots.load import load_robot

    art = EXAMPLES["maintplan.paths"]()
    line = art.data.paths[0]
    back = [[0.4, 0.0, 0.1], [0.4, 0.0, 0.05], [0.4, 0.0, 0.1 + 1e-9]]  # approach, target, retreat
    from maintplan_cli.artifacts.paths import Trajectory

    traj = trajectory_for(load_robot("sphere:0.03"), np.array(back))
    prim = line.model_copy(update={"name": "pull:peg", "kind": "primitive", "smoothed": back, "raw": back,
                                   "trajectory": Trajectory.model_validate(traj), "metrics": line.metrics.model_copy(
                                       update={"length": 0.1, "deviation": 4.31e7, "smoothness": np.pi})})
    art = art.model_copy(update={"data": art.data.model_copy(update={"paths": [line, prim]}),
                                 "timing": {"q.t_p": 0.0123, "pull:peg.t_p": 0.0004}})
    html = metrics_section({"pathplan": art}, {})
    rows = {m.group(1): m.group(0) for m in re.finditer(r"<tr><td>([^<]+)</td>.*?</tr>", html, re.S)}
    assert "4.31e+07" not in html and "–" in rows["pull:peg"]
    assert "0.0123" in rows["q"] and "0.0004" in rows["pull:peg"]
    t = traj["points"][-1]["time_from_start"]
    assert f"{t['sec'] + t['nanosec'] * 1e-9:.3g}" in rows["pull:peg"]


def test_robot_drawn_along_the_motion():
    import numpy as np

    from maintplan_cli.pathplan.plot import ROBOT_POSES, robot_skeletons
    from maintplan_cli.robots.load import load_robot

    ur5 = load_robot("ur5")
    q0 = ur5.home()
    paths = [np.linspace(q0, q0 + 0.3, 50), np.linspace(q0 + 0.3, q0 - 0.2, 80)]
    arms = robot_skeletons(ur5, paths)
    assert len(arms) == ROBOT_POSES and all(a.shape == (ur5.dof + 2, 3) for a in arms)
    np.testing.assert_allclose(arms[0][-1], ur5.fk(q0)[0, :3, 3])  # first pose: the start, its TCP last
    np.testing.assert_allclose(arms[-1][-1], ur5.fk(q0 - 0.2)[0, :3, 3])
    assert robot_skeletons(load_robot("sphere:0.03"), paths) == []


def test_interactive_view_is_drawn_in_chromium(report, chromium, tmp_path):
    """The report's 3D view (a canvas and its script, nothing loaded from elsewhere) draws in
    headless Chromium: its script marks what it drew, and a screenshot of it is not blank."""
    import numpy as np
    from PIL import Image

    html = report.read_text()
    assert '<canvas id="view3d"' in html and 'id="scene3d"' in html
    base = [chromium, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run([*base, "--dump-dom", report.resolve().as_uri()], capture_output=True, text=True, timeout=120)
    m = re.search(r'<canvas id="view3d"[^>]*data-drawn="(\d+)"', dom.stdout)
    assert m and int(m.group(1)) >= 1, "the view's script did not draw"  # (the example: one path)
    i = html.index('<canvas id="view3d"')
    j = html.index("</script>", html.index("<script>", i)) + len("</script>")
    page = tmp_path / "view.html"
    page.write_text(f'<!DOCTYPE html><html><body style="margin:0">{html[i:j]}</body></html>')
    shot = tmp_path / "view.png"
    res = subprocess.run([*base, "--hide-scrollbars", f"--screenshot={shot}", "--window-size=900,600", page.as_uri()],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and shot.exists(), res.stderr[-2000:]
    px = np.asarray(Image.open(shot).convert("RGB"), dtype=int)
    drawn = np.any(px < 235, axis=2)  # anything darker than the white background
    assert drawn.mean() > 0.002, "the canvas is blank"
    blue = np.all(np.abs(px - [31, 119, 180]) < 40, axis=2)  # the first path's colour (tab:blue)
    assert blue.sum() > 20, "no path drawn"

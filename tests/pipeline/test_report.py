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

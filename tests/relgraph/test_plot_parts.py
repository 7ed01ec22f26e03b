"""relgraph --plot draws each part with its allowed directions: the valve (fixed) and a screw
(rot, its screw axis) no longer give the same empty sphere."""

from __future__ import annotations

import numpy as np

from maintplan_cli.relgraph.io import load_model
from maintplan_cli.relgraph.plots import plot_spaces
from maintplan_cli.relgraph.sda import build_relation_graph


def test_parts_drawn_with_their_directions(samples, tmp_path):
    from PIL import Image  # matplotlib's own dependency

    loaded = load_model(samples / "valve" / "assembly.yaml")
    data = build_relation_graph(loaded.assembly, n_samples=300, rng=np.random.default_rng(0))
    files = {p.stem: p for p in plot_spaces(data, tmp_path, meshes=loaded.meshes)}
    pics = {k: np.asarray(Image.open(files[k]).convert("RGB"), dtype=int) for k in ("valve", "screw_1", "airhose_1")}
    assert pics["valve"].shape == pics["screw_1"].shape
    assert np.abs(pics["valve"] - pics["screw_1"]).mean() > 1.0  # different parts, different pictures

    def share(img, rgb, tol=18):
        return float(np.mean(np.all(np.abs(img - np.asarray(rgb)) < tol, axis=2)))

    left = slice(0, pics["screw_1"].shape[1] // 2)
    assert share(pics["screw_1"][:, left], (148, 103, 189)) > 1e-4  # the screw axis, tab:purple
    assert share(pics["airhose_1"][:, left], (214, 39, 40)) > 1e-4  # its allowed ray, tab:red
    assert share(pics["valve"][:, left], (148, 103, 189)) == 0 and share(pics["valve"][:, left], (214, 39, 40)) == 0

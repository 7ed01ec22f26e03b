"""An interactive 3D view for report.html: a <canvas> and a few lines of JavaScript, no library,
no network, no WebGL (a 2D canvas draws it, so headless Chromium without a GPU shows it too).

Drag to turn the view, the wheel to zoom. It draws the occupied voxels (points, thinned), the
smoothed paths and the robot's links at poses along the motion; the page's pictures stay as
rendered views beside it.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

#: at most this many occupied-voxel points and points per path go into the page
MAX_OBSTACLES, MAX_PATH_POINTS = 3000, 200

_JS = r"""
(function () {
  var cv = document.getElementById('view3d'), ctx = cv.getContext('2d');
  var S = JSON.parse(document.getElementById('scene3d').textContent);
  var yaw = -0.9, pitch = 0.45, zoom = 1.0, drag = null;
  var all = S.obstacles.concat([].concat.apply([], S.paths), [].concat.apply([], S.robot));
  var lo = [1e9, 1e9, 1e9], hi = [-1e9, -1e9, -1e9];
  all.forEach(function (p) { for (var k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); } });
  var c = [0, 1, 2].map(function (k) { return (lo[k] + hi[k]) / 2; });
  var span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  var colours = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
  function project(p) {
    var x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    var cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
    var x1 = cy * x - sy * y, y1 = sy * x + cy * y;          // turn about z (up)
    var y2 = cp * y1 - sp * z, z2 = sp * y1 + cp * z;        // tilt towards the viewer
    var s = zoom * 0.8 * Math.min(cv.width, cv.height) / span;
    return [cv.width / 2 + s * x1, cv.height / 2 - s * z2, y2];
  }
  function line(pts, colour, width) {
    if (pts.length < 2) return 0;
    ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.beginPath();
    pts.forEach(function (p, i) { var q = project(p); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
    ctx.stroke(); return 1;
  }
  function draw() {
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, cv.width, cv.height);
    var n = 0;
    ctx.fillStyle = 'rgba(120,120,120,0.35)';
    S.obstacles.forEach(function (p) { var q = project(p); ctx.fillRect(q[0] - 1.5, q[1] - 1.5, 3, 3); n++; });
    S.robot.forEach(function (arm, i) { n += line(arm, 'rgba(30,30,30,' + (0.3 + 0.5 * i / Math.max(1, S.robot.length - 1)) + ')', 5); });
    S.paths.forEach(function (p, i) { n += line(p, colours[i % 10], 2.5); });
    cv.setAttribute('data-drawn', String(n));
  }
  cv.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', function () { drag = null; });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    yaw += (e.clientX - drag[0]) * 0.01; pitch += (e.clientY - drag[1]) * 0.01; drag = [e.clientX, e.clientY]; draw();
  });
  cv.addEventListener('wheel', function (e) { e.preventDefault(); zoom *= e.deltaY < 0 ? 1.1 : 1 / 1.1; draw(); });
  draw();
})();
"""


def _thin(a: np.ndarray, n: int) -> np.ndarray:
    return a[np.linspace(0, len(a) - 1, n).astype(int)] if len(a) > n else a


def viewer_html(obstacles: np.ndarray | None, paths: list[Any], arms: list[np.ndarray]) -> str:
    """The canvas, its scene as JSON (metres, 4 decimals) and the script that draws it."""
    obs = np.zeros((0, 3)) if obstacles is None or not len(obstacles) else np.asarray(obstacles, float)
    pts = [np.asarray(p.smoothed or p.raw, float) for p in paths if (p.smoothed or p.raw)]
    if pts:  # the view centres on the motion: only obstacles near it
        stack = np.vstack(pts + list(arms))
        lo, hi = stack.min(axis=0), stack.max(axis=0)
        pad = 0.1 * float((hi - lo).max() or 0.1)
        obs = obs[np.all((obs >= lo - pad) & (obs <= hi + pad), axis=1)]
    scene = {"obstacles": np.round(_thin(obs, MAX_OBSTACLES), 4).tolist(),
             "paths": [np.round(_thin(p, MAX_PATH_POINTS), 4).tolist() for p in pts],
             "robot": [np.round(a, 4).tolist() for a in arms]}
    data = json.dumps(scene, separators=(",", ":")).replace("</", "<\\/")
    return ('<p>An interactive view of the same scene: drag to turn it, the wheel to zoom.</p>'
            '<canvas id="view3d" width="900" height="600" style="border:1px solid #ddd;max-width:100%"></canvas>'
            f'<script type="application/json" id="scene3d">{data}</script><script>{_JS}</script>')

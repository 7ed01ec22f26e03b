"""report.html: one self-contained page of a run, and the GLB scene beside it.

Sections with stable ids, in pipeline order: ``relgraph`` (relation graph and
disassembly spaces), ``mpset`` (primitives in the paper's notation), ``beliefs``
(belief table, MP_vis and MP_acc), ``sequence`` (chosen order and its costs), ``asd``
(the subdivision), ``paths`` (rendered 3D views), ``metrics`` (the paper's path metrics
and stage times) and ``program`` (the checked DSL program). Pictures are inline PNGs;
the page loads nothing from anywhere else and runs no script.
"""

from __future__ import annotations

import html
from typing import Any

import numpy as np

from maintplan_cli.pipeline import report_figures as figs
from maintplan_cli.pipeline.stages import CHAIN, RunContext

DEVIATION_MIN_DISTANCE = 0.005  # m: |Δp*| of a path whose ends lie closer is not shown

SECTIONS = ("relgraph", "mpset", "beliefs", "sequence", "asd", "paths", "metrics", "program")

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0 auto;max-width:1100px;padding:1em 2em;
color:#222}
h1{font-size:1.5em;margin-bottom:0}.sub{color:#666;margin-top:.2em}
h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;font-size:.85em;margin:.6em 0}th,td{border:1px solid #ddd;padding:.25em .5em;
text-align:left}th{background:#f4f4f4}td.n{text-align:right;font-variant-numeric:tabular-nums}
pre{background:#f7f7f7;border:1px solid #e3e3e3;padding:.8em;overflow-x:auto;font-size:.8em}
img{max-width:100%}.missing{color:#999;font-style:italic}nav a{margin-right:.8em}
code{background:#f4f4f4;padding:0 .2em}
"""


def esc(x: Any) -> str:
    return html.escape("" if x is None else str(x))


def num(x: Any, digits: int = 3) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return esc(x)
    return f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def table(headers: list[str], rows: list[list[Any]], numeric: set[int] | None = None) -> str:
    numeric = numeric or set()
    head = "".join(f"<th>{esc(h)}</th>" for h in headers)
    body = []
    for r in rows:
        cells = "".join(
            f'<td class="n">{num(v)}</td>' if i in numeric else f"<td>{esc(v)}</td>" for i, v in enumerate(r)
        )
        body.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def img(uri: str, alt: str) -> str:
    return f'<img src="{uri}" alt="{esc(alt)}">'


def section(sid: str, title: str, body: str) -> str:
    return f'<section id="{sid}"><h2>{esc(title)}</h2>{body}</section>'


def missing(stage: str) -> str:
    return f'<p class="missing">not produced in this run (stage {esc(stage)} disabled or not run)</p>'


def load_all(ctx: RunContext) -> dict[str, Any]:
    """Every artifact of the run that exists, validated, keyed by stage name."""
    from maintplan_cli.artifacts.io import read_artifact

    found: dict[str, Any] = {}
    for st in CHAIN:
        p = ctx.out(st.name)
        if not p.exists():
            continue
        found[st.name] = p.read_text(encoding="utf-8") if p.suffix == ".mpl" else read_artifact(p)
    det = ctx.detections()
    if "simulate" not in found and det is not None and det.exists():
        found["simulate"] = read_artifact(det)
    return found


# --------------------------------------------------------------------------- sections
def relgraph_section(rg: Any) -> str:
    if rg is None:
        return missing("relgraph")
    d = rg.data
    types = {c.id: c.type for c in d.assembly.components}
    rows = []
    for c in d.components:
        s = c.space.summary
        rows.append([c.id, types.get(c.id, ""), c.sdof, " ".join(c.free_axes) or "–", s.n_allowed, s.dimension,
                     None if s.half_angle is None else round(float(s.half_angle) * 57.29577951308232, 1)])
    edges = [[e.a, e.b, ", ".join(f"{f.ssr}/{f.fg}" for f in e.features), e.sdof] for e in d.connections]
    return (
        f"<p>{len(d.components)} components, {len(d.connections)} connections (|SDoF|), "
        f"{d.n_samples} sphere samples plus the exact candidate rays (Algorithm 1, Eq. 1).</p>"
        + img(figs.relation_graph(d.components, d.connections), "relation graph")
        + "<h3>Disassembly spaces</h3>"
        + table(["component", "type", "sdof", "free axes", "allowed dirs", "cone dim", "half-angle (deg)"], rows,
                {4, 5, 6})
        + "<h3>Connections</h3>" + table(["a", "b", "features (SSR/FG)", "edge sdof"], edges)
    )


def notation(p: Any) -> str:
    return f"{p.post}({p.component}) <= {p.op}[{p.tool}, {p.pre}({p.component})]"


def mpset_section(mp: Any, seq: Any) -> str:
    if mp is None:
        return missing("mp-plan")
    d = mp.data
    order = {pid: i + 1 for i, pid in enumerate(seq.data.order)} if seq is not None else {}
    rows = [[order.get(p.id, "–"), p.id, p.tool, f"{p.pre} → {p.post}", ", ".join(p.requires) or "–",
             p.force if p.force is not None else p.torque, p.pose.distance] for p in d.primitives]
    lines = "\n".join(notation(p) for p in d.primitives)
    return (
        f"<p>Target C<sub>da</sub> = <code>{esc(d.target)}</code>: {len(d.primitives)} manipulation primitives "
        f"(Eq. 2-5, Table I notation).</p><pre>{esc(lines)}</pre>"
        + table(["order", "primitive", "tool", "sdof", "requires", "force/torque", "distance (m)"], rows, {5, 6})
    )


def beliefs_section(bel: Any, det: Any) -> str:
    if bel is None:
        return missing("fuse")
    d = bel.data
    rows = [[c.id, c.probability[-1] if c.probability else None, c.log_odds[-1] if c.log_odds else None, c.state,
             c.p_trust, c.pose_source] for c in d.components]
    excl = [[e.primitive, e.reason, ", ".join(e.blockers) or "–", e.detail] for e in d.excluded]
    prec = [[p.before, p.after] for p in d.precedences]
    frames = len(det.data.frames) if det is not None else None
    p_trust = d.components[0].p_trust if d.components else None
    out = (
        f"<p>Binary Bayes filter in log-odds over {num(frames)} detection frames (Eq. 6-7).</p>"
        + (img(figs.beliefs(d.components, p_trust), "beliefs") if d.components else "")
        + table(["component", "belief", "log-odds", "state", "P_trust", "pose"], rows, {1, 2, 4})
        + f"<p>MP<sub>vis</sub> ({len(d.visible)}): {esc(', '.join(d.visible)) or '–'}<br>"
        f"MP<sub>acc</sub> ({len(d.accessible)}): {esc(', '.join(d.accessible)) or '–'}</p>"
    )
    if excl:
        out += "<h3>Excluded primitives</h3>" + table(["primitive", "reason", "blockers", "detail"], excl)
    if prec:
        out += "<h3>Extra precedences for sequence</h3>" + table(["before", "after"], prec)
    return out


def sequence_section(seq: Any) -> str:
    if seq is None:
        return missing("sequence")
    d = seq.data
    rows = [[i + 1, s.id, s.travel, s.tool_change, s.cost] for i, s in enumerate(d.steps)]
    bound = "" if d.lower_bound is None else f", lower bound {num(d.lower_bound, 4)}"
    return (
        f"<p>Solver <code>{esc(d.solver)}</code>: total cost {num(d.cost, 4)} s, "
        f"{'proved optimal' if d.optimal else 'not proved optimal'}{bound}; "
        f"{d.stats.expanded} states expanded (Eq. 8).</p>"
        + table(["#", "primitive", "travel (s)", "tool change (s)", "cost (s)"], rows, {0, 2, 3, 4})
    )


def asd_section(asd: Any) -> str:
    if asd is None:
        return missing("asd")
    d = asd.data
    by_depth: dict[int, list[Any]] = {}
    for lf in d.leaves:
        by_depth.setdefault(lf.depth, []).append(lf)
    rows = [[k, len(v), v[0].step, sum(x.occupancy for x in v) / len(v)] for k, v in sorted(by_depth.items())]
    p = d.params
    return (
        f"<p>{len(d.leaves)} leaves; ρ<sub>global</sub> = {num(d.rho_global)} (Eq. 11); s<sub>max</sub> = "
        f"{num(p.s_max)} m, ρ<sub>limit</sub> = {num(p.rho_limit)}, max depth {p.max_depth}, "
        f"s<sub>min</sub> = {num(d.s_min)} m (Algorithm 2).</p>"
        + (img(figs.asd_leaves(d.leaves), "ASD subdivision") if d.leaves else "")
        + table(["depth", "leaves", "step (m)", "mean ρ"], rows, {0, 1, 2, 3})
    )


def symbolic_motions(mp: Any, seq: Any, placement: Any) -> list[Any]:
    """Straight lines of the primitives in sequence order, world frame: each leg from the previous
    primitive's end to the next approach pose, and each primitive's own motion (approach -> target)."""
    from types import SimpleNamespace

    from maintplan_cli.geometry.poses import to_world

    prims = {p.id: p for p in mp.data.primitives}
    order = [pid for pid in (seq.data.order if seq is not None else list(prims)) if pid in prims]
    lines, last = [], None
    for pid in order:
        pose = prims[pid].pose
        a = [float(x) for x in to_world(placement, pose.approach)[0]]
        b = [float(x) for x in to_world(placement, pose.target)[0]]
        if last is not None:
            lines.append(SimpleNamespace(name=f"leg->{pid}", smoothed=[last, a], raw=[last, a]))
        lines.append(SimpleNamespace(name=pid, smoothed=[a, b], raw=[a, b]))
        last = b
    return lines


def paths_section(paths: Any, vox: Any, mp: Any = None, seq: Any = None, placement: Any = None,
                  robot: Any = None) -> str:
    obstacles = figs.occupied_points(vox) if vox is not None else None
    if paths is None:
        if mp is None:
            return missing("pathplan")
        lines = symbolic_motions(mp, seq, placement)
        return (
            f'{missing("pathplan")}<p>The primitives\' symbolic motions instead, in the chosen order: straight '
            f"legs between them and each pull/twist from its approach pose ({len(lines)} segments; grey: "
            "occupied voxels). The program keeps these motions symbolic.</p>"
            + img(figs.paths_3d(lines, obstacles), "symbolic motions in 3D")
        )
    d = paths.data
    legend = table(["path", "kind", "planner", "step", "points"],
                   [[p.name, p.kind, p.planner, p.step, len(p.smoothed)] for p in d.paths], {4})
    arm = figs.robot_along(d.paths, obstacles, robot) if robot is not None else None
    from maintplan_cli.pathplan.plot import ROBOT_POSES, robot_skeletons
    from maintplan_cli.pipeline.viewer import viewer_html

    arms = robot_skeletons(robot, [p.smoothed_joints for p in d.paths if p.smoothed_joints]) if robot else []
    view = viewer_html(obstacles, d.paths, arms)

    return (
        f"<p>{len(d.paths)} paths for robot <code>{esc(d.robot)}</code> (smoothed; circles start, triangles goal; "
        "grey: occupied voxels). The 3D scene is also in <code>scene.glb</code>.</p>"
        + img(figs.paths_3d(d.paths, obstacles), "paths in 3D")
        + (f"<p>The robot's links at {ROBOT_POSES} poses evenly along the whole motion (later poses darker), "
           "with the paths in colour.</p>" + img(arm, "the robot along its motion") if arm else "") + view + legend
    )


def _robot(ctx: RunContext, paths: Any) -> Any:
    """The robot the paths were planned for, on the scene's base (tool as planned), or None."""
    if paths is None:
        return None
    from maintplan_cli.errors import MaintplanError
    from maintplan_cli.robots.load import load_robot

    prm = paths.params or {}
    base = None
    if ctx.data.scene:
        from maintplan_cli.artifacts.io import read_artifact
        from maintplan_cli.artifacts.scene import Scene

        base = read_artifact(ctx.src(ctx.data.scene), Scene).data.base.matrix()
    try:
        robot = load_robot(str(prm.get("robot") or paths.data.robot), base=base)
        if not robot.is_point and (prm.get("tool_length") or prm.get("part_radius")):
            robot = robot.attach(length=prm.get("tool_length") or None, part_radius=prm.get("part_radius") or None)
    except MaintplanError:
        return None  # a robot file moved since: the paths are drawn without it
    return robot


def _placement(ctx: RunContext) -> Any:
    """The assembly's pose in the world, from the run's scene (None: identity)."""
    if not ctx.data.scene:
        return None
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.scene import Scene

    sc = read_artifact(ctx.src(ctx.data.scene), Scene).data
    return sc.assembly.pose if sc.assembly is not None else None


def metrics_section(found: dict[str, Any], manifest_summary: dict[str, Any]) -> str:
    out = ""
    paths = found.get("pathplan")
    if paths is not None:
        rows = []
        timing = paths.timing or {}
        for p in paths.data.paths:
            m = p.metrics
            # |Δp*| = |p| / |goal - start| means something only where they differ: a primitive's
            # out-and-back motion ends near its start (the ratio ran to 4e7)
            ends = p.smoothed or p.raw
            apart = float(np.linalg.norm(np.subtract(ends[-1][:3], ends[0][:3]))) if len(ends) > 1 else 0.0
            dev = m.deviation if m.deviation is not None and apart >= DEVIATION_MIN_DISTANCE else None
            duration = None
            if p.trajectory is not None and p.trajectory.points:
                t = p.trajectory.points[-1].time_from_start
                duration = t.sec + t.nanosec * 1e-9
            rows.append([p.name, p.kind, "yes" if m.success else "no", m.length, duration, dev, m.smoothness,
                         m.vertices, timing.get(f"{p.name}.t_p")])
        out += ("<h3>Paths (Tables II-III)</h3><p>|p|: length of the smoothed path; duration: its trajectory under "
                "the robot's velocity and acceleration limits; |Δp*| = |p| / |goal − start| (– where start and goal "
                f"lie within {DEVIATION_MIN_DISTANCE * 1e3:g} mm); κ: total turning angle; |V|: expanded or tree "
                "nodes; t_p: planning time (a primitive's straight motion is checked, not searched).</p>"
                + table(["path", "kind", "success", "|p| (m)", "duration (s)", "|Δp*|", "κ (rad)", "|V|", "t_p (s)"],
                        rows, {3, 4, 5, 6, 7, 8}))
    rows = []
    for st in CHAIN:
        art = found.get(st.name)
        timing = getattr(art, "timing", None) or {}
        counts = manifest_summary.get(st.name, {})
        if art is None and not counts:
            continue
        total = timing.get("total", sum(v for v in timing.values()) if timing else None)
        rows.append([st.name, st.output, total, ", ".join(f"{k}={v}" for k, v in list(counts.items())[:5])])
    out += "<h3>Stages</h3>" + table(["stage", "artifact", "time (s)", "summary"], rows, {2})
    return out


def program_section(text: str | None) -> str:
    if text is None:
        return missing("compile-dsl")
    return f"<p>The checked program (<code>program.mpl</code>, {len(text.splitlines())} lines).</p><pre>{esc(text)}</pre>"


def build_html(ctx: RunContext, found: dict[str, Any], manifest_summary: dict[str, Any]) -> str:
    seq = found.get("sequence")
    parts = {
        "relgraph": ("Relation graph and disassembly spaces", relgraph_section(found.get("relgraph"))),
        "mpset": ("Manipulation primitives", mpset_section(found.get("mp-plan"), seq)),
        "beliefs": ("Beliefs, visibility and accessibility", beliefs_section(found.get("fuse"), found.get("simulate"))),
        "sequence": ("Sequence", sequence_section(seq)),
        "asd": ("Adaptive space division", asd_section(found.get("asd"))),
        "paths": ("Paths", paths_section(found.get("pathplan"), found.get("voxelize"), found.get("mp-plan"), seq,
                                         _placement(ctx), _robot(ctx, found.get("pathplan")))),
        "metrics": ("Metrics", metrics_section(found, manifest_summary)),
        "program": ("Program", program_section(found.get("compile-dsl"))),
    }
    nav = "".join(f'<a href="#{sid}">{esc(parts[sid][0].split(",")[0])}</a>' for sid in SECTIONS)
    body = "".join(section(sid, *parts[sid]) for sid in SECTIONS)
    name = esc(ctx.data.name)
    return (
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>maintplan: {name}</title>'
        f'<meta name="viewport" content="width=device-width, initial-scale=1"><style>{CSS}</style></head><body>'
        f"<h1>maintplan report: {name}</h1><p class=\"sub\">target <code>{esc(ctx.data.target)}</code>, "
        f"seed {ctx.data.seed}, config <code>{esc(ctx.config_file.name)}</code></p><nav>{nav}</nav>{body}"
        "</body></html>\n"
    )


def write_outputs(ctx: RunContext, *, html: bool = True, glb: bool = True) -> dict[str, Any]:
    """Write report.html and/or scene.glb into OUTDIR; returns counts for the run summary."""
    from maintplan_cli.artifacts.io import atomic_write_bytes, atomic_write_text
    from maintplan_cli.pipeline.cache import Manifest

    found = load_all(ctx)
    counts: dict[str, Any] = {"artifacts": len(found)}
    if html:
        summaries = {k: v.get("summary", {}) for k, v in Manifest(ctx.outdir).stages.items()}
        text = build_html(ctx, found, summaries)
        atomic_write_text(ctx.outdir / "report.html", text)
        counts["report_bytes"] = len(text.encode())
    if glb:
        from maintplan_cli.pipeline.glb import scene_glb

        payload, n = scene_glb(ctx, found)
        atomic_write_bytes(ctx.outdir / "scene.glb", payload)
        counts["glb_nodes"] = n
    return counts

"""Visibility and accessibility at each primitive's disassembly state (Fig. 4)."""

from __future__ import annotations

from maintplan_cli.fuse.fusion import FuseOptions, fuse_beliefs
from maintplan_cli.fuse.visibility import visibility_table
from tests.fuse import scenes as S


def run(mp, meshes, camera, **kw):
    ids = list(meshes)
    return fuse_beliefs(mp, S.seen_by_all(ids), components=ids, meshes=meshes, camera=camera, **kw)


def test_visibility_table_names_the_hiding_component():
    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    table = visibility_table(meshes, S.TOP)
    ok, frac, blockers = table.judge("block", {"base", "cover"}, 0.1)
    assert not ok and frac == 0.0 and blockers == ["cover"]
    ok, frac, _ = table.judge("block", {"base"}, 0.1)
    assert ok and frac == 1.0
    # the base is partly hidden by the block and the cover from above, never by itself
    ok, frac, blockers = table.judge("base", {"block", "cover"}, 0.1)
    assert ok and 0.3 < frac < 0.95 and blockers[0] == "cover"


def test_occluded_component_leaves_mp_vis_when_the_plan_cannot_remove_the_cover():
    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    res = run(S.mpset(S.prim("block")), meshes, S.TOP)
    assert res.data.visible == [] and res.data.accessible == []
    (exc,) = res.unresolved
    assert exc.primitive == "pull:block" and exc.reason == "occluded" and exc.blockers == ["cover"]
    assert "not removed by the plan: cover" in exc.detail


def test_occlusion_by_a_removable_component_becomes_an_extra_precedence():
    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    mp = S.mpset(S.prim("block"), S.prim("cover", approach=(0, 0, 0.09)))
    res = run(mp, meshes, S.TOP)
    assert res.unresolved == []
    assert [(p.before, p.after) for p in res.data.precedences] == [("pull:cover", "pull:block")]
    assert set(res.data.visible) == {"pull:block", "pull:cover"}
    assert res.data.excluded == []
    (exc,) = res.data.freed
    assert exc.resolved and exc.reason == "occluded" and exc.blockers == ["cover"]


def test_component_visible_at_its_disassembly_state():
    """The cover is removed by a primitive the block's pull requires: no extra precedence needed."""
    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    mp = S.mpset(S.prim("cover", approach=(0, 0, 0.09)), S.prim("block", requires=["pull:cover"]))
    res = run(mp, meshes, S.TOP)
    assert res.data.visible == ["pull:cover", "pull:block"] and res.data.precedences == []
    assert res.data.excluded == [] and res.data.freed == []


def test_colliding_tool_leaves_mp_acc_but_stays_in_mp_vis():
    meshes = {"base": S.BASE, "block": S.BLOCK, "bar": S.BAR}
    res = run(S.mpset(S.prim("block")), meshes, S.SIDE)
    assert res.data.visible == ["pull:block"]
    assert res.data.accessible == []
    (exc,) = res.unresolved
    assert exc.reason == "tool_collision" and exc.blockers == ["bar"]
    # a slim screwdriver envelope passes beside the bar
    res = run(S.mpset(S.prim("block", op="twist", tool="sd", pre="rot")), meshes, S.SIDE)
    assert res.data.accessible == ["twist:block"]


def test_tool_collision_resolved_by_removing_the_overhang_first():
    meshes = {"base": S.BASE, "block": S.BLOCK, "bar": S.BAR}
    mp = S.mpset(S.prim("block"), S.prim("bar", approach=(-0.0325, 0, 0.08)))
    res = run(mp, meshes, S.SIDE)
    assert res.unresolved == []
    assert res.data.accessible == ["pull:block", "pull:bar"]
    assert [(p.before, p.after) for p in res.data.precedences] == [("pull:bar", "pull:block")]
    assert res.data.excluded == [] and [e.reason for e in res.data.freed] == ["tool_collision"]


def test_not_accepted_component_is_excluded_and_rejected_one_hides_nothing():
    from maintplan_cli.artifacts.detections import DetectionsData

    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    frames = [{"t": 0.1 * k, "detections": [{"component": "block", "p": 0.9}, {"component": "base", "p": 0.9},
                                            {"component": "cover", "p": 0.1}]} for k in range(5)]
    det = DetectionsData.model_validate({"frames": frames})
    mp = S.mpset(S.prim("block"), S.prim("cover", approach=(0, 0, 0.09)))
    res = fuse_beliefs(mp, det, components=list(meshes), meshes=meshes, camera=S.TOP, options=FuseOptions())
    states = {b.id: b.state for b in res.data.components}
    assert states == {"base": "accepted", "block": "accepted", "cover": "rejected"}
    assert res.data.visible == ["pull:block"]  # the cover is not there, so it hides nothing
    (exc,) = res.unresolved
    assert exc.primitive == "pull:cover" and exc.reason == "not_accepted"


def test_plan_states_disassembly_reassembly_and_cycles():
    from maintplan_cli.fuse.states import PlanStates

    twist = S.prim("screw", op="twist", tool="sd", pre="rot")
    pull_s = S.prim("screw", requires=["twist:screw"])
    pull_b = S.prim("block", requires=["pull:screw"])
    plan = PlanStates(S.mpset(twist, pull_s, pull_b))
    comps = {"base", "block", "screw"}
    assert plan.moved_before("pull:block") == {"screw"}
    assert plan.present("pull:block", comps, set()) == {"base"}
    assert plan.present("pull:screw", comps, {"base"}) == {"block"}  # absent components are gone too
    assert plan.fix_for("pull:screw", "block") is None  # block leaves only after the screw: a cycle
    assert plan.fix_for("pull:block", "base") is None  # nothing removes the base
    # reassembly: put the block first, then the screw; a part placed later is not there yet
    put_b = {**S.prim("block"), "id": "put:block", "op": "put", "pre": "free", "post": "agpp"}
    put_s = {**S.prim("screw"), "id": "put:screw", "op": "put", "pre": "free", "post": "fits",
             "requires": ["put:block"]}
    mp = S.mpset(put_b, put_s).model_copy(update={"mode": "reassemble"})
    plan = PlanStates(mp)
    assert plan.present("put:block", comps, set()) == {"base"}
    assert plan.present("put:screw", comps, set()) == {"base", "block"}
    assert plan.fix_for("put:block", "screw") == ("put:block", "put:screw")
    assert plan.fix_for("put:screw", "block") is None


def test_component_never_in_view_is_excluded_unless_admitted():
    """The cover hides the block in every frame; the plan removes the cover first."""
    from maintplan_cli.artifacts.detections import DetectionsData

    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    frames = [{"t": 0.1 * k, "visible": ["base", "cover"],
               "detections": [{"component": "base", "p": 0.9}, {"component": "cover", "p": 0.9}]} for k in range(5)]
    det = DetectionsData.model_validate({"frames": frames})
    twist = S.prim("block", op="twist", requires=["pull:cover"])
    mp = S.mpset(S.prim("cover", approach=(0, 0, 0.09)), twist, S.prim("block", requires=["twist:block"]))
    # default: the paper's visibility test; no frame saw the block, so nothing acts on it
    res = fuse_beliefs(mp, det, components=list(meshes), meshes=meshes, camera=S.TOP)
    block = next(b for b in res.data.components if b.id == "block")
    assert block.state == "uncertain" and block.updates == 0
    assert res.data.accessible == ["pull:cover"] and res.data.visible == ["pull:cover"]
    assert [(e.primitive, e.reason) for e in res.unresolved] == [("twist:block", "unseen"), ("pull:block", "unseen")]
    assert "never in view" in res.unresolved[0].detail and "--admit-unseen" in res.unresolved[0].detail
    (part,) = res.data.unseen
    assert part.component == "block" and part.primitives == ["twist:block", "pull:block"] and not part.admitted
    assert part.belief == 0.5  # the prior, untouched
    # --admit-unseen: judged on its CAD pose, as before
    res = fuse_beliefs(mp, det, components=list(meshes), meshes=meshes, camera=S.TOP,
                       options=FuseOptions(admit_unseen=True))
    assert res.data.accessible == ["pull:cover", "twist:block", "pull:block"] and res.unresolved == []
    assert [n.primitive for n in res.data.freed] == ["twist:block", "pull:block"]
    note = res.data.freed[0]
    assert note.reason == "unseen" and note.resolved and "never in view" in note.detail
    assert res.data.unseen[0].admitted
    # a primitive on another part that needs the unseen one is reported with it
    after = {**S.prim("base", op="move"), "requires": ["pull:block"]}
    res = fuse_beliefs(S.mpset(*mp_prims(mp), after), det, components=list(meshes), meshes=meshes, camera=S.TOP)
    assert res.data.unseen[0].dependents == ["move:base"]
    # seen but inconclusive is another matter: excluded
    frames = [{"t": 0.1 * k, "detections": [{"component": c, "p": 0.9 if c != "block" else 0.5}
                                            for c in meshes]} for k in range(5)]
    res = fuse_beliefs(mp, DetectionsData.model_validate({"frames": frames}), components=list(meshes),
                       meshes=meshes, camera=S.TOP)
    assert [(e.primitive, e.reason) for e in res.unresolved] == [("twist:block", "not_accepted"), ("pull:block", "not_accepted")]
    assert res.data.unseen == []


def mp_prims(mp):
    return [p.model_dump() for p in mp.primitives]

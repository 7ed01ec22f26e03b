"""Knowledge base: rules (4) and (5), tables, and the checks on user files."""

from __future__ import annotations

import copy

import pytest
import yaml

from maintplan_cli.artifacts.assembly import Component
from maintplan_cli.artifacts.kb import KBData
from maintplan_cli.errors import InputError
from maintplan_cli.mp_plan.kb import DEFAULT_KB_PATH, KnowledgeBase, load_kb


def default_doc() -> dict:
    return yaml.safe_load(DEFAULT_KB_PATH.read_text())


def kb_from(doc: dict) -> KnowledgeBase:
    return KnowledgeBase(KBData.model_validate(doc["data"]), source="kb.yaml")


@pytest.mark.parametrize(
    "comp, op, tool",
    [
        (Component(id="screw_1", type="screw", attributes={"thread": "M4"}), "twist", "sd.M4"),
        (Component(id="screw_1", type="screw"), "twist", "sd"),
        (Component(id="screw_1", type="screw", attributes={"thread": "M4"}), "pull", "gr.3f"),
        (Component(id="airhose_1", type="airhose"), "pull", "gr.ah"),
        (Component(id="block", type="block"), "pull", "gr.2f"),
        (Component(id="nut", type="nut", attributes={"thread": "M16"}), "twist", "wr.M16"),
    ],
)
def test_rule_5_tools(comp, op, tool):
    assert load_kb().tool(comp, op) == tool


def test_thread_from_feature_fills_template():
    assert load_kb().tool(Component(id="s", type="screw"), "twist", thread="M6") == "sd.M6"


def test_rule_4_transitions():
    kb = load_kb()
    part = Component(id="p")
    assert (kb.transition(part, "rot").op, kb.transition(part, "rot").effect) == ("twist", "unscrew")
    for s in ("fits", "lin", "agpp"):
        assert kb.transition(part, s).op == "pull"
    assert kb.transition(part, "fix") is None and kb.is_blocked_state("fix")


def test_specs_efforts_and_change_times():
    kb = load_kb()
    assert kb.spec("sd.M5").family == "screwdriver"  # glob key sd.M*
    assert kb.effort("twist", "sd.M4", "M4") == (30.0, 2.9)
    assert kb.effort("twist", "sd", None) == (30.0, 2.0)
    assert kb.effort("pull", "gr.ah", None) == (60.0, None)
    assert kb.change_time("sd", "sd.M4") == kb.change_time("sd.M4", "sd") == 2.0
    assert kb.change_time("gr.2f", "gr.3f") == 4.0 and kb.change_time("gr.2f", "sd") == 8.0
    assert kb.change_time("gr.2f", "gr.2f") == 0.0


def test_typed_transition_wins():
    doc = default_doc()
    doc["data"]["transitions"].append({"sdof": "lin", "op": "move", "effect": "remove", "post": "free",
                                       "when_type": ["connector"]})
    kb = kb_from(doc)
    assert kb.transition(Component(id="c", type="connector"), "lin").op == "move"
    assert kb.transition(Component(id="c", type="block"), "lin").op == "pull"


def test_loop_cycle_is_detected():
    doc = default_doc()
    doc["data"]["transitions"][1] = {"sdof": "fits", "op": "twist", "effect": "unscrew", "post": "rot"}
    with pytest.raises(InputError, match=r"rules loop: fits -> rot -> fits"):
        kb_from(doc)


def test_self_loop_is_detected():
    doc = default_doc()
    doc["data"]["transitions"][0] = {"sdof": "rot", "op": "twist", "effect": "unscrew", "post": "rot"}
    with pytest.raises(InputError, match="rules loop"):
        kb_from(doc)


def test_duplicate_rule_rejected():
    doc = copy.deepcopy(default_doc())
    doc["data"]["transitions"].append(doc["data"]["transitions"][0])
    with pytest.raises(ValueError, match="second rule for sdof 'rot'"):
        kb_from(doc)

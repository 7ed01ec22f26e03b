"""Hand-built MP sets for the sequence tests (the mp-plan stage's output has this shape)."""

from __future__ import annotations

from maintplan_cli.artifacts.mpset import MPSetData


def prim(pid: str, tool: str, xyz, requires=(), op: str = "pull"):
    comp = pid.split(":", 1)[1]
    x, y, z = xyz
    return {
        "id": pid, "op": op, "component": comp, "tool": tool, "pre": "fits" if op == "pull" else "rot",
        "post": "free" if op == "pull" else "fits",
        "pose": {"approach": [x, y, z], "direction": [0.0, 0.0, 1.0], "distance": 0.05, "target": [x, y, z + 0.05]},
        "requires": list(requires),
    }


def four_screws(tool_change: bool = True) -> MPSetData:
    """A cover held by four screws: every screw is twisted out before the cover is pulled."""
    ps = [prim(f"twist:screw_{k}", "sd", (0.1 * k, 0.0, 0.0), op="twist") for k in range(1, 5)]
    ps.append(prim("pull:cover", "gr.2f", (0.15, 0.05, 0.0), [f"twist:screw_{k}" for k in range(1, 5)]))
    ps.append(prim("pull:pin", "gr.3f", (0.4, 0.3, 0.0)))
    table = {"sd": {"gr.2f": 8.0, "gr.3f": 8.0}, "gr.2f": {"sd": 8.0, "gr.3f": 4.0}, "gr.3f": {"sd": 8.0, "gr.2f": 4.0}}
    return MPSetData(target="cover", primitives=ps, tool_change=table if tool_change else {})

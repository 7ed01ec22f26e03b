# The default knowledge base of mp-plan (paper §III.A.1, Eq. 2-5, Table I).
# Copy it, change it, pass it with `maintplan mp-plan --kb my_kb.yaml`; check it with
# `maintplan validate my_kb.yaml`. Units: SI (m, N, N m, s).
kind: maintplan.kb
schema_version: 1
data:
  name: default

  # Rule (4) sdof_k(C) => MP and the transition delta of Eq. (2)-(3):
  #   post(C) <= op[tool, sdof(C)]
  # effect: what the primitive does to the relational model before the planner asks the
  #   relation analysis again: remove = the component leaves (its connections are dropped);
  #   unscrew = its screwed features are rewritten as concentric ones.
  # post: the sdof the rule expects; the re-queried one is recorded in the plan.
  # when_type (optional): the rule only applies to these component types; a rule with
  #   when_type wins over the generic one for the same sdof.
  transitions:
    - {sdof: rot, op: twist, effect: unscrew, post: fits}
    - {sdof: fits, op: pull, effect: remove, post: free}
    - {sdof: lin, op: pull, effect: remove, post: free}
    - {sdof: agpp, op: pull, effect: remove, post: free}
    - {sdof: free, op: pull, effect: remove, post: free}   # a loose target is still taken away

  # sdofs that have no primitive on purpose: the planner removes what blocks the component.
  blocked: [fix]

  # Rule (5) C and MP => tau, the first match wins. `type` (one or a list), `id` (glob) and
  # `attributes` (value, or "*" for any value) must all match; "{thread}" in the tool name
  # is the component's attribute (or the thread of its screwed feature).
  tool_rules:
    - {op: twist, type: [screw, bolt], attributes: {thread: "*"}, tool: "sd.{thread}"}
    - {op: twist, type: [screw, bolt], tool: sd}
    - {op: twist, type: [nut], attributes: {thread: "*"}, tool: "wr.{thread}"}
    - {op: twist, type: [nut], tool: wr}
    - {op: twist, tool: sd}
    - {op: pull, type: [screw, bolt, nut], tool: gr.3f}
    - {op: pull, type: [airhose, hose], tool: gr.ah}
    - {op: pull, tool: gr.2f}
    - {op: put, type: [screw, bolt, nut], tool: gr.3f}
    - {op: put, type: [airhose, hose], tool: gr.ah}
    - {op: put, tool: gr.2f}
    - {op: move, tool: gr.2f}

  # Per tool: force (N; for twist the axial push), default torque (N m, used when the
  # screw has no thread), the envelope the fuse stage sweeps for accessibility (a
  # cylinder of radius x length behind the tool centre point, along the approach axis),
  # gripper opening (m). Keys may be globs (tried after exact names, in file order).
  tools:
    sd:
      {family: screwdriver, force: 30.0, torque: 2.0, envelope: {radius: 0.015, length: 0.20},
       description: "generic screwdriver, bit chosen on site"}
    "sd.M*":
      {family: screwdriver, force: 30.0, torque: 3.0, envelope: {radius: 0.012, length: 0.20},
       description: "screwdriver with the bit for that metric thread"}
    wr:
      {family: screwdriver, force: 30.0, torque: 10.0, envelope: {radius: 0.025, length: 0.20},
       description: "adjustable wrench for a nut of unknown size"}
    "wr.M*":
      {family: screwdriver, force: 30.0, torque: 10.0, envelope: {radius: 0.02, length: 0.20},
       description: "socket wrench for nuts of that thread"}
    gr.2f:
      {family: gripper, force: 40.0, opening: 0.085, envelope: {radius: 0.045, length: 0.16},
       description: "two-finger parallel gripper"}
    gr.3f:
      {family: gripper, force: 20.0, opening: 0.03, envelope: {radius: 0.03, length: 0.14},
       description: "three-finger centric gripper for screws and pins"}
    gr.ah:
      {family: hose_gripper, force: 60.0, opening: 0.02, envelope: {radius: 0.025, length: 0.15},
       description: "air-hose gripper: presses the push-in collet and pulls"}

  # ISO 262 coarse pitch; torques for property class 8.8 (about 70 % of tightening torque
  # breaks the joint loose; the tightening value is used for both ways).
  threads:
    M2: {pitch: 0.0004, torque: 0.35}
    M2.5: {pitch: 0.00045, torque: 0.7}
    M3: {pitch: 0.0005, torque: 1.2}
    M4: {pitch: 0.0007, torque: 2.9}
    M5: {pitch: 0.0008, torque: 6.0}
    M6: {pitch: 0.001, torque: 10.0}
    M8: {pitch: 0.00125, torque: 25.0}
    M10: {pitch: 0.0015, torque: 49.0}
    M12: {pitch: 0.00175, torque: 85.0}
    M16: {pitch: 0.002, torque: 210.0}

  # Tool changeover times for the sequence stage, s. A pair is symmetric unless the
  # other direction is listed too; otherwise same_family or default applies.
  tool_change:
    default: 8.0
    same_family: 4.0
    pairs:
      - {from: sd, to: "sd.M4", time: 2.0}

  motion:
    margin: 0.01            # m past the point where the bounds clear the neighbours
    prefer_axis_aligned: false
    default_size: 0.02      # m, box assumed around a component without mesh or extents
    default_pitch: 0.001    # m per turn for a twist without a known thread
    fcl_shrink: 0.0001      # m, so sliding contacts do not count as collisions

  anchors:
    types: [base, housing, frame, fixture]
    ids: []

  reassembly: {pull: put, twist: twist, put: pull, move: move}

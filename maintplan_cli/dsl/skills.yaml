# Skill library: how each manipulation primitive of a program runs as skill primitives
# (paper §IV: "the parser will call the skill primitives [31] of the robot with the
# correct parameterization"). One list of skills per op, executed in order.
#
# A parameter written `$field` binds to the statement: `$from`, `$to` (poses -> world TCP
# positions, m), `$via` (a planned path), `$along` (unit direction, world frame), `$force`
# (N), `$torque` (N m), `$rotate` (rad), `$tool`, `$component`, `$members`. Any other value
# is passed through as a constant (e.g. the control mode).
version: 1
skills:
  move:
    - skill: move_ptp
      params: {goal: $to, path: $via}
  twist:
    - skill: approach
      params: {goal: $from, tool: $tool}
    - skill: grasp
      params: {tool: $tool, component: $component}
    - skill: screw
      params: {goal: $to, axis: $along, torque: $torque, angle: $rotate, control: torque}
    - skill: release
      params: {tool: $tool}
  pull:
    - skill: approach
      params: {goal: $from, tool: $tool}
    - skill: grasp
      params: {tool: $tool, component: $component, carrying: $members}
    - skill: retract
      params: {goal: $to, path: $via, direction: $along, force: $force, control: force}
    - skill: release
      params: {tool: $tool}
  put:
    - skill: approach
      params: {goal: $from, tool: $tool}
    - skill: insert
      params: {goal: $to, path: $via, direction: $along, force: $force, control: force}
    - skill: release
      params: {tool: $tool}

start_state:
  joint_state:
    name: [arm_joint1, arm_joint2, arm_joint3]
    position: [0.0, 0.0, 0.0]
goal_constraints:
  - joint_constraints:
      - {joint_name: arm_joint1, position: -1.0}
      - {joint_name: arm_joint2, position: 0.0}
      - {joint_name: arm_joint3, position: 0.0}

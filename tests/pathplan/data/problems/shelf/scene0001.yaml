# written by hand in MotionBenchMaker's layout: a pillar in the arm's horizontal sweep, a post behind
name: pillar
robot_model_name: arm3_spherized
robot_state:
  joint_state:
    name: [arm_joint1, arm_joint2, arm_joint3]
    position: [0, 0, 0]
world:
  collision_objects:
    - id: pillar
      primitives:
        - type: box
          dimensions: [0.1, 0.1, 0.5]
      primitive_poses:
        - position: [0.45, 0.45, 0.25]
          orientation: [0, 0, 0.3826834, 0.9238795]
    - id: post
      pose:
        position: [-0.5, 0.0, 0.0]
        orientation: [0, 0, 0, 1]
      primitives:
        - type: cylinder
          dimensions: [0.6, 0.05]
      primitive_poses:
        - position: [0, 0, 0.3]
          orientation: [0, 0, 0, 1]

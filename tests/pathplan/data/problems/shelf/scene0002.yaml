# ROS message spelling ({x: .., y: ..}); a sphere where the hand is at the start, and a mesh
name: blocked
world:
  collision_objects:
    - id: ball
      header: {frame_id: base_link}
      primitives:
        - type: sphere
          dimensions: [0.05]
      primitive_poses:
        - position: {x: 0.63, y: 0.0, z: 0.4}
          orientation: {x: 0, y: 0, z: 0, w: 1}
    - id: wedge
      meshes:
        - vertices:
            - {x: 0.0, y: 0.0, z: 0.0}
            - {x: 0.2, y: 0.0, z: 0.0}
            - {x: 0.0, y: 0.2, z: 0.0}
            - {x: 0.0, y: 0.0, z: 0.2}
          triangles:
            - vertex_indices: [0, 2, 1]
            - vertex_indices: [0, 1, 3]
            - vertex_indices: [0, 3, 2]
            - vertex_indices: [1, 2, 3]
      mesh_poses:
        - position: {x: -0.6, y: -0.6, z: 0.0}
          orientation: {x: 0, y: 0, z: 0, w: 1}

<?xml version="1.0"?>
<robot name="arm3_spherized">
  <link name="base_link">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.25" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0.0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
    <collision><origin xyz="0.1 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
    <collision><origin xyz="0.2 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
    <collision><origin xyz="0.3 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>
  <link name="link3">
    <collision><origin xyz="0.0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision><origin xyz="0.1 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision><origin xyz="0.2 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0.03 -0.04 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
    <collision><origin xyz="0.03 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
    <collision><origin xyz="0.03 0.04 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="finger">
    <collision><origin xyz="0.07 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <joint name="arm_joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="2"/>
  </joint>
  <joint name="arm_joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="2"/>
  </joint>
  <joint name="arm_joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="2"/>
  </joint>
  <joint name="hand_joint" type="fixed">
    <parent link="link3"/>
    <child link="hand"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="finger_joint" type="fixed">
    <parent link="hand"/>
    <child link="finger"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>

<?xml version="1.0"?>
<!-- A small test arm with analytic forward kinematics (libs/kinematics tests, tests/reach):
     base -> lift (prismatic along z, 0..0.2 m, origin 0.1 m up) -> yaw (revolute about z)
     -> shoulder (revolute about y, 0.3 m up) -> elbow (revolute about y, 0.25 m along x)
     -> wrist (revolute about x, 0.2 m along x, through a fixed joint) -> tool (fixed, 0.05 m along x).
     With q = (d, a, b, c, e) the tip is at
       r = 0.25 cos b + 0.25 cos(b + c),   h = 0.1 + d + 0.3 - 0.25 sin b - 0.25 sin(b + c)
       p = (r cos a, r sin a, h), R = Rz(a) Ry(b + c) Rx(e). -->
<robot name="test_arm">
  <link name="base"/>
  <link name="column"/>
  <link name="turntable"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="fore_end"/>
  <link name="hand"/>
  <link name="tool"/>
  <joint name="lift" type="prismatic">
    <parent link="base"/><child link="column"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.2" effort="10" velocity="1"/>
  </joint>
  <joint name="yaw" type="revolute">
    <parent link="column"/><child link="turntable"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="1"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="turntable"/><child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="fore_fixed" type="fixed">
    <parent link="fore"/><child link="fore_end"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="fore_end"/><child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="1"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
</robot>

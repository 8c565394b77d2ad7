<?xml version="1.0"?>
<!-- A small arm for the simulation tests: a prismatic lift along z, then three revolute joints
     about z (a planar arm), with a finger hanging down to the TCP: it moves objects standing
     on the plane z = 0 with a side grasp. -->
<robot name="arm3">
  <link name="base_link">
    <collision><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.05" length="0.15"/></geometry></collision>
  </link>
  <link name="column"/>
  <link name="link1">
    <collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.04 0.04"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0.125 0 0"/><geometry><box size="0.25 0.04 0.04"/></geometry></collision>
  </link>
  <link name="link3">
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.03 0.03"/></geometry></collision>
  </link>
  <link name="tool0">
    <collision><origin xyz="0 0 0.075"/><geometry><box size="0.01 0.03 0.13"/></geometry></collision>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="base_link"/><child link="column"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.02" upper="0.06" effort="10" velocity="1"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="column"/><child link="link1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.25 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="1"/>
  </joint>
  <joint name="finger" type="fixed">
    <parent link="link3"/><child link="tool0"/>
    <origin xyz="0.06 0 -0.15"/>
  </joint>
</robot>

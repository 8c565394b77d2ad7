<?xml version="1.0"?>
<!-- Not a valid URDF: a joint names a link that does not exist. -->
<robot name="broken">
  <link name="base_link"/>
  <joint name="j" type="revolute">
    <parent link="base_link"/><child link="nowhere"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>

<?xml version="1.0"?>
<robot name="pioneer3dx">
  <link name="base_link"/>
  <link name="left_wheel"/>
  <link name="right_wheel"/>
  <link name="laser"/>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 -0.165 0.0975"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 0.165 0.0975"/>
  </joint>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/><child link="laser"/>
    <origin xyz="0.14 0 0.3" rpy="0 0 0"/>
  </joint>
</robot>

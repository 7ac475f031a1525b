<?xml version="1.0"?>
<!-- Mitsubishi RV-2F-D, generated for sds_ompl from the joint chain of the maker's ROS 2 description
     (rv2fr_macro.xacro): metres and radians as URDF wants; sds_ompl.robots.RV2F is the same arm in mm.
     Collision cylinders have the radii of sds_ompl's link capsules (estimates, not the maker's CAD). -->
<robot name="rv2f">
  <link name="base_link"/>
  <link name="link1">
    <collision><origin xyz="0 0 0.1475" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.295"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0 0 0.115" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.23"/></geometry></collision>
  </link>
  <link name="link3">
    <collision><origin xyz="-0.025 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <link name="link4">
    <collision><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.27"/></geometry></collision>
  </link>
  <link name="link5">
    <collision><origin xyz="0 0 0.035" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.07"/></geometry></collision>
  </link>
  <link name="flange"/>
  <joint name="J1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.1887902048" upper="4.1887902048" velocity="5.2359877560" effort="100"/>
  </joint>
  <joint name="J2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.295" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0943951024" upper="2.0943951024" velocity="2.6179938780" effort="100"/>
  </joint>
  <joint name="J3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.23" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0000000000" upper="2.7925268032" velocity="5.2359877560" effort="100"/>
  </joint>
  <joint name="J4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="-0.05 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.4906585040" upper="3.4906585040" velocity="7.8539816340" effort="100"/>
  </joint>
  <joint name="J5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.27" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0943951024" upper="2.0943951024" velocity="7.8539816340" effort="100"/>
  </joint>
  <joint name="J6" type="revolute">
    <parent link="link5"/><child link="flange"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2831853072" upper="6.2831853072" velocity="12.5663706144" effort="100"/>
  </joint>
</robot>

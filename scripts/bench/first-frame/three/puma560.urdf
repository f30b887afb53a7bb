<?xml version="1.0"?>
<!-- The Puma 560 that LinkLab opens with (crates/kin/presets/puma560.json, standard DH from
     tests/fixtures/rtb-cases.json), as a URDF of plain shapes for the three.js page of
     scripts/bench/first-frame.sh: joint i+1 sits at link i's Tz(d) Tx(a) Rx(alpha). -->
<robot name="puma560">
  <material name="base"><color rgba="0.45 0.47 0.52 1"/></material>
  <material name="arm"><color rgba="0.88 0.48 0.37 1"/></material>
  <material name="wrist"><color rgba="0.24 0.25 0.29 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.16" length="0.04"/></geometry><material name="base"/></visual>
  </link>
  <link name="link1">
    <visual><origin xyz="0 0 0.33"/><geometry><cylinder radius="0.08" length="0.62"/></geometry><material name="base"/></visual>
  </link>
  <link name="link2">
    <visual><geometry><cylinder radius="0.09" length="0.2"/></geometry><material name="arm"/></visual>
    <visual><origin xyz="0.2159 0 0"/><geometry><box size="0.48 0.11 0.09"/></geometry><material name="arm"/></visual>
  </link>
  <link name="link3">
    <visual><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.07" length="0.2"/></geometry><material name="arm"/></visual>
  </link>
  <link name="link4">
    <visual><origin xyz="0 0 0.2159"/><geometry><cylinder radius="0.045" length="0.4318"/></geometry><material name="arm"/></visual>
  </link>
  <link name="link5">
    <visual><geometry><sphere radius="0.05"/></geometry><material name="wrist"/></visual>
  </link>
  <link name="link6">
    <visual><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.03" length="0.06"/></geometry><material name="wrist"/></visual>
    <visual><origin xyz="0 0 0.08"/><geometry><box size="0.1 0.02 0.04"/></geometry><material name="wrist"/></visual>
  </link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.7925" upper="2.7925" effort="100" velocity="1"/></joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.67183" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/><limit lower="-0.7854" upper="3.9270" effort="100" velocity="1"/></joint>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0.4318 0 0"/><axis xyz="0 0 1"/><limit lower="-3.9270" upper="0.7854" effort="100" velocity="1"/></joint>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/><limit lower="-1.9199" upper="2.9671" effort="100" velocity="1"/></joint>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/><limit lower="-1.7453" upper="1.7453" effort="100" velocity="1"/></joint>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/><limit lower="-4.6426" upper="4.6426" effort="100" velocity="1"/></joint>
</robot>

<?xml version="1.0"?>
<robot name="long_arm">
  <link name="base_link"/>
  <link name="link1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link3"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link4"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link5"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link6"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link7"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link8"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link9"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link10"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link11"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link12"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link13"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link14"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link15"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link16"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link17"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link18"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link19"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link20"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link21"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link22"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link23"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link24"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link25"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint7" type="revolute"><parent link="link6"/><child link="link7"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint8" type="revolute"><parent link="link7"/><child link="link8"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint9" type="revolute"><parent link="link8"/><child link="link9"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint10" type="revolute"><parent link="link9"/><child link="link10"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint11" type="revolute"><parent link="link10"/><child link="link11"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint12" type="revolute"><parent link="link11"/><child link="link12"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint13" type="revolute"><parent link="link12"/><child link="link13"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint14" type="revolute"><parent link="link13"/><child link="link14"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint15" type="revolute"><parent link="link14"/><child link="link15"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint16" type="revolute"><parent link="link15"/><child link="link16"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint17" type="revolute"><parent link="link16"/><child link="link17"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint18" type="revolute"><parent link="link17"/><child link="link18"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint19" type="revolute"><parent link="link18"/><child link="link19"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint20" type="revolute"><parent link="link19"/><child link="link20"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint21" type="revolute"><parent link="link20"/><child link="link21"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint22" type="revolute"><parent link="link21"/><child link="link22"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint23" type="revolute"><parent link="link22"/><child link="link23"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="joint24" type="revolute"><parent link="link23"/><child link="link24"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="joint25" type="revolute"><parent link="link24"/><child link="link25"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
</robot>

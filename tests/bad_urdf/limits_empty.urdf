<?xml version="1.0"?>
<!-- A moving joint whose limits leave it no room: an error, as in a TOML row; lower="0" upper="0" would mean none. -->
<robot name="r">
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/><origin xyz="0.2 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="1" upper="1" effort="1" velocity="1"/></joint>
</robot>

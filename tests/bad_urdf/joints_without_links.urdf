<?xml version="1.0"?>
<!-- The only link has no name, so no joint can name its links: the missing name is the one error,
     not also one for each end of each joint. -->
<robot name="arm">
  <link/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>

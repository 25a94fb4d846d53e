<?xml version="1.0"?>
<robot name="two_link">
  <link name="base_link"/>
</robot>

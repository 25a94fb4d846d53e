<robot name="arm">
  <link name="base"/>
</robot>

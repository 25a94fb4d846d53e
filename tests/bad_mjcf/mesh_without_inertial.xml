<mujoco model="arm">
  <asset>
    <mesh name="forearm" file="forearm.stl"/>
  </asset>
  <worldbody>
    <body name="forearm">
      <joint name="elbow" axis="0 1 0"/>
      <geom type="mesh" mesh="forearm"/>
    </body>
  </worldbody>
</mujoco>

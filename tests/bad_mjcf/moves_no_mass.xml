<mujoco model="arm">
  <worldbody>
    <body name="upper">
      <joint name="shoulder" axis="0 1 0"/>
      <geom type="sphere" size="0.1" mass="0"/>
    </body>
  </worldbody>
</mujoco>

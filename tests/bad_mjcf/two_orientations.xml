<mujoco model="arm">
  <worldbody>
    <body name="upper" quat="1 0 0 0" euler="0 90 0">
      <joint name="shoulder" axis="0 1 0"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>

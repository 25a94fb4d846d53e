<mujoco model="arm">
  <worldbody>
    <body name="upper" pos="0 0.1">
      <joint name="shoulder" axis="0 1 x" range="-90 nan"/>
      <geom type="box" size="0.1 0.2"/>
      <inertial pos="0 0 0" mass="-1" diaginertia="0.1 0.1 0.1"/>
    </body>
  </worldbody>
</mujoco>

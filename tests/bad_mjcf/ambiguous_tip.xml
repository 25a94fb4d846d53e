<mujoco model="two_arms">
  <worldbody>
    <body name="left">
      <joint name="left_shoulder" axis="0 1 0"/>
      <geom type="sphere" size="0.1"/>
    </body>
    <body name="right" pos="1 0 0">
      <joint name="right_shoulder" axis="0 1 0"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>

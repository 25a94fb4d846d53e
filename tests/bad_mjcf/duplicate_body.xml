<mujoco model="arm">
  <worldbody>
    <body name="link">
      <joint name="shoulder" axis="0 1 0"/>
      <geom type="sphere" size="0.1"/>
      <body name="link" pos="0 0 0.3">
        <joint name="elbow" axis="0 1 0"/>
        <geom type="sphere" size="0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>

<mujoco model="arm">
  <worldbody>
    <body name="upper">
      <joint name="shoulder" type="ball"/>
      <geom type="capsule" fromto="0 0 0 0 0 0.5" size="0.04"/>
      <body name="lower" pos="0 0 0.5">
        <joint name="elbow" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.4" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>

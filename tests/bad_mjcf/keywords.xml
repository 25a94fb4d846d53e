<mujoco model="arm">
  <compiler angle="deg" inertiafromgeom="yes"/>
  <worldbody>
    <body name="upper">
      <joint name="shoulder" type="hingee" axis="0 1 0"/>
      <geom type="spere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>

<mujoco model="arm">
  <default>
    <default class="limb">
      <joint axis="0 1 0" damping="0.1"/>
    </default>
  </default>
  <worldbody>
    <body name="upper">
      <joint name="shoulder" class="lmb"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>

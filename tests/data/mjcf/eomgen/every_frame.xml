<!-- eomgen's own test model (MIT, as the repository): every way MJCF places a frame and every
     primitive's inertia, on a spatial chain of hinge and slide joints, angles in degrees. -->
<mujoco model="every_frame">
  <compiler eulerseq="zyx"/>
  <option gravity="0.3 -1.2 -9.5"/>
  <default>
    <joint damping="0.2" armature="0.01"/>
    <geom density="800"/>
    <default class="limb">
      <joint axis="0 1 0" frictionloss="0.3"/>
      <geom type="capsule" size="0.04"/>
      <default class="knob">
        <geom type="box" size="0.01 0.02 0.015" pos="0.02 0 0.01" euler="0 30 0"/>
        <site pos="0.01 0.02 0.03" quat="0.9 0 0.3 0.1"/>
      </default>
      <default class="wrist">
        <joint axis="1 0 0" range="-120 120"/>
      </default>
    </default>
  </default>
  <worldbody>
    <geom type="plane" size="2 2 0.1"/>
    <body name="base" pos="0.1 0.2 0.3" euler="30 -20 10">
      <joint name="yaw" axis="0 0 1" pos="0.02 0 0.05" ref="15"/>
      <geom type="cylinder" size="0.08 0.05" pos="0 0 0.02"/>
      <geom type="box" size="0.05 0.07 0.03" pos="0.03 0 0.1" axisangle="1 1 0 40"/>
      <body name="upper" childclass="limb" pos="0 0 0.15" quat="0.9 0.1 -0.3 0.2">
        <joint name="shoulder"/>
        <joint name="twist" axis="0.3 0.4 0.8" pos="0 0.01 0.02"/>
        <geom fromto="0 0 0 0.3 0.05 -0.02"/>
        <inertial pos="0.15 0.02 0" euler="10 20 30" mass="1.3" diaginertia="0.004 0.012 0.011"/>
        <body name="slider" pos="0.3 0 0" xyaxes="0 1 0 -1 0 0.2">
          <joint name="reach" type="slide" axis="1 0.2 0" range="-0.1 0.2" ref="0.05"/>
          <geom type="ellipsoid" size="0.03 0.05 0.08" zaxis="0.2 -0.3 1"/>
          <geom class="knob"/>
          <geom class="knob" pos="-0.02 0.01 0" axisangle="0 0 1 20"/>
          <body name="hand" pos="0.1 0 0" zaxis="0 -1 -0.1">
            <joint name="wrist" class="wrist"/>
            <inertial pos="0.02 0.01 0.03" quat="0.7 0.7 0 0.1" mass="0.6" diaginertia="0.004 0.003 0.002"/>
            <geom type="sphere" size="0.03" pos="0.05 0 0"/>
            <site name="tool" class="knob" euler="0 90 45"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>

<mujoco model="arm">
  <worldbody>
    <body name="upper">
      <joint name="shoulder"/>

<!-- cartpole-swingup for lemca: a cart on a 3.6 m rail with a 1 m hinged pole, inside a
     rangefinder enclosure. written from dm_control's cartpole parameters (research anchors §5.1):
     rk4 at 0.01 s (one physics step per 100 hz control step), contacts off. -->
<mujoco model="lemca-cartpole">
  <compiler angle="radian"/>
  <option timestep="0.01" integrator="RK4">
    <flag contact="disable"/>
  </option>
  <!-- peak stack use of random episodes is checked against nstack in tests/engine/sim. -->
  <size nstack="2000" njmax="8" nconmax="4"/>

  <default>
    <!-- enclosure: geom group 3, no contacts; only rays see it. -->
    <default class="wall">
      <geom type="box" group="3" contype="0" conaffinity="0" rgba=".5 .5 .55 .15"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 -4 4" dir="0 1 -1"/>
    <geom name="floor" type="plane" pos="0 0 -0.05" size="4 2 0.1" rgba=".3 .3 .3 1"
          contype="0" conaffinity="0"/>
    <geom name="rail_front" type="capsule" fromto="-1.8 0.07 1 1.8 0.07 1" size="0.02"
          contype="0" conaffinity="0" mass="0"/>
    <geom name="rail_back" type="capsule" fromto="-1.8 -0.07 1 1.8 -0.07 1" size="0.02"
          contype="0" conaffinity="0" mass="0"/>

    <!-- inner faces: x = -3 / 3, z = -0.05 (floor) / 2.5 (ceiling). -->
    <geom name="wall_left" class="wall" pos="-3.05 0 1.225" size="0.05 1 1.375"/>
    <geom name="wall_right" class="wall" pos="3.05 0 1.225" size="0.05 1 1.375"/>
    <geom name="wall_floor" class="wall" pos="0 0 -0.1" size="3.1 1 0.05"/>
    <geom name="wall_ceiling" class="wall" pos="0 0 2.55" size="3.1 1 0.05"/>

    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1.8 1.8"
             solreflimit="0.08 1" damping="5e-4"/>
      <geom name="cart" type="box" size="0.2 0.15 0.1" mass="1" rgba=".7 .5 .3 1"/>
      <body name="pole_1">
        <joint name="hinge_1" type="hinge" axis="0 1 0" damping="2e-6"/>
        <geom name="pole_1" type="capsule" fromto="0 0 0 0 0 1" size="0.045" mass="0.1"
              rgba=".5 .5 .7 1"/>
        <!-- rangefinder origin, rigidly attached to the pole tip. -->
        <site name="rangefinder" pos="0 0 1" size="0.01"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="slide" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>

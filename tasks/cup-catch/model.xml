<!-- cup-catch for lemca: a spring-mounted cup driven in x and z, a ball on a 0.3 m string,
     inside a rangefinder enclosure. written from dm_control's ball_in_cup parameters (research
     anchors §5.2): mujoco's default euler at 0.002 s, 10 physics steps per 50 hz control step. -->
<mujoco model="lemca-cup-catch">
  <compiler angle="radian"/>
  <option timestep="0.002" integrator="Euler"/>
  <!-- peak stack, contact and constraint use are checked against these in tests/engine/sim. -->
  <size nstack="3000" njmax="48" nconmax="12"/>

  <default>
    <default class="cup">
      <joint type="slide" damping="3" stiffness="20"/>
      <geom type="capsule" size="0.008" rgba=".7 .5 .3 1"/>
    </default>
    <default class="wall">
      <geom type="box" group="3" contype="0" conaffinity="0" rgba=".5 .5 .55 .15"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 -2 3" dir="0 1 -1"/>
    <geom name="ground" type="plane" pos="0 0 0" size="0.6 0.2 10" rgba=".3 .3 .3 1"/>

    <!-- inner faces: x = -1 / 1, z = 0 (ground) / 1.6 (ceiling). -->
    <geom name="wall_left" class="wall" pos="-1.05 0 0.8" size="0.05 1 0.85"/>
    <geom name="wall_right" class="wall" pos="1.05 0 0.8" size="0.05 1 0.85"/>
    <geom name="wall_floor" class="wall" pos="0 0 -0.05" size="1.1 1 0.05"/>
    <geom name="wall_ceiling" class="wall" pos="0 0 1.65" size="1.1 1 0.05"/>

    <body name="cup" pos="0 0 0.6" childclass="cup">
      <joint name="cup_x" axis="1 0 0"/>
      <joint name="cup_z" axis="0 0 1"/>
      <geom name="cup_part_0" fromto="-0.05 0 0 -0.05 0 -0.075"/>
      <geom name="cup_part_1" fromto="-0.05 0 -0.075 -0.025 0 -0.1"/>
      <geom name="cup_part_2" fromto="-0.025 0 -0.1 0.025 0 -0.1"/>
      <geom name="cup_part_3" fromto="0.025 0 -0.1 0.05 0 -0.075"/>
      <geom name="cup_part_4" fromto="0.05 0 -0.075 0.05 0 0"/>
      <site name="cup" pos="0 0 -0.108" size="0.005"/>
      <site name="target" type="box" pos="0 0 -0.05" size="0.05 0.006 0.05" rgba="0 1 0 .1"/>
      <!-- rangefinder origin at the cup's centre. -->
      <site name="rangefinder" pos="0 0 -0.05" size="0.005"/>
    </body>

    <body name="ball" pos="0 0 0.2">
      <joint name="ball_x" type="slide" axis="1 0 0"/>
      <joint name="ball_z" type="slide" axis="0 0 1"/>
      <geom name="ball" type="sphere" size="0.025" rgba=".8 .2 .2 1"/>
      <site name="ball" size="0.005"/>
    </body>
  </worldbody>

  <tendon>
    <!-- the string: only its upper limit acts (a rope, not a rod). -->
    <spatial name="string" limited="true" range="0 0.3" width="0.001">
      <site site="ball"/>
      <site site="cup"/>
    </spatial>
  </tendon>

  <actuator>
    <motor name="x" joint="cup_x" gear="5" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="z" joint="cup_z" gear="5" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>

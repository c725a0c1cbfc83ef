<!-- finger-spin for lemca: a two-link planar finger and a free spinner on a hinge, no gravity,
     inside a rangefinder enclosure. written from dm_control's finger parameters (research anchors
     §5.3): 0.01 s, elliptic cones, 200 solver iterations, 2 physics steps per 50 hz control step;
     the spinner's damping is the spin task's 0.03. -->
<mujoco model="lemca-finger-spin">
  <compiler angle="degree"/>
  <option timestep="0.01" cone="elliptic" iterations="200">
    <flag gravity="disable"/>
  </option>
  <!-- peak stack, contact and constraint use are checked against these in tests/engine/sim. -->
  <size nstack="3000" njmax="48" nconmax="12"/>

  <default>
    <geom solimp="0 0.9 0.01" solref="0.02 1"/>
    <joint type="hinge" axis="0 -1 0"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
    <default class="finger">
      <joint damping="2.5" limited="true"/>
      <site type="ellipsoid" size="0.025 0.03 0.025" rgba=".5 .5 .9 .3"/>
    </default>
    <default class="wall">
      <geom type="box" group="3" contype="0" conaffinity="0" rgba=".5 .5 .55 .15"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 -2 3" dir="0 1 -1"/>
    <geom name="ground" type="plane" pos="0 0 0" size="0.6 0.2 10" rgba=".3 .3 .3 1"/>

    <!-- inner faces: x = -0.8 / 0.8, z = 0 (ground) / 1 (ceiling). -->
    <geom name="wall_left" class="wall" pos="-0.85 0 0.5" size="0.05 1 0.55"/>
    <geom name="wall_right" class="wall" pos="0.85 0 0.5" size="0.05 1 0.55"/>
    <geom name="wall_floor" class="wall" pos="0 0 -0.05" size="0.9 1 0.05"/>
    <geom name="wall_ceiling" class="wall" pos="0 0 1.05" size="0.9 1 0.05"/>

    <body name="proximal" pos="-0.2 0 0.4" childclass="finger">
      <joint name="proximal" range="-110 110" ref="-90"/>
      <geom name="proximal_decoration" type="cylinder" fromto="0 -0.033 0 0 0.033 0"
            size="0.034" rgba=".4 .4 .4 1"/>
      <geom name="proximal" type="capsule" fromto="0 0 0 0 0 -0.17" size="0.03"
            rgba=".7 .5 .3 1"/>
      <body name="distal" pos="0 0 -0.18">
        <joint name="distal" range="-110 110"/>
        <geom name="distal" type="capsule" fromto="0 0 0 0 0 -0.16" size="0.028"
              contype="0" conaffinity="0" rgba=".7 .5 .3 1"/>
        <geom name="fingertip" type="capsule" fromto="0 0 -0.13 0 0 -0.161" size="0.03"
              rgba=".8 .3 .3 1"/>
        <site name="touchtop" pos="0.01 0 -0.17"/>
        <site name="touchbottom" pos="-0.01 0 -0.17"/>
        <!-- rangefinder origin, rigidly attached to the fingertip. -->
        <site name="rangefinder" type="sphere" pos="0 0 -0.161" size="0.005"/>
      </body>
    </body>

    <body name="spinner" pos="0.2 0 0.4">
      <joint name="hinge" frictionloss="0.1" damping="0.03"/>
      <geom name="cap1" type="capsule" size="0.04 0.09" pos="0.02 0 0" rgba=".3 .6 .3 1"/>
      <geom name="cap2" type="capsule" size="0.04 0.09" pos="-0.02 0 0" rgba=".3 .6 .3 1"/>
      <site name="tip" type="sphere" size="0.02" pos="0 0 0.13" rgba="1 1 1 0"/>
      <geom name="spinner_decoration" type="cylinder" fromto="0 -0.045 0 0 0.045 0"
            size="0.02" rgba=".4 .4 .4 1"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="proximal" joint="proximal" gear="30"/>
    <motor name="distal" joint="distal" gear="15"/>
  </actuator>

  <sensor>
    <touch name="touchtop" site="touchtop"/>
    <touch name="touchbottom" site="touchbottom"/>
  </sensor>
</mujoco>

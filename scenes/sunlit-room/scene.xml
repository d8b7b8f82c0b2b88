<?xml version="1.0" encoding="utf-8"?>
<!--
  sunlit-room: every kind of light lightcuts turns into point lights, in one scene.
  - an environment map: the Preetham sky written by `lightcuts sky` (../sky-room/sky.exr),
    seen through the windows in both side walls;
  - the sun (Mitsuba 0.6's `sun` emitter) in that sky's sun direction, through the right window;
  - two ceiling lamps (area emitters);
  - indirect light: max_depth 4 (three bounces) through virtual point lights.
  The room itself is ../sky-room/scene.xml (generated as the `sky` kind of `lightcuts generate room`).
  Mitsuba 3 has no `sun` plugin: this file is for lightcuts (Mitsuba 0.6 knew all of it).
  Render with the lightcuts integrator (see the README).
-->
<scene version="3.0.0">
    <default name="max_depth" value="4"/>
    <default name="spp" value="4"/>
    <default name="res" value="256"/>
    <include filename="../sky-room/scene.xml"/>

    <!-- Direction towards the sun, as `lightcuts sky` printed for ../sky-room/sky.exr
         (sun elevation 40 degrees, azimuth 200, zenith on +Y). -->
    <emitter type="sun">
        <vector name="sun_direction" x="0.71985" y="0.64279" z="-0.262"/>
        <float name="turbidity" value="3"/>
    </emitter>

    <bsdf type="diffuse" id="lamp_housing"><rgb name="reflectance" value="0.8"/></bsdf>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.35" y="0.35"/><rotate x="1" angle="90"/><translate x="2.5" y="2.98" z="3.5"/>
        </transform>
        <ref id="lamp_housing"/>
        <emitter type="area"><rgb name="radiance" value="9 7.6 5.6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.35" y="0.35"/><rotate x="1" angle="90"/><translate x="5.5" y="2.98" z="3.5"/>
        </transform>
        <ref id="lamp_housing"/>
        <emitter type="area"><rgb name="radiance" value="9 7.6 5.6"/></emitter>
    </shape>
</scene>

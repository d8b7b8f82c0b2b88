<?xml version="1.0" encoding="utf-8"?>
<!--
  Path length behind delta bounces, written for lightcuts: a closed-off room (2 x 2 x 2,
  open towards the camera) lit by a ceiling lamp, a glass cube on the floor (smooth
  dielectric, IOR 1.5) and a mirror on the right wall. Mitsuba's max_depth counts every delta
  bounce as a vertex, so at max_depth 4 the walls seen directly get two bounces of indirect
  light, the walls seen in the mirror (one delta bounce) one, and the walls seen through the
  cube (two refractions) direct light alone.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D res=.. scene.xml
-->
<scene version="3.0.0">
    <default name="max_depth" value="4"/>
    <default name="spp" value="64"/>
    <default name="res" value="128"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 0, -3.4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <string name="pixel_format" value="rgb"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="twosided" id="white">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="orange">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.45, 0.1"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="blue">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.15, 0.3, 0.8"/>
        </bsdf>
    </bsdf>

    <!-- Rectangles are [-1,1]^2 in the xy plane with normal +z. -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <rotate y="1" angle="180"/>
            <translate z="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="left">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1"/>
        </transform>
        <ref id="orange"/>
    </shape>
    <shape type="rectangle" id="right">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>

    <!-- A mirror standing off the right wall, turned to the camera and the left wall. -->
    <shape type="rectangle" id="mirror">
        <transform name="to_world">
            <scale x="0.45" y="0.6"/>
            <rotate y="1" angle="-130"/>
            <translate x="0.68" y="-0.1" z="0.1"/>
        </transform>
        <bsdf type="conductor">
            <string name="material" value="Ag"/>
        </bsdf>
    </shape>

    <!-- Cubes are [-1,1]^3: a glass block 5 mm above the floor, left of centre (its bottom
         face on the floor itself would be a coplanar pair that renderers resolve
         differently: before, the floor in front of it differed from Mitsuba by +1.5%). -->
    <shape type="cube" id="glass">
        <transform name="to_world">
            <scale x="0.35" y="0.45" z="0.35"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.35" y="-0.545" z="-0.1"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <!-- 0.6 x 0.6 lamp just below the ceiling, emitting downwards. -->
    <shape type="rectangle" id="lamp">
        <transform name="to_world">
            <scale x="0.3" y="0.3"/>
            <rotate x="1" angle="90"/>
            <translate y="0.998"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="12, 12, 12"/>
        </emitter>
    </shape>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!--
  A room with a cube of smoke, written for lightcuts (participating media).
  Room: floor y = 0, ceiling y = 2, walls at x = ±1 (red at x = -1, on the right in the image; green at x = +1) and z = 1 (back),
  open towards the camera (z < -1). Ceiling area light 0.5 × 0.5 facing down. In the middle a
  cube of homogeneous smoke, [-0.75, 0.35] × [0.03, 1.13] × [-0.65, 0.45] (clear of the floor: coplanar faces would make the medium at the floor ambiguous), bounded by a null BSDF:
  extinction σ_t = 1.5 · (0.6, 0.75, 0.95) per unit (Mitsuba wants RGB values within [0, 1]) (bluish in transmission), albedo 0.8,
  Henyey-Greenstein phase g = 0.4. A white block stands behind the smoke.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D res=.. -D albedo=.. scene.xml
  max_depth 2 = direct light only, including single scattering in the smoke (volpath).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="res" value="128"/>
    <!-- The smoke's single-scattering albedo; 0 makes it a pure absorber. -->
    <default name="albedo" value="0.8"/>

    <integrator type="volpath">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world">
            <lookat origin="0, 1, -3.6" target="0, 0.9, 0" up="0, 1, 0"/>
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
            <rgb name="reflectance" value="0.75, 0.74, 0.72"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="red">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.63, 0.07, 0.05"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="green">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.14, 0.45, 0.09"/>
        </bsdf>
    </bsdf>

    <medium type="homogeneous" id="smoke">
        <rgb name="sigma_t" value="0.6, 0.75, 0.95"/>
        <float name="albedo" value="$albedo"/>
        <float name="scale" value="1.5"/>
        <phase type="hg">
            <float name="g" value="0.4"/>
        </phase>
    </medium>

    <!-- Rectangles are [-1,1]^2 in the xy plane with normal +z. -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="2"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back_wall">
        <transform name="to_world">
            <rotate y="1" angle="180"/>
            <translate y="1" z="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="left_wall">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle" id="right_wall">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="1"/>
        </transform>
        <ref id="green"/>
    </shape>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.25" y="0.25"/>
            <rotate x="1" angle="90"/>
            <translate y="1.995"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>

    <shape type="cube" id="block">
        <transform name="to_world">
            <scale x="0.2" y="0.45" z="0.2"/>
            <rotate y="1" angle="20"/>
            <translate x="0.45" y="0.45" z="0.7"/>
        </transform>
        <ref id="white"/>
    </shape>

    <shape type="cube" id="smoke_box">
        <transform name="to_world">
            <scale x="0.55" y="0.55" z="0.55"/>
            <translate x="-0.2" y="0.58" z="-0.1"/>
        </transform>
        <bsdf type="null"/>
        <ref name="interior" id="smoke"/>
    </shape>
</scene>

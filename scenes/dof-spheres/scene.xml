<?xml version="1.0" encoding="utf-8"?>
<!--
  Depth of field: a thinlens camera focused on the middle of three diffuse spheres (2.5 m,
  5 m and 9 m from the lens), on a diffuse floor before a back wall; a checkered floor band
  shows the blur growing with depth. Lit by two point lights and one rectangular area light
  above the scene. Units: metres.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D aperture=.. -D focus=.. scene.xml
  max_depth 2 = direct light only (what a plain lightcut computes).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="64"/>
    <default name="aperture" value="0.12"/>
    <default name="focus" value="5"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="thinlens">
        <float name="fov" value="45"/>
        <float name="aperture_radius" value="$aperture"/>
        <float name="focus_distance" value="$focus"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 0" target="0, 0.7, -5" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <string name="pixel_format" value="rgb"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor">
        <texture type="checkerboard" name="reflectance">
            <rgb name="color0" value="0.75, 0.75, 0.7"/>
            <rgb name="color1" value="0.25, 0.25, 0.25"/>
            <transform name="to_uv">
                <scale x="12" y="12"/>
            </transform>
        </texture>
    </bsdf>
    <bsdf type="diffuse" id="wall">
        <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.75, 0.2, 0.1"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.2, 0.65, 0.2"/>
    </bsdf>
    <bsdf type="diffuse" id="blue">
        <rgb name="reflectance" value="0.15, 0.25, 0.75"/>
    </bsdf>

    <!-- Floor, 12 m wide and 14 m deep, from z = +2 to z = -12. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale x="6" y="1" z="7"/>
            <translate z="-5"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <!-- Back wall at z = -12. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="6" y="4"/>
            <translate y="4" z="-12"/>
        </transform>
        <ref id="wall"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.55" y="0.4" z="-2.5"/>
        <float name="radius" value="0.4"/>
        <ref id="red"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.3" y="0.6" z="-5"/>
        <float name="radius" value="0.6"/>
        <ref id="green"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.6" y="1.0" z="-9"/>
        <float name="radius" value="1.0"/>
        <ref id="blue"/>
    </shape>

    <emitter type="point">
        <point name="position" x="-2.5" y="3.5" z="-3"/>
        <rgb name="intensity" value="30, 27, 24"/>
    </emitter>
    <emitter type="point">
        <point name="position" x="3" y="2.5" z="-6"/>
        <rgb name="intensity" value="18, 20, 27"/>
    </emitter>
    <!-- A 2 m × 1 m panel 4.5 m up, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1" y="0.5"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="4.5" z="-6"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 6"/>
        </emitter>
    </shape>
</scene>

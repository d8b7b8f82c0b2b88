<?xml version="1.0" encoding="utf-8"?>
<!--
  An orthographic view (Mitsuba's `orthographic` sensor): a diffuse floor with a checkered
  band, two spheres and a cube seen obliquely from above, so that parallel edges stay
  parallel and the far sphere is drawn as large as the near one. The sensor plane is 6 m
  wide (to_world's scale of 3: Mitsuba's plane is [-1, 1] × [-1/aspect, 1/aspect]). Lit by a
  point light and a rectangular area light. Units: metres.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D rfilter=.. scene.xml (rfilter: box, the
  default here, or another of Mitsuba's reconstruction filters, e.g. mitchell, lanczos)
  max_depth 2 = direct light only (what a plain lightcut computes).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="64"/>
    <default name="rfilter" value="box"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="orthographic">
        <float name="near_clip" value="0.5"/>
        <float name="far_clip" value="40"/>
        <transform name="to_world">
            <scale x="3" y="3"/>
            <lookat origin="6, 7, 9" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <string name="pixel_format" value="rgb"/>
            <rfilter type="$rfilter"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor">
        <texture type="checkerboard" name="reflectance">
            <rgb name="color0" value="0.75, 0.75, 0.7"/>
            <rgb name="color1" value="0.3, 0.3, 0.3"/>
            <transform name="to_uv">
                <scale x="8" y="8"/>
            </transform>
        </texture>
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

    <!-- Floor, 8 m × 8 m at y = 0. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale x="4" y="1" z="4"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="-1.2" y="0.6" z="1.0"/>
        <float name="radius" value="0.6"/>
        <ref id="red"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.6" z="-1.8"/>
        <float name="radius" value="0.6"/>
        <ref id="green"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="30"/>
            <translate x="1.3" y="0.5" z="1.2"/>
        </transform>
        <ref id="blue"/>
    </shape>

    <emitter type="point">
        <point name="position" x="-3" y="4" z="-1"/>
        <rgb name="intensity" value="25, 22, 20"/>
    </emitter>
    <!-- A 2 m × 1 m panel 3.5 m up, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1" y="0.5"/>
            <rotate x="1" angle="90"/>
            <translate x="1" y="3.5" z="0.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="5, 5, 5"/>
        </emitter>
    </shape>
</scene>

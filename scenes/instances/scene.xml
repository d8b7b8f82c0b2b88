<?xml version="1.0" encoding="utf-8"?>
<!--
  Instancing (Mitsuba's `shapegroup` and `instance`): one group — a faceted gem (gem.obj,
  16 flat faces) on a sphere, on a disk — placed four times: as defined, rotated and
  scaled, mirrored (scale x = -1: normals must stay outward, or the one-sided diffuse gem
  turns black), and raised on a tilted axis. A diffuse floor and back wall; lit by a point
  light and a rectangular area light. Units: metres.

  Overridable: mitsuba -D max_depth=.. -D spp=.. scene.xml
  max_depth 2 = direct light only (what a plain lightcut computes).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0.2, 2.4, 6.5" target="0.2, 0.6, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
    </bsdf>

    <shape type="shapegroup" id="ornament">
        <shape type="obj">
            <string name="filename" value="gem.obj"/>
            <transform name="to_world">
                <translate y="0.9"/>
            </transform>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.75, 0.2, 0.1"/>
            </bsdf>
        </shape>
        <shape type="sphere">
            <point name="center" x="0" y="0.45" z="0"/>
            <float name="radius" value="0.3"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.2, 0.6, 0.2"/>
            </bsdf>
        </shape>
        <shape type="disk">
            <transform name="to_world">
                <scale value="0.45"/>
                <rotate x="1" angle="-90"/>
                <translate y="0.15"/>
            </transform>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.15, 0.25, 0.75"/>
            </bsdf>
        </shape>
    </shape>

    <shape type="instance">
        <ref id="ornament"/>
        <transform name="to_world">
            <translate x="-1.9" z="-0.3"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="ornament"/>
        <transform name="to_world">
            <scale value="0.7"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.6" z="0.6"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="ornament"/>
        <transform name="to_world">
            <scale x="-1.1" y="1.1" z="1.1"/>
            <rotate y="1" angle="40"/>
            <translate x="0.7" z="-0.5"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="ornament"/>
        <transform name="to_world">
            <rotate z="1" angle="-20"/>
            <translate x="2.0" y="0.3" z="0.2"/>
        </transform>
    </shape>

    <!-- Floor, 10 m × 8 m at y = 0; back wall at z = -3. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale x="5" y="1" z="4"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="5" y="3"/>
            <translate y="3" z="-3"/>
        </transform>
        <ref id="grey"/>
    </shape>

    <emitter type="point">
        <point name="position" x="-2.5" y="3" z="2"/>
        <rgb name="intensity" value="12, 11, 10"/>
    </emitter>
    <!-- A 2 m × 1 m panel 3.2 m up, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1" y="0.5"/>
            <rotate x="1" angle="90"/>
            <translate x="1" y="3.2" z="0.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="5, 5, 5"/>
        </emitter>
    </shape>
</scene>

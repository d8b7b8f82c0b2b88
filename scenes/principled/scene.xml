<?xml version="1.0" encoding="utf-8"?>
<!--
  Mitsuba 3's `principled` BSDF (the Disney BSDF): five spheres on a principled floor, each
  showing other lobes — a rough dielectric with retro-reflection, a rough metal, a clearcoat
  over a dark base, sheen with flatness, and an anisotropic tinted specular — and behind them
  a pane of principled rough glass (`spec_trans` 1) with a point light behind it, whose light
  the pane refracts towards the camera. Roughness ≥ 0.35 (GGX α ≥ 0.12): the highlights are
  lobes the lights' points resolve. Lit by a 2 m × 1 m area panel and two point lights.
  Units: metres.

  Overridable: mitsuba -D max_depth=.. -D spp=.. scene.xml
  max_depth 2 = direct light only (what a plain lightcut computes).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="width" value="128"/>
    <default name="height" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="36"/>
        <transform name="to_world">
            <lookat origin="0, 1.4, 6.8" target="0, 0.45, 0" up="0, 1, 0"/>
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

    <!-- Floor, 12 m × 8 m at y = 0: a rough grey dielectric. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale x="6" y="1" z="4"/>
        </transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.55, 0.55, 0.52"/>
            <float name="roughness" value="0.7"/>
        </bsdf>
    </shape>
    <!-- Back wall at z = -3, diffuse. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="6" y="3"/>
            <translate y="3" z="-3"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="-2.4" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.8, 0.25, 0.1"/>
            <float name="roughness" value="0.9"/>
            <float name="specular" value="0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.95, 0.7, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.4"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.1, 0.15, 0.5"/>
            <float name="roughness" value="0.6"/>
            <float name="clearcoat" value="1"/>
            <float name="clearcoat_gloss" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.2, 0.6, 0.25"/>
            <float name="roughness" value="0.8"/>
            <float name="sheen" value="1"/>
            <float name="sheen_tint" value="0.5"/>
            <float name="flatness" value="0.7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.7, 0.6, 0.75"/>
            <float name="roughness" value="0.35"/>
            <float name="anisotropic" value="0.8"/>
            <float name="metallic" value="0.3"/>
            <float name="spec_tint" value="0.7"/>
        </bsdf>
    </shape>

    <!-- A 1.6 m × 1 m pane of rough glass behind the spheres, a light behind it. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.8" y="0.5"/>
            <rotate y="1" angle="-20"/>
            <translate x="-1.4" y="1.2" z="-1.6"/>
        </transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.95, 1.0"/>
            <float name="roughness" value="0.6"/>
            <float name="spec_trans" value="1"/>
            <float name="eta" value="1.5"/>
        </bsdf>
    </shape>
    <emitter type="point">
        <point name="position" x="-1.2" y="1.3" z="-2.9"/>
        <rgb name="intensity" value="2, 2, 2"/>
    </emitter>

    <emitter type="point">
        <point name="position" x="-3" y="3.5" z="3"/>
        <rgb name="intensity" value="15, 14, 13"/>
    </emitter>
    <!-- A 2 m × 1 m panel 3 m up, facing down, in front of the spheres. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1" y="0.5"/>
            <rotate x="1" angle="90"/>
            <translate x="1" y="3" z="1.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="5, 5, 5"/>
        </emitter>
    </shape>
</scene>

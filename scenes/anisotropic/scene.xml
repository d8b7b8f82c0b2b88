<?xml version="1.0" encoding="utf-8"?>
<!--
  Anisotropic glossy reflection, whose highlights follow the shading frame's tangent:
  Mitsuba orients it by ∂p/∂u of the surface's uv parametrisation. A brushed-aluminium sphere
  (`roughconductor`, GGX, α_u 0.05 along φ, α_v 0.4) with its pole towards the camera, so
  that its highlights are radial streaks; a brushed floor (α_u 0.4 along x, α_v 0.08)
  stretching highlights across it; a `principled` sphere (anisotropic 0.9) on its side
  (rotated 90° about x); a cylinder (`roughconductor`, α_u 0.05 around it) standing
  upright. Lit by a small area panel and two point lights. Units: metres.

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
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 6" target="0, 0.7, 0" up="0, 1, 0"/>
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

    <!-- Brushed floor, 10 m × 6 m at y = 0. -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale x="5" y="1" z="3"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.4"/>
            <float name="alpha_v" value="0.08"/>
        </bsdf>
    </shape>
    <!-- Back wall at z = -3, diffuse. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="5" y="3"/>
            <translate y="3" z="-3"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </shape>

    <!-- Pole towards the camera: radial highlights. -->
    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.7"/>
            <translate x="-1.6" y="0.7" z="0"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.4"/>
        </bsdf>
    </shape>
    <!-- On its side: the pole points up, the tangent runs around the vertical. -->
    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.7"/>
            <rotate x="1" angle="90"/>
            <translate x="0.1" y="0.7" z="0"/>
        </transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.8, 0.55, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.45"/>
            <float name="anisotropic" value="0.9"/>
        </bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" x="1.8" y="0" z="0"/>
        <point name="p1" x="1.8" y="1.6" z="0"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.3"/>
        </bsdf>
    </shape>

    <emitter type="point">
        <point name="position" x="-2.5" y="3" z="3"/>
        <rgb name="intensity" value="12, 12, 12"/>
    </emitter>
    <emitter type="point">
        <point name="position" x="2.5" y="2" z="2.5"/>
        <rgb name="intensity" value="6, 6, 7"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.5" y="0.3"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="3" z="1.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 12, 12"/>
        </emitter>
    </shape>
</scene>

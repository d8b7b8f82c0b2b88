<?xml version="1.0" encoding="utf-8"?>
<!--
  Sharp glossy reflections of an HDR environment (written here for lightcuts' BSDF-sample
  sharing, tests/glossy_highlights.rs): a gold sphere (roughconductor, GGX, alpha 0.03)
  filling the view, lit only by Poly Haven's royal_esplanade_1k.hdr from the shared scenes (a
  path relative to this file; -D envmap=/abs/path.hdr for another). Units: metres.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D width=.. -D height=.. -D envmap=.. scene.xml
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="16"/>
    <default name="width" value="96"/>
    <default name="height" value="96"/>
    <default name="envmap" value="../../../shared/scenes/envmaps-hdr/examples/textures/equirectangular/royal_esplanade_1k.hdr"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0, 0.3, 4" target="0, 0, 0" up="0, 1, 0"/>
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

    <emitter type="envmap">
        <string name="filename" value="$envmap"/>
        <float name="scale" value="0.5"/>
        <transform name="to_world">
            <rotate y="1" angle="60"/>
        </transform>
    </emitter>

    <shape type="sphere">
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.03"/>
        </bsdf>
    </shape>
</scene>

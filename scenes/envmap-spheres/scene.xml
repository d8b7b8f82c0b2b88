<?xml version="1.0" encoding="utf-8"?>
<!--
  Two diffuse spheres and a smooth plastic one on a diffuse floor, lit only by an HDR
  environment map (default: Poly Haven's royal_esplanade_1k.hdr from the shared scenes, by a
  path relative to this file; pass -D envmap=/abs/path.hdr to use another). The map is turned
  60 deg about y and scaled by 0.5. Units: metres.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D res=.. -D envmap=.. scene.xml
  max_depth 2 = direct light only (what a plain lightcut computes).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="res" value="128"/>
    <default name="envmap" value="../../../shared/scenes/envmaps-hdr/examples/textures/equirectangular/royal_esplanade_1k.hdr"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 5" target="0, 0.5, 0" up="0, 1, 0"/>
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

    <emitter type="envmap">
        <string name="filename" value="$envmap"/>
        <float name="scale" value="0.5"/>
        <transform name="to_world">
            <rotate y="1" angle="60"/>
        </transform>
    </emitter>

    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.6, 0.6, 0.55"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.7, 0.15, 0.1"/>
    </bsdf>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
    </bsdf>
    <bsdf type="plastic" id="blue">
        <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.6"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="4"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.1" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <ref id="red"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.1" y="0.45" z="0.8"/>
        <float name="radius" value="0.45"/>
        <ref id="white"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.1" y="0.55" z="-0.3"/>
        <float name="radius" value="0.55"/>
        <ref id="blue"/>
    </shape>
</scene>

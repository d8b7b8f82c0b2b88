<?xml version="1.0" encoding="utf-8"?>
<!-- Shared by scene_sunsky.xml and scene_envmap.xml: a grey ground, three diffuse objects and a
     camera looking north-west-ish, so that the sunlit (south) side of the sky lights the scene
     unevenly and shadows from the sky are visible. Y is up. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="128"/>

    <integrator type="path">
        <integer name="max_depth" value="2"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="4, 3, 6" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.7, 0.2, 0.15"/>
    </bsdf>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="200"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="1" z="0"/>
        <float name="radius" value="1"/>
        <ref id="white"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.6" y="0.6" z="0.6"/>
            <rotate y="1" angle="30"/>
            <translate x="2" y="0.6" z="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="1.5" z="0.3"/>
            <translate x="-2" y="1.5" z="1"/>
        </transform>
        <ref id="grey"/>
    </shape>
</scene>

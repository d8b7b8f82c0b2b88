<?xml version="1.0" encoding="utf-8"?>
<!--
  Cornell box, written for lightcuts from the published Cornell box measurements
  (Cornell University Program of Computer Graphics, "Cornell Box Data"; units: millimetres).
  Room 556 x 548.8 x 559 (x: green wall at 0 .. red wall at 556; y: floor 0 .. ceiling 548.8;
  z: open front 0 .. back wall 559). Blocks from the published vertices: short block
  167 x 165 x 167 centred at (185.5, 82.5, 169) turned -17 deg about y; tall block
  165 x 330 x 165 centred at (368.5, 165, 351.25) turned +17.2 deg. Light 130 x 105 centred at
  (278, _, 279.5), 0.5 mm below the ceiling, facing down. Camera at (278, 273, -800), fov 39.3 deg.
  Reflectances are the usual RGB fits of the measured spectra.

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D res=.. scene.xml
  max_depth 2 = direct light only (what a plain lightcut computes).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="res" value="256"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <transform name="to_world">
            <lookat origin="278, 273, -800" target="278, 273, -799" up="0, 1, 0"/>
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
            <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="red">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="green">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
        </bsdf>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <!-- Rectangles are [-1,1]^2 in the xy plane with normal +z; transforms apply top to bottom. -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale x="278" y="279.5"/>
            <rotate x="1" angle="-90"/>
            <translate x="278" y="0" z="279.5"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <scale x="278" y="279.5"/>
            <rotate x="1" angle="90"/>
            <translate x="278" y="548.8" z="279.5"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back_wall">
        <transform name="to_world">
            <scale x="278" y="274.4"/>
            <rotate y="1" angle="180"/>
            <translate x="278" y="274.4" z="559"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="red_wall">
        <transform name="to_world">
            <scale x="279.5" y="274.4"/>
            <rotate y="1" angle="-90"/>
            <translate x="556" y="274.4" z="279.5"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle" id="green_wall">
        <transform name="to_world">
            <scale x="279.5" y="274.4"/>
            <rotate y="1" angle="90"/>
            <translate x="0" y="274.4" z="279.5"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- Cubes are [-1,1]^3: scale by half sizes, turn about y, move to the centre. -->
    <shape type="cube" id="short_block">
        <transform name="to_world">
            <scale x="83.6" y="82.5" z="83.6"/>
            <rotate y="1" angle="-17"/>
            <translate x="185.5" y="82.5" z="169"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="tall_block">
        <transform name="to_world">
            <scale x="82.7" y="165" z="82.7"/>
            <rotate y="1" angle="17.2"/>
            <translate x="368.5" y="165" z="351.25"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- 130 x 105 mm light, 0.5 mm below the ceiling, emitting downwards (normal -y). -->
    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="65" y="52.5"/>
            <rotate x="1" angle="90"/>
            <translate x="278" y="548.3" z="279.5"/>
        </transform>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>
</scene>

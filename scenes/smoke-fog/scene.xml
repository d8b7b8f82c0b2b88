<?xml version="1.0" encoding="utf-8"?>
<!--
  The smoke-box room (scenes/smoke-box) filled with fog instead of a cube of smoke: the
  sensor's exterior medium, homogeneous, sigma_t 0.25 per unit, albedo (0.9, 0.9, 0.85),
  isotropic. No shape is a medium transition, so the fog fills all space (also outside the
  open front). The only light, a spot above the open front and out of the picture, throws a
  beam through the fog into the room. (A light inside the picture would leave fog points
  arbitrarily close to it, whose 1/d² makes single scattering noisy in any unbiased renderer,
  Mitsuba's volpath included.)

  Overridable: mitsuba -D max_depth=.. -D spp=.. -D res=.. scene.xml
  max_depth 2 = direct light only, including single scattering in the fog (volpath).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="64"/>
    <default name="res" value="128"/>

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
        <!-- The medium the camera is in: no shape bounds it, so it fills all space. -->
        <medium type="homogeneous" name="exterior">
            <float name="sigma_t" value="0.25"/>
            <rgb name="albedo" value="0.9, 0.9, 0.85"/>
            <phase type="isotropic"/>
        </medium>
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

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-0.3, 2.25, -1.7" target="0.1, 0, 0.3" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="30, 27, 21"/>
        <float name="cutoff_angle" value="22"/>
        <float name="beam_width" value="16"/>
    </emitter>

    <shape type="cube" id="block">
        <transform name="to_world">
            <scale x="0.2" y="0.45" z="0.2"/>
            <rotate y="1" angle="20"/>
            <translate x="0.45" y="0.45" z="0.7"/>
        </transform>
        <ref id="white"/>
    </shape>

</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- Written by scripts/motion_wheel.py for lightcuts' motion blur (Mitsuba 0.6's <animation>
     syntax, which Mitsuba 3 does not read). See README.md. -->
<scene version="3.0.0">
  <default name="spp" value="16"/>
  <integrator type="path"><integer name="max_depth" value="2"/></integrator>
  <sensor type="thinlens">
    <float name="aperture_radius" value="0.08"/>
    <float name="focus_distance" value="4.3"/>
    <float name="fov" value="50"/>
    <float name="shutter_open" value="0"/>
    <float name="shutter_close" value="1"/>
    <transform name="to_world"><lookat origin="0, 1.3, 4.2" target="0, 0.9, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm">
      <integer name="width" value="256"/><integer name="height" value="192"/>
      <rfilter type="box"/>
    </film>
    <medium type="homogeneous" name="exterior">
      <float name="sigma_t" value="0.12"/>
      <rgb name="albedo" value="0.85 0.85 0.85"/>
      <phase type="isotropic"/>
    </medium>
  </sensor>

  <bsdf type="diffuse" id="floor"><rgb name="reflectance" value="0.55 0.55 0.5"/></bsdf>
  <bsdf type="diffuse" id="wall"><rgb name="reflectance" value="0.5 0.55 0.65"/></bsdf>
  <shape type="rectangle">
    <transform name="to_world"><rotate x="1" angle="-90"/><scale x="3" y="1" z="2.5"/><translate z="0.5"/></transform>
    <ref id="floor"/>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale x="3" y="1.6"/><translate y="1.6" z="-1.5"/></transform>
    <ref id="wall"/>
  </shape>

  <!-- The wheel: 100 degrees clockwise over the shutter, about its axle at (0, 1, 0). -->
  <shape type="obj">
    <string name="filename" value="wheel.obj"/>
    <animation name="to_world">
      <transform time="0"><translate y="1"/></transform>
      <transform time="1"><rotate z="1" angle="-100"/><translate y="1"/></transform>
    </animation>
    <bsdf type="roughplastic">
      <rgb name="diffuse_reflectance" value="0.7 0.15 0.1"/>
      <float name="alpha" value="0.2"/>
    </bsdf>
  </shape>

  <!-- A static area lamp under the ceiling. -->
  <shape type="rectangle">
    <transform name="to_world"><scale x="0.4" y="0.25"/><rotate x="1" angle="90"/><translate x="-1.2" y="2.7" z="0.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="6 5.5 4.5"/></emitter>
  </shape>

  <!-- A point light moving across, low over the floor in front of the wheel. -->
  <emitter type="point">
    <animation name="to_world">
      <transform time="0"><translate x="-1.8" y="0.45" z="0.9"/></transform>
      <transform time="1"><translate x="1.8" y="0.45" z="0.9"/></transform>
    </animation>
    <rgb name="intensity" value="0.4 0.6 1.2"/>
  </emitter>

  <!-- A spot light sweeping over the floor and the wall. -->
  <emitter type="spot">
    <animation name="to_world">
      <transform time="0"><lookat origin="0, 2.6, 2" target="-1.6, 0, -0.5" up="0, 1, 0"/></transform>
      <transform time="1"><lookat origin="0, 2.6, 2" target="1.6, 0, -0.5" up="0, 1, 0"/></transform>
    </animation>
    <rgb name="intensity" value="14 11 7"/>
    <float name="cutoff_angle" value="18"/>
    <float name="beam_width" value="12"/>
  </emitter>

  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.400" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-2.191" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.983" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.774" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.565" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.357" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-1.148" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.939" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.730" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.522" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.313" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="-0.104" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.104" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.313" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.522" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.730" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="0.939" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.148" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.357" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.565" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.774" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="1.983" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="0.086"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="0.514"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="0.943"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="1.371"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.191" y="2.6" z="1.800"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="-1.200"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="-0.771"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="-0.343"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="0.086"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="0.514"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="0.943"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="1.371"/><rgb name="intensity" value="0.0500 0.0450 0.0350"/></emitter>
  <emitter type="point"><point name="position" x="2.400" y="2.6" z="1.800"/><rgb name="intensity" value="0.0450 0.0405 0.0350"/></emitter>
</scene>

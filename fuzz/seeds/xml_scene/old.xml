<?xml version="1.0"?>
<scene version="0.6.0"><sensor type="perspective"><float name="fov" value="30"/>
<film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="gaussian"/></film>
<sampler type="independent"><integer name="sampleCount" value="2"/></sampler></sensor>
<shape type="obj"><string name="filename" value="input.obj"/></shape>
<shape type="ply"><string name="filename" value="input.ply"/></shape>
<shape type="serialized"><string name="filename" value="input.serialized"/><integer name="shapeIndex" value="1"/></shape>
<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="input.png"/></texture></bsdf></shape>
<shape type="rectangle"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"/></bsdf></shape>
<include filename="input.xml"/>
</scene>
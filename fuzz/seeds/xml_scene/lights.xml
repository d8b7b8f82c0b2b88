<scene version="2.1.0"><sensor type="perspective"><float name="fov" value="45"/>
 <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
 <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<shape type="cube"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform>
 <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf></shape>
<shape type="disk"><bsdf type="twosided"><bsdf type="plastic"><spectrum name="diffuse_reflectance" value="400:0.1, 700:0.9"/></bsdf></bsdf></shape>
<shape type="cylinder"><float name="radius" value="0.3"/><bsdf type="dielectric"/></shape>
<emitter type="spot"><transform name="to_world"><lookat origin="1,1,1" target="0,0,0"/></transform><float name="cutoff_angle" value="20"/></emitter>
<emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/><blackbody name="irradiance" temperature="5000"/></emitter>
<emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>
<scene version="3.0.0">
<default name="spp" value="4"/>
<integrator type="path"><integer name="max_depth" value="$spp"/></integrator>
<sensor type="perspective"><float name="fov" value="45"/>
 <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
 <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>
<shape type="sphere"><point name="center" x="0" y="0" z="0"/><float name="radius" value="1"/><ref id="white"/></shape>
<shape type="rectangle"><transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/><translate y="-1"/></transform>
 <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
<emitter type="point"><point name="position" value="0, 2, 0"/><rgb name="intensity" value="5"/></emitter>
</scene>
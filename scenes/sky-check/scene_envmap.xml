<?xml version="1.0" encoding="utf-8"?>
<!-- The same sky as scene_sunsky.xml, as the lat-long image `lightcuts sky` writes from
     scene_sunsky.xml's emitter (render.sh makes it). -->
<scene version="3.0.0">
    <include filename="geometry.xml"/>
    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
    </emitter>
</scene>

<?xml version="1.0" encoding="utf-8"?>
<!-- Sky only (sun_scale 0) from our `sunsky`: sun 35 deg high towards the south-east.
     The sky frame's +Z is turned onto world +Y (rotate x by -90: sky +X south stays +X,
     sky +Y west becomes world -Z). -->
<scene version="3.0.0">
    <include filename="geometry.xml"/>
    <emitter type="sunsky">
        <float name="sun_scale" value="0"/>
        <float name="turbidity" value="3"/>
        <vector name="sun_direction" x="0.5792" y="0.5736" z="0.5792"/>
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
        </transform>
    </emitter>
</scene>

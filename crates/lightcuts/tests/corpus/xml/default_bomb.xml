<scene version="3.0.0">
<default name="p0" value="xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"/>
<default name="p1" value="$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0$p0"/>
<default name="p2" value="$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1$p1"/>
<default name="p3" value="$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2$p2"/>
<default name="p4" value="$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3$p3"/>
<default name="p5" value="$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4$p4"/>
<default name="p6" value="$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5$p5"/>
<default name="p7" value="$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6$p6"/>
<string name="s" value="$p7"/>
</scene>

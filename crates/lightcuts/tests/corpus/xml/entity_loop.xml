<?xml version="1.0"?>
<!DOCTYPE scene [
<!ENTITY a "&b;">
<!ENTITY b "&a;">
]>
<scene version="3.0.0">&a;</scene>

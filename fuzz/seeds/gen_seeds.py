"""Writes the small valid seed inputs for the fuzz targets (run from fuzz/seeds)."""
import os, struct, zlib

def put(target, name, data):
    os.makedirs(target, exist_ok=True)
    with open(os.path.join(target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())

# --- OBJ
put("obj", "quad.obj", """# quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
""")
put("obj", "neg.obj", "o a\ng g1\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nf 1//1 2//1 3//1\nvn 0 0 1\ns off\n")
put("obj", "tri.obj", "v 0 0 0 1\nv 1e3 0 0\nv 0 -1.5e-3 0\nvt 0.5 0.5 0\nf 1/1 2/1 3/1\nl 1 2\n")

# --- PLY
tri_verts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]
faces = [(3, 0, 1, 2), (4, 0, 1, 3, 2)]
def ply_header(fmt, extra_vprops="", vcount=4, fcount=2, ftype="uchar int"):
    return (f"ply\nformat {fmt} 1.0\ncomment seed\nelement vertex {vcount}\n"
            f"property float x\nproperty float y\nproperty float z\n{extra_vprops}"
            f"element face {fcount}\nproperty list {ftype} vertex_indices\nend_header\n")
asc = ply_header("ascii", "property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n")
for v in tri_verts:
    asc += f"{v[0]} {v[1]} {v[2]} 0 0 1 {v[0]} {v[1]}\n"
for f in faces:
    asc += " ".join(map(str, f)) + "\n"
put("ply", "ascii.ply", asc)
for name, fmt, e in [("binle.ply", "binary_little_endian", "<"), ("binbe.ply", "binary_big_endian", ">")]:
    body = b"".join(struct.pack(e + "3f", *v) for v in tri_verts)
    for f in faces:
        body += struct.pack(e + "B", f[0]) + struct.pack(e + f"{f[0]}i", *f[1:])
    put("ply", name, ply_header(fmt).encode() + body)
# double coordinates, ushort list counts, extra element
hdr = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
       "property double z\nproperty uchar red\nelement face 1\nproperty list ushort uint vertex_index\n"
       "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n")
body = b"".join(struct.pack("<3dB", *v, 255) for v in tri_verts[:3])
body += struct.pack("<H3I", 3, 0, 1, 2) + struct.pack("<2i", 0, 1)
put("ply", "double.ply", hdr.encode() + body)

# --- serialized
def ser_mesh(version, flags, verts, tris, name="mesh", double=False):
    payload = struct.pack("<I", flags | (0x2000 if double else 0))
    if version == 4:
        payload += name.encode() + b"\0"
    payload += struct.pack("<QQ", len(verts), len(tris))
    fc = "d" if double else "f"
    for v in verts:
        payload += struct.pack("<3" + fc, *v)
    if flags & 1:
        for v in verts:
            payload += struct.pack("<3" + fc, 0, 0, 1)
    if flags & 2:
        for v in verts:
            payload += struct.pack("<2" + fc, v[0], v[1])
    if flags & 8:
        for v in verts:
            payload += struct.pack("<3" + fc, 1, 1, 1)
    for t in tris:
        payload += struct.pack("<3I", *t)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(payload)
m0 = ser_mesh(4, 0x3, tri_verts, [(0, 1, 2), (1, 3, 2)])
m1 = ser_mesh(4, 0x8 | 0x10, tri_verts[:3], [(0, 1, 2)], name="second", double=True)
put("serialized", "two.serialized", m0 + m1 + struct.pack("<QQI", 0, len(m0), 2))
m3 = ser_mesh(3, 0x1, tri_verts[:3], [(0, 1, 2)])
put("serialized", "v3.serialized", m3 + struct.pack("<II", 0, 1))

# --- images
def png(w, h, color_type=2, bitdepth=8):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    ch = {0: 1, 2: 3, 6: 4}[color_type] * bitdepth // 8
    raw = b"".join(b"\0" + bytes((x * 37 + y * 11) & 255 for x in range(w * ch)) for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bitdepth, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
put("image", "rgb.png", png(4, 3))
put("image", "rgba16.png", png(2, 2, 6, 16))
put("image", "gray.png", png(3, 1, 0))
hdr = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n" + bytes([128, 64, 32, 129] * 6)
put("image", "tiny.hdr", hdr)
def exr(w, h, ptype=1):  # ptype 1 = half, 2 = float; uncompressed scanlines
    def attr(name, typ, val):
        return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(val)) + val
    chl = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", ptype, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<4i", 0, 0, w - 1, h - 1)
    head = (b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + attr("channels", "chlist", chl)
            + attr("compression", "compression", b"\0") + attr("dataWindow", "box2i", box)
            + attr("displayWindow", "box2i", box) + attr("lineOrder", "lineOrder", b"\0")
            + attr("pixelAspectRatio", "float", struct.pack("<f", 1))
            + attr("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0))
            + attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    size = 2 if ptype == 1 else 4
    line_bytes = 3 * w * size
    table_end = len(head) + 8 * h
    offsets = b"".join(struct.pack("<Q", table_end + y * (8 + line_bytes)) for y in range(h))
    lines = b""
    for y in range(h):
        if ptype == 1:
            px = b"".join(struct.pack("<e", 0.25 * (x + y + c)) for c in range(3) for x in range(w))
        else:
            px = b"".join(struct.pack("<f", 0.25 * (x + y + c)) for c in range(3) for x in range(w))
        lines += struct.pack("<ii", y, line_bytes) + px
    return head + offsets + lines
put("image", "half.exr", exr(3, 2, 1))
put("image", "float.exr", exr(2, 2, 2))

# --- XML scenes (obj/ply references resolve beside the fuzz input, usually to nothing)
cam = """<sensor type="perspective"><float name="fov" value="45"/>
 <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
 <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>"""
put("xml_scene", "basic.xml", f"""<scene version="3.0.0">
<default name="spp" value="4"/>
<integrator type="path"><integer name="max_depth" value="$spp"/></integrator>
{cam}
<bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>
<shape type="sphere"><point name="center" x="0" y="0" z="0"/><float name="radius" value="1"/><ref id="white"/></shape>
<shape type="rectangle"><transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/><translate y="-1"/></transform>
 <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
<emitter type="point"><point name="position" value="0, 2, 0"/><rgb name="intensity" value="5"/></emitter>
</scene>""")
put("xml_scene", "lights.xml", f"""<scene version="2.1.0">{cam}
<shape type="cube"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform>
 <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf></shape>
<shape type="disk"><bsdf type="twosided"><bsdf type="plastic"><spectrum name="diffuse_reflectance" value="400:0.1, 700:0.9"/></bsdf></bsdf></shape>
<shape type="cylinder"><float name="radius" value="0.3"/><bsdf type="dielectric"/></shape>
<emitter type="spot"><transform name="to_world"><lookat origin="1,1,1" target="0,0,0"/></transform><float name="cutoff_angle" value="20"/></emitter>
<emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/><blackbody name="irradiance" temperature="5000"/></emitter>
<emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>""")
put("xml_scene", "old.xml", f"""<?xml version="1.0"?>
<scene version="0.6.0"><sensor type="perspective"><float name="fov" value="30"/>
<film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="gaussian"/></film>
<sampler type="independent"><integer name="sampleCount" value="2"/></sampler></sensor>
<shape type="obj"><string name="filename" value="input.obj"/></shape>
<shape type="ply"><string name="filename" value="input.ply"/></shape>
<shape type="serialized"><string name="filename" value="input.serialized"/><integer name="shapeIndex" value="1"/></shape>
<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="input.png"/></texture></bsdf></shape>
<shape type="rectangle"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"/></bsdf></shape>
<include filename="input.xml"/>
</scene>""")

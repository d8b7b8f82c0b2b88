#!/usr/bin/env python3
"""Peak memory per million point lights and per million triangles.

Lights: generated rooms (`lightcuts generate room`) with N point lights, rendered 16×12 with
lightcuts; reports the process peak (VmHWM) and what the light lists and trees hold.
Triangles: a binary PLY grid of about N triangles written here, rendered 16×12 with brute force
and one point light. Prints a table and writes JSON.

    python3 scripts/bench_memory.py [--lightcuts target/release/lightcuts] [--out mem.json]
"""
import argparse, json, os, struct, subprocess, sys, tempfile

def render(lc, scene, tmp, extra):
    stats = os.path.join(tmp, "stats.json")
    r = subprocess.run([lc, "render", scene, "-o", os.path.join(tmp, "o.exr"), "--quiet",
                        "--width", "16", "--height", "12", "--spp", "1", "--stats", stats] + extra,
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(r.stderr)
    with open(stats) as f:
        return json.load(f)

def grid_ply(path, n_tris):
    k = max(2, int((n_tris / 2) ** 0.5))
    with open(path, "wb") as f:
        f.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {(k + 1) ** 2}\n"
                "property float x\nproperty float y\nproperty float z\n"
                f"element face {2 * k * k}\nproperty list uchar int vertex_indices\nend_header\n".encode())
        f.write(b"".join(struct.pack("<3f", i / k * 2 - 1, j / k * 2 - 1, 0.0)
                         for j in range(k + 1) for i in range(k + 1)))
        faces = bytearray()
        for j in range(k):
            for i in range(k):
                a = j * (k + 1) + i
                faces += struct.pack("<B3i", 3, a, a + 1, a + k + 2)
                faces += struct.pack("<B3i", 3, a, a + k + 2, a + k + 1)
        f.write(faces)
    return 2 * k * k

SCENE = """<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film></sensor>
  <emitter type="point"><point name="position" x="0" y="0" z="2"/></emitter>
  <shape type="ply"><string name="filename" value="{ply}"/></shape>
</scene>"""

def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument("--lightcuts", default=os.path.join(root, "target/release/lightcuts"))
    ap.add_argument("--out", default="mem.json")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in (100_000, 1_000_000):
            scene = os.path.join(tmp, f"room{n}.xml")
            subprocess.run([a.lightcuts, "generate", "room", "--lights", str(n), "-o", scene], check=True, capture_output=True)
            j = render(a.lightcuts, scene, tmp, ["--integrator", "lightcuts"])
            rows.append({"what": f"{n} point lights", "peak_rss_mb": j["peak_rss_bytes"] / 2**20,
                         "lights_mb": j["light_bytes"] / 2**20, "trees_mb": j["light_tree"]["bytes"] / 2**20,
                         "scene_file_mb": os.path.getsize(scene) / 2**20})
        for n in (100_000, 1_000_000):
            ply = os.path.join(tmp, f"grid{n}.ply")
            tris = grid_ply(ply, n)
            scene = os.path.join(tmp, f"mesh{n}.xml")
            with open(scene, "w") as f:
                f.write(SCENE.format(ply=ply))
            j = render(a.lightcuts, scene, tmp, ["--integrator", "brute"])
            rows.append({"what": f"{tris} triangles", "peak_rss_mb": j["peak_rss_bytes"] / 2**20,
                         "triangles": j["triangles"], "scene_file_mb": os.path.getsize(ply) / 2**20})
    for r in rows:
        print(json.dumps(r))
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=2)

if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Lightcuts vs brute force on generated rooms (10k, 100k, 1M point lights) and a real scene.

For each scene: lightcuts renders the whole image; brute force renders a centred crop (the
whole image for small N, a sampled window for large N, as marked) and lightcuts renders the
same crop again so the error is measured pixel for pixel against the exact sum. Times are CPU
seconds of the render phase from `--stats`; brute-force time per pixel is scaled to the full
image when only a crop was rendered. Prints a table and writes JSON.

    python3 scripts/bench_lightcuts.py [--lightcuts target/release/lightcuts] [--out bench.json]
        [--sizes 10000,100000,1000000] [--max-error 0.02] [--res 128] [--skip-real] [--brute-frac F]
"""
import argparse, json, os, subprocess, sys, tempfile, time

def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
    return r

def render(lc, scene, out, stats, extra):
    run([lc, "render", scene, "-o", out, "--stats", stats, "--quiet"] + extra)
    with open(stats) as f:
        return json.load(f)

def compare(lc, a, b):
    return json.loads(run([lc, "compare", a, b, "--json"]).stdout)

def bench(lc, name, scene, size, crop, common, tmp, max_error, tree):
    w, h = size
    lcopts = ["--integrator", "lightcuts", "--max-error", str(max_error), "--light-tree", tree]
    full = render(lc, scene, f"{tmp}/{name}-lc.exr", f"{tmp}/{name}-lc.json", common + lcopts)
    cx, cy, cw, ch = crop
    cropopt = ["--crop", f"{cx},{cy},{cw},{ch}"]
    bf = render(lc, scene, f"{tmp}/{name}-bf-crop.exr", f"{tmp}/{name}-bf-crop.json",
                common + cropopt + ["--integrator", "brute"])
    lcc = render(lc, scene, f"{tmp}/{name}-lc-crop.exr", f"{tmp}/{name}-lc-crop.json", common + cropopt + lcopts)
    err = compare(lc, f"{tmp}/{name}-lc-crop.exr", f"{tmp}/{name}-bf-crop.exr")
    scale = (w * h) / (cw * ch)
    brute_s = bf["cpu_seconds"] * scale
    tree_info = full["light_tree"]
    return {
        "scene": name,
        "lights": full["point_lights"]["total"],
        "pixels": w * h,
        "brute_pixels": cw * ch,
        "brute_estimated_from_crop": scale > 1,
        "tree_build_cpu_s": tree_info["build_cpu_seconds"],
        "tree_bytes": tree_info["bytes"],
        "bytes_per_node": tree_info["bytes_per_node"],
        "brute_cpu_s": brute_s,
        "lightcuts_cpu_s": full["cpu_seconds"],
        "speedup": brute_s / full["cpu_seconds"] if full["cpu_seconds"] > 0 else float("nan"),
        "avg_cut": full["avg_cut_size"],
        "max_cut": full["max_cut_size"],
        "frac_max_cut_hit": full["frac_max_cut_hit"],
        "mean_rel_err": err["mean_rel_error"],
        "p99_rel_err": err["p99_rel_error"],
        "frac_over_2pct": err["frac_over_2pct"],
        "brightness_bias": err["brightness_bias"],
        "lightcuts_shadow_rays": full["shadow_rays"],
        "peak_rss_bytes": full["peak_rss_bytes"],
        "load_s": full["load_seconds"],
    }

def main():
    ap = argparse.ArgumentParser()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--lightcuts", default=os.path.join(root, "target/release/lightcuts"))
    ap.add_argument("--out", default="bench.json")
    ap.add_argument("--sizes", default="10000,100000,1000000")
    ap.add_argument("--max-error", type=float, default=0.02)
    ap.add_argument("--light-tree", default="agglomerative")
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--skip-real", action="store_true")
    ap.add_argument("--brute-frac", type=int, default=0,
                    help="brute force on a centred 1/F × 1/F window (default: 1, 2, 4 for 10k, 100k, 1M; 1 = whole image)")
    a = ap.parse_args()
    lc = a.lightcuts
    rows = []
    load = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        w, h = a.res, a.res * 3 // 4
        for n in [int(s) for s in a.sizes.split(",")]:
            scene = f"{tmp}/room{n}.xml"
            run([lc, "generate", "room", "--lights", str(n), "--res", str(w), "-o", scene])
            # Brute force costs N shadow rays per pixel: sample a centred window for large N.
            frac = a.brute_frac or (1 if n <= 10000 else (2 if n <= 100000 else 4))
            cw, ch = w // frac, h // frac
            crop = ((w - cw) // 2, (h - ch) // 2, cw, ch)
            common = ["--spp", "1", "--width", str(w), "--height", str(h)]
            rows.append(bench(lc, f"room-{n}", scene, (w, h), crop, common, tmp, a.max_error, a.light_tree))
            print(json.dumps(rows[-1]), flush=True)
        if not a.skip_real:
            real = os.path.join(root, "../shared/scenes/bitterli-cornell-box/scenes/cornell-box/scene.xml")
            if os.path.exists(real):
                common = ["--spp", "1", "--width", "128", "--height", "128", "--area-samples", "100000", "--rfilter", "box"]
                rows.append(bench(lc, "bitterli-cornell-box (100k area samples)", real, (128, 128), (32, 32, 64, 64), common, tmp, a.max_error, a.light_tree))
                print(json.dumps(rows[-1]), flush=True)
    cols = ["scene", "lights", "tree_build_cpu_s", "brute_cpu_s", "lightcuts_cpu_s", "speedup", "avg_cut", "mean_rel_err", "p99_rel_err", "frac_over_2pct"]
    print(f"\nmax-error {a.max_error}, tree {a.light_tree}, load average at start {load[0]:.2f}; brute time marked * is scaled from a centred crop")
    print(" | ".join(cols))
    for r in rows:
        star = "*" if r["brute_estimated_from_crop"] else ""
        print(" | ".join([r["scene"], str(r["lights"]), f"{r['tree_build_cpu_s']:.3f}", f"{r['brute_cpu_s']:.1f}{star}",
                          f"{r['lightcuts_cpu_s']:.2f}", f"{r['speedup']:.0f}×", f"{r['avg_cut']:.0f}",
                          f"{100*r['mean_rel_err']:.2f}%", f"{100*r['p99_rel_err']:.2f}%", f"{100*r['frac_over_2pct']:.2f}%"]))
    with open(a.out, "w") as f:
        json.dump({"max_error": a.max_error, "light_tree": a.light_tree, "load_average": load, "rows": rows}, f, indent=2)

if __name__ == "__main__":
    main()

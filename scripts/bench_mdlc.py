#!/usr/bin/env python3
"""Multidimensional Lightcuts against per-sample lightcuts and the exact sums, at several spp.

    python3 scripts/bench_mdlc.py [--spp 16 64 256] [--out docs/bench-mdlc.json]

Scenes: a generated mixed room (`lightcuts generate room --lights 2000 --kind mixed`, tent
filter: anti-aliasing) and `scenes/dof-spheres` (thinlens: depth of field), each at 64×48 /
96×64 with --area-samples 1024. For each spp: `--integrator mdlc` and `--integrator
lightcuts --representatives fixed` (one cut per eye sample) over the whole image; on a centred
crop (a quarter of each side) `mdlc-brute` (the exact sum over mdlc's gather–light pairs) and
`brute` (the exact sum per eye sample, same eye samples as lightcuts with fixed
representatives), against which each is measured; the exact renders' CPU seconds are scaled
from the crop to the image. All renders single-threaded (`--threads 1`, CPU seconds of the
render from the stats).
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LC = os.environ.get("LC", os.path.join(ROOT, "target", "release", "lightcuts"))


def run(args):
    subprocess.run([LC] + args, check=True, stderr=subprocess.DEVNULL,
                   stdout=subprocess.DEVNULL)


def render(scene, out, integrator, spp, extra, tmp):
    stats = os.path.join(tmp, os.path.basename(out) + ".json")
    run(["render", scene, "-o", out, "--integrator", integrator, "--spp", str(spp),
         "--stats", stats, "--quiet", "--threads", "1"] + extra)
    with open(stats) as f:
        return json.load(f)


def compare(a, b):
    p = subprocess.run([LC, "compare", a, b, "--json"], check=True, capture_output=True, text=True)
    return json.loads(p.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spp", type=int, nargs="+", default=[16, 64, 256])
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "bench-mdlc.json"))
    a = ap.parse_args()
    load_start = os.getloadavg()
    tmp = tempfile.mkdtemp(prefix="bench-mdlc-")
    room = os.path.join(tmp, "room.xml")
    run(["generate", "room", "--lights", "2000", "--kind", "mixed", "-o", room])
    scenes = [
        ("room-2000-mixed (AA, tent)", room, 64, 48, ["--rfilter", "tent"]),
        ("dof-spheres (DoF)", os.path.join(ROOT, "scenes", "dof-spheres", "scene.xml"), 96, 64, []),
    ]
    rows = []
    for name, path, w, h, extra in scenes:
        size = ["--width", str(w), "--height", str(h), "--area-samples", "1024"] + extra
        crop = ["--crop", f"{3 * w // 8},{3 * h // 8},{w // 4},{h // 4}"]
        scale = 16.0
        for spp in a.spp:
            o = lambda tag: os.path.join(tmp, f"{tag}-{spp}.exr")
            md = render(path, o("mdlc"), "mdlc", spp, size, tmp)
            lc = render(path, o("lc"), "lightcuts", spp, size + ["--representatives", "fixed"], tmp)
            mdc = render(path, o("mdlc-crop"), "mdlc", spp, size + crop, tmp)
            lcc = render(path, o("lc-crop"), "lightcuts", spp,
                         size + crop + ["--representatives", "fixed"], tmp)
            ex = render(path, o("exact-pairs"), "mdlc-brute", spp, size + crop, tmp)
            br = render(path, o("brute"), "brute", spp, size + crop, tmp)
            m = md["render"]["mdlc"]
            row = {
                "scene": name, "spp": spp, "lights": md["point_lights"]["total"],
                "pairs_per_pixel": m["pairs_per_pixel"],
                "mdlc_avg_cut": m["avg_cut_size"],
                "mdlc_fraction_pairs": m["fraction_pairs_evaluated"],
                "mdlc_shadow_rays_per_pixel": m["shadow_rays_per_pixel"],
                "mdlc_cpu_s": md["cpu_seconds"],
                "lightcuts_avg_cut_per_sample": lc["avg_cut_size"],
                "lightcuts_shadow_rays_per_pixel": lc["shadow_rays"] / lc["pixels"],
                "lightcuts_cpu_s": lc["cpu_seconds"],
                "exact_pairs_cpu_s_scaled": ex["cpu_seconds"] * scale,
                "brute_cpu_s_scaled": br["cpu_seconds"] * scale,
                "mdlc_vs_exact_pairs": compare(o("mdlc-crop"), o("exact-pairs")),
                "lightcuts_vs_brute": compare(o("lc-crop"), o("brute")),
            }
            rows.append(row)
            print(f"{name} spp {spp}: pairs/px {row['pairs_per_pixel']:.0f}, mdlc cut "
                  f"{row['mdlc_avg_cut']:.0f} ({100 * row['mdlc_fraction_pairs']:.3f}% of pairs), "
                  f"rays/px {row['mdlc_shadow_rays_per_pixel']:.0f}, {row['mdlc_cpu_s']:.2f} s; "
                  f"lightcuts cut/sample {row['lightcuts_avg_cut_per_sample']:.0f}, rays/px "
                  f"{row['lightcuts_shadow_rays_per_pixel']:.0f}, {row['lightcuts_cpu_s']:.2f} s; "
                  f"exact pairs {row['exact_pairs_cpu_s_scaled']:.1f} s*, brute "
                  f"{row['brute_cpu_s_scaled']:.1f} s*; mean err mdlc "
                  f"{row['mdlc_vs_exact_pairs']['mean_rel_error']:.4f} (>2%: "
                  f"{row['mdlc_vs_exact_pairs']['frac_over_2pct']:.4f}), lightcuts "
                  f"{row['lightcuts_vs_brute']['mean_rel_error']:.4f} (>2%: "
                  f"{row['lightcuts_vs_brute']['frac_over_2pct']:.4f})", flush=True)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump({"load_average_start": load_start, "load_average_end": os.getloadavg(),
                   "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()

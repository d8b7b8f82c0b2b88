#!/usr/bin/env python3
"""What each effect costs under Multidimensional Lightcuts, on the bundled motion-wheel scene.

    python3 scripts/mdlc_effects.py [--width 128 --height 96] [--spp 64] [--out docs/mdlc-effects.json]

Rows, each adding one effect to the one before (scenes/motion-wheel, 4800 point lights):
direct only (1 eye sample per pixel, pinhole, no medium, 1 instant) → + anti-aliasing (`--spp`
gather points per pixel) → + depth of field (`thinlens`, aperture 0.08, focus on the wheel)
→ + fog (homogeneous medium as the sensor's exterior, volume gather points) → + motion blur
(256 instants): scene.xml, all-effects.xml (scene.xml with thinlens and fog, written by
scripts/motion_wheel.py) and, for the depth-of-field row, scene.xml with the thinlens alone
(a text edit into a temporary folder).
Every row: `--integrator mdlc` over the whole image (CPU seconds from the stats, the cut's
share too), and on a crop `mdlc-brute` (the exact sum over the same gather–light pairs) for
mdlc's error; plain lightcuts run once per eye sample (`--integrator lightcuts`, the same
eye samples as `brute` with the same seed) **at equal error**: of the settings in
LIGHTCUTS_SETTINGS (cheapest last), the cheapest whose error on the crop against `brute` is
at most mdlc's, timed over the whole image. Separately, motion alone: 256 gather points at 256
instants against 256 gather points at 1 instant (the same anti-aliasing, the time dimension
alone) and against 1 gather point at 1 instant (the seed's "256 time samples for 6.7x").
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import tempfile

# Plain-lightcuts settings tried for the equal-error comparison, most accurate first.
LIGHTCUTS_SETTINGS = [
    ["--max-error", "0.015"],
    ["--max-error", "0.03"],
    ["--max-error", "0.06", "--estimate-depth", "1"],
    ["--max-error", "0.1", "--estimate-depth", "0"],
    ["--max-error", "0.2", "--estimate-depth", "0"],
    ["--max-error", "0.4", "--estimate-depth", "0"],
]

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LC = os.environ.get("LC", os.path.join(ROOT, "target", "release", "lightcuts"))
WHEEL = os.path.join(ROOT, "scenes", "motion-wheel")


def render(scene, out, integrator, spp, extra):
    stats = out + ".json"
    subprocess.run([LC, "render", scene, "-o", out, "--integrator", integrator, "--spp", str(spp),
                    "--stats", stats, "--quiet"] + extra, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(stats) as f:
        return json.load(f)


def render_median(scene, out, integrator, spp, extra, repeat):
    """`render` `repeat` times: the stats of the run with the median CPU seconds (short
    renders on a shared machine vary by tens of percent from run to run)."""
    runs = sorted((render(scene, out, integrator, spp, extra) for _ in range(repeat)),
                  key=lambda r: r["cpu_seconds"])
    best = runs[len(runs) // 2]
    best["cpu_seconds_runs"] = [r["cpu_seconds"] for r in runs]
    return best


def compare(a, b):
    p = subprocess.run([LC, "compare", a, b, "--json"], check=True, capture_output=True, text=True)
    return json.loads(p.stdout)


def variant(tmp, name):
    """scene.xml with the thinlens of all-effects.xml but no fog (the depth-of-field row)."""
    xml = open(os.path.join(WHEEL, "scene.xml")).read()
    xml = xml.replace('<sensor type="perspective">',
                      '<sensor type="thinlens">\n    <float name="aperture_radius" value="0.08"/>'
                      '\n    <float name="focus_distance" value="4.3"/>')
    path = os.path.join(tmp, name + ".xml")
    open(path, "w").write(xml)
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--width", type=int, default=128)
    ap.add_argument("--height", type=int, default=96)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--crop", default="56,36,16,12", help="x,y,w,h of the error crop")
    ap.add_argument("--repeat", type=int, default=3, help="mdlc runs per row (median CPU s)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "mdlc-effects.json"))
    a = ap.parse_args()
    load_start = os.getloadavg()
    tmp = tempfile.mkdtemp(prefix="mdlc-effects-")
    shutil.copy(os.path.join(WHEEL, "wheel.obj"), tmp)
    size = ["--width", str(a.width), "--height", str(a.height)]
    crop = size + ["--crop", a.crop]
    base, everything = os.path.join(WHEEL, "scene.xml"), os.path.join(WHEEL, "all-effects.xml")
    rows_spec = [
        ("direct only", base, 1, 1),
        ("+ anti-aliasing", base, a.spp, 1),
        ("+ depth of field", variant(tmp, "dof"), a.spp, 1),
        ("+ fog (medium)", everything, a.spp, 1),
        ("+ motion blur (256 instants)", everything, a.spp, 256),
    ]
    rows = []
    for name, scene, spp, instants in rows_spec:
        t = ["--time-samples", str(instants)]
        key = re.sub(r"[^a-z]+", "-", name).strip("-")
        o = lambda s: os.path.join(tmp, f"{key}-{s}.exr")
        md = render_median(scene, o("mdlc"), "mdlc", spp, size + t, a.repeat)
        render(scene, o("mdlc-c"), "mdlc", spp, crop + t)
        ex = render(scene, o("exact-c"), "mdlc-brute", spp, crop + t)
        render(scene, o("brute-c"), "brute", spp, crop + t)
        e_md = compare(o("mdlc-c"), o("exact-c"))
        # Plain lightcuts at equal error: the cheapest setting at most as wrong as mdlc.
        # Fixed representatives (as the published table was measured; any mode now shades
        # brute force's eye samples, the shading draws having their own stream).
        fixed = ["--representatives", "fixed"]
        chosen, e_lc = LIGHTCUTS_SETTINGS[0], None
        for setting in LIGHTCUTS_SETTINGS:
            render(scene, o("lc-c"), "lightcuts", spp, crop + t + fixed + setting)
            e = compare(o("lc-c"), o("brute-c"))
            if e["mean_rel_error"] > e_md["mean_rel_error"] and e_lc is not None:
                break
            chosen, e_lc = setting, e
        lc = render(scene, o("lc"), "lightcuts", spp, size + t + fixed + chosen)
        m = md["render"].get("mdlc") or {}
        row = {
            "effects": name, "spp": spp, "instants": instants,
            "mdlc_cpu_s": md["cpu_seconds"], "mdlc_cpu_s_runs": md["cpu_seconds_runs"],
            "lightcuts_cpu_s": lc["cpu_seconds"],
            "lightcuts_setting": " ".join(chosen),
            "speedup_at_equal_error": lc["cpu_seconds"] / md["cpu_seconds"],
            "gather_points_per_pixel": m.get("gather_points_per_pixel"),
            "pairs_per_pixel": m.get("pairs_per_pixel"), "avg_cut": m.get("avg_cut_size"),
            "fraction_pairs_evaluated": m.get("fraction_pairs_evaluated"),
            "mdlc_phase_seconds": {k: m.get(k) for k in ("trace_seconds", "gather_tree_seconds", "cut_seconds")},
            "mdlc_mean_rel_error": e_md["mean_rel_error"], "mdlc_frac_over_2pct": e_md["frac_over_2pct"],
            "lightcuts_mean_rel_error": e_lc["mean_rel_error"], "lightcuts_frac_over_2pct": e_lc["frac_over_2pct"],
            "exact_crop_cpu_s": ex["cpu_seconds"],
        }
        rows.append(row)
        print(f"{name:30s} spp {spp:4d} T {instants:3d}: mdlc {row['mdlc_cpu_s']:.2f} s "
              f"(cut {row['avg_cut']:.0f} of {row['pairs_per_pixel'] or 0:.0f} pairs, "
              f"err {100 * row['mdlc_mean_rel_error']:.2f}%, >2% {100 * row['mdlc_frac_over_2pct']:.2f}%) | "
              f"lightcuts per gather point ({row['lightcuts_setting']}) {row['lightcuts_cpu_s']:.2f} s "
              f"(err {100 * row['lightcuts_mean_rel_error']:.2f}%, >2% {100 * row['lightcuts_frac_over_2pct']:.2f}%)",
              flush=True)
    # Motion alone on the plain scene: 256 gather points at 256 instants against 256 at 1
    # instant (the same anti-aliasing) and against 1 gather point at 1 instant.
    base = rows_spec[0][1]
    one = render_median(base, os.path.join(tmp, "m1.exr"), "mdlc", 1,
                        size + ["--time-samples", "1"], a.repeat)
    aa = render_median(base, os.path.join(tmp, "m256-1.exr"), "mdlc", 256,
                       size + ["--time-samples", "1"], a.repeat)
    many = render_median(base, os.path.join(tmp, "m256.exr"), "mdlc", 256,
                         size + ["--time-samples", "256"], a.repeat)
    cut_s = lambda r: r["render"].get("mdlc", {}).get("cut_seconds")
    motion = {
        "one_instant_cpu_s": one["cpu_seconds"], "instants_256_cpu_s": many["cpu_seconds"],
        "gather_256_one_instant_cpu_s": aa["cpu_seconds"],
        "ratio_total": many["cpu_seconds"] / one["cpu_seconds"],
        "ratio_same_gather_points": many["cpu_seconds"] / aa["cpu_seconds"],
        "one_instant_cut_s": cut_s(one), "instants_256_cut_s": cut_s(many),
        "gather_256_one_instant_cut_s": cut_s(aa),
        "pairs_per_pixel": many["render"].get("mdlc", {}).get("pairs_per_pixel"),
        "avg_cut": many["render"].get("mdlc", {}).get("avg_cut_size"),
        "avg_cut_one_instant_256_gather": aa["render"].get("mdlc", {}).get("avg_cut_size"),
        "fraction_pairs_evaluated": many["render"].get("mdlc", {}).get("fraction_pairs_evaluated"),
    }
    if cut_s(aa) and cut_s(many):
        motion["ratio_cut_same_gather_points"] = cut_s(many) / cut_s(aa)
    if motion["one_instant_cut_s"] and motion["instants_256_cut_s"]:
        motion["ratio_cut"] = motion["instants_256_cut_s"] / motion["one_instant_cut_s"]
    print("motion alone:", json.dumps(motion))
    out = {
        "command": f"python3 scripts/mdlc_effects.py --width {a.width} --height {a.height} --spp {a.spp} --repeat {a.repeat}",
        "load_start": load_start, "load_end": os.getloadavg(), "rows": rows, "motion_alone": motion,
    }
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1)
    print("ratio all effects / direct only (mdlc CPU s):",
          round(rows[-1]["mdlc_cpu_s"] / rows[0]["mdlc_cpu_s"], 2))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Mitsuba 3 at equal time: its error against a converged reference for a CPU-seconds budget.

    ~/.cache/lightcuts-peers/venv/bin/python scripts/mitsuba_equal_time.py SCENE.xml REF.exr \\
        --budget CPU_SECONDS [--variant scalar_rgb|llvm_ad_rgb] [--start-spp 1] [--seed 0]
        [--uniform] [--max-depth 2] [--integrator path|volpath] [--threads N] [-D name=value]... [--json OUT.json]

Renders SCENE with Mitsuba 3 the way scripts/mitsuba_reference.py does (integrator `path`, or
`volpath` with --integrator volpath,
max_depth 2 = direct light only, box pixel filter, film forced to the reference's size) and, by
default, with power-weighted emitter sampling (`--power-weights` of mitsuba_reference.py: each
point/spot emitter's `sampling_weight` ∝ its power, in a temporary copy of the XML; other emitter
types keep weight 1). spp doubles from --start-spp while the next render is predicted to fit the
budget; a last render then uses the spp the measured rate predicts for the budget itself, so the
final row is Mitsuba at (about) equal CPU time. Each row is an independent render (seed + row).

Per row: spp, CPU seconds of the render alone (getrusage of this process, all threads; scene
loading is reported separately), and relative RMSE against the reference, where
relative RMSE = sqrt(mean over pixels and channels of (t - r)^2) / mean(r).
Also printed: the RMSE extrapolated to exactly the budget from the last row (error ∝ 1/sqrt(spp),
time ∝ spp). The table goes to stdout, everything to a JSON file (--json, default
SCENE_STEM.mitsuba_equal_time.json in the current folder).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import platform
import sys
import time
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba_reference as mref  # noqa: E402


def read_rgb_exr(path: str):
    """The RGB channels of an EXR as float64 (h, w, 3), via the OpenEXR package."""
    import numpy as np
    import OpenEXR
    try:
        f = OpenEXR.File(path)
    except Exception as e:  # noqa: BLE001
        sys.exit(f"{path}: cannot read EXR: {e}")
    ch = f.channels()
    if "RGB" in ch:
        a = np.asarray(ch["RGB"].pixels, dtype=np.float64)
    elif all(k in ch for k in ("R", "G", "B")):
        a = np.stack([np.asarray(ch[k].pixels, dtype=np.float64) for k in ("R", "G", "B")], axis=-1)
    else:
        sys.exit(f"{path}: no RGB channels (found {', '.join(sorted(ch))})")
    if a.ndim != 3 or a.shape[2] < 3:
        sys.exit(f"{path}: unexpected RGB shape {a.shape}")
    return a[:, :, :3]


def mean_rel_error(test, ref) -> float:
    """`lightcuts compare`'s mean relative error: per pixel |Y(t) - Y(r)| / max(Y(r), 0.01 mean Y(r)),
    Y the Rec. 709 luminance, averaged; less swayed than the RMSE by a few bright outliers."""
    import numpy as np
    lum = lambda im: 0.2126 * im[..., 0] + 0.7152 * im[..., 1] + 0.0722 * im[..., 2]  # noqa: E731
    yt, yr = lum(test.astype(np.float64)), lum(ref.astype(np.float64))
    return float(np.mean(np.abs(yt - yr) / np.maximum(yr, 0.01 * yr.mean())))


def rel_rmse(t, r) -> float:
    import numpy as np
    m = float(np.mean(r))
    if not m > 0:
        return float("nan")
    return float(np.sqrt(np.mean((t.astype(np.float64) - r) ** 2)) / m)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene")
    p.add_argument("reference", help="converged reference EXR (RGB); fixes the film size")
    p.add_argument("--budget", type=float, required=True, help="CPU seconds for one render")
    p.add_argument("--variant", default="scalar_rgb",
                   help="Mitsuba variant (default scalar_rgb: llvm compiles for long with "
                        "thousands of emissive shapes)")
    p.add_argument("--start-spp", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-depth", type=int, default=2)
    p.add_argument("--integrator", choices=["path", "volpath"], default="path",
                   help="volpath for scenes with participating media")
    p.add_argument("--uniform", action="store_true",
                   help="Mitsuba's default uniform light selection instead of power weights")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("-D", dest="define", action="append", default=[], metavar="name=value")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    if not a.budget > 0:
        p.error("--budget must be positive")
    if a.start_spp < 1:
        p.error("--start-spp must be at least 1")
    for path in (a.scene, a.reference):
        if not os.path.exists(path):
            sys.exit(f"{path}: no such file")
    defines = []
    for d in a.define:
        if "=" not in d:
            p.error(f"-D {d}: expected name=value")
        defines.append(tuple(d.split("=", 1)))
    json_path = a.json or (os.path.splitext(os.path.basename(a.scene))[0]
                           + ".mitsuba_equal_time.json")

    if "DRJIT_LIBLLVM_PATH" not in os.environ:
        for c in mref.LLVM19_CANDIDATES:
            if os.path.exists(c):
                os.environ["DRJIT_LIBLLVM_PATH"] = c
                break
    import drjit as dr
    import mitsuba as mi
    mi.set_variant(a.variant)
    if a.threads:
        dr.set_thread_count(a.threads)

    ref = read_rgb_exr(a.reference)
    h, w = ref.shape[:2]
    # The namespace mitsuba_reference.SceneEditor expects.
    ed_args = types.SimpleNamespace(
        scene=a.scene, width=w, height=h, box_filter=True, power_weights=not a.uniform,
        define=defines, spp=None, samples_per_pass=None, spp_per_render=None,
        integrator=a.integrator)

    def render_once(spp: int, seed: int):
        ed_args.spp = spp
        ed_args.samples_per_pass = None
        if a.variant.startswith("llvm"):   # bound memory as mitsuba_reference.py does
            per = 1
            while per * 2 * w * h <= (1 << 24) and per * 2 <= spp:
                per *= 2
            if spp % per == 0:
                ed_args.samples_per_pass = per
        c0 = mref.cpu_seconds()
        notes = io.StringIO()
        with contextlib.redirect_stderr(notes):  # the same notes for every row: print once
            scene, _ = mref.load_scene(mi, ed_args, a.max_depth, spp)
        if not rows:
            sys.stderr.write(notes.getvalue())
        c1, w1 = mref.cpu_seconds(), time.time()
        img = mref.render(mi, scene, spp, seed)
        c2, w2 = mref.cpu_seconds(), time.time()
        if img.shape[:2] != (h, w):
            sys.exit(f"render is {img.shape[1]}x{img.shape[0]}, reference {w}x{h}")
        return img, c1 - c0, c2 - c1, w2 - w1

    rows = []

    def run(spp: int):
        img, load_s, cpu_s, wall_s = render_once(spp, a.seed + len(rows))
        row = {"spp": spp, "cpu_s": cpu_s, "wall_s": wall_s, "load_cpu_s": load_s,
               "rel_rmse": rel_rmse(img, ref), "mean_rel_error": mean_rel_error(img, ref),
               "mean_ratio": float(img.mean() / ref.mean()) if ref.mean() > 0 else float("nan")}
        rows.append(row)
        print(f"{spp:>8d} {cpu_s:>10.3f} {wall_s:>9.3f} {row['rel_rmse']:>10.5f} "
              f"{row['mean_rel_error']:>13.5f} {row['mean_ratio']:>10.4f}", flush=True)
        return row

    print(f"{a.scene}: Mitsuba {mi.__version__} {a.variant}, {w}x{h}, {a.integrator} max_depth "
          f"{a.max_depth}, box filter, {'uniform' if a.uniform else 'power-weighted'} light "
          f"selection; budget {a.budget:g} CPU-s")
    print(f"{'spp':>8} {'cpu_s':>10} {'wall_s':>9} {'rel_rmse':>10} {'mean_rel_err':>13} "
          f"{'mean/ref':>10}")
    spp = a.start_spp
    last = run(spp)
    while True:
        rate = last["cpu_s"] / last["spp"]          # CPU-s per spp, from the latest render
        if last["cpu_s"] >= a.budget or rate <= 0:
            break
        if 2 * last["spp"] * rate <= a.budget:
            last = run(2 * last["spp"])
        else:
            target = int(a.budget / rate)
            if target > last["spp"]:
                last = run(target)
            break
    # Noise falls as 1/sqrt(spp), time grows as spp: both errors scaled to the budget.
    scale = math.sqrt(last["cpu_s"] / a.budget) if last["cpu_s"] > 0 else None
    est = last["rel_rmse"] * scale if scale else None
    est_mean = last["mean_rel_error"] * scale if scale else None
    print(f"at the budget ({a.budget:g} CPU-s): rel. RMSE ≈ {est:.5f}, mean rel. error ≈ "
          f"{est_mean:.5f} (extrapolated from {last['spp']} spp, {last['cpu_s']:.3f} CPU-s)")

    out = {
        "scene": os.path.abspath(a.scene), "reference": os.path.abspath(a.reference),
        "budget_cpu_s": a.budget, "variant": a.variant, "mitsuba": mi.__version__,
        "drjit": dr.__version__, "integrator": a.integrator, "max_depth": a.max_depth,
        "rfilter": "box", "light_selection": "uniform" if a.uniform else "power",
        "width": w, "height": h, "seed": a.seed, "threads": a.threads,
        "host": platform.node(), "cpu_count": os.cpu_count(),
        "rel_rmse_definition": "sqrt(mean over pixels and channels of (t-r)^2) / mean(r)",
        "rows": rows,
        "mean_rel_error_definition": "mean over pixels of |Y(t)-Y(r)| / max(Y(r), 0.01 mean Y(r))",
        "at_budget": {"rel_rmse_extrapolated": est, "mean_rel_error_extrapolated": est_mean,
                      "from_spp": last["spp"],
                      "from_cpu_s": last["cpu_s"]},
    }
    with open(json_path, "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")
    print(f"wrote {json_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

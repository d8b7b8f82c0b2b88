#!/usr/bin/env python3
"""Compare our sky (Preetham, exported by `lightcuts sky`) with Mitsuba 3's own `sunsky`
(Hosek-Wilkie), and check that Mitsuba reads our EXR as an `envmap` the way we wrote it.

    ~/.cache/lightcuts-peers/venv/bin/python scripts/sky_compare.py \
        [--lightcuts target/release/lightcuts] [--turbidity 3] [--elevations 10,30,60] \
        [--width 256] [--json OUT.json]
    ~/.cache/lightcuts-peers/venv/bin/python scripts/sky_compare.py --convention

For each sun elevation (sun due south, azimuth 180 deg, zenith on world +Y):
  1. `lightcuts sky --y-up --sun-elevation E --sun-azimuth 180 -o sky.exr` (sky only, no sun);
  2. Mitsuba's `sunsky` with sun_scale 0 and the same sun direction and to_world, evaluated at
     every texel direction of the same lat-long grid;
  3. our EXR loaded as Mitsuba's `envmap` and evaluated at the same directions: it must give
     back the texels (checks the u,v <-> direction convention end to end).
It prints the mean relative difference of sky luminance (solid-angle weighted, upper
hemisphere), the mean RGB ratio ours/Mitsuba, and both horizontal irradiances (sum of
L cos(theta) d(omega) with the texel solid angles of the rows-on-poles layout).

--convention prints Mitsuba's envmap values for the synthetic 8x4 image used by the Rust test
`emitters::sunsky::latlong::tests::matches_mitsuba_envmap_eval`.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import mitsuba as mi
import drjit as dr

mi.set_variant("llvm_ad_rgb")

# Sky frame (+Z up) -> world (+Y up): x -> x, y -> -z, z -> y (as `lightcuts sky --y-up`).
Y_UP = mi.ScalarTransform4f([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])


def grid_dirs(w: int, h: int):
    """Texel-centre directions of Mitsuba's envmap layout (see latlong.rs)."""
    u = (np.arange(w) + 0.5) / w
    v = np.arange(h) / (h - 1)
    phi, theta = np.meshgrid(2 * np.pi * u, np.pi * v)
    d = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)
    dtheta = np.pi / (h - 1)
    lo = np.clip(np.arange(h) - 0.5, 0, None) * dtheta
    hi = np.clip(np.arange(h) + 0.5, None, h - 1) * dtheta
    sa = (np.cos(lo) - np.cos(hi)) * 2 * np.pi / w
    return d.reshape(-1, 3), np.repeat(sa, w)


def eval_emitter(e, d: np.ndarray) -> np.ndarray:
    si = dr.zeros(mi.SurfaceInteraction3f, len(d))
    si.wi = mi.Vector3f(-d[:, 0], -d[:, 1], -d[:, 2])
    v = e.eval(si)
    return np.stack([np.array(v[0]), np.array(v[1]), np.array(v[2])], -1)


def lum(rgb: np.ndarray) -> np.ndarray:
    return 0.212671 * rgb[..., 0] + 0.715160 * rgb[..., 1] + 0.072169 * rgb[..., 2]


def compare(lc: str, turbidity: float, elev: float, width: int, tmp: Path) -> dict:
    exr = tmp / f"sky_{elev:g}.exr"
    run = subprocess.run([lc, "sky", "--y-up", "--sun-elevation", str(elev), "--sun-azimuth", "180",
                          "--turbidity", str(turbidity), "--width", str(width), "-o", str(exr)],
                         check=True, capture_output=True, text=True)
    # `lightcuts sky` reports the sun's irradiance (on a surface facing it) on stderr.
    m = re.search(r"irradiance \(([^)]*)\)", run.stderr)
    sun_ours = [float(x) for x in m.group(1).split(",")] if m else None
    h = width // 2 + 1
    d, sa = grid_dirs(width, h)
    ours = np.array(mi.Bitmap(str(exr))).reshape(-1, 3).astype(np.float64)
    # Sun towards azimuth 180 (south = sky +X), elevation E, in world (+Y up).
    e = math.radians(elev)
    local = np.array([math.cos(e), 0.0, math.sin(e)])
    world = [local[0], local[2], -local[1]]
    sky = mi.load_dict({"type": "sunsky", "sun_scale": 0.0, "turbidity": turbidity,
                        "sun_direction": mi.ScalarVector3f(world), "to_world": Y_UP})
    theirs = eval_emitter(sky, d)
    # Mitsuba's sun: a uniform disk (complex_sun off) of radiance L over 0.5358 deg: E = L * omega.
    sun = mi.load_dict({"type": "sunsky", "sky_scale": 0.0, "turbidity": turbidity,
                        "sun_direction": mi.ScalarVector3f(world), "to_world": Y_UP})
    omega = 2 * math.pi * (1 - math.cos(math.radians(0.5 * 0.5358)))
    sun_theirs = (eval_emitter(sun, np.array([world]))[0] * omega).tolist()
    env = mi.load_dict({"type": "envmap", "filename": str(exr)})
    back = eval_emitter(env, d)
    up = d[:, 1] > 1e-6
    lo, lt = lum(ours), lum(theirs)
    w_up = sa[up]
    rel = np.abs(lo[up] - lt[up]) / np.maximum(lt[up], 1e-12)
    ratio = [float((ours[up, c] * w_up).sum() / (theirs[up, c] * w_up).sum()) for c in range(3)]
    cosw = np.clip(d[:, 1], 0, None) * sa
    e_ours, e_theirs = float((lo * cosw).sum()), float((lt * cosw).sum())
    rt = np.abs(back - ours).max() / max(ours.max(), 1e-12)
    return {
        "elevation_deg": elev, "turbidity": turbidity, "width": width,
        "mean_rel_luminance_diff": float((rel * w_up).sum() / w_up.sum()),
        "rgb_ratio_ours_over_mitsuba": ratio,
        "horizontal_irradiance_ours": e_ours, "horizontal_irradiance_mitsuba": e_theirs,
        "irradiance_ratio": e_ours / e_theirs,
        "envmap_roundtrip_max_rel_err": float(rt),
        "sun_irradiance_ours": sun_ours, "sun_irradiance_mitsuba": sun_theirs,
    }


def convention() -> None:
    img = np.zeros((4, 8, 3), dtype=np.float32)
    for y in range(4):
        for x in range(8):
            img[y, x] = [x + 1, y + 1, 1]
    env = mi.load_dict({"type": "envmap", "bitmap": mi.Bitmap(img)})
    dirs = np.array([[1, 0, 0], [-1, 0, 0], [0, 0, -1], [0, 0, 1], [0, -1, 0],
                     [0.7, 0.1, -0.7], [0.3, 0.5, 0.8]], dtype=np.float64)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    for d, v in zip(dirs, eval_emitter(env, dirs)):
        print(np.round(d, 4).tolist(), np.round(v[:2], 5).tolist())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lightcuts", default="target/release/lightcuts")
    ap.add_argument("--turbidity", type=float, default=3.0)
    ap.add_argument("--elevations", default="10,30,60")
    ap.add_argument("--width", type=int, default=256)
    ap.add_argument("--json")
    ap.add_argument("--convention", action="store_true")
    a = ap.parse_args()
    if a.convention:
        convention()
        return 0
    rows = []
    with tempfile.TemporaryDirectory() as t:
        for elev in [float(x) for x in a.elevations.split(",")]:
            r = compare(a.lightcuts, a.turbidity, elev, a.width, Path(t))
            rows.append(r)
            print(f"T={r['turbidity']:g} elev={elev:4g}: mean |dL|/L {r['mean_rel_luminance_diff']:.3f}, "
                  f"RGB ratio ours/mitsuba {np.round(r['rgb_ratio_ours_over_mitsuba'], 3).tolist()}, "
                  f"E_h ours {r['horizontal_irradiance_ours']:.4f} mitsuba "
                  f"{r['horizontal_irradiance_mitsuba']:.4f} (ratio {r['irradiance_ratio']:.3f}), "
                  f"envmap round trip max rel err {r['envmap_roundtrip_max_rel_err']:.2e}; "
                  f"sun E ours {np.round(r['sun_irradiance_ours'], 4).tolist()} "
                  f"mitsuba {np.round(r['sun_irradiance_mitsuba'], 4).tolist()}")
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Mitsuba 3's `principled` BSDF evaluated at random parameters and direction pairs: the
table `crates/lightcuts/src/bsdfs/principled_mitsuba.json` that the unit tests of
`bsdfs/principled.rs` compare our eval with.

    $HOME/.cache/lightcuts-peers/venv/bin/python scripts/principled_eval_mitsuba.py

(needs scripts/peers/setup-mitsuba.sh). Directions are in the local frame, both above the
surface (spec_trans 0: the lobes we implement); each parameter set has four
[to_view, to_light, Mitsuba's eval = f · cos θ_light] triples.
"""
import json
import os
import random

import mitsuba as mi

mi.set_variant("scalar_rgb")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "lightcuts", "src", "bsdfs", "principled_mitsuba.json")
FLOATS = ["roughness", "anisotropic", "metallic", "spec_tint", "sheen", "sheen_tint",
          "flatness", "clearcoat", "clearcoat_gloss"]


def direction(rng):
    # Uniform on the upper hemisphere, away from the exact grazing angle.
    while True:
        x, y, z = (rng.uniform(-1, 1) for _ in range(3))
        n = (x * x + y * y + z * z) ** 0.5
        if 0.05 < n <= 1 and z / n > 0.02:
            return [x / n, y / n, z / n]


def main():
    rng = random.Random(2026)
    cases = []
    for k in range(120):
        params = {"base_color": [round(rng.uniform(0.02, 1), 4) for _ in range(3)]}
        # Each float lobe present in about half the cases, so each alone is also tested.
        for name in FLOATS:
            if name == "roughness" or rng.random() < 0.5:
                params[name] = round(rng.uniform(0.0, 1.0), 4)
        if k % 3 == 0:
            params["eta"] = round(rng.uniform(1.05, 2.5), 4)
        elif k % 3 == 1:
            params["specular"] = round(rng.uniform(0.0, 1.0), 4)
        d = {"type": "principled",
             "base_color": {"type": "rgb", "value": params["base_color"]}}
        d.update({n: v for n, v in params.items() if n != "base_color"})
        bsdf = mi.load_dict(d)
        evals = []
        for _ in range(4):
            wi, wo = direction(rng), direction(rng)
            if rng.random() < 0.25:  # near the mirror direction: the specular peak
                wo = [-wi[0] + rng.uniform(-0.05, 0.05), -wi[1] + rng.uniform(-0.05, 0.05), wi[2]]
                n = sum(c * c for c in wo) ** 0.5
                wo = [c / n for c in wo]
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(wi)
            si.n = mi.Normal3f(0, 0, 1)
            si.sh_frame = mi.Frame3f(si.n)
            si.uv = mi.Point2f(0.5, 0.5)
            v = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(wo))
            r = lambda xs: [float("%.7g" % x) for x in xs]
            evals.append([r(wi), r(wo), r([v[0], v[1], v[2]])])
        cases.append({"params": params, "evals": evals})
    with open(OUT, "w") as f:
        f.write('{"mitsuba": "%s", "variant": "scalar_rgb", "cases": [\n' % mi.__version__)
        f.write(",\n".join(json.dumps(c, separators=(",", ":")) for c in cases))
        f.write("\n]}\n")
    print(f"wrote {OUT}: {len(cases)} parameter sets, 4 direction pairs each")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Mitsuba 3's `principled` BSDF evaluated at random parameters and direction pairs: the
table `crates/lightcuts/src/bsdfs/principled_mitsuba.json` that the unit tests of
`bsdfs/principled.rs` compare our eval with.

    $HOME/.cache/lightcuts-peers/venv/bin/python scripts/principled_eval_mitsuba.py

(needs scripts/peers/setup-mitsuba.sh). Directions are in the local frame, both above the
surface, and with `spec_trans` also below (inside, refraction); each parameter set has four
[to_view, to_light, Mitsuba's eval = f · cos θ_light, its relative spread under 1-ulp
nudges of to_light] entries.
"""
import json
import os
import random
import struct

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "lightcuts", "src", "bsdfs", "principled_mitsuba.json")
FLOATS = ["roughness", "anisotropic", "metallic", "spec_tint", "sheen", "sheen_tint",
          "flatness", "clearcoat", "clearcoat_gloss", "spec_trans"]


def direction(rng, below=False):
    # Uniform on the upper (or lower) hemisphere, away from the exact grazing angle.
    while True:
        x, y, z = (rng.uniform(-1, 1) for _ in range(3))
        n = (x * x + y * y + z * z) ** 0.5
        if 0.05 < n <= 1 and z / n > 0.02:
            return [x / n, y / n, -z / n if below else z / n]


def main():
    rng = random.Random(2026)
    cases = []
    for k in range(160):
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
            # With a glass lobe, also from inside and towards the other side.
            glass = params.get("spec_trans", 0) > 0
            wi = direction(rng, glass and rng.random() < 0.3)
            wo = direction(rng, glass and rng.random() < 0.5)
            if glass and rng.random() < 0.3:  # near the refracted direction: the glass peak
                eta = params.get("eta") or 2 / (1 - (0.08 * params.get("specular", 0.5)) ** 0.5) - 1
                e = eta if wi[2] > 0 else 1 / eta  # interior over the viewer's side
                sin2 = (1 - wi[2] ** 2) / (e * e)
                if sin2 < 1:
                    cz = (1 - sin2) ** 0.5
                    wo = [-wi[0] / e + rng.uniform(-0.05, 0.05), -wi[1] / e + rng.uniform(-0.05, 0.05),
                          -cz if wi[2] > 0 else cz]
                    n = sum(c * c for c in wo) ** 0.5
                    wo = [c / n for c in wo]
            elif rng.random() < 0.25:  # near the mirror direction: the specular peak
                wo = [-wi[0] + rng.uniform(-0.05, 0.05), -wi[1] + rng.uniform(-0.05, 0.05), wi[2]]
                n = sum(c * c for c in wo) ** 0.5
                wo = [c / n for c in wo]
            # Evaluated and stored as the f32 values they become (9 digits): near a sharp
            # peak, 7 digits would move the half vector enough to change D by 1%.
            f32 = lambda xs: [struct.unpack("f", struct.pack("f", x))[0] for x in xs]
            wi, wo = f32(wi), f32(wo)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(wi)
            si.n = mi.Normal3f(0, 0, 1)
            si.sh_frame = mi.Frame3f(si.n)
            si.uv = mi.Point2f(0.5, 0.5)
            v = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(wo))
            # The value's own f32 uncertainty: its spread under 1-ulp nudges of wo (at a sharp
            # clearcoat peak 1 ulp of the half vector's z moves D by ~0.5%).
            spread = 0.0
            for k in range(6):
                nudged = list(wo)
                nudged[k // 2] = float(np.nextafter(np.float32(wo[k // 2]),
                                                    np.float32(np.inf if k % 2 else -np.inf)))
                u = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(nudged))
                for c in range(3):
                    spread = max(spread, abs(u[c] - v[c]) / max(abs(v[c]), 1e-3))
            r = lambda xs: [float("%.9g" % x) for x in xs]
            evals.append([r(wi), r(wo), r([v[0], v[1], v[2]]), float("%.3g" % spread)])
        cases.append({"params": params, "evals": evals})
    with open(OUT, "w") as f:
        f.write('{"mitsuba": "%s", "variant": "scalar_rgb", "cases": [\n' % mi.__version__)
        f.write(",\n".join(json.dumps(c, separators=(",", ":")) for c in cases))
        f.write("\n]}\n")
    print(f"wrote {OUT}: {len(cases)} parameter sets, 4 direction pairs each")


if __name__ == "__main__":
    main()

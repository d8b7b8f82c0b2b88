#!/usr/bin/env python3
"""Render a Mitsuba 3 XML scene to an EXR reference with Mitsuba 3 itself.

    python scripts/mitsuba_reference.py SCENE.xml -o OUT.exr [--variant scalar_rgb|llvm_ad_rgb]
        [--spp N] [--seed N] [--max-depth N] [-D name=value]... [--width W --height H]
        [--box-filter] [--halves] [--power-weights] [--samples-per-pass N] [--threads N]
        [--integrator path|volpath]

Run it with the interpreter of the venv made by scripts/peers/setup-mitsuba.sh
($HOME/.cache/lightcuts-peers/venv/bin/python).

What it forces, for any scene (also scenes split into <include> fragments):
  * the integrator becomes  <integrator type="path"><integer name="max_depth" value=N/></integrator>
    (type="volpath" with --integrator volpath, for scenes with participating media);
    (default N = 2: direct light only, what a plain lightcut computes);
  * with --spp, the sampler's sample_count (and mi.render(spp=...));
  * with --width/--height, the film size (crop_* removed);
  * with --box-filter, the film's <rfilter> becomes type="box".
The edited XML files go to a private temporary folder (never into the scene's folder, which may
be read-only shared data). So that everything resolves as in the original, the edited top-level
file starts with <path value="SCENE_DIR"/> (Mitsuba resolves relative file names, includes
included, against the top-level scene's folder), <include> file names are made absolute, and
relative <path> values are made absolute. Unedited fragments are included in place. The temporary
folder is removed afterwards.

--halves renders two independent halves (spp/2 each, seeds S and S+1000003), writes their mean,
and prints the noise estimate of that mean: relative RMSE between the halves / 2, where
relative RMSE = sqrt(mean over pixels and channels of (a-b)^2) / mean(mean image). It is quoted
over all pixels and over non-emitter pixels. Emitter pixels are found exactly, by a cheap extra
pass with max_depth=1 (only directly visible emission): a pixel is an emitter pixel when any of
its samples saw emission, dilated by one pixel to catch partly covered edge pixels.

--power-weights sets sampling_weight = power on point and spot emitters, so Mitsuba picks lights
in proportion to their power instead of uniformly: same expected image, less noise with many
unequal lights. On llvm variants the render runs in passes (samples_per_pass, ~16M samples per
pass) to bound memory; Mitsuba 3.9.1 warns that this parameter is deprecated (harmless).

A JSON sidecar OUT.json records spp, variant, seeds, max_depth, size, filter, noise figures,
CPU seconds (this process, all threads: getrusage) and wall seconds.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import resource
import shutil
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

SEED_OFFSET_SECOND_HALF = 1000003
LLVM19_CANDIDATES = [
    "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
    "/usr/lib/llvm-19/lib/libLLVM.so",
    "/usr/lib/aarch64-linux-gnu/libLLVM-19.so",
]


def cpu_seconds() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


# --------------------------------------------------------------------------- XML editing


class SceneEditor:
    """Edits a scene file and its includes; writes edited copies beside the originals."""

    def __init__(self, args):
        self.args = args
        self.tmpdir = tempfile.mkdtemp(prefix="mitsuba_ref_")
        self.top_dir = os.path.dirname(os.path.abspath(args.scene))
        self.temp_files: list[str] = []
        self.texts: list[str] = []          # text of every file used, to check -D names
        self.found = {"integrator": 0, "film": 0, "sampler": 0}

    def _integrator(self, max_depth: int) -> ET.Element:
        e = ET.Element("integrator", {"type": self.args.integrator})
        ET.SubElement(e, "integer", {"name": "max_depth", "value": str(max_depth)})
        spp = self.args.spp_per_render
        if self.args.samples_per_pass and spp and spp > self.args.samples_per_pass:
            if spp % self.args.samples_per_pass:
                sys.exit(f"spp per render ({spp}) must be a multiple of samples per pass "
                         f"({self.args.samples_per_pass})")
            ET.SubElement(e, "integer", {"name": "samples_per_pass",
                                         "value": str(self.args.samples_per_pass)})
        return e

    def _edit_film(self, film: ET.Element):
        a = self.args
        self.found["film"] += 1
        for child in list(film):
            name = child.get("name")
            if a.width is not None and a.height is not None and name in (
                    "crop_width", "crop_height", "crop_offset_x", "crop_offset_y"):
                film.remove(child)
            elif a.width is not None and name == "width":
                child.set("value", str(a.width))
            elif a.height is not None and name == "height":
                child.set("value", str(a.height))
        names = {c.get("name") for c in film}
        for key, val in (("width", a.width), ("height", a.height)):
            if val is not None and key not in names:
                film.insert(0, ET.Element("integer", {"name": key, "value": str(val)}))
        if a.box_filter:
            for rf in film.findall("rfilter"):
                film.remove(rf)
            film.append(ET.Element("rfilter", {"type": "box"}))

    def _edit_sensor(self, sensor: ET.Element):
        for film in sensor.findall("film"):
            self._edit_film(film)
        if self.args.spp is not None:
            spp = self.args.spp_per_render
            samplers = sensor.findall("sampler")
            if not samplers:
                s = ET.SubElement(sensor, "sampler", {"type": "independent"})
                samplers = [s]
            for s in samplers:
                self.found["sampler"] += 1
                for c in list(s):
                    if c.get("name") == "sample_count":
                        s.remove(c)
                s.insert(0, ET.Element("integer", {"name": "sample_count", "value": str(spp)}))

    def _power_weights(self, root: ET.Element) -> bool:
        """Set sampling_weight = emitted power (luminance) on point and spot emitters.

        Only changes how Mitsuba picks a light per sample (its default is uniform, 1/N), not
        the expected image. Point: 4 pi I; spot: 2 pi I (1 - cos(cutoff)). Emitters of other
        types keep their weight (1) -- mixing them with power weights would be arbitrary, so a
        warning is printed."""
        changed = False
        for em in root.iter("emitter"):
            t = em.get("type")
            if t not in ("point", "spot"):
                self.found.setdefault("unweighted", 0)
                self.found["unweighted"] += 1
                continue
            I, cutoff = None, 20.0
            for c in em:
                if c.get("name") == "intensity" and c.tag in ("rgb", "float"):
                    try:
                        v = [float(x) for x in re.split(r"[,\s]+", c.get("value", "").strip()) if x]
                    except ValueError:
                        v = None
                    if v:
                        v = v * 3 if len(v) == 1 else v
                        I = 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2]
                if c.get("name") == "cutoff_angle":
                    try:
                        cutoff = float(c.get("value"))
                    except (TypeError, ValueError):
                        pass
            if I is None or I <= 0:
                continue
            w = 4 * math.pi * I if t == "point" else 2 * math.pi * I * (1 - math.cos(math.radians(cutoff)))
            for c in list(em):
                if c.get("name") == "sampling_weight":
                    em.remove(c)
            em.append(ET.Element("float", {"name": "sampling_weight", "value": repr(w)}))
            changed = True
            self.found["weighted"] = self.found.get("weighted", 0) + 1
        return changed

    def process(self, path: str, max_depth: int, top: bool) -> str:
        """Return the path to load/include instead of `path` (an edited temp copy or itself)."""
        path = os.path.abspath(path)
        tree = ET.parse(path)
        root = tree.getroot()
        changed = False
        for i, child in enumerate(list(root)):
            if child.tag == "integrator":
                root.remove(child)
                changed = True
                self.found["integrator"] += 1
            elif child.tag == "sensor":
                self._edit_sensor(child)
                changed = True
            elif child.tag == "path":
                v = child.get("value", "")
                if v and not os.path.isabs(v):
                    child.set("value", os.path.normpath(os.path.join(os.path.dirname(path), v)))
                    changed = True
            elif child.tag == "include":
                fn = child.get("filename")
                cands = [fn] if os.path.isabs(fn) else [
                    os.path.join(self.top_dir, fn), os.path.join(os.path.dirname(path), fn)]
                inc = next((c for c in cands if os.path.exists(c)), None)
                if inc is not None:
                    new = self.process(inc, max_depth, top=False)
                    child.set("filename", os.path.abspath(new))
                    changed = True
                else:
                    print(f"warning: include {fn} not found beside {path}; left as is",
                          file=sys.stderr)
        if self.args.power_weights:
            changed |= self._power_weights(root)
        if top:
            root.insert(0, self._integrator(max_depth))
            root.insert(0, ET.Element("path", {"value": self.top_dir}))
            changed = True
        text = ET.tostring(root, encoding="unicode")
        self.texts.append(text)
        if not changed:
            return path
        fd, tmp = tempfile.mkstemp(prefix=os.path.splitext(os.path.basename(path))[0] + "_",
                                   suffix=".xml", dir=self.tmpdir)
        with os.fdopen(fd, "w") as f:
            f.write(text)
        self.temp_files.append(tmp)
        return tmp

    def cleanup(self):
        shutil.rmtree(self.tmpdir, ignore_errors=True)
        self.temp_files.clear()


def load_scene(mi, args, max_depth: int, spp: int | None):
    """Load the scene with the forced settings; returns (scene, defines used)."""
    ed = SceneEditor(args)
    args.spp_per_render = spp
    try:
        top = ed.process(args.scene, max_depth, top=True)
        all_text = "\n".join(ed.texts)
        defines = {}
        for name, value in args.define:
            if re.search(r"\$" + re.escape(name) + r"\b", all_text):
                defines[name] = value
            elif name == "max_depth":
                pass  # taken as --max-depth when that is not given
            else:
                print(f"note: -D {name}={value} is not referenced once the integrator/film/"
                      f"sampler are forced; ignored", file=sys.stderr)
        scene = mi.load_file(top, **defines)
    finally:
        ed.cleanup()
    if args.power_weights:
        print(f"power weights: {ed.found.get('weighted', 0)} point/spot emitters weighted, "
              f"{ed.found.get('unweighted', 0)} other emitters left at weight 1", file=sys.stderr)
    if ed.found["film"] == 0 and (args.width or args.box_filter):
        print("warning: no <film> found in the top-level sensor(s); size/filter not forced",
              file=sys.stderr)
    return scene, defines


# --------------------------------------------------------------------------- rendering


def render(mi, scene, spp: int | None, seed: int):
    import numpy as np
    kw = {"seed": seed}
    if spp is not None:
        kw["spp"] = spp
    img = mi.render(scene, **kw)
    a = np.array(img, dtype=np.float32)
    if a.ndim == 2:
        a = a[:, :, None]
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    return a[:, :, :3].copy()


def write_exr(mi, path: str, img):
    import numpy as np
    bmp = mi.Bitmap(np.ascontiguousarray(img, dtype=np.float32), mi.Bitmap.PixelFormat.RGB)
    bmp.write(path)


def emitter_mask(mi, args, seed: int):
    """Pixels that directly see an emitter (max_depth=1 pass), dilated by one pixel."""
    import numpy as np
    scene, _ = load_scene(mi, args, max_depth=1, spp=16)
    e = render(mi, scene, 16, seed)
    m = e.max(axis=2) > 0
    d = m.copy()
    d[1:, :] |= m[:-1, :]
    d[:-1, :] |= m[1:, :]
    d[:, 1:] |= m[:, :-1]
    d[:, :-1] |= m[:, 1:]
    return d


def rel_rmse(a, b, ref, mask=None):
    import numpy as np
    if mask is not None:
        a, b, ref = a[mask], b[mask], ref[mask]
    if a.size == 0:
        return float("nan")
    mref = float(np.mean(ref))
    if mref <= 0:
        return float("nan")
    return float(np.sqrt(np.mean((a.astype(np.float64) - b) ** 2)) / mref)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--variant", default=None,
                   help="scalar_rgb or llvm_ad_rgb (default: llvm_ad_rgb if it works, else scalar_rgb)")
    p.add_argument("--spp", type=int, default=None, help="total samples per pixel (both halves)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-depth", type=int, default=None,
                   help="path max_depth (default: -D max_depth=N if given, else 2 = direct only)")
    p.add_argument("-D", dest="define", action="append", default=[], metavar="name=value")
    p.add_argument("--width", type=int)
    p.add_argument("--height", type=int)
    p.add_argument("--box-filter", action="store_true")
    p.add_argument("--halves", action="store_true")
    p.add_argument("--power-weights", action="store_true",
                   help="pick point/spot lights in proportion to their power (sampling_weight); "
                        "same expected image, less noise with many unequal lights")
    p.add_argument("--samples-per-pass", type=int, default=None,
                   help="llvm: render in passes of this many spp (bounds memory; default: "
                        "about 16M samples per pass, rounded to a power of two)")
    p.add_argument("--threads", type=int, default=None, help="render threads (default: all cores)")
    p.add_argument("--integrator", choices=["path", "volpath"], default="path",
                   help="Mitsuba integrator (volpath for participating media)")
    args = p.parse_args(argv)
    if (args.width is None) != (args.height is None):
        p.error("--width and --height go together")
    defs = []
    for d in args.define:
        if "=" not in d:
            p.error(f"-D {d}: expected name=value")
        k, v = d.split("=", 1)
        defs.append((k, v))
    args.define = defs
    if args.max_depth is None:
        given = [v for k, v in defs if k == "max_depth"]
        args.max_depth = int(given[-1]) if given else 2
    if args.halves and args.spp is not None and args.spp < 2:
        p.error("--halves needs --spp >= 2")

    if "DRJIT_LIBLLVM_PATH" not in os.environ:
        for c in LLVM19_CANDIDATES:
            if os.path.exists(c):
                os.environ["DRJIT_LIBLLVM_PATH"] = c
                break

    import numpy as np
    import drjit as dr
    import mitsuba as mi

    variant = args.variant
    if variant is None:
        try:
            mi.set_variant("llvm_ad_rgb")
            variant = "llvm_ad_rgb"
        except Exception as e:  # noqa: BLE001
            print(f"llvm_ad_rgb unavailable ({e}); using scalar_rgb", file=sys.stderr)
            variant = "scalar_rgb"
    mi.set_variant(variant)
    if args.samples_per_pass is None and variant.startswith("llvm"):
        w, h = args.width or 1024, args.height or 1024   # unknown size: assume large
        spp_pass = 1
        while spp_pass * 2 * w * h <= (1 << 24):
            spp_pass *= 2
        args.samples_per_pass = spp_pass
    if args.threads:
        try:
            dr.set_thread_count(args.threads)
        except Exception as e:  # noqa: BLE001
            print(f"warning: could not set thread count: {e}", file=sys.stderr)

    cpu0, wall0 = cpu_seconds(), time.time()
    info = {
        "scene": os.path.abspath(args.scene),
        "mitsuba": mi.__version__,
        "drjit": dr.__version__,
        "variant": variant,
        "integrator": args.integrator,
        "max_depth": args.max_depth,
        "defines": dict(args.define),
        "box_filter": args.box_filter,
        "power_weights": args.power_weights,
        "host": platform.node(),
        "cpu_count": os.cpu_count(),
        "threads": args.threads,
        "samples_per_pass": args.samples_per_pass,
    }

    if args.halves:
        spp_half = None if args.spp is None else args.spp // 2
        scene, used = load_scene(mi, args, args.max_depth, spp_half)
        seeds = [args.seed, args.seed + SEED_OFFSET_SECOND_HALF]
        c1, w1 = cpu_seconds(), time.time()
        a = render(mi, scene, spp_half, seeds[0])
        c2, w2 = cpu_seconds(), time.time()
        b = render(mi, scene, spp_half, seeds[1])
        c3, w3 = cpu_seconds(), time.time()
        img = 0.5 * (a + b)
        spp_half_eff = spp_half if spp_half is not None else int(scene.sensors()[0].sampler().sample_count())
        mask_em = emitter_mask(mi, args, args.seed + 2 * SEED_OFFSET_SECOND_HALF)
        c4, w4 = cpu_seconds(), time.time()
        non_em = ~mask_em
        lit = non_em & (img.max(axis=2) > 0)
        noise_all = rel_rmse(a, b, img) / 2
        noise_nonem = rel_rmse(a, b, img, non_em) / 2
        info.update({
            "spp": 2 * spp_half_eff, "spp_per_half": spp_half_eff, "seeds": seeds,
            "noise_rel_rmse_all": noise_all,
            "noise_rel_rmse_non_emitter": noise_nonem,
            "noise_rel_rmse_lit_non_emitter": rel_rmse(a, b, img, lit) / 2,
            "emitter_pixels": int(mask_em.sum()),
            "emitter_pixel_rule": "any of 16 spp sees emission with max_depth=1, dilated by 1 px",
            "cpu_s_load": c1 - cpu0, "cpu_s_half_a": c2 - c1, "cpu_s_half_b": c3 - c2,
            "cpu_s_emitter_pass": c4 - c3,
            "wall_s_half_a": w2 - w1, "wall_s_half_b": w3 - w2,
        })
    else:
        scene, used = load_scene(mi, args, args.max_depth, args.spp)
        c1 = cpu_seconds()
        img = render(mi, scene, args.spp, args.seed)
        spp_eff = args.spp if args.spp is not None else int(scene.sensors()[0].sampler().sample_count())
        info.update({"spp": spp_eff, "seeds": [args.seed],
                     "cpu_s_load": c1 - cpu0, "cpu_s_render": cpu_seconds() - c1})

    info["defines_used"] = used
    info["height"], info["width"] = int(img.shape[0]), int(img.shape[1])
    info["mean_rgb"] = [float(x) for x in img.reshape(-1, 3).mean(axis=0)]
    info["cpu_s"] = cpu_seconds() - cpu0
    info["wall_s"] = time.time() - wall0
    out_dir = os.path.dirname(os.path.abspath(args.output))
    os.makedirs(out_dir, exist_ok=True)
    write_exr(mi, args.output, img)
    side = os.path.splitext(args.output)[0] + ".json"
    with open(side, "w") as f:
        json.dump(info, f, indent=2, sort_keys=True)
        f.write("\n")

    print(f"wrote {args.output} ({info['width']}x{info['height']}) and {side}")
    print(f"variant {variant}  spp {info['spp']}  max_depth {args.max_depth}  "
          f"cpu {info['cpu_s']:.2f} s  wall {info['wall_s']:.2f} s")
    if args.halves:
        print(f"noise (rel. RMSE between halves / 2): all pixels {info['noise_rel_rmse_all']:.5f}  "
              f"non-emitter {info['noise_rel_rmse_non_emitter']:.5f}  "
              f"lit non-emitter {info['noise_rel_rmse_lit_non_emitter']:.5f}  "
              f"({info['emitter_pixels']} emitter pixels)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

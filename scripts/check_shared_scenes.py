#!/usr/bin/env python3
"""Check which scene XMLs under a folder load in Mitsuba 3 (scalar_rgb), as-is and with the
integrator forced to `path` (what scripts/mitsuba_reference.py does). Prints a Markdown table.

    $HOME/.cache/lightcuts-peers/venv/bin/python scripts/check_shared_scenes.py [/work/shared/scenes]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mitsuba as mi  # noqa: E402

mi.set_variant("scalar_rgb")
import mitsuba_reference as mr  # noqa: E402


class A:  # the arguments SceneEditor needs
    def __init__(self, scene):
        self.scene, self.width, self.height, self.box_filter = scene, None, None, False
        self.spp, self.spp_per_render, self.samples_per_pass = None, None, None
        self.power_weights, self.define = False, []


def first_line(e):
    s = str(e).strip().splitlines()
    s = [x for x in s if x.strip()]
    msg = s[0] if s else repr(e)
    if "parser.cpp" in msg and ":" in msg:
        msg = msg.split("): ", 1)[-1]
    return msg.replace("|", "/")[:160]


root = sys.argv[1] if len(sys.argv) > 1 else "/work/shared/scenes"
print("| scene | loads as-is | loads with integrator=path | note |")
print("|---|---|---|---|")
for dp, _, fns in sorted(os.walk(root)):
    for fn in sorted(fns):
        if not fn.endswith(".xml"):
            continue
        p = os.path.join(dp, fn)
        rel = os.path.relpath(p, root)
        with open(p, errors="replace") as fh:
            head = fh.read()
        is_fragment = "<sensor" not in head and "<include" not in head
        try:
            mi.load_file(p)
            as_is, note = "yes", ""
        except Exception as e:  # noqa: BLE001
            as_is, note = "no", first_line(e)
        try:
            mr.load_scene(mi, A(p), 2, None)
            forced = "yes"
        except Exception as e:  # noqa: BLE001
            forced = "no"
            if as_is == "yes" or not note:
                note = first_line(e)
        if is_fragment:
            note = "fragment (no sensor; included by another file)" + ("; " + note if note else "")
        print(f"| {rel} | {as_is} | {forced} | {note} |", flush=True)

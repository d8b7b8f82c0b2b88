"""Prints Mitsuba 3's envmap radiance for a few directions, for the convention test in
crates/lightcuts/src/emitters/environment.rs (run with the peers venv's python)."""
import mitsuba as mi
import numpy as np

mi.set_variant('scalar_rgb')
W, H = 8, 5
img = np.zeros((H, W, 3), dtype=np.float32)
for y in range(H):
    for x in range(W):
        img[y, x] = [1 + x, 1 + 10 * y, 1 + x * y]
bmp = mi.Bitmap(img)
# Mitsuba's Python composes to the right: this is rotate(z, 90°) · rotate(x, 30°).
rot = mi.ScalarTransform4f().rotate([0, 0, 1], 90).rotate([1, 0, 0], 30)
for name, tw in [('identity', mi.ScalarTransform4f()), ('rotated', rot)]:
    e = mi.load_dict({'type': 'envmap', 'bitmap': bmp, 'scale': 2.0, 'to_world': tw})
    for d in [[0, 0, -1], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0.3, 0.5, -0.8],
              [-0.6, -0.2, 0.4], [0.1, 0.9, 0.2]]:
        d = np.array(d, dtype=np.float64)
        d /= np.linalg.norm(d)
        si = mi.SurfaceInteraction3f()
        si.wi = mi.ScalarVector3f(-d)  # eval() looks along -wi
        v = e.eval(si)
        print(name, [round(float(c), 6) for c in d], [float(c) for c in v])

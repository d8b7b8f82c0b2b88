//! `room`: a furnished 8 × 3 × 6 m room (y up) lit by N generated lights.
//!
//! The layout follows `scripts/gen_many_lights.py` (table, sofa, cabinet, bookshelf, crate, two
//! spheres), with one `roughplastic` sphere and a `roughconductor` crate so that glossy BSDF
//! bounds are exercised. Lights keep at least 0.3 m from walls and ceiling and stay above all
//! furniture (y ≥ 2.2 m), so none sits inside an object or on a surface.
//!
//! Total emitted power of the N lights is fixed ([`TOTAL_POWER`]), so the image brightness does
//! not depend on N: each light's power is `TOTAL_POWER · sᵢ / Σ s`, with `sᵢ` log-uniform over a
//! 10× range and colours drawn from warm/neutral/cool whites and a few saturated accents
//! (normalised to luminance 1, so power is luminance power).

use std::f64::consts::PI;
use std::io::{self, Write};

use super::xml::{escape as xml_escape, F, F3, S, S3};
use super::Rng;
use crate::error::{Error, Result};

pub const ROOM: [f64; 3] = [8.0, 3.0, 6.0];
/// Luminance power (W) of all N lights together: that of 16 W/sr of point lights.
pub const TOTAL_POWER: f64 = 4.0 * PI * 16.0;
/// Irradiance (W/m², per channel before tint) of the `mixed` room's directional "sun".
pub const SUN_IRRADIANCE: f64 = 2.0;
/// Upper bound on `--lights` (≈ 150 bytes each: 1.5 GB of XML at the bound).
pub const MAX_LIGHTS: usize = 10_000_000;

const LOWEST_LIGHT: f64 = 2.2;
/// Window in the right wall (x = 8) of the `mixed` room: y and z ranges.
const WINDOW_Y: [f64; 2] = [1.2, 2.4];
const WINDOW_Z: [f64; 2] = [2.0, 4.0];
/// The `sky` room's windows, in both side walls: larger, since the sky is all its light.
const SKY_WINDOW_Y: [f64; 2] = [0.8, 2.6];
const SKY_WINDOW_Z: [f64; 2] = [1.0, 5.0];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    /// N `point` emitters.
    Point,
    /// N `spot` emitters aimed down at the floor and furniture.
    Spot,
    /// N small emissive `rectangle`s on the ceiling.
    Area,
    /// 60% point, 20% spot, 20% area, plus one `directional` sun through a window.
    Mixed,
    /// No lights: an `envmap` (`RoomOptions::envmap`) seen through windows in the left and
    /// right walls is all the light there is.
    Sky,
}

impl LightKind {
    pub fn name(self) -> &'static str {
        match self {
            LightKind::Point => "point",
            LightKind::Spot => "spot",
            LightKind::Area => "area",
            LightKind::Mixed => "mixed",
            LightKind::Sky => "sky",
        }
    }
}

#[derive(Clone, Debug)]
pub struct RoomOptions {
    pub lights: usize,
    pub kind: LightKind,
    pub seed: u64,
    /// Film width and height (the `res` default of the scene).
    pub res: u32,
    /// Samples per pixel (the `spp` default of the scene).
    pub spp: u32,
    /// The lat-long map of the `sky` kind (written as the `envmap` default, `-D envmap=..`).
    pub envmap: Option<String>,
}

impl Default for RoomOptions {
    fn default() -> Self {
        RoomOptions {
            lights: 1000,
            kind: LightKind::Point,
            seed: 0,
            res: 256,
            spp: 64,
            envmap: None,
        }
    }
}

impl RoomOptions {
    pub fn validate(&self) -> Result<()> {
        if self.kind == LightKind::Sky {
            if self.lights != 0 {
                return Err(Error::Other(
                    "the sky room has no lights of its own: leave out --lights".into(),
                ));
            }
            if self.envmap.is_none() {
                return Err(Error::Other(
                    "the sky room needs --envmap FILE (a lat-long EXR or HDR)".into(),
                ));
            }
        } else if self.lights == 0 || self.lights > MAX_LIGHTS {
            return Err(Error::Other(format!(
                "--lights must be in 1..={MAX_LIGHTS}, got {}",
                self.lights
            )));
        }
        if self.res == 0 || self.res > 16384 {
            return Err(Error::Other(format!(
                "--res must be in 1..=16384, got {}",
                self.res
            )));
        }
        if self.spp == 0 {
            return Err(Error::Other("--spp must be at least 1".into()));
        }
        Ok(())
    }

    /// (point, spot, area) counts.
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = self.lights;
        match self.kind {
            LightKind::Point => (n, 0, 0),
            LightKind::Spot => (0, n, 0),
            LightKind::Area => (0, 0, n),
            LightKind::Mixed => {
                let (s, a) = (n / 5, n / 5);
                (n - s - a, s, a)
            }
            LightKind::Sky => (0, 0, 0),
        }
    }
}

/// What was written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RoomSummary {
    pub point: usize,
    pub spot: usize,
    pub area: usize,
    pub directional: usize,
    /// Shapes other than the area emitters' rectangles.
    pub shapes: usize,
    pub bytes: u64,
    /// Luminance power of the N lights, W (the sun excluded).
    pub power: f64,
}

struct Counting<W> {
    inner: W,
    n: u64,
}

impl<W: Write> Write for Counting<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let k = self.inner.write(buf)?;
        self.n += k as u64;
        Ok(k)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

fn scale(c: [f64; 3], k: f64) -> [f64; 3] {
    [c[0] * k, c[1] * k, c[2] * k]
}

/// A lamp colour of luminance 1 and a strength, log-uniform over a 10× range.
fn colour_and_strength(rng: &mut Rng) -> ([f64; 3], f64) {
    const ACCENTS: [[f64; 3]; 4] = [
        [1.0, 0.25, 0.2],
        [0.25, 1.0, 0.35],
        [0.3, 0.4, 1.0],
        [1.0, 0.3, 0.9],
    ];
    let u = rng.f64();
    let c = if u < 0.45 {
        [1.0, 0.78, 0.52]
    } else if u < 0.75 {
        [1.0, 0.95, 0.9]
    } else if u < 0.9 {
        [0.75, 0.85, 1.0]
    } else {
        ACCENTS[rng.index(ACCENTS.len())]
    };
    let s = rng.range(-0.5 * 10f64.ln(), 0.5 * 10f64.ln()).exp();
    (scale(c, 1.0 / luminance(c)), s)
}

/// Cell `g` of a grid of about `n` square-ish cells over [x0, x1] × [z0, z1], filled row by row:
/// (centre x, centre z, cell dx, cell dz).
fn grid_cell(g: usize, n: usize, x: [f64; 2], z: [f64; 2]) -> [f64; 4] {
    let (w, d) = (x[1] - x[0], z[1] - z[0]);
    let nx = ((n as f64 * w / d).sqrt().ceil() as usize).max(1);
    let nz = n.div_ceil(nx).max(1);
    let (dx, dz) = (w / nx as f64, d / nz as f64);
    let (i, j) = (g % nx, g / nx);
    [
        x[0] + (i as f64 + 0.5) * dx,
        z[0] + (j as f64 + 0.5) * dz,
        dx,
        dz,
    ]
}

/// A uniformly jittered point in a grid cell.
fn jitter(c: [f64; 4], rng: &mut Rng) -> [f64; 2] {
    [
        c[0] + (rng.f64() - 0.5) * c[2],
        c[1] + (rng.f64() - 0.5) * c[3],
    ]
}

const STREAM_POINT: u64 = 1 << 56;
const STREAM_SPOT: u64 = 2 << 56;
const STREAM_AREA: u64 = 3 << 56;

struct Lamp {
    pos: [f64; 3],
    colour: [f64; 3],
    /// Relative power.
    s: f64,
}

/// Point light `i` of `n`: half on a jittered grid under the ceiling, a quarter along the walls
/// (0.3 m off them), a quarter anywhere in the upper room.
fn point_light(seed: u64, i: usize, n: usize) -> Lamp {
    let mut rng = Rng::new(seed, STREAM_POINT | i as u64);
    let (colour, s) = colour_and_strength(&mut rng);
    let [rx, ry, rz] = ROOM;
    let pos = match i % 4 {
        0 | 1 => {
            let g = i / 4 * 2 + i % 4;
            let ng = n / 4 * 2 + (n % 4).min(2);
            let c = jitter(grid_cell(g, ng, [0.5, rx - 0.5], [0.5, rz - 0.5]), &mut rng);
            [c[0], rng.range(2.3, ry - 0.3), c[1]]
        }
        2 => {
            let y = rng.range(LOWEST_LIGHT, ry - 0.3);
            let t = rng.f64() * 2.0 * (rx + rz);
            let (a, b) = (0.3, 0.3 + (rng.f64() - 0.5) * 0.2);
            if t < rx {
                [t.clamp(a, rx - a), y, b]
            } else if t < 2.0 * rx {
                [(t - rx).clamp(a, rx - a), y, rz - b]
            } else if t < 2.0 * rx + rz {
                [b, y, (t - 2.0 * rx).clamp(a, rz - a)]
            } else {
                [rx - b, y, (t - 2.0 * rx - rz).clamp(a, rz - a)]
            }
        }
        _ => [
            rng.range(0.3, rx - 0.3),
            rng.range(LOWEST_LIGHT, ry - 0.3),
            rng.range(0.3, rz - 0.3),
        ],
    };
    Lamp { pos, colour, s }
}

struct Spot {
    lamp: Lamp,
    target: [f64; 3],
    cutoff: f64,
    beam: f64,
}

impl Spot {
    /// Solid-angle integral of Mitsuba's falloff (1 to `beam`, linear in angle to 0 at
    /// `cutoff`): power = intensity × this.
    fn solid_angle(&self) -> f64 {
        let (c, b) = (self.cutoff.to_radians(), self.beam.to_radians());
        2.0 * PI * (1.0 + (b.sin() - c.sin()) / (c - b))
    }
}

/// Spot `i` of `n`: on a jittered grid just below the ceiling, aimed down at a point up to
/// 1.2 m aside at floor-to-table height, cone 20–45°.
fn spot_light(seed: u64, i: usize, n: usize) -> Spot {
    let mut rng = Rng::new(seed, STREAM_SPOT | i as u64);
    let (colour, s) = colour_and_strength(&mut rng);
    let [rx, ry, rz] = ROOM;
    let c = jitter(grid_cell(i, n, [0.5, rx - 0.5], [0.5, rz - 0.5]), &mut rng);
    let pos = [c[0], rng.range(ry - 0.4, ry - 0.15), c[1]];
    let target = [
        (pos[0] + rng.range(-1.2, 1.2)).clamp(0.2, rx - 0.2),
        rng.range(0.0, 0.8),
        (pos[2] + rng.range(-1.2, 1.2)).clamp(0.2, rz - 0.2),
    ];
    let cutoff = rng.range(20.0, 45.0);
    let beam = cutoff * rng.range(0.5, 0.85);
    Spot {
        lamp: Lamp { pos, colour, s },
        target,
        cutoff,
        beam,
    }
}

struct Panel {
    lamp: Lamp,
    /// Half sizes along x and z.
    half: [f64; 2],
}

/// Area light `i` of `n`: a downward-facing rectangle 2 mm below the ceiling, on a jittered grid,
/// 28–40% of its cell on a side.
fn area_light(seed: u64, i: usize, n: usize) -> Panel {
    let mut rng = Rng::new(seed, STREAM_AREA | i as u64);
    let (colour, s) = colour_and_strength(&mut rng);
    let [rx, ry, rz] = ROOM;
    let [cx, cz, dx, dz] = grid_cell(i, n, [0.4, rx - 0.4], [0.4, rz - 0.4]);
    let hx = 0.2 * dx * rng.range(0.7, 1.0);
    let hz = 0.2 * dz * rng.range(0.7, 1.0);
    // Jitter the centre within its cell so that the panel never leaves it.
    let pos = [
        cx + rng.range(-1.0, 1.0) * (dx / 2.0 - hx),
        ry - 0.002,
        cz + rng.range(-1.0, 1.0) * (dz / 2.0 - hz),
    ];
    Panel {
        lamp: Lamp { pos, colour, s },
        half: [hx, hz],
    }
}

/// A furniture box: id, lower and upper corner, material, turn about y in degrees.
type BoxSpec = (String, [f64; 3], [f64; 3], &'static str, f64);

/// Writes the room as Mitsuba 3 XML.
pub fn write_room<W: Write>(w: W, opts: &RoomOptions) -> io::Result<RoomSummary> {
    opts.validate()
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e.to_string()))?;
    let mut w = Counting { inner: w, n: 0 };
    let (np, ns, na) = opts.counts();
    let n = opts.lights as f64;
    let seed = opts.seed;
    let window = matches!(opts.kind, LightKind::Mixed | LightKind::Sky);
    let sky = opts.kind == LightKind::Sky;

    // Pass 1: the normalisation of each kind's share of the power.
    let sum_p: f64 = (0..np).map(|i| point_light(seed, i, np).s).sum();
    let sum_s: f64 = (0..ns)
        .map(|i| {
            let s = spot_light(seed, i, ns);
            s.lamp.s * s.solid_angle()
        })
        .sum();
    let sum_a: f64 = (0..na).map(|i| area_light(seed, i, na).lamp.s).sum();
    // Power per unit of s (points, areas) or s·Ω (spots), each kind getting its count's share.
    let k_p = if np > 0 {
        TOTAL_POWER * np as f64 / n / sum_p
    } else {
        0.0
    };
    let k_s = if ns > 0 {
        TOTAL_POWER * ns as f64 / n / sum_s
    } else {
        0.0
    };
    let k_a = if na > 0 {
        TOTAL_POWER * na as f64 / n / sum_a
    } else {
        0.0
    };

    let mut sum = RoomSummary {
        point: np,
        spot: ns,
        area: na,
        directional: usize::from(opts.kind == LightKind::Mixed),
        ..Default::default()
    };
    let mut lights_desc = Vec::new();
    for (k, name) in [(np, "point"), (ns, "spot"), (na, "area")] {
        if k > 0 {
            lights_desc.push(format!("{k} {name}"));
        }
    }
    if opts.kind == LightKind::Mixed {
        lights_desc.push("1 directional (through a window in the right wall)".into());
    }
    if sky {
        lights_desc.push("an environment map (through windows in the left and right walls)".into());
    }
    write!(
        w,
        r#"<?xml version="1.0" encoding="utf-8"?>
<!--
  GENERATED by: lightcuts generate room, lights={lights} kind={kind} seed={seed} res={res} spp={spp}
  A furnished {rx} x {ry} x {rz} m room (y up) lit by {desc} emitters.
  Total emitted power of the {lights} lights: {power} W (luminance), independent of their number.
  Units: metres; point/spot intensity W/sr; area radiance W/(m^2 sr); directional irradiance W/m^2.
  Overridable: -D spp=.. -D res=.. -D max_depth=.. (max_depth 2 = direct light only).
-->
<scene version="3.0.0">
    <default name="max_depth" value="2"/>
    <default name="spp" value="{spp}"/>
    <default name="res" value="{res}"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="75"/>
        <transform name="to_world">
            <lookat origin="4, 1.7, 0.25" target="4, 1.1, 4" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <string name="pixel_format" value="rgb"/>
            <rfilter type="box"/>
        </film>
    </sensor>

"#,
        lights = opts.lights,
        kind = opts.kind.name(),
        res = opts.res,
        spp = opts.spp,
        rx = ROOM[0],
        ry = ROOM[1],
        rz = ROOM[2],
        desc = lights_desc.join(", "),
        power = F(TOTAL_POWER),
    )?;

    for (id, c) in [
        ("floor", [0.55, 0.42, 0.3]),
        ("wall", [0.75, 0.73, 0.68]),
        ("ceiling", [0.8, 0.8, 0.8]),
        ("back_wall", [0.45, 0.55, 0.65]),
        ("wood", [0.5, 0.3, 0.15]),
        ("fabric", [0.2, 0.35, 0.6]),
        ("cabinet", [0.8, 0.8, 0.75]),
        ("shelf", [0.35, 0.22, 0.12]),
        ("green", [0.15, 0.55, 0.2]),
        ("lamp", [0.8, 0.8, 0.8]),
    ] {
        writeln!(
            w,
            r#"    <bsdf type="twosided" id="mat_{id}">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="{}"/>
        </bsdf>
    </bsdf>"#,
            F3(c)
        )?;
    }
    w.write_all(
        br#"    <bsdf type="roughplastic" id="mat_glossy_red">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.15"/>
        <rgb name="diffuse_reflectance" value="0.7,0.12,0.1"/>
    </bsdf>
    <bsdf type="roughconductor" id="mat_metal">
        <string name="material" value="Al"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.25"/>
    </bsdf>

    <!-- Room: rectangles are [-1,1]^2 in xy with normal +z. -->
"#,
    )?;

    let [rx, ry, rz] = ROOM;
    let (hx, hy, hz) = (rx / 2.0, ry / 2.0, rz / 2.0);
    let mut rect = |w: &mut Counting<W>, id: &str, s: [f64; 2], rot: &str, t: [f64; 3], m: &str| {
        sum.shapes += 1;
        writeln!(
            w,
            r#"    <shape type="rectangle" id="{id}">
        <transform name="to_world">
            <scale x="{}" y="{}"/>{rot}
            <translate value="{}"/>
        </transform>
        <ref id="mat_{m}"/>
    </shape>"#,
            F(s[0]),
            F(s[1]),
            F3(t)
        )
    };
    let rot =
        |axis: &str, a: f64| format!("\n            <rotate {axis}=\"1\" angle=\"{}\"/>", F(a));
    rect(
        &mut w,
        "floor",
        [hx, hz],
        &rot("x", -90.0),
        [hx, 0.0, hz],
        "floor",
    )?;
    rect(
        &mut w,
        "ceiling",
        [hx, hz],
        &rot("x", 90.0),
        [hx, ry, hz],
        "ceiling",
    )?;
    rect(
        &mut w,
        "back",
        [hx, hy],
        &rot("y", 180.0),
        [hx, hy, rz],
        "back_wall",
    )?;
    rect(&mut w, "front", [hx, hy], "", [hx, hy, 0.0], "wall")?;
    // Side walls: the right one (x = rx, normal −x) has a window for `mixed` and `sky`, the
    // left one (x = 0, normal +x) for `sky`; a wall with a window is four panels around it.
    for (side, x, angle, open) in [("left", 0.0, 90.0, sky), ("right", rx, -90.0, window)] {
        if !open {
            rect(
                &mut w,
                side,
                [hz, hy],
                &rot("y", angle),
                [x, hy, hz],
                "wall",
            )?;
            continue;
        }
        let (wy, wz) = if sky {
            (SKY_WINDOW_Y, SKY_WINDOW_Z)
        } else {
            (WINDOW_Y, WINDOW_Z)
        };
        let panels = [
            ("below", [0.0, rz], [0.0, wy[0]]),
            ("above", [0.0, rz], [wy[1], ry]),
            ("front", [0.0, wz[0]], wy),
            ("back", [wz[1], rz], wy),
        ];
        for (part, z, y) in panels {
            rect(
                &mut w,
                &format!("{side}_{part}"),
                [(z[1] - z[0]) / 2.0, (y[1] - y[0]) / 2.0],
                &rot("y", angle),
                [x, (y[0] + y[1]) / 2.0, (z[0] + z[1]) / 2.0],
                "wall",
            )?;
        }
    }

    w.write_all(b"\n    <!-- Furniture: cubes are [-1,1]^3. -->\n")?;
    let mut boxes: Vec<BoxSpec> = vec![
        (
            "table_top".into(),
            [2.6, 0.72, 2.6],
            [4.4, 0.77, 3.6],
            "wood",
            0.0,
        ),
        (
            "sofa_seat".into(),
            [6.6, 0.0, 1.8],
            [7.5, 0.45, 4.0],
            "fabric",
            -8.0,
        ),
        (
            "sofa_back".into(),
            [7.5, 0.0, 1.8],
            [7.8, 0.95, 4.0],
            "fabric",
            -8.0,
        ),
        (
            "sofa_arm0".into(),
            [6.6, 0.0, 1.6],
            [7.8, 0.65, 1.8],
            "fabric",
            -8.0,
        ),
        (
            "sofa_arm1".into(),
            [6.6, 0.0, 4.0],
            [7.8, 0.65, 4.2],
            "fabric",
            -8.0,
        ),
        (
            "cabinet".into(),
            [0.2, 0.0, 1.5],
            [0.9, 1.1, 3.2],
            "cabinet",
            0.0,
        ),
        (
            "bookshelf".into(),
            [1.2, 0.0, 5.55],
            [3.4, 2.1, 5.95],
            "shelf",
            0.0,
        ),
        (
            "crate".into(),
            [5.0, 0.0, 4.6],
            [5.8, 0.8, 5.4],
            "metal",
            25.0,
        ),
    ];
    for (i, (x, z)) in [(2.7, 2.7), (4.3, 2.7), (2.7, 3.5), (4.3, 3.5)]
        .into_iter()
        .enumerate()
    {
        boxes.push((
            format!("table_leg{i}"),
            [x - 0.04, 0.0, z - 0.04],
            [x + 0.04, 0.72, z + 0.04],
            "wood",
            0.0,
        ));
    }
    for i in 0..4 {
        let y = 0.45 + 0.5 * i as f64;
        boxes.push((
            format!("shelf_board{i}"),
            [1.25, y, 5.3],
            [3.35, y + 0.03, 5.55],
            "shelf",
            0.0,
        ));
    }
    for (id, lo, hi, m, yrot) in &boxes {
        sum.shapes += 1;
        let c: [f64; 3] = std::array::from_fn(|k| (lo[k] + hi[k]) / 2.0);
        let h: [f64; 3] = std::array::from_fn(|k| (hi[k] - lo[k]) / 2.0);
        let r = if *yrot != 0.0 {
            rot("y", *yrot)
        } else {
            String::new()
        };
        writeln!(
            w,
            r#"    <shape type="cube" id="{id}">
        <transform name="to_world">
            <scale value="{}"/>{r}
            <translate value="{}"/>
        </transform>
        <ref id="mat_{m}"/>
    </shape>"#,
            F3(h),
            F3(c)
        )?;
    }
    for (id, c, r, m) in [
        ("ball_table", [3.2, 0.97, 3.1], 0.2, "glossy_red"),
        ("ball_floor", [5.4, 0.35, 2.2], 0.35, "green"),
    ] {
        sum.shapes += 1;
        writeln!(
            w,
            r#"    <shape type="sphere" id="{id}">
        <transform name="to_world">
            <scale value="{}"/>
            <translate value="{}"/>
        </transform>
        <ref id="mat_{m}"/>
    </shape>"#,
            F(r),
            F3(c)
        )?;
    }

    if np > 0 {
        writeln!(
            w,
            "\n    <!-- {np} point lights: half on a jittered grid under the ceiling, a quarter along the walls, a quarter at random; y >= {LOWEST_LIGHT} m. -->"
        )?;
        for i in 0..np {
            let l = point_light(seed, i, np);
            let p = k_p * l.s;
            sum.power += p;
            writeln!(
                w,
                r#"    <emitter type="point"><point name="position" value="{}"/><rgb name="intensity" value="{}"/></emitter>"#,
                F3(l.pos),
                S3(scale(l.colour, p / (4.0 * PI)))
            )?;
        }
    }
    if ns > 0 {
        writeln!(
            w,
            "\n    <!-- {ns} spot lights under the ceiling, aimed down; cones 20-45 degrees. -->"
        )?;
        for i in 0..ns {
            let s = spot_light(seed, i, ns);
            let p = k_s * s.lamp.s * s.solid_angle();
            sum.power += p;
            writeln!(
                w,
                r#"    <emitter type="spot"><transform name="to_world"><lookat origin="{}" target="{}" up="0,0,1"/></transform><rgb name="intensity" value="{}"/><float name="cutoff_angle" value="{}"/><float name="beam_width" value="{}"/></emitter>"#,
                F3(s.lamp.pos),
                F3(s.target),
                S3(scale(s.lamp.colour, k_s * s.lamp.s)),
                F(s.cutoff),
                F(s.beam)
            )?;
        }
    }
    if na > 0 {
        writeln!(
            w,
            "\n    <!-- {na} area lights: small rectangles 2 mm below the ceiling, facing down. -->"
        )?;
        for i in 0..na {
            let a = area_light(seed, i, na);
            let p = k_a * a.lamp.s;
            sum.power += p;
            let area = 4.0 * a.half[0] * a.half[1];
            writeln!(
                w,
                r#"    <shape type="rectangle"><transform name="to_world"><scale x="{}" y="{}"/><rotate x="1" angle="90"/><translate value="{}"/></transform><ref id="mat_lamp"/><emitter type="area"><rgb name="radiance" value="{}"/></emitter></shape>"#,
                S(a.half[0]),
                S(a.half[1]),
                F3(a.lamp.pos),
                S3(scale(a.lamp.colour, p / (PI * area)))
            )?;
        }
    }
    if let (true, Some(map)) = (sky, &opts.envmap) {
        writeln!(
            w,
            r#"
    <!-- The only light: this map, through the windows in the left and right walls. -->
    <default name="envmap" value="{}"/>
    <emitter type="envmap">
        <string name="filename" value="$envmap"/>
    </emitter>"#,
            xml_escape(map)
        )?;
    }
    if opts.kind == LightKind::Mixed {
        writeln!(
            w,
            r#"
    <!-- Sun through the window in the right wall (x = {rx}, y {}-{}, z {}-{}). -->
    <emitter type="directional">
        <vector name="direction" value="-1,-0.7,0.15"/>
        <rgb name="irradiance" value="{}"/>
    </emitter>"#,
            F(WINDOW_Y[0]),
            F(WINDOW_Y[1]),
            F(WINDOW_Z[0]),
            F(WINDOW_Z[1]),
            S3(scale([1.0, 0.93, 0.8], SUN_IRRADIANCE))
        )?;
    }
    w.write_all(b"</scene>\n")?;
    w.flush()?;
    sum.bytes = w.n;
    Ok(sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gen(opts: &RoomOptions) -> (String, RoomSummary) {
        let mut v = Vec::new();
        let s = write_room(&mut v, opts).unwrap();
        (String::from_utf8(v).unwrap(), s)
    }

    #[test]
    fn power_is_normalised_for_every_kind() {
        for kind in [
            LightKind::Point,
            LightKind::Spot,
            LightKind::Area,
            LightKind::Mixed,
        ] {
            for n in [1, 7, 500] {
                let (_, s) = gen(&RoomOptions {
                    lights: n,
                    kind,
                    ..Default::default()
                });
                assert!(
                    (s.power / TOTAL_POWER - 1.0).abs() < 1e-9,
                    "{kind:?} {n}: {}",
                    s.power
                );
                assert_eq!(s.point + s.spot + s.area, n);
            }
        }
    }

    #[test]
    fn sky_room_has_two_windows_and_only_the_environment() {
        let opts = RoomOptions {
            lights: 0,
            kind: LightKind::Sky,
            envmap: Some("/maps/a&b.exr".into()),
            ..Default::default()
        };
        let (xml, s) = gen(&opts);
        assert_eq!((s.point, s.spot, s.area, s.directional), (0, 0, 0, 0));
        assert!(xml.contains(r#"<default name="envmap" value="/maps/a&amp;b.exr"/>"#));
        assert_eq!(xml.matches(r#"<emitter type="envmap">"#).count(), 1);
        assert_eq!(xml.matches("<emitter").count(), 1);
        for side in ["left", "right"] {
            assert!(xml.contains(&format!(r#"id="{side}_below""#)), "{side}");
            assert!(!xml.contains(&format!(r#"id="{side}""#)), "{side}");
        }
        let no_map = RoomOptions {
            envmap: None,
            ..opts.clone()
        };
        assert!(no_map
            .validate()
            .unwrap_err()
            .to_string()
            .contains("--envmap"));
        let with_lights = RoomOptions { lights: 5, ..opts };
        assert!(with_lights
            .validate()
            .unwrap_err()
            .to_string()
            .contains("--lights"));
    }

    #[test]
    fn lights_stay_inside_the_room_and_above_the_furniture() {
        for n in [1, 3, 1000] {
            for i in 0..n {
                let p = point_light(5, i, n).pos;
                let s = spot_light(5, i, n).lamp.pos;
                let a = area_light(5, i, n);
                for q in [p, s] {
                    assert!(q[0] >= 0.19 && q[0] <= ROOM[0] - 0.19, "{q:?}");
                    assert!(q[1] >= LOWEST_LIGHT && q[1] <= ROOM[1] - 0.15, "{q:?}");
                    assert!(q[2] >= 0.19 && q[2] <= ROOM[2] - 0.19, "{q:?}");
                }
                let c = a.lamp.pos;
                assert!(c[0] - a.half[0] >= 0.4 - 1e-9 && c[0] + a.half[0] <= ROOM[0] - 0.4 + 1e-9);
                assert!(c[2] - a.half[1] >= 0.4 - 1e-9 && c[2] + a.half[1] <= ROOM[2] - 0.4 + 1e-9);
            }
        }
    }

    #[test]
    fn area_panels_do_not_overlap() {
        let n = 200;
        let panels: Vec<Panel> = (0..n).map(|i| area_light(3, i, n)).collect();
        for (i, a) in panels.iter().enumerate() {
            for b in &panels[i + 1..] {
                let sx = (a.lamp.pos[0] - b.lamp.pos[0]).abs() < a.half[0] + b.half[0];
                let sz = (a.lamp.pos[2] - b.lamp.pos[2]).abs() < a.half[1] + b.half[1];
                assert!(!(sx && sz), "overlap");
            }
        }
    }

    #[test]
    fn spot_solid_angle_matches_numeric_integral() {
        let s = spot_light(1, 0, 1);
        let (c, b) = (s.cutoff.to_radians(), s.beam.to_radians());
        let m = 100_000;
        let mut acc = 0.0;
        for k in 0..m {
            let t = (k as f64 + 0.5) / m as f64 * c;
            let f = if t < b { 1.0 } else { (c - t) / (c - b) };
            acc += f * t.sin() * c / m as f64;
        }
        assert!((2.0 * PI * acc / s.solid_angle() - 1.0).abs() < 1e-6);
    }
}

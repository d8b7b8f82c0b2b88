//! The render loop: tiles over a thread pool, each pixel seeded from its own index so that the
//! image is bitwise identical whatever the thread count; tiles merge into the film in order.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::color::Rgb;
use crate::error::{Error, Result};
use crate::film::{Film, Image, TileFilm};
use crate::integrators::mdlc::MdlcStats;
use crate::integrators::{trace_eye, EyeVertex, Integrator, Mdlc, SampleStats};
use crate::math::sampling::{hash64, rooks_for, stratum, Rng};
use crate::math::Vec2;
use crate::scene::Scene;
use crate::stats;

pub const TILE: usize = 16;

#[derive(Clone, Debug)]
pub struct RenderOptions {
    pub spp: u32,
    pub seed: u64,
    /// Worker threads; 0 = one per core.
    pub threads: usize,
}

/// Totals over a render, for the stats JSON.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct RenderStats {
    pub wall_seconds: f64,
    pub cpu_seconds: f64,
    pub pixels: u64,
    pub samples: u64,
    pub shadow_rays: u64,
    pub shading_points: u64,
    /// Multidimensional lightcuts (`render_pixels`): gather points, pairs, cut sizes, phases.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mdlc: Option<MdlcStats>,
    pub avg_cut_size: f64,
    pub max_cut_size: u64,
    pub frac_max_cut_hit: f64,
    pub threads: usize,
    /// Non-finite sample values replaced by 0 (should stay 0).
    pub nonfinite_samples: u64,
    /// Indirect light (VPLs), summed luminance over shading points, and the part the VPL
    /// distance clamp removed (unclamped − clamped; lightcuts: over the cut's representatives).
    pub indirect_luminance: f64,
    pub clamped_luminance: f64,
    /// clamped / (indirect + clamped): the share of the unclamped indirect light removed.
    pub clamped_fraction: f64,
}

pub struct RenderOutput {
    /// R, G, B plus per-pixel AOVs: `shadow_rays` and `cut_size` (means per eye sample),
    /// `max_cut_hit` (share of samples whose cut reached the maximum).
    pub image: Image,
    pub stats: RenderStats,
}

struct TileResult {
    film: TileFilm,
    /// The light seen directly, from its own eye samples (`FilmSpec::emission_samples`).
    emission: Option<TileFilm>,
    x0: usize,
    y0: usize,
    w: usize,
    h: usize,
    shadow_rays: Vec<f32>,
    cut_size: Vec<f32>,
    max_cut: Vec<f32>,
    stats: RenderStats,
    /// Raw sums over shading points, turned into averages once all tiles are in.
    cut_sum: u64,
    max_hits: u64,
}

/// Renders the scene's film window. `progress(done, total)` is called after each tile;
/// `cancel` stops at the next tile boundary (the result then holds only finished tiles).
pub fn render(
    scene: &Scene,
    integrator: &dyn Integrator,
    opts: &RenderOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<RenderOutput> {
    let (start, cpu0, pool, tiles) = begin(scene, opts)?;
    let (wx, wy, ww, wh) = scene.film.window();
    let film = Film::new(ww, wh, scene.film.filter);
    let threads = pool.current_num_threads();
    let spp = opts.spp.max(1);
    // Directly seen light from more eye samples than are shaded: a film of its own.
    let emission =
        (scene.film.emission_samples_at(spp) > spp).then(|| Film::new(ww, wh, scene.film.filter));
    let results = run_tiles(&pool, &tiles, progress, cancel, |tile| {
        let films = (&film, emission.as_ref());
        render_tile(scene, integrator, films, (wx, wy), tile, spp, opts.seed)
    });

    let mut film = film;
    let mut emission = emission;
    let n = ww * wh;
    let (mut shadow, mut cuts, mut maxcut) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
    let mut total = RenderStats {
        threads,
        ..Default::default()
    };
    let mut cut_sum = 0u64;
    let mut max_hits = 0u64;
    for r in results.iter().flatten() {
        film.merge(&r.film);
        if let (Some(e), Some(t)) = (emission.as_mut(), r.emission.as_ref()) {
            e.merge(t);
        }
        for y in 0..r.h {
            for x in 0..r.w {
                let i = (r.y0 + y) * ww + r.x0 + x;
                let j = y * r.w + x;
                shadow[i] = r.shadow_rays[j];
                cuts[i] = r.cut_size[j];
                maxcut[i] = r.max_cut[j];
            }
        }
        total.pixels += r.stats.pixels;
        total.samples += r.stats.samples;
        total.shadow_rays += r.stats.shadow_rays;
        total.shading_points += r.stats.shading_points;
        total.max_cut_size = total.max_cut_size.max(r.stats.max_cut_size);
        total.nonfinite_samples += r.stats.nonfinite_samples;
        total.indirect_luminance += r.stats.indirect_luminance;
        total.clamped_luminance += r.stats.clamped_luminance;
        cut_sum += r.cut_sum;
        max_hits += r.max_hits;
    }
    if total.shading_points > 0 {
        total.avg_cut_size = cut_sum as f64 / total.shading_points as f64;
        total.frac_max_cut_hit = max_hits as f64 / total.shading_points as f64;
    }
    let aovs = [
        ("shadow_rays", shadow),
        ("cut_size", cuts),
        ("max_cut_hit", maxcut),
    ];
    let mut image = film.develop();
    if let Some(e) = &emission {
        for (p, q) in image.iter_mut().zip(e.develop()) {
            *p += q;
        }
    }
    Ok(finish((ww, wh), &image, aovs, total, (start, cpu0)))
}

/// The output image (RGB and the AOV channels) and the totals, with what is derived from
/// the sums and the clocks filled in.
fn finish<const N: usize>(
    (ww, wh): (usize, usize),
    rgb: &[Rgb],
    aovs: [(&str, Vec<f32>); N],
    mut total: RenderStats,
    (start, cpu0): (Instant, f64),
) -> RenderOutput {
    let unclamped = total.indirect_luminance + total.clamped_luminance;
    if unclamped > 0.0 {
        total.clamped_fraction = total.clamped_luminance / unclamped;
    }
    let mut image = Image::from_rgb(ww, wh, rgb);
    for (name, data) in aovs {
        image.add_channel(name, data);
    }
    total.wall_seconds = start.elapsed().as_secs_f64();
    total.cpu_seconds = stats::cpu_seconds() - cpu0;
    RenderOutput {
        image,
        stats: total,
    }
}

/// The time instant of sample `s` of a pixel's `spp`: the samples are stratified over the
/// `instants` (each gets spp / instants of them when that divides), a stratum per sample,
/// rotated by `shift`.
fn instant(s: u32, spp: u32, shift: u32, instants: u32, rng: &mut Rng) -> u32 {
    if instants <= 1 {
        return 0;
    }
    let stratum = (s + shift) % spp;
    let u = (stratum as f64 + rng.next_f32() as f64) / spp as f64;
    ((u * instants as f64) as u32).min(instants - 1)
}

/// Eye sample `s` of `n` (`rooks` from [`rooks_for`]) at the pixel whose corner is `pixel`:
/// its film position, stratified over the pixel (a fresh draw decorrelates the lens sample),
/// and what its eye path found at its instant.
fn eye_sample(
    scene: &Scene,
    pixel: Vec2,
    (s, n, rooks): (u32, u32, &[u32]),
    time_shift: u32,
    rng: &mut Rng,
) -> (Vec2, EyeVertex) {
    let film_pos = pixel + stratum(s, n, rooks, rng.next_2d());
    let lens = rng.next_2d();
    let time = instant(s, n, time_shift, scene.instants(), rng);
    let (ray, t_max) = scene.camera.generate_ray_at(film_pos, lens, time);
    (film_pos, trace_eye(scene, ray, t_max, time, rng))
}

/// Mixed into a pixel's seed for its shading stream (see `render_tile`).
const SHADING_STREAM: u64 = 0x5eed_5a4d_e000_0001;

/// One tile's samples: `spp` shaded eye samples per pixel into `film`, and with an
/// `emission` film the directly seen light from its own `FilmSpec::emission_samples` eye
/// samples there instead (what the shaded samples saw of it is then left out).
fn render_tile(
    scene: &Scene,
    integrator: &dyn Integrator,
    (film, emission): (&Film, Option<&Film>),
    window_origin: (usize, usize),
    (tx, ty, tw, th): (usize, usize, usize, usize),
    spp: u32,
    seed: u64,
) -> TileResult {
    let mut tile = film.tile(tx, ty, tx + tw, ty + th);
    let mut emission_tile = emission.map(|e| e.tile(tx, ty, tx + tw, ty + th));
    let emission_spp = scene.film.emission_samples_at(spp);
    let mut st = RenderStats::default();
    let mut cut_sum = 0u64;
    let mut max_hits = 0u64;
    let mut aov_rays = vec![0f32; tw * th];
    let mut aov_cut = vec![0f32; tw * th];
    let mut aov_max = vec![0f32; tw * th];
    let seed_key = hash64(seed);
    for y in 0..th {
        for x in 0..tw {
            // Pixel coordinates on the full film, which is what the camera maps.
            let fx = window_origin.0 + tx + x;
            let fy = window_origin.1 + ty + y;
            let pixel_index = (fy * scene.film.width + fx) as u64;
            let mut rng = Rng::new(seed_key ^ hash64(pixel_index), pixel_index);
            // Shading draws (per-sample representatives) take their own stream, so that the
            // eye samples are the same whatever the integrator: lightcuts and brute force then
            // shade the same points, and their difference is the cut's error alone.
            let mut shade_rng =
                Rng::new(seed_key ^ hash64(pixel_index ^ SHADING_STREAM), pixel_index);
            let mut px = SampleStats::default();
            let mut pixel_max = 0u64;
            // Rotates the instants' strata per pixel, so that they do not follow the pixel's.
            let time_shift = if scene.instants() > 1 {
                rng.next_u32() % spp
            } else {
                0
            };
            let pixel = Vec2::new(fx as f32, fy as f32);
            let origin = Vec2::new(window_origin.0 as f32, window_origin.1 as f32);
            let rooks = rooks_for(spp, &mut rng);
            for s in 0..spp {
                let (film_pos, eye) =
                    eye_sample(scene, pixel, (s, spp, &rooks), time_shift, &mut rng);
                let mut value = if emission_tile.is_some() {
                    Rgb::ZERO
                } else {
                    eye.emitted
                };
                // Volume gather points are shaded like the surface point (their material is
                // the medium's phase function).
                for sp in eye.shading.iter().chain(&eye.volume) {
                    let mut ss = SampleStats::default();
                    value += sp.weight * integrator.shade(scene, sp, &mut shade_rng, &mut ss);
                    st.shading_points += 1;
                    st.indirect_luminance += ss.indirect as f64;
                    st.clamped_luminance += ss.clamped as f64;
                    cut_sum += ss.cut_size;
                    max_hits += ss.max_cut_hit as u64;
                    pixel_max = pixel_max.max(ss.cut_size);
                    px.shadow_rays += ss.shadow_rays;
                    px.cut_size += ss.cut_size;
                    if ss.max_cut_hit {
                        aov_max[y * tw + x] += 1.0;
                    }
                }
                if !value.is_finite() {
                    st.nonfinite_samples += 1;
                    value = Rgb::ZERO;
                }
                tile.add_sample(film_pos - origin, value);
            }
            if let Some(et) = emission_tile.as_mut() {
                // Stratified as the shaded samples are, on their own grid; eye rays only.
                let rooks = rooks_for(emission_spp, &mut rng);
                for s in 0..emission_spp {
                    let strata = (s, emission_spp, &rooks[..]);
                    let (film_pos, eye) = eye_sample(scene, pixel, strata, time_shift, &mut rng);
                    let mut value = eye.emitted;
                    if !value.is_finite() {
                        st.nonfinite_samples += 1;
                        value = Rgb::ZERO;
                    }
                    et.add_sample(film_pos - origin, value);
                }
            }
            let i = y * tw + x;
            aov_rays[i] = px.shadow_rays as f32 / spp as f32;
            aov_cut[i] = px.cut_size as f32 / spp as f32;
            aov_max[i] /= spp as f32;
            st.shadow_rays += px.shadow_rays;
            st.max_cut_size = st.max_cut_size.max(pixel_max);
            st.samples += spp as u64;
            st.pixels += 1;
        }
    }
    TileResult {
        film: tile,
        emission: emission_tile,
        x0: tx,
        y0: ty,
        w: tw,
        h: th,
        shadow_rays: aov_rays,
        cut_size: aov_cut,
        max_cut: aov_max,
        stats: st,
        cut_sum,
        max_hits,
    }
}

type Tile = (usize, usize, usize, usize);

/// Start of a render: wall clock, CPU seconds, the thread pool and the window's tiles.
fn begin(
    scene: &Scene,
    opts: &RenderOptions,
) -> Result<(Instant, f64, rayon::ThreadPool, Vec<Tile>)> {
    let (start, cpu0) = (Instant::now(), stats::cpu_seconds());
    let (_, _, ww, wh) = scene.film.window();
    Ok((start, cpu0, thread_pool(opts.threads)?, tiles(ww, wh)))
}

/// Runs `f` on every tile over the pool, calling `progress(done, total)` after each; tiles
/// not started when `cancel` is set give `None`.
fn run_tiles<T: Send>(
    pool: &rayon::ThreadPool,
    tiles: &[Tile],
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
    f: impl Fn(Tile) -> T + Sync,
) -> Vec<Option<T>> {
    let done = AtomicUsize::new(0);
    pool.install(|| {
        tiles
            .par_iter()
            .map(|&tile| {
                if cancel.load(Ordering::Relaxed) {
                    return None;
                }
                let r = f(tile);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, tiles.len());
                Some(r)
            })
            .collect()
    })
}

/// The window's tiles (x, y, width, height), row by row.
fn tiles(ww: usize, wh: usize) -> Vec<Tile> {
    let mut tiles = Vec::new();
    for ty in (0..wh).step_by(TILE) {
        for tx in (0..ww).step_by(TILE) {
            tiles.push((tx, ty, TILE.min(ww - tx), TILE.min(wh - ty)));
        }
    }
    tiles
}

fn thread_pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::Other(format!("cannot start the thread pool: {e}")))
}

/// One tile of a per-pixel render: values, AOVs and totals.
struct PixelTile {
    x0: usize,
    y0: usize,
    w: usize,
    rgb: Vec<Rgb>,
    shadow_rays: Vec<f32>,
    cut_size: Vec<f32>,
    max_cut: Vec<f32>,
    gather_points: Vec<f32>,
    stats: RenderStats,
    mdlc: MdlcStats,
}

/// Renders the film window pixel by pixel with Multidimensional Lightcuts: each pixel's
/// gather points, gather tree and product cut live only while that pixel is computed. The
/// pixel value is Σ strength ⊙ radiance (the filter is applied through the gather points'
/// strengths, not by splatting). AOVs per pixel: `shadow_rays`, `cut_size` (pair nodes),
/// `max_cut_hit` (0/1), `gather_points`. Same seeding as [`render`]: per pixel, whatever the
/// thread count.
pub fn render_pixels(
    scene: &Scene,
    mdlc: &Mdlc,
    opts: &RenderOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<RenderOutput> {
    if scene.film.filter.has_negative_lobes() {
        return Err(Error::Other(format!(
            "{}: --integrator {} needs a reconstruction filter without negative lobes (box, \
             tent, gaussian), not {:?}: its gather points' strengths must be positive; use \
             --rfilter or --integrator lightcuts",
            scene.source.display(),
            mdlc.name(),
            scene.film.filter
        )));
    }
    let (start, cpu0, pool, tiles) = begin(scene, opts)?;
    let (wx, wy, ww, wh) = scene.film.window();
    let threads = pool.current_num_threads();
    let spp = opts.spp.max(1);
    let seed_key = hash64(opts.seed);
    let results = run_tiles(&pool, &tiles, progress, cancel, |(tx, ty, tw, th)| {
        let mut t = PixelTile {
            x0: tx,
            y0: ty,
            w: tw,
            rgb: vec![Rgb::ZERO; tw * th],
            shadow_rays: vec![0.0; tw * th],
            cut_size: vec![0.0; tw * th],
            max_cut: vec![0.0; tw * th],
            gather_points: vec![0.0; tw * th],
            stats: RenderStats::default(),
            mdlc: MdlcStats::default(),
        };
        for y in 0..th {
            for x in 0..tw {
                let (fx, fy) = (wx + tx + x, wy + ty + y);
                let pixel_index = (fy * scene.film.width + fx) as u64;
                let mut rng = Rng::new(seed_key ^ hash64(pixel_index), pixel_index);
                let (mut value, ps) = mdlc.pixel(scene, fx, fy, spp, &mut rng);
                if !value.is_finite() {
                    t.stats.nonfinite_samples += 1;
                    value = Rgb::ZERO;
                }
                let i = y * tw + x;
                t.rgb[i] = value;
                t.shadow_rays[i] = ps.sample.shadow_rays as f32;
                t.cut_size[i] = ps.cut_size as f32;
                t.max_cut[i] = ps.max_cut_hit as u8 as f32;
                t.gather_points[i] = ps.gather_points as f32;
                t.stats.pixels += 1;
                t.stats.samples += spp as u64;
                t.stats.shadow_rays += ps.sample.shadow_rays;
                t.stats.shading_points += ps.gather_points;
                t.stats.max_cut_size = t.stats.max_cut_size.max(ps.cut_size);
                t.stats.indirect_luminance += ps.sample.indirect as f64;
                t.stats.clamped_luminance += ps.sample.clamped as f64;
                t.mdlc.add(&ps);
            }
        }
        t
    });
    let n = ww * wh;
    let mut rgb = vec![Rgb::ZERO; n];
    let mut aovs = [vec![0f32; n], vec![0f32; n], vec![0f32; n], vec![0f32; n]];
    let mut total = RenderStats {
        threads,
        ..Default::default()
    };
    let mut m = MdlcStats::default();
    for t in results.iter().flatten() {
        let tile_aovs = [&t.shadow_rays, &t.cut_size, &t.max_cut, &t.gather_points];
        for (j, v) in t.rgb.iter().enumerate() {
            let i = (t.y0 + j / t.w) * ww + t.x0 + j % t.w;
            rgb[i] = *v;
            for (a, src) in aovs.iter_mut().zip(tile_aovs) {
                a[i] = src[j];
            }
        }
        let s = &t.stats;
        total.pixels += s.pixels;
        total.samples += s.samples;
        total.shadow_rays += s.shadow_rays;
        total.shading_points += s.shading_points;
        total.max_cut_size = total.max_cut_size.max(s.max_cut_size);
        total.nonfinite_samples += s.nonfinite_samples;
        total.indirect_luminance += s.indirect_luminance;
        total.clamped_luminance += s.clamped_luminance;
        m.merge(&t.mdlc);
    }
    m.finish(total.pixels);
    total.avg_cut_size = m.avg_cut_size;
    total.frac_max_cut_hit = m.frac_max_cut_hit;
    total.mdlc = Some(m);
    let [shadow, cuts, maxcut, gathers] = aovs;
    let aovs = [
        ("shadow_rays", shadow),
        ("cut_size", cuts),
        ("max_cut_hit", maxcut),
        ("gather_points", gathers),
    ];
    Ok(finish((ww, wh), &rgb, aovs, total, (start, cpu0)))
}

//! Multidimensional Lightcuts (`--integrator mdlc`): each pixel from its gather points
//! ([`crate::gather`]) through one product cut over (gather tree × light trees); with `exact`
//! (`--integrator mdlc-brute`) the exact sum over every gather–light pair of the same gather
//! points instead, the reference the cut is measured against.

use std::time::Instant;

use super::{Brute, SampleStats};
use crate::color::Rgb;
use crate::cuts::{product_cut, ProductOptions};
use crate::gather::{emission, gather_points, GatherPoint, GatherTree};
use crate::integrators::bsdf_mis::bsdf_samples;
use crate::integrators::caustics::caustic_samples;
use crate::lights::PointLights;
use crate::lighttree::LightTrees;
use crate::math::sampling::Rng;
use crate::scene::Scene;

pub struct Mdlc<'a> {
    pub lights: &'a PointLights,
    pub trees: &'a LightTrees,
    pub options: ProductOptions,
    /// Sum every pair exactly (one shadow ray per gather point and light) instead of cutting.
    pub exact: bool,
    /// Lights present at each instant, for the pair counts: `present[k]` counting the VPLs at
    /// particle vertices ≤ k (behind delta bounces, with a bounded max_depth), the last entry
    /// all of them.
    present: Vec<Vec<u64>>,
}

/// What one pixel cost.
#[derive(Clone, Copy, Debug, Default)]
pub struct PixelStats {
    pub gather_points: u64,
    /// Gather–light pairs: gather points × lights present at their instants.
    pub pairs: u64,
    /// Pair nodes in the final cut (exact: the pairs).
    pub cut_size: u64,
    pub evaluated: u64,
    pub max_cut_hit: bool,
    pub sample: SampleStats,
    /// Thread seconds tracing eye paths, building the gather tree, cutting.
    pub trace_seconds: f64,
    pub tree_seconds: f64,
    pub cut_seconds: f64,
}

impl<'a> Mdlc<'a> {
    pub fn new(
        lights: &'a PointLights,
        trees: &'a LightTrees,
        options: ProductOptions,
        exact: bool,
    ) -> Self {
        Mdlc {
            lights,
            trees,
            options,
            exact,
            present: present_by_vertex(lights),
        }
    }

    pub fn name(&self) -> &'static str {
        if self.exact {
            "mdlc-brute"
        } else {
            "mdlc"
        }
    }

    /// The value of pixel (`fx`, `fy`) of the full film from `spp` eye samples.
    pub fn pixel(
        &self,
        scene: &Scene,
        fx: usize,
        fy: usize,
        spp: u32,
        rng: &mut Rng,
    ) -> (Rgb, PixelStats) {
        let mut st = PixelStats::default();
        let t0 = Instant::now();
        let gather = gather_points(scene, fx, fy, spp, rng);
        // The light seen directly: from more eye samples than gather points where asked.
        // (`FilmSpec::emission_samples`; at most `spp`: the gather points' own).
        let n = scene.film.emission_samples_at(spp);
        let mut value = if n > spp {
            emission(scene, fx, fy, n, rng)
        } else {
            gather.emitted
        };
        let t1 = Instant::now();
        st.trace_seconds = (t1 - t0).as_secs_f64();
        st.gather_points = gather.points.len() as u64;
        // A gather point's class: the index of its light counts, which also picks its trees
        // (`LightTrees::for_eye_vertex`; the last class is every light).
        let vertices = &self.lights.vpl_vertex;
        let last = self.present.len() - 1;
        let class = |g: &GatherPoint| vertices.deepest_at(g.sp.eye_vertex).min(last);
        st.pairs = gather
            .points
            .iter()
            .map(|g| {
                self.present[class(g)]
                    .get(g.sp.time as usize)
                    .copied()
                    .unwrap_or(0)
            })
            .sum();
        // The BSDF samples' share of area and environment lights at glossy gather points, beside the cut.
        // And the light that reaches them through delta surfaces (caustics), which no light
        // node holds.
        for g in &gather.points {
            let shared = bsdf_samples(scene, self.lights, &g.sp, rng, &mut st.sample);
            let caustic = caustic_samples(scene, &self.lights.caustics, &g.sp, rng, &mut st.sample);
            value += g.strength * (shared + caustic);
        }
        if self.exact {
            let brute = Brute {
                lights: self.lights,
            };
            for g in &gather.points {
                let mut ss = SampleStats::default();
                value += g.strength * brute.shade_points(scene, &g.sp, &mut ss);
                st.sample.shadow_rays += ss.shadow_rays;
                st.sample.indirect += ss.indirect * g.strength.luminance();
                st.sample.clamped += ss.clamped * g.strength.luminance();
            }
            st.cut_size = st.pairs;
            st.evaluated = st.pairs;
            st.cut_seconds = t1.elapsed().as_secs_f64();
            return (value, st);
        }
        let diagonal = scene.bounds.diagonal().length();
        // Gather points behind delta bounces may use fewer VPLs (a bounded max_depth): one cut
        // per class of points that share their light trees, nearly always one per pixel.
        // A stable sort: a pixel of one class keeps its points' order.
        let mut points = gather.points;
        points.sort_by_key(class);
        while let Some(c) = points.last().map(class) {
            let group = points.split_off(points.partition_point(|g| class(g) < c));
            let eye_vertex = group[0].sp.eye_vertex;
            let trees = self.trees.for_eye_vertex(self.lights, eye_vertex);
            let t_tree = Instant::now();
            let tree = GatherTree::build(group, &scene.bsdfs, diagonal);
            let t_cut = Instant::now();
            st.tree_seconds += (t_cut - t_tree).as_secs_f64();
            let r = product_cut(
                scene,
                self.lights,
                trees,
                &tree,
                &self.options,
                rng,
                &mut st.sample,
            );
            value += r.value;
            st.cut_size += r.size as u64;
            st.evaluated += r.evaluated as u64;
            st.max_cut_hit |= r.max_cut_hit;
            st.cut_seconds += t_cut.elapsed().as_secs_f64();
        }
        (value, st)
    }
}

/// [`Mdlc::present`]: per VPL depth limit k below the deepest VPL (only with a bounded
/// max_depth), then for all lights.
fn present_by_vertex(lights: &PointLights) -> Vec<Vec<u64>> {
    let limited = if lights.vpl_vertex.max_depth >= 0 {
        lights.vpl_vertex.deepest(lights)
    } else {
        0
    };
    (0..limited)
        .map(|k| lights.present_per_instant_within(k))
        .chain(std::iter::once(lights.present_per_instant()))
        .collect()
}

/// Totals of an mdlc render, for the stats JSON.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct MdlcStats {
    pub gather_points_per_pixel: f64,
    pub pairs_per_pixel: f64,
    /// Pair nodes in the final cut, per pixel.
    pub avg_cut_size: f64,
    /// Pair nodes evaluated (final cut and refined ones), per pixel.
    pub evaluated_per_pixel: f64,
    /// avg_cut_size / pairs_per_pixel.
    pub fraction_pairs_evaluated: f64,
    pub shadow_rays_per_pixel: f64,
    pub frac_max_cut_hit: f64,
    /// Thread seconds (summed over workers) per phase.
    pub trace_seconds: f64,
    pub gather_tree_seconds: f64,
    pub cut_seconds: f64,
}

impl MdlcStats {
    pub fn add(&mut self, p: &PixelStats) {
        self.gather_points_per_pixel += p.gather_points as f64;
        self.pairs_per_pixel += p.pairs as f64;
        self.avg_cut_size += p.cut_size as f64;
        self.evaluated_per_pixel += p.evaluated as f64;
        self.shadow_rays_per_pixel += p.sample.shadow_rays as f64;
        self.frac_max_cut_hit += p.max_cut_hit as u8 as f64;
        self.trace_seconds += p.trace_seconds;
        self.gather_tree_seconds += p.tree_seconds;
        self.cut_seconds += p.cut_seconds;
    }
    pub fn merge(&mut self, o: &MdlcStats) {
        self.gather_points_per_pixel += o.gather_points_per_pixel;
        self.pairs_per_pixel += o.pairs_per_pixel;
        self.avg_cut_size += o.avg_cut_size;
        self.evaluated_per_pixel += o.evaluated_per_pixel;
        self.shadow_rays_per_pixel += o.shadow_rays_per_pixel;
        self.frac_max_cut_hit += o.frac_max_cut_hit;
        self.trace_seconds += o.trace_seconds;
        self.gather_tree_seconds += o.gather_tree_seconds;
        self.cut_seconds += o.cut_seconds;
    }
    /// Sums (as [`add`](Self::add) and [`merge`](Self::merge) keep them) into per-pixel means.
    pub fn finish(&mut self, pixels: u64) {
        let n = pixels.max(1) as f64;
        self.gather_points_per_pixel /= n;
        self.pairs_per_pixel /= n;
        self.avg_cut_size /= n;
        self.evaluated_per_pixel /= n;
        self.shadow_rays_per_pixel /= n;
        self.frac_max_cut_hit /= n;
        if self.pairs_per_pixel > 0.0 {
            self.fraction_pairs_evaluated = self.avg_cut_size / self.pairs_per_pixel;
        }
    }
}

//! Lightcuts: the point lights summed through a cut of the light trees, with every cluster's
//! error bounded by `max_error` of the total.

use super::bsdf_mis::bsdf_samples;
use super::caustics::caustic_samples;
use super::{Integrator, SampleStats, ShadingPoint};
use crate::color::Rgb;
use crate::cuts::{lightcut, CutOptions};
use crate::lights::PointLights;
use crate::lighttree::LightTrees;
use crate::math::sampling::Rng;
use crate::scene::Scene;

pub struct Lightcuts<'a> {
    pub lights: &'a PointLights,
    pub trees: &'a LightTrees,
    pub options: CutOptions,
}

impl Integrator for Lightcuts<'_> {
    fn name(&self) -> &'static str {
        "lightcuts"
    }

    fn shade(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        rng: &mut Rng,
        stats: &mut SampleStats,
    ) -> Rgb {
        // The BSDF samples' share of area and environment lights (sharp glossy receivers) is part of the total
        // the cut's clusters are measured against.
        let shared = bsdf_samples(scene, self.lights, sp, rng, stats);
        // Light through delta surfaces, which no cluster holds (none in most scenes); drawn
        // before the cut, as brute force draws it, and not part of the cut's total (its
        // noise would move the threshold).
        let caustic = caustic_samples(scene, &self.lights.caustics, sp, rng, stats);
        let r = lightcut(
            scene,
            self.lights,
            self.trees,
            sp,
            &self.options,
            shared,
            rng,
            stats,
        );
        stats.cut_size += r.size as u64;
        stats.max_cut_hit |= r.max_cut_hit;
        r.value + shared + caustic
    }
}

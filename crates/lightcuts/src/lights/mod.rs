//! Point lights: every kind of illumination becomes lights of three types (Lightcuts §1):
//! omni (point and spot lights), oriented (area-light samples, later diffuse VPLs) and
//! directional (distant lights, later environment maps and sky), plus the VPLs particles leave
//! in media, omni lights shaped by a phase function ([`VolumeLight`]). They are plain data; the
//! integrators and light trees read them.

mod conversion;
pub mod emission;
pub mod environment;
mod omni_tint;
mod point_light;
mod volume_light;
pub mod vpl;

use crate::color::Rgb;
use crate::math::Vec3;

pub use conversion::{from_scene, LightOptions, DEFAULT_VPL_MIN_DISTANCE};
pub use omni_tint::{OmniTint, NO_TINT};
pub use point_light::{
    clamped_geometry, DirectionalLight, Geometry, Incident, OmniLight, OrientedLight,
};
pub use volume_light::{total_power as volume_power, VolumeLight};

/// All point lights of a scene, one list per type (each type gets its own light tree).
#[derive(Clone, Debug, Default)]
pub struct PointLights {
    pub omni: Vec<OmniLight>,
    pub oriented: Vec<OrientedLight>,
    pub directional: Vec<DirectionalLight>,
    /// Indirect light: VPLs (oriented lights from particle tracing, [`vpl`]), their own tree.
    pub indirect: Vec<OrientedLight>,
    /// Indirect light scattered in media: volume VPLs ([`VolumeLight`]), their own tree.
    pub volume: Vec<VolumeLight>,
    /// d² below which the VPLs' G is clamped (0: exact), surface and volume ones alike, see
    /// [`clamped_geometry`].
    pub indirect_min_dist2: f32,
    /// How many point lights came from each kind of emitter (for the stats).
    pub origins: Origins,
    /// The instant each light exists at, for scenes with motion (empty lists otherwise).
    pub times: LightTimes,
    /// The particle vertex of each VPL, which bounds the eye vertices it may light.
    pub vpl_vertex: VplVertices,
    /// Omni lights whose colour depends on direction (textured spots, projectors): each omni
    /// light's index into `omni_tints` ([`NO_TINT`] for the others; lights past the end of
    /// the list have none), a side array as `times` is.
    pub omni_tint_index: Vec<u32>,
    pub omni_tints: Vec<OmniTint>,
    /// What sharing area and environment lights with BSDF samples at sharp glossy receivers
    /// needs: the sample count and the densities the points were drawn with
    /// ([`crate::integrators::bsdf_mis`]).
    pub mis: crate::integrators::bsdf_mis::LightMis,
    /// How many directions each shading point samples for the light that reaches it through
    /// delta surfaces, which no point light gives ([`crate::integrators::caustics`]).
    pub caustics: crate::integrators::caustics::Caustics,
}

/// The particle vertex k of each VPL (1 = the first hit from an emitter), parallel to
/// `PointLights::indirect` and `::volume`, or empty (every VPL at vertex 1), and the
/// `max_depth` the VPLs were traced for. A VPL lights a point at eye vertex v only when
/// k + v + 1 ≤ max_depth ([`vpl::max_vertex_at`]).
#[derive(Clone, Debug)]
pub struct VplVertices {
    pub indirect: Vec<u16>,
    pub volume: Vec<u16>,
    /// −1 (the default): unbounded, every VPL lights every point.
    pub max_depth: i64,
}

impl Default for VplVertices {
    fn default() -> Self {
        VplVertices {
            indirect: Vec::new(),
            volume: Vec::new(),
            max_depth: -1,
        }
    }
}

impl VplVertices {
    /// The deepest particle vertex of the VPLs that may light a point at eye vertex
    /// `eye_vertex` (`usize::MAX`: all of them).
    #[inline]
    pub fn deepest_at(&self, eye_vertex: u16) -> usize {
        vpl::max_vertex_at(self.max_depth, eye_vertex)
    }
    /// Vertex of light `i` of a list with vertices `vertices`.
    #[inline]
    pub fn of(vertices: &[u16], i: usize) -> usize {
        vertices.get(i).map_or(1, |&k| usize::from(k))
    }
    /// The deepest vertex of any VPL (0 without VPLs).
    pub fn deepest(&self, lights: &PointLights) -> usize {
        let deepest = |v: &[u16], n: usize| {
            if n == 0 {
                0
            } else {
                v.iter().map(|&k| usize::from(k)).max().unwrap_or(1)
            }
        };
        deepest(&self.indirect, lights.indirect.len())
            .max(deepest(&self.volume, lights.volume.len()))
    }
}

/// [`LightTimes`] entry of a light present at every instant (of a static emitter).
pub const ALWAYS: u32 = u32::MAX;

/// Time instants of the point lights (motion blur), in side arrays so that the light structs
/// stay as they are and static scenes pay nothing. Each list is either empty (every light of
/// that type is present at every instant) or parallel to its light list, holding the one
/// instant a light of a moving emitter exists at, or [`ALWAYS`].
#[derive(Clone, Debug, Default)]
pub struct LightTimes {
    /// Number of instants (0 or 1: no motion).
    pub instants: u32,
    pub omni: Vec<u32>,
    pub oriented: Vec<u32>,
    pub directional: Vec<u32>,
    pub indirect: Vec<u32>,
    pub volume: Vec<u32>,
}

impl LightTimes {
    /// True when light `i` of a list with instants `times` shines at instant `time`.
    #[inline]
    pub fn present(times: &[u32], i: usize, time: u32) -> bool {
        times.get(i).is_none_or(|&t| t == ALWAYS || t == time)
    }
    /// Appends to `times` the instant `time` for lights up to `len`, for a scene with motion.
    pub fn tag(times: &mut Vec<u32>, len: usize, time: u32) {
        times.resize(len, time);
    }
    pub fn bytes(&self) -> usize {
        4 * (self.omni.capacity()
            + self.oriented.capacity()
            + self.directional.capacity()
            + self.indirect.capacity()
            + self.volume.capacity())
    }
}

/// Point-light counts by the emitter they came from (the types above mix them: directional
/// lights come from `directional` emitters, the sun, environment maps and the sky).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Origins {
    pub point: usize,
    pub spot: usize,
    pub area: usize,
    pub directional: usize,
    pub env: usize,
    pub sun: usize,
    pub sky: usize,
    pub indirect: usize,
    /// Volume VPLs (particles scattered in media).
    pub volume: usize,
}

impl PointLights {
    /// The factor in [0, 1] per channel omni light `i` has towards `x`: for a textured spot or
    /// a projector its intensity that way over the bound its `intensity` carries
    /// ([`OmniTint`]); 1 for the others.
    #[inline]
    pub fn omni_tint(&self, i: usize, x: Vec3) -> Rgb {
        match self.omni_tint_index.get(i) {
            Some(&t) if t != NO_TINT => {
                self.omni_tints[t as usize].tint((x - self.omni[i].position).normalize_or_zero())
            }
            _ => Rgb::ONE,
        }
    }
    /// How many lights are present at each instant (index = instant; one entry without
    /// motion): the lights a receiver at that instant pairs with.
    pub fn present_per_instant(&self) -> Vec<u64> {
        self.present_per_instant_within(usize::MAX)
    }
    /// [`present_per_instant`](Self::present_per_instant) counting only the VPLs at particle
    /// vertices ≤ `deepest` (what a point behind delta bounces pairs with,
    /// [`VplVertices::deepest_at`]).
    pub fn present_per_instant_within(&self, deepest: usize) -> Vec<u64> {
        let t = &self.times;
        let n = t.instants.max(1) as usize;
        let mut counts = vec![0u64; n];
        let mut always = 0u64;
        let (kv, vv) = (&self.vpl_vertex.indirect[..], &self.vpl_vertex.volume[..]);
        for (times, len, vertices) in [
            (&t.omni, self.omni.len(), None),
            (&t.oriented, self.oriented.len(), None),
            (&t.directional, self.directional.len(), None),
            (&t.indirect, self.indirect.len(), Some(kv)),
            (&t.volume, self.volume.len(), Some(vv)),
        ] {
            for i in 0..len {
                if vertices.is_some_and(|v| VplVertices::of(v, i) > deepest) {
                    continue;
                }
                let k = times.get(i).copied().unwrap_or(ALWAYS);
                match counts.get_mut(k as usize) {
                    Some(c) if k != ALWAYS => *c += 1,
                    _ => always += 1,
                }
            }
        }
        counts.iter_mut().for_each(|c| *c += always);
        counts
    }
    pub fn len(&self) -> usize {
        self.omni.len()
            + self.oriented.len()
            + self.directional.len()
            + self.indirect.len()
            + self.volume.len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Memory held by the light lists.
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        self.omni.capacity() * size_of::<OmniLight>()
            + self.oriented.capacity() * size_of::<OrientedLight>()
            + self.directional.capacity() * size_of::<DirectionalLight>()
            + self.indirect.capacity() * size_of::<OrientedLight>()
            + self.volume.capacity() * size_of::<VolumeLight>()
            + self.times.bytes()
            + (self.vpl_vertex.indirect.capacity() + self.vpl_vertex.volume.capacity()) * 2
            + self.omni_tint_index.capacity() * 4
            + self.omni_tints.capacity() * size_of::<OmniTint>()
    }
}

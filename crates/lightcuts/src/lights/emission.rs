//! Emission sampling: where particle paths (for indirect-light VPLs, [`super::vpl`]) start.
//!
//! Every emitter that can start particles implements [`EmissionSampler`]: a power, to choose
//! between emitters, and a sampled ray carrying its flux. Environment and sun/sky emitters
//! plug in by implementing the trait (their rays start from [`distant_origin`], the disk
//! covering the scene that directional sources shoot from) and adding an arm to [`sources`].
//! Distant emitters need nothing more: their directional point lights become beams.

use std::borrow::Cow;
use std::f32::consts::PI;

use super::DirectionalLight;
use crate::color::Rgb;
use crate::emitters::{AreaEmitter, Emitter, PointEmitter, ProjectorEmitter, SpotEmitter};
use crate::math::sampling::{square_to_cosine_hemisphere, square_to_disk, square_to_uniform_cone};
use crate::math::{offset_origin, Bounds3, Frame, Transform, Vec2, Vec3};
use crate::scene::Scene;
use crate::shapes::{AreaSampler, SurfacePoint, TriangleMesh};

/// One emitted particle: a ray (unit direction) and the flux it carries, radiance · cos over
/// the pdf of (position, direction), so that its expectation is the emitter's power.
#[derive(Clone, Copy, Debug)]
pub struct EmissionRay {
    pub origin: Vec3,
    pub dir: Vec3,
    pub flux: Rgb,
}

/// An emitter that can start particle paths.
pub trait EmissionSampler: Sync {
    /// Total emitted power (RGB, watts): emitters are chosen ∝ its luminance.
    fn power(&self) -> Rgb;
    /// A particle from two uniform 2-D samples; `None` where the sample carries nothing.
    fn sample(&self, u_pos: Vec2, u_dir: Vec2) -> Option<EmissionRay>;
}

/// The particle sources of a scene, one per emitter that emits. Distant light (`directional`
/// emitters, the sun, environment maps and the sky) comes in as the directional point lights
/// it was already converted to, each a parallel beam: the indirect light then starts from the
/// same discretisation as the direct light.
pub fn sources<'a>(
    scene: &'a Scene,
    distant: &[DirectionalLight],
) -> Vec<Box<dyn EmissionSampler + 'a>> {
    sources_at(scene, distant, 0)
}

/// [`sources`] with the emitters and shapes of time instant `time` (`distant`: the
/// directional lights present then).
pub fn sources_at<'a>(
    scene: &'a Scene,
    distant: &[DirectionalLight],
    time: u32,
) -> Vec<Box<dyn EmissionSampler + 'a>> {
    let mut out: Vec<Box<dyn EmissionSampler>> = Vec::new();
    for i in 0..scene.emitters.len() {
        match scene.emitter_at(i, time) {
            Emitter::Area(a) => {
                if let Some(s) = AreaSource::new(scene.mesh_at(a.shape, time), a) {
                    out.push(Box::new(s));
                }
            }
            Emitter::Point(p) => out.push(Box::new(PointSource(p))),
            Emitter::Spot(s) => out.push(Box::new(SpotSource::new(s))),
            Emitter::Projector(p) => out.push(Box::new(ProjectorSource(p))),
            Emitter::Directional(_) | Emitter::SunSky(_) | Emitter::Environment(_) => {}
        }
    }
    for l in distant {
        out.push(Box::new(DistantSource {
            direction: l.direction,
            irradiance: l.intensity,
            bounds: scene.bounds,
        }));
    }
    out.retain(|s| s.power().luminance() > 0.0 && s.power().is_finite());
    out
}

/// A uniform point on the disk, perpendicular to `dir`, that covers the scene's bounding
/// sphere, placed upstream of it: rays from it along `dir` reach every point of the scene
/// from that direction. Returns the point and the disk's area (the pdf's inverse).
pub fn distant_origin(bounds: &Bounds3, dir: Vec3, u: Vec2) -> (Vec3, f32) {
    let center = bounds.center();
    let radius = (0.5 * bounds.diagonal().length()).max(1e-3);
    let frame = Frame::from_normal(dir);
    let d = square_to_disk(u) * radius;
    // A little beyond the sphere so that the disk never cuts geometry.
    let origin = center - dir * (1.01 * radius) + frame.s * d.x + frame.t * d.y;
    (origin, PI * radius * radius)
}

/// Uniform direction on the unit sphere.
fn square_to_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// An area emitter: position uniform by area, direction cosine-weighted about the front
/// normal (Mitsuba's area lights emit from the front only): flux = L_e(uv) · π · A.
struct AreaSource<'a> {
    /// Borrowed from the scene, or made for the instant (a moving shape kept in object space).
    mesh: Cow<'a, TriangleMesh>,
    emitter: &'a AreaEmitter,
    sampler: AreaSampler,
    area: f32,
}

impl<'a> AreaSource<'a> {
    fn new(mesh: Cow<'a, TriangleMesh>, emitter: &'a AreaEmitter) -> Option<Self> {
        let sampler = AreaSampler::new(&mesh)?;
        let area = sampler.total_area() as f32;
        Some(AreaSource {
            mesh,
            emitter,
            sampler,
            area,
        })
    }
}

impl EmissionSampler for AreaSource<'_> {
    fn power(&self) -> Rgb {
        self.emitter.radiance.mean() * (PI * self.area)
    }
    fn sample(&self, u_pos: Vec2, u_dir: Vec2) -> Option<EmissionRay> {
        let mesh = &*self.mesh;
        let SurfacePoint {
            triangle: t,
            b1,
            b2,
            position: p,
        } = self.sampler.sample(mesh, u_pos.x as f64, u_pos.y);
        let n = mesh.face_normal(t).try_normalize()?;
        let radiance = self.emitter.radiance.eval(mesh.uv(t, b1, b2));
        if radiance.is_black() {
            return None;
        }
        let dir = Frame::from_normal(n)
            .to_world(square_to_cosine_hemisphere(u_dir))
            .try_normalize()?;
        Some(EmissionRay {
            origin: offset_origin(p, n, dir),
            dir,
            flux: radiance * (PI * self.area),
        })
    }
}

/// An isotropic point light: uniform directions, flux = 4π I.
struct PointSource<'a>(&'a PointEmitter);

impl EmissionSampler for PointSource<'_> {
    fn power(&self) -> Rgb {
        self.0.intensity * (4.0 * PI)
    }
    fn sample(&self, _u_pos: Vec2, u_dir: Vec2) -> Option<EmissionRay> {
        Some(EmissionRay {
            origin: self.0.position,
            dir: square_to_sphere(u_dir),
            flux: self.power(),
        })
    }
}

/// A spot light: directions uniform in its cutoff cone (solid angle Ω = 2π(1 − cos θ_c)),
/// flux = I · texture · falloff · Ω; `power` is the bound I · max texture · Ω, which is only
/// used to choose.
struct SpotSource<'a> {
    spot: &'a SpotEmitter,
    /// World to the spot's frame, for its texture (`None` without one).
    to_local: Option<Transform>,
}

impl<'a> SpotSource<'a> {
    fn new(spot: &'a SpotEmitter) -> Self {
        let to_local = spot.texture.as_ref().map(|_| spot.to_world.inverse());
        SpotSource { spot, to_local }
    }
    fn solid_angle(&self) -> f32 {
        2.0 * PI * (1.0 - self.spot.profile.cos_cutoff)
    }
}

impl EmissionSampler for SpotSource<'_> {
    fn power(&self) -> Rgb {
        let max = self.spot.texture.as_ref().map_or(Rgb::ONE, |t| t.max());
        self.spot.intensity * max * self.solid_angle()
    }
    fn sample(&self, _u_pos: Vec2, u_dir: Vec2) -> Option<EmissionRay> {
        let axis = self.spot.axis().try_normalize()?;
        let local = square_to_uniform_cone(u_dir, self.spot.profile.cos_cutoff);
        let falloff = self.spot.profile.falloff(local.z);
        if !(falloff > 0.0) {
            return None;
        }
        let dir = Frame::from_normal(axis).to_world(local).try_normalize()?;
        let texture = self
            .to_local
            .map_or(Rgb::ONE, |t| self.spot.texture_at(t.vector(dir)));
        Some(EmissionRay {
            origin: self.spot.position(),
            dir,
            flux: self.spot.intensity * texture * (falloff * self.solid_angle()),
        })
    }
}

/// A projector: directions uniform in the cone around its frustum (Ω = 2π(1 − cos θ_corner)),
/// flux = I(ω) · Ω; `power` is the bound max I · Ω.
struct ProjectorSource<'a>(&'a ProjectorEmitter);

impl ProjectorSource<'_> {
    fn solid_angle(&self) -> f32 {
        2.0 * PI * (1.0 - self.0.cos_corner())
    }
}

impl EmissionSampler for ProjectorSource<'_> {
    fn power(&self) -> Rgb {
        self.0.max_intensity() * self.solid_angle()
    }
    fn sample(&self, _u_pos: Vec2, u_dir: Vec2) -> Option<EmissionRay> {
        let local = square_to_uniform_cone(u_dir, self.0.cos_corner());
        let flux = self.0.intensity_towards(local) * self.solid_angle();
        if flux.is_black() {
            return None;
        }
        Some(EmissionRay {
            origin: self.0.position(),
            dir: self.0.to_world.vector(local).try_normalize()?,
            flux,
        })
    }
}

/// A directional light (a `directional` emitter, or one of the sun's): parallel rays from
/// [`distant_origin`], flux = E · disk area.
struct DistantSource {
    /// Where the light travels.
    direction: Vec3,
    irradiance: Rgb,
    bounds: Bounds3,
}

impl EmissionSampler for DistantSource {
    fn power(&self) -> Rgb {
        let (_, area) = distant_origin(&self.bounds, Vec3::Z, Vec2::ZERO);
        self.irradiance * area
    }
    fn sample(&self, u_pos: Vec2, _u_dir: Vec2) -> Option<EmissionRay> {
        let dir = self.direction.try_normalize()?;
        let (origin, area) = distant_origin(&self.bounds, dir, u_pos);
        Some(EmissionRay {
            origin,
            dir,
            flux: self.irradiance * area,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Rng;

    #[test]
    fn distant_disk_covers_the_scene_and_starts_outside_it() {
        let b = Bounds3 {
            min: Vec3::new(-1.0, 0.0, 2.0),
            max: Vec3::new(3.0, 1.0, 4.0),
        };
        let dir = Vec3::new(0.3, -1.0, 0.2).normalize();
        let radius = 0.5 * b.diagonal().length();
        let mut rng = Rng::new(3, 0);
        for _ in 0..1000 {
            let (o, area) = distant_origin(&b, dir, rng.next_2d());
            assert!((area - PI * radius * radius).abs() < 1e-3 * area);
            // Upstream of the bounding sphere, within the disk's radius of the axis.
            let rel = o - b.center();
            assert!(rel.dot(dir) < -radius);
            assert!((rel - dir * rel.dot(dir)).length() <= radius * 1.0001);
        }
    }

    #[test]
    fn sphere_directions_are_unit_and_balanced() {
        let mut rng = Rng::new(5, 0);
        let mut mean = Vec3::ZERO;
        for _ in 0..20_000 {
            let v = square_to_sphere(rng.next_2d());
            assert!((v.length() - 1.0).abs() < 1e-5);
            mean += v;
        }
        assert!((mean / 20_000.0).length() < 0.02);
    }
}

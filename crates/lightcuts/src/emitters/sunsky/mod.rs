//! Sun and sky: Mitsuba 3's `sunsky` and Mitsuba 0.6's `sun`, `sky` and `sunsky`.
//!
//! **Sky model: Preetham et al. 1999** ([`preetham`]), not the Hosek–Wilkie 2012 model that
//! Mitsuba 3 (and 0.6) use. What differs from Mitsuba 3:
//! - the sky's angular shape and colour follow Preetham's Perez fits; Hosek–Wilkie is brighter
//!   near the horizon and around the sun at high turbidity, and has a ground-albedo term, which
//!   Preetham lacks (`albedo` is accepted and ignored with a warning);
//! - turbidity below 2 (outside Preetham's fit; Mitsuba accepts [1, 10]) is raised to 2;
//! - the sun's radiance is Preetham's transmittance (Rayleigh + aerosol, no ozone/water/gas
//!   bands) applied to a 5772 K black body, a uniform disk (Mitsuba's default too; its
//!   `complex_sun` limb darkening is not modelled);
//! - measured against Mitsuba 3.9.1's `sunsky` by `scripts/sky_compare.py --elevations
//!   5,10,30,60,85` (T = 3, sun due south, 256×129 lat-long grid): our sky is brighter, its
//!   horizontal irradiance 1.72, 1.51, 1.54, 1.66, 1.77 × Mitsuba's at sun elevations 5°, 10°,
//!   30°, 60°, 85° (mean |ΔL|/L over the sky 0.54–0.71; Preetham's zenith luminance is known to
//!   be high: Zotti, Wilkie, Purgathofer 2007); our sun's irradiance is within 8% of Mitsuba's
//!   above 30° elevation, but 0.4–0.6 × at 5°–10° (Preetham's aerosol extinction at air mass ≈ 10).
//!
//! What is the same: the sun's position from date, time and place (the PSA algorithm,
//! [`sun_position`], checked against Mitsuba's values), the sky frame (+Z up, +X south, +Y west
//! under `to_world`; Mitsuba 0.6's is +Y up, reproduced for the 0.6 forms), `sun_direction` in
//! world space, `sun_aperture` keeping the sun's irradiance fixed, the scales, and no sun or sky
//! at all while the sun is below the horizon.
//!
//! Lights: the sun becomes [`SUN_LIGHTS`] directional lights spread over its disk
//! ([`SunSky::sun_lights`]); the sky is exported as a lat-long radiance image in Mitsuba's
//! `envmap` convention ([`SunSky::sky_latlong`], [`latlong`]) to become directional lights as
//! an environment map does.

pub mod latlong;
pub mod preetham;
pub mod sun_position;

use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::lights::DirectionalLight;
use crate::math::{Frame, Mat3, Mat4, Transform, Vec3};
use crate::scene_description::Plugin;
use crate::textures::Image;
use preetham::PreethamSky;
pub use sun_position::{DateTime, Location};

/// Mitsuba's sun aperture (full angle, degrees): the Sun's mean apparent diameter.
pub const SUN_APERTURE_DEG: f64 = 0.5358;
/// Directional lights the sun becomes: a few, so that shadow edges get the disk's penumbra.
pub const SUN_LIGHTS: usize = 8;
/// Preetham's fit does not extend below this turbidity.
const MIN_TURBIDITY: f64 = 2.0;

/// Where the sun is.
#[derive(Clone, Copy, Debug)]
pub enum SunPosition {
    /// World-space direction towards the sun.
    Direction(Vec3),
    /// From a date and place (PSA algorithm).
    Time(DateTime, Location),
}

/// Everything that defines a sun and sky, whichever way it was given.
#[derive(Clone, Copy, Debug)]
pub struct SunSkyParams {
    pub turbidity: f64,
    pub sun_scale: f64,
    pub sky_scale: f64,
    /// Full angle of the sun's disk, degrees; its irradiance does not depend on it.
    pub sun_aperture_deg: f64,
    pub sun: SunPosition,
    /// Sky frame (+Z up) → world.
    pub to_world: Transform,
}

impl Default for SunSkyParams {
    fn default() -> Self {
        SunSkyParams {
            turbidity: 3.0,
            sun_scale: 1.0,
            sky_scale: 1.0,
            sun_aperture_deg: SUN_APERTURE_DEG,
            sun: SunPosition::Time(DateTime::default(), Location::default()),
            to_world: Transform::IDENTITY,
        }
    }
}

/// The sun seen from the ground.
#[derive(Clone, Copy, Debug)]
pub struct Sun {
    /// World-space unit direction towards the sun's centre.
    pub direction: Vec3,
    /// Half the disk's angular diameter, radians.
    pub angular_radius: f64,
    /// Uniform radiance over the disk.
    pub radiance: Rgb,
    /// Irradiance on a surface facing the sun: radiance × the disk's solid angle.
    pub irradiance: Rgb,
}

/// Width of the lat-long grid the sky is sampled on for rendering.
pub const SKY_WIDTH: u32 = 512;

#[derive(Clone, Debug)]
pub struct SunSky {
    params: SunSkyParams,
    /// Unit direction towards the sun in the sky frame.
    sun_local: Vec3,
    /// `None` while the sun is below the horizon.
    sky: Option<PreethamSky>,
}

/// Mitsuba 0.6's sky frame in terms of Mitsuba 3's: 0.6 puts the zenith on +Y and the sun at
/// (sin φ sin θ, cos θ, −cos φ sin θ) for azimuth φ from north (its `toSphere` in `sun.h`, with
/// the PSA azimuth not shifted by π), i.e. 3's (x, y, z) ↦ (−y, z, x).
fn legacy_frame() -> Transform {
    Transform::new(Mat4::from_mat3(Mat3::from_cols(Vec3::Z, -Vec3::X, Vec3::Y)))
}

/// Parameters that only Mitsuba 0.6's `sunsky` has (after the camelCase → snake_case upgrade).
const LEGACY_ONLY: &[&str] = &["sun_radius_scale", "extend", "stretch", "resolution"];

impl SunSky {
    /// Errors name the offending parameter; turbidity is clamped to [2, 10].
    pub fn new(params: SunSkyParams) -> std::result::Result<SunSky, String> {
        let p = params;
        if !(1.0..=10.0).contains(&p.turbidity) {
            return Err(format!("turbidity {} is outside [1, 10]", p.turbidity));
        }
        if !(p.sun_scale >= 0.0 && p.sun_scale.is_finite()) {
            return Err(format!("sun_scale {} must be finite and ≥ 0", p.sun_scale));
        }
        if !(p.sky_scale >= 0.0 && p.sky_scale.is_finite()) {
            return Err(format!("sky_scale {} must be finite and ≥ 0", p.sky_scale));
        }
        if !(p.sun_aperture_deg > 0.0 && p.sun_aperture_deg < 180.0) {
            return Err(format!(
                "sun_aperture {} must be in ]0, 180[ degrees",
                p.sun_aperture_deg
            ));
        }
        let sun_local = match p.sun {
            SunPosition::Direction(d) => p.to_world.inverse().vector(d),
            SunPosition::Time(t, loc) => {
                if !(1..=12).contains(&t.month) || !(1..=31).contains(&t.day) {
                    return Err(format!(
                        "date {}-{}-{} is not a valid date",
                        t.year, t.month, t.day
                    ));
                }
                if !(-90.0..=90.0).contains(&loc.latitude) || !loc.longitude.is_finite() {
                    return Err(format!(
                        "latitude {} / longitude {} out of range",
                        loc.latitude, loc.longitude
                    ));
                }
                if !(t.hour.is_finite()
                    && t.minute.is_finite()
                    && t.second.is_finite()
                    && loc.timezone.is_finite())
                {
                    return Err("time and timezone must be finite".into());
                }
                sun_position::sun_direction(&t, &loc)
            }
        };
        let sun_local = sun_local
            .try_normalize()
            .ok_or_else(|| "sun_direction has zero length".to_string())?;
        let sun_zenith = (sun_local.z as f64).clamp(-1.0, 1.0).acos();
        let turbidity = p.turbidity.max(MIN_TURBIDITY);
        let sky = (sun_local.z >= 0.0).then(|| PreethamSky::new(turbidity, sun_zenith));
        Ok(SunSky {
            params: SunSkyParams { turbidity, ..p },
            sun_local,
            sky,
        })
    }

    /// Mitsuba 3 `sunsky`, or Mitsuba 0.6 `sun`, `sky`, `sunsky` (names already snake_case).
    pub fn from_plugin(p: &Plugin, diag: &Diagnostics) -> Result<SunSky> {
        let kind = p.kind.as_str();
        let legacy = kind != "sunsky" || LEGACY_ONLY.iter().any(|n| p.has(n));
        let mut params = SunSkyParams {
            turbidity: p.float("turbidity", 3.0)? as f64,
            ..Default::default()
        };
        if params.turbidity < MIN_TURBIDITY && params.turbidity >= 1.0 {
            diag.warn_at(
                &p.loc,
                format!(
                    "{}: turbidity {} is below the Preetham sky model's range; using {MIN_TURBIDITY}",
                    p.describe(),
                    params.turbidity
                ),
            )?;
        }
        (params.sun_scale, params.sky_scale) = match kind {
            "sun" => (p.float("scale", 1.0)? as f64, 0.0),
            "sky" => (0.0, p.float("scale", 1.0)? as f64),
            _ => (
                p.float("sun_scale", 1.0)? as f64,
                p.float("sky_scale", 1.0)? as f64,
            ),
        };
        params.sun_aperture_deg = if legacy {
            SUN_APERTURE_DEG * p.float("sun_radius_scale", 1.0)? as f64
        } else {
            p.float("sun_aperture", SUN_APERTURE_DEG as f32)? as f64
        };
        params.sun = match p.vector_opt("sun_direction")? {
            Some(d) => SunPosition::Direction(d),
            None => {
                let d = DateTime::default();
                let l = Location::default();
                SunPosition::Time(
                    DateTime {
                        year: p.int("year", d.year)?,
                        month: p.int("month", d.month)?,
                        day: p.int("day", d.day)?,
                        hour: p.float("hour", d.hour as f32)? as f64,
                        minute: p.float("minute", d.minute as f32)? as f64,
                        second: p.float("second", d.second as f32)? as f64,
                    },
                    Location {
                        latitude: p.float("latitude", l.latitude as f32)? as f64,
                        longitude: p.float("longitude", l.longitude as f32)? as f64,
                        timezone: p.float("timezone", l.timezone as f32)? as f64,
                    },
                )
            }
        };
        let to_world = p.transform("to_world")?;
        params.to_world = if legacy {
            legacy_frame().then(&to_world)
        } else {
            to_world
        };
        Self::warn_unmodelled(p, diag)?;
        let sky = SunSky::new(params).map_err(|m| p.error(m))?;
        if sky.sky.is_none() {
            diag.warn_at(
                &p.loc,
                format!(
                    "{}: the sun is below the horizon, so the sun and sky emit nothing (as in Mitsuba)",
                    p.describe()
                ),
            )?;
        }
        Ok(sky)
    }

    /// Parameters read (so not reported as unused) but outside the Preetham model.
    fn warn_unmodelled(p: &Plugin, diag: &Diagnostics) -> Result<()> {
        let mut ignored = Vec::new();
        if p.prop("albedo").is_some()
            || p.children
                .iter()
                .any(|c| c.name.as_deref() == Some("albedo"))
        {
            ignored.push("albedo (the Preetham model has no ground albedo)");
        }
        if p.bool("complex_sun", false)? {
            ignored.push("complex_sun (no limb darkening: the sun is a uniform disk)");
        }
        if p.float("stretch", 1.0)? != 1.0 {
            ignored.push("stretch (the sky ends at the horizon)");
        }
        if p.bool("extend", false)? {
            ignored.push("extend (the sky ends at the horizon)");
        }
        // Mitsuba 0.6 tabulated its sky at this resolution; we evaluate it analytically.
        let _ = p.int_opt("resolution")?;
        for what in ignored {
            diag.warn_at(&p.loc, format!("{}: {what}; ignored", p.describe()))?;
        }
        Ok(())
    }

    pub fn params(&self) -> &SunSkyParams {
        &self.params
    }

    /// Sky radiance (without the sun) arriving from world direction `dir` (towards the sky).
    pub fn sky_radiance(&self, dir: Vec3) -> Rgb {
        let Some(sky) = &self.sky else {
            return Rgb::ZERO;
        };
        if self.params.sky_scale == 0.0 {
            return Rgb::ZERO;
        }
        let Some(local) = self.params.to_world.inverse().vector(dir).try_normalize() else {
            return Rgb::ZERO;
        };
        if local.z < 0.0 {
            return Rgb::ZERO;
        }
        let gamma = (local.dot(self.sun_local) as f64).clamp(-1.0, 1.0).acos();
        sky.radiance(local.z as f64, gamma) * self.params.sky_scale as f32
    }

    /// The sky (no sun) as a `width` × `height` lat-long linear-RGB radiance image in world
    /// space (`to_world` already applied: use it with an identity transform and scale 1), laid
    /// out as Mitsuba's `envmap` reads it ([`latlong`]; rows on the poles, so a height of
    /// width / 2 + 1 gives square texels).
    pub fn sky_latlong(&self, width: u32, height: u32) -> Image {
        let mut texels = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                texels.push(self.sky_radiance(latlong::pixel_direction(x, y, width, height)));
            }
        }
        Image {
            width,
            height,
            texels,
        }
    }

    /// The sky as an environment light (what escaping rays see, converted to directional
    /// lights like an `envmap`), unless it is below the horizon or scaled to zero. Sampled on
    /// a [`SKY_WIDTH`] × (SKY_WIDTH / 2 + 1) grid: the Preetham sky is smooth at that scale.
    pub fn sky_environment(&self) -> Option<crate::emitters::Environment> {
        self.sky.as_ref()?;
        if !(self.params.sky_scale > 0.0) {
            return None;
        }
        let image = self.sky_latlong(SKY_WIDTH, SKY_WIDTH / 2 + 1);
        let mut env = crate::emitters::Environment::from_lat_long(
            &image,
            crate::math::Transform::IDENTITY,
            1.0,
        )
        .ok()?;
        env.is_sky = true;
        Some(env)
    }

    /// The sun, unless it is below the horizon or scaled to zero.
    pub fn sun(&self) -> Option<Sun> {
        self.sky.as_ref()?;
        if self.params.sun_scale == 0.0 {
            return None;
        }
        let half = (0.5 * self.params.sun_aperture_deg).to_radians();
        let solid_angle = std::f64::consts::TAU * (1.0 - half.cos());
        // A wider or narrower disk keeps the sun's irradiance (Mitsuba's `get_area_ratio`).
        let default_half = (0.5 * SUN_APERTURE_DEG).to_radians();
        let area_ratio = (1.0 - default_half.cos()) / (1.0 - half.cos());
        let sun_zenith = (self.sun_local.z as f64).clamp(-1.0, 1.0).acos();
        let radiance = preetham::sun_radiance(self.params.turbidity, sun_zenith)
            * (self.params.sun_scale * area_ratio) as f32;
        let direction = self
            .params
            .to_world
            .vector(self.sun_local)
            .try_normalize()?;
        Some(Sun {
            direction,
            angular_radius: half,
            radiance,
            irradiance: radiance * solid_angle as f32,
        })
    }

    /// The sun as `k` (≥ 1) directional lights at points of a Vogel spiral over its disk, each
    /// carrying 1/k of its irradiance, so their sum is the model's irradiance exactly.
    pub fn sun_lights(&self, k: usize) -> Vec<DirectionalLight> {
        let Some(sun) = self.sun() else {
            return Vec::new();
        };
        let k = k.max(1);
        let frame = Frame::from_normal(sun.direction);
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..k)
            .map(|i| {
                let towards = if k == 1 {
                    sun.direction
                } else {
                    // Equal-area rings: radius ∝ √((i + ½)/k) of the disk's angular radius.
                    let r = sun.angular_radius * ((i as f64 + 0.5) / k as f64).sqrt();
                    let phi = golden * i as f64;
                    let local = Vec3::new(
                        (r.sin() * phi.cos()) as f32,
                        (r.sin() * phi.sin()) as f32,
                        r.cos() as f32,
                    );
                    frame.to_world(local).normalize()
                };
                DirectionalLight {
                    direction: -towards,
                    intensity: sun.irradiance / k as f32,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;

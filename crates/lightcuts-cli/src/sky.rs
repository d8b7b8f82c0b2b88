//! `lightcuts sky`: writes a sun-and-sky's sky as a lat-long EXR in Mitsuba's `envmap` layout,
//! so that Mitsuba can render it as an `envmap` and the conversion be checked against it.

use std::path::PathBuf;

use clap::Args;
use lightcuts::emitters::sunsky::{
    sun_position, DateTime, Location, SunPosition, SunSky, SunSkyParams,
};
use lightcuts::emitters::Emitter;
use lightcuts::film;
use lightcuts::math::{Mat3, Mat4, Transform, Vec3};
use lightcuts::scene::{self, LoadOptions};
use lightcuts::{Diagnostics, Error, Result};

#[derive(Args)]
pub struct SkyArgs {
    /// Take the first `sunsky`/`sky` emitter of this scene (its own parameters, to_world
    /// included); the sky options below are then not allowed.
    #[arg(long, conflicts_with_all = ["turbidity", "sun_elevation", "latitude", "hour", "sky_scale"])]
    scene: Option<PathBuf>,
    /// Atmospheric turbidity (Preetham's model covers 2 to 10).
    #[arg(long, value_parser = parse_turbidity)]
    turbidity: Option<f64>,
    /// Sun elevation above the horizon, degrees (with --sun-azimuth).
    #[arg(long, allow_hyphen_values = true, requires = "sun_azimuth", conflicts_with_all = ["latitude", "hour"])]
    sun_elevation: Option<f64>,
    /// Sun azimuth, degrees clockwise from north (Mitsuba's convention).
    #[arg(long, allow_hyphen_values = true, requires = "sun_elevation")]
    sun_azimuth: Option<f64>,
    /// Place and time (Mitsuba's defaults: Tokyo, 2010-07-10 15:00).
    #[arg(long, allow_hyphen_values = true)]
    latitude: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    longitude: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    timezone: Option<f64>,
    #[arg(long)]
    year: Option<i64>,
    #[arg(long)]
    month: Option<i64>,
    #[arg(long)]
    day: Option<i64>,
    #[arg(long)]
    hour: Option<f64>,
    #[arg(long)]
    minute: Option<f64>,
    #[arg(long)]
    sky_scale: Option<f64>,
    /// Put the sky's zenith on world +Y (Mitsuba 3's sky frame has +Z up; scenes usually
    /// rotate it so). Off: the image is of the sky frame itself.
    #[arg(long)]
    y_up: bool,
    /// Image width; the height is width / 2 + 1 (rows on both poles, as envmap reads them).
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(4..=16384))]
    width: u32,
    #[arg(short, long)]
    output: PathBuf,
}

fn parse_turbidity(s: &str) -> std::result::Result<f64, String> {
    let t: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (2.0..=10.0).contains(&t) {
        Ok(t)
    } else {
        Err(format!("{t} is outside [2, 10]"))
    }
}

fn from_args(a: &SkyArgs) -> Result<SunSky> {
    let d = DateTime::default();
    let l = Location::default();
    let to_world = if a.y_up {
        // Sky X → X, Y → −Z, Z → Y: a right-handed rotation about X.
        Transform::new(Mat4::from_mat3(Mat3::from_cols(Vec3::X, -Vec3::Z, Vec3::Y)))
    } else {
        Transform::IDENTITY
    };
    let sun = match (a.sun_elevation, a.sun_azimuth) {
        (Some(e), Some(az)) => SunPosition::Direction(to_world.vector(
            sun_position::direction_from_zenith_azimuth((90.0 - e).to_radians(), az.to_radians()),
        )),
        _ => SunPosition::Time(
            DateTime {
                year: a.year.unwrap_or(d.year),
                month: a.month.unwrap_or(d.month),
                day: a.day.unwrap_or(d.day),
                hour: a.hour.unwrap_or(d.hour),
                minute: a.minute.unwrap_or(d.minute),
                second: 0.0,
            },
            Location {
                latitude: a.latitude.unwrap_or(l.latitude),
                longitude: a.longitude.unwrap_or(l.longitude),
                timezone: a.timezone.unwrap_or(l.timezone),
            },
        ),
    };
    SunSky::new(SunSkyParams {
        turbidity: a.turbidity.unwrap_or(3.0),
        sky_scale: a.sky_scale.unwrap_or(1.0),
        sun,
        to_world,
        ..Default::default()
    })
    .map_err(Error::Other)
}

fn from_scene(path: &std::path::Path) -> Result<SunSky> {
    let diag = Diagnostics::new(false);
    let s = scene::load(path, &LoadOptions::default(), &diag)?;
    for w in diag.warnings() {
        eprintln!("warning: {w}");
    }
    s.emitters
        .into_iter()
        .find_map(|e| match e {
            Emitter::SunSky(s) if s.params().sky_scale > 0.0 => Some(*s),
            _ => None,
        })
        .ok_or_else(|| Error::format(path, "the scene has no sunsky or sky emitter with a sky"))
}

pub fn cmd_sky(a: SkyArgs) -> Result<()> {
    let sky = match &a.scene {
        Some(path) => from_scene(path)?,
        None => from_args(&a)?,
    };
    let (w, h) = (a.width, a.width / 2 + 1);
    let img = sky.sky_latlong(w, h);
    film::write_image(
        &a.output,
        &film::Image::from_rgb(w as usize, h as usize, &img.texels),
        0.0,
    )?;
    match sky.sun() {
        Some(sun) => eprintln!(
            "{}: {w}×{h} sky; sun (not in the image) towards ({:.5}, {:.5}, {:.5}), irradiance ({:.4}, {:.4}, {:.4})",
            a.output.display(),
            sun.direction.x,
            sun.direction.y,
            sun.direction.z,
            sun.irradiance.r(),
            sun.irradiance.g(),
            sun.irradiance.b()
        ),
        None => eprintln!("{}: {w}×{h} sky; no sun", a.output.display()),
    }
    Ok(())
}

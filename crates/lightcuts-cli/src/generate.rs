//! `lightcuts generate`: writes a benchmark scene (Mitsuba 3 XML) with many lights.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use lightcuts::generate::{self, LightKind, RoomOptions};
use lightcuts::Result;

#[derive(Clone, Copy, ValueEnum)]
pub enum Preset {
    /// A furnished 8 × 3 × 6 m room: walls, boxes, spheres, one glossy plastic, one rough metal.
    Room,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Kind {
    /// Point emitters near the ceiling and walls.
    Point,
    /// Spot emitters under the ceiling, aimed down.
    Spot,
    /// Small emissive rectangles on the ceiling.
    Area,
    /// 60% point, 20% spot, 20% area, plus a directional sun through a window.
    Mixed,
    /// No lights: an environment map (--envmap) through windows in two walls.
    Sky,
}

#[derive(Args)]
pub struct GenerateArgs {
    /// What to generate.
    #[arg(value_enum)]
    preset: Preset,
    /// Number of lights (total power stays the same: each light's ∝ 1/N); not for --kind sky.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=generate::room_max_lights()))]
    lights: Option<u64>,
    /// The lat-long environment map (EXR or HDR) of --kind sky; written relative to the scene
    /// when it lies in the scene's folder or below, else as an absolute path.
    #[arg(long, value_name = "FILE")]
    envmap: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "point")]
    kind: Kind,
    /// Seed: the same options always give the same file, byte for byte.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Film width and height (the scene's `res` default).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=16384))]
    res: u32,
    /// Samples per pixel (the scene's `spp` default).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    spp: u32,
    /// Output scene file.
    #[arg(short, long)]
    output: PathBuf,
}

pub fn cmd_generate(a: GenerateArgs) -> Result<()> {
    let start = std::time::Instant::now();
    match a.preset {
        Preset::Room => {
            let sky = matches!(a.kind, Kind::Sky);
            if a.lights.is_none() && !sky {
                return Err(lightcuts::Error::Other("--lights N is required".into()));
            }
            let envmap = match &a.envmap {
                Some(p) if !p.is_file() => {
                    return Err(lightcuts::Error::format(p, "no such environment map file"));
                }
                Some(p) => Some(envmap_reference(p, &a.output)?),
                None => None,
            };
            let opts = RoomOptions {
                lights: a.lights.unwrap_or(0) as usize,
                kind: match a.kind {
                    Kind::Point => LightKind::Point,
                    Kind::Spot => LightKind::Spot,
                    Kind::Area => LightKind::Area,
                    Kind::Mixed => LightKind::Mixed,
                    Kind::Sky => LightKind::Sky,
                },
                seed: a.seed,
                res: a.res,
                spp: a.spp,
                envmap,
            };
            let s = generate::write_room_file(&a.output, &opts)?;
            eprintln!(
                "{}: room with {} point, {} spot, {} area, {} directional emitters, {} other shapes; {:.1} MB in {:.2} s",
                a.output.display(),
                s.point,
                s.spot,
                s.area,
                s.directional,
                s.shapes,
                s.bytes as f64 / 1e6,
                start.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}

/// How the scene file names the map: relative to the scene's folder when it is inside it (so
/// that scene and map move together), else absolute.
fn envmap_reference(map: &std::path::Path, scene: &std::path::Path) -> Result<String> {
    let abs = |p: &std::path::Path| std::path::absolute(p).map_err(|e| lightcuts::Error::io(p, e));
    let map_abs = abs(map)?;
    let dir = abs(scene)?.parent().map(|d| d.to_path_buf());
    let shown = match dir.as_deref().and_then(|d| map_abs.strip_prefix(d).ok()) {
        Some(rel) => rel.to_path_buf(),
        None => map_abs,
    };
    Ok(shown.display().to_string())
}

//! Light-tree build cost and quality: random omni and oriented lights in a room-like box,
//! built with both methods. Per row: CPU seconds of the build (`stats::cpu_seconds`, which
//! stays meaningful on a shared machine), nodes, bytes per node, tree bytes, the process's
//! peak RSS so far, and the summed cluster metric (lower is better).
//!
//! `cargo run --release --example bench_tree -- --lights N [--method topdown|agglomerative|both]
//!  [--type omni|oriented|both] [--seed S]`
//!
//! Peak RSS is process-wide and only grows; run one method and type per process to read it
//! per build.

use lightcuts::color::Rgb;
use lightcuts::lights::{OmniLight, OrientedLight, PointLights};
use lightcuts::lighttree::{BuildMethod, BuildOptions, LightTrees};
use lightcuts::math::sampling::Rng;
use lightcuts::math::Vec3;
use lightcuts::stats::{cpu_seconds, peak_rss_bytes};

struct Args {
    lights: usize,
    methods: Vec<BuildMethod>,
    types: Vec<&'static str>,
    seed: u64,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        lights: 100_000,
        methods: vec![BuildMethod::TopDown, BuildMethod::Agglomerative],
        types: vec!["omni", "oriented"],
        seed: 1,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--lights" => args.lights = value()?.parse().map_err(|e| format!("--lights: {e}"))?,
            "--seed" => args.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--method" => {
                args.methods = match value()?.as_str() {
                    "topdown" => vec![BuildMethod::TopDown],
                    "agglomerative" => vec![BuildMethod::Agglomerative],
                    "both" => vec![BuildMethod::TopDown, BuildMethod::Agglomerative],
                    s => return Err(format!("--method: unknown '{s}'")),
                }
            }
            "--type" => {
                args.types = match value()?.as_str() {
                    "omni" => vec!["omni"],
                    "oriented" => vec!["oriented"],
                    "both" => vec!["omni", "oriented"],
                    s => return Err(format!("--type: unknown '{s}'")),
                }
            }
            _ => return Err(format!("unknown argument '{flag}'")),
        }
    }
    Ok(args)
}

const ROOM: Vec3 = Vec3::new(10.0, 4.0, 8.0);

fn rand3(rng: &mut Rng) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
}

fn rand_rgb(rng: &mut Rng) -> Rgb {
    // A wide range of brightness, as VPLs and mixed lamps have.
    let s = (rng.next_f32() * 4.0 - 2.0).exp();
    Rgb::new(
        0.5 + rng.next_f32(),
        0.5 + rng.next_f32(),
        0.5 + rng.next_f32(),
    ) * s
}

/// Omni lights: 70 % in 64 small lamp clusters, 30 % spread through the room.
fn omni_lights(n: usize, rng: &mut Rng) -> Vec<OmniLight> {
    let lamps: Vec<Vec3> = (0..64).map(|_| rand3(rng) * ROOM).collect();
    (0..n)
        .map(|_| {
            let position = if rng.next_f32() < 0.7 {
                let c = lamps[(rng.next_u32() % 64) as usize];
                (c + (rand3(rng) - Vec3::splat(0.5)) * 0.3).clamp(Vec3::ZERO, ROOM)
            } else {
                rand3(rng) * ROOM
            };
            OmniLight {
                position,
                intensity: rand_rgb(rng),
                spot: None,
            }
        })
        .collect()
}

/// Oriented lights on the room's six faces, facing inwards, half of them on ceiling panels
/// (as area-light samples and VPLs are).
fn oriented_lights(n: usize, rng: &mut Rng) -> Vec<OrientedLight> {
    (0..n)
        .map(|_| {
            let u = rand3(rng);
            let (position, normal) = if rng.next_f32() < 0.5 {
                let panel = (rng.next_u32() % 4) as f32;
                let x = 1.0 + panel * 2.2 + u.x * 1.0;
                (Vec3::new(x, ROOM.y, 2.0 + u.z * 4.0), Vec3::NEG_Y)
            } else {
                let face = rng.next_u32() % 6;
                let p = u * ROOM;
                match face {
                    0 => (Vec3::new(0.0, p.y, p.z), Vec3::X),
                    1 => (Vec3::new(ROOM.x, p.y, p.z), Vec3::NEG_X),
                    2 => (Vec3::new(p.x, 0.0, p.z), Vec3::Y),
                    3 => (Vec3::new(p.x, ROOM.y, p.z), Vec3::NEG_Y),
                    4 => (Vec3::new(p.x, p.y, 0.0), Vec3::Z),
                    _ => (Vec3::new(p.x, p.y, ROOM.z), Vec3::NEG_Z),
                }
            };
            OrientedLight {
                position,
                normal,
                intensity: rand_rgb(rng),
            }
        })
        .collect()
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("bench_tree: {e}");
            std::process::exit(2);
        }
    };
    let diag = ROOM.length();
    println!(
        "{:>9} {:>13} {:>9} {:>9} {:>10} {:>6} {:>11} {:>10} {:>14}",
        "lights", "method", "type", "cpu_s", "nodes", "B/node", "tree_MiB", "rss_MiB", "metric_sum"
    );
    for &ty in &args.types {
        let mut rng = Rng::new(args.seed, 99);
        let mut lights = PointLights::default();
        match ty {
            "omni" => lights.omni = omni_lights(args.lights, &mut rng),
            _ => lights.oriented = oriented_lights(args.lights, &mut rng),
        }
        for &method in &args.methods {
            let opts = BuildOptions {
                method,
                seed: args.seed,
                scene_diagonal: diag,
            };
            let t0 = cpu_seconds();
            let trees = LightTrees::build(&lights, &opts);
            let secs = cpu_seconds() - t0;
            let tree = if ty == "omni" {
                &trees.omni
            } else {
                &trees.oriented
            };
            let nodes = tree.nodes.len();
            println!(
                "{:>9} {:>13} {:>9} {:>9.3} {:>10} {:>6} {:>11.2} {:>10.1} {:>14.6e}",
                args.lights,
                format!("{method:?}"),
                ty,
                secs,
                nodes,
                std::mem::size_of_val(&tree.nodes[0]),
                tree.bytes() as f64 / (1 << 20) as f64,
                peak_rss_bytes() as f64 / (1 << 20) as f64,
                tree.total_size(diag),
            );
        }
    }
}

//! Shadow-ray and closest-hit throughput of `lightcuts::accel` on two synthetic scenes of
//! about `--tris` triangles: (a) a soup of small random triangles in a box, (b) tessellated
//! spheres inside a closed room. Shadow rays go from surface points seen by a camera to
//! random point lights, as Lightcuts casts them. Rates are per CPU-second, which stays
//! meaningful on a shared machine.
//!
//! `cargo run --release --example bench_rays -- [--tris N] [--rays N] [--scene soup|room|both]`

use std::time::Instant;

use lightcuts::accel::Accel;
use lightcuts::math::sampling::Rng;
use lightcuts::math::{offset_origin, Ray, Vec3};
use lightcuts::shapes::TriangleMesh;
use lightcuts::stats::{cpu_seconds, peak_rss_bytes};
use rayon::prelude::*;

struct Args {
    tris: usize,
    rays: usize,
    scenes: Vec<&'static str>,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        tris: 1_000_000,
        rays: 1_000_000,
        scenes: vec!["soup", "room"],
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--tris" => args.tris = value()?.parse().map_err(|e| format!("--tris: {e}"))?,
            "--rays" => args.rays = value()?.parse().map_err(|e| format!("--rays: {e}"))?,
            "--scene" => {
                args.scenes = match value()?.as_str() {
                    "soup" => vec!["soup"],
                    "room" => vec!["room"],
                    "both" => vec!["soup", "room"],
                    s => return Err(format!("--scene: unknown '{s}'")),
                }
            }
            _ => return Err(format!("unknown argument '{flag}'")),
        }
    }
    Ok(args)
}

fn rand3(rng: &mut Rng) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
}

/// A scene plus where its camera sits, what it looks at, and where lights may go.
struct Scene {
    meshes: Vec<TriangleMesh>,
    eye: Vec3,
    target: Vec3,
    light_box: (Vec3, Vec3),
}

/// Random triangles with edges of about the mean spacing, in the unit cube.
fn soup(n: usize, rng: &mut Rng) -> Scene {
    let size = 1.5 / (n as f32).cbrt();
    let mut positions = Vec::with_capacity(3 * n);
    for _ in 0..n {
        let c = rand3(rng);
        for _ in 0..3 {
            positions.push(c + (rand3(rng) - Vec3::splat(0.5)) * size);
        }
    }
    let indices = (0..n as u32)
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    Scene {
        meshes: vec![TriangleMesh {
            positions,
            indices,
            ..Default::default()
        }],
        eye: Vec3::new(0.5, 0.5, -1.0),
        target: Vec3::splat(0.5),
        light_box: (Vec3::ZERO, Vec3::ONE),
    }
}

/// A UV sphere with `2 * rings * segments` triangles (minus the pole slivers).
fn sphere(center: Vec3, radius: f32, rings: u32, segments: u32) -> TriangleMesh {
    let mut positions = Vec::new();
    for r in 0..=rings {
        let theta = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..segments {
            let phi = std::f32::consts::TAU * s as f32 / segments as f32;
            let dir = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            positions.push(center + dir * radius);
        }
    }
    let mut indices = Vec::new();
    for r in 0..rings {
        for s in 0..segments {
            let a = r * segments + s;
            let b = r * segments + (s + 1) % segments;
            let (c, d) = (a + segments, b + segments);
            if r > 0 {
                indices.push([a, b, c]);
            }
            if r + 1 < rings {
                indices.push([b, d, c]);
            }
        }
    }
    TriangleMesh {
        positions,
        indices,
        ..Default::default()
    }
}

/// A closed room [0,10]³ (each wall a 32×32 grid of quads) holding spheres of ~2000
/// triangles each, enough of them to reach about `n` triangles.
fn room(n: usize, rng: &mut Rng) -> (Scene, Vec<(Vec3, f32)>) {
    let size = 10.0;
    let grid = 32u32;
    let mut walls = TriangleMesh::default();
    for axis in 0..3 {
        for side in [0.0f32, size] {
            let base = walls.positions.len() as u32;
            for i in 0..=grid {
                for j in 0..=grid {
                    let (u, v) = (size * i as f32 / grid as f32, size * j as f32 / grid as f32);
                    let mut p = [0.0; 3];
                    p[axis] = side;
                    p[(axis + 1) % 3] = u;
                    p[(axis + 2) % 3] = v;
                    walls.positions.push(Vec3::from(p));
                }
            }
            for i in 0..grid {
                for j in 0..grid {
                    let a = base + i * (grid + 1) + j;
                    let (b, c, d) = (a + 1, a + grid + 1, a + grid + 2);
                    walls.indices.push([a, b, d]);
                    walls.indices.push([a, d, c]);
                }
            }
        }
    }
    let per_sphere = 2 * 32 * 31;
    let count = (n.saturating_sub(walls.indices.len()) / per_sphere).max(1);
    let mut meshes = vec![walls];
    let mut balls = Vec::new();
    for _ in 0..count {
        let radius = 0.15 + 0.5 * rng.next_f32();
        let c = Vec3::splat(radius) + rand3(rng) * (size - 2.0 * radius);
        meshes.push(sphere(c, radius, 32, 32));
        balls.push((c, radius));
    }
    let scene = Scene {
        meshes,
        eye: Vec3::new(0.5, 5.0, 0.5),
        target: Vec3::splat(5.0),
        light_box: (Vec3::splat(0.2), Vec3::splat(size - 0.2)),
    };
    (scene, balls)
}

/// Camera rays through a 60° cone around eye → target.
fn camera_rays(scene: &Scene, n: usize, rng: &mut Rng) -> Vec<Ray> {
    let w = (scene.target - scene.eye).normalize();
    let frame = lightcuts::math::Frame::from_normal(w);
    (0..n)
        .map(|_| {
            let (x, y) = (rng.next_f32() - 0.5, rng.next_f32() - 0.5);
            let d = frame.to_world(Vec3::new(x * 1.15, y * 1.15, 1.0));
            Ray::new(scene.eye, d)
        })
        .collect()
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("bench_rays: {e}");
            std::process::exit(2);
        }
    };
    println!(
        "threads: {}, tris ≈ {}, rays = {}",
        rayon::current_num_threads(),
        args.tris,
        args.rays
    );
    for name in &args.scenes {
        let mut rng = Rng::new(42, 7);
        let (scene, balls) = match *name {
            "soup" => (soup(args.tris, &mut rng), Vec::new()),
            _ => room(args.tris, &mut rng),
        };
        bench(name, &scene, &balls, args.rays, &mut rng);
    }
    println!(
        "peak RSS: {:.0} MiB",
        peak_rss_bytes() as f64 / (1 << 20) as f64
    );
}

/// CPU seconds and wall seconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c0, w0) = (cpu_seconds(), Instant::now());
    let r = f();
    (r, cpu_seconds() - c0, w0.elapsed().as_secs_f64())
}

fn bench(name: &str, scene: &Scene, balls: &[(Vec3, f32)], n_rays: usize, rng: &mut Rng) {
    let (accel, build_cpu, build_wall) = timed(|| Accel::build(&scene.meshes));
    println!(
        "\n[{name}] triangles {}  build {:.2} s wall, {:.2} s CPU",
        accel.triangle_count(),
        build_wall,
        build_cpu
    );

    // Closest hit: camera rays, also the source of shadow-ray origins.
    let cam = camera_rays(scene, n_rays, rng);
    let (hits, cpu, wall) = timed(|| {
        cam.iter()
            .map(|r| accel.intersect(r, f32::INFINITY))
            .collect::<Vec<_>>()
    });
    let n_hit = hits.iter().flatten().count();
    println!(
        "closest  1 thread : {:>9} rays, {:5.1}% hit, {:.2} s CPU ({:.2} wall) → {:.2} Mrays/CPU-s",
        cam.len(),
        100.0 * n_hit as f64 / cam.len() as f64,
        cpu,
        wall,
        cam.len() as f64 / cpu / 1e6
    );
    let (_, cpu, wall) = timed(|| {
        cam.par_iter()
            .with_min_len(1024)
            .filter(|r| accel.intersect(r, f32::INFINITY).is_some())
            .count()
    });
    println!(
        "closest  rayon    : {:.2} s CPU ({:.2} wall) → {:.2} Mrays/CPU-s, {:.2} Mrays/s wall",
        cpu,
        wall,
        cam.len() as f64 / cpu / 1e6,
        cam.len() as f64 / wall / 1e6
    );

    // Shadow rays from the visible points to random lights (not inside a sphere).
    let (lo, hi) = scene.light_box;
    let mut shadow = Vec::with_capacity(n_rays);
    let points: Vec<(Vec3, Vec3)> = cam
        .iter()
        .zip(&hits)
        .filter_map(|(r, h)| {
            h.map(|h| {
                let ng = scene.meshes[h.mesh as usize].face_normal(h.tri as usize);
                (r.at(h.t), ng)
            })
        })
        .collect();
    if points.is_empty() {
        println!("no visible points; skipping shadow rays");
        return;
    }
    while shadow.len() < n_rays {
        let (p, ng) = points[shadow.len() % points.len()];
        let light = lo + rand3(rng) * (hi - lo);
        if balls.iter().any(|&(c, r)| (light - c).length() < r) {
            continue;
        }
        let o = offset_origin(p, ng, light - p);
        shadow.push(Ray::new(o, light - o));
    }
    let t_max = 1.0 - 1e-4;
    let (occ, cpu, wall) = timed(|| shadow.iter().filter(|r| accel.occluded(r, t_max)).count());
    println!(
        "shadow   1 thread : {:>9} rays, {:5.1}% occluded, {:.2} s CPU ({:.2} wall) → {:.2} Mrays/CPU-s",
        shadow.len(),
        100.0 * occ as f64 / shadow.len() as f64,
        cpu,
        wall,
        shadow.len() as f64 / cpu / 1e6
    );
    let (occ_par, cpu, wall) = timed(|| {
        shadow
            .par_iter()
            .with_min_len(1024)
            .filter(|r| accel.occluded(r, t_max))
            .count()
    });
    assert_eq!(occ, occ_par, "parallel and serial answers differ");
    println!(
        "shadow   rayon    : {:.2} s CPU ({:.2} wall) → {:.2} Mrays/CPU-s, {:.2} Mrays/s wall",
        cpu,
        wall,
        shadow.len() as f64 / cpu / 1e6,
        shadow.len() as f64 / wall / 1e6
    );
}

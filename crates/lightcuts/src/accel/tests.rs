use super::*;
use crate::math::sampling::Rng;

fn mesh(tris: &[[Vec3; 3]]) -> TriangleMesh {
    TriangleMesh {
        positions: tris.iter().flatten().copied().collect(),
        indices: (0..tris.len() as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect(),
        ..Default::default()
    }
}

/// A square of two triangles at height z, spanning [-1, 1]² in x and y.
fn square_at(z: f32) -> [[Vec3; 3]; 2] {
    let p = |x, y| Vec3::new(x, y, z);
    [
        [p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0)],
        [p(-1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)],
    ]
}

fn random_point(rng: &mut Rng) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
}

/// Small random triangles in the unit box, so the BVH has real depth.
fn soup(rng: &mut Rng, n: usize, size: f32) -> Vec<[Vec3; 3]> {
    (0..n)
        .map(|_| {
            let c = random_point(rng);
            let mut v = || c + (random_point(rng) - Vec3::splat(0.5)) * size;
            [v(), v(), v()]
        })
        .collect()
}

fn next_up(x: f32) -> f32 {
    f32::from_bits(x.to_bits() + 1)
}

#[test]
fn accel_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Accel>();
}

#[test]
fn empty_scene_has_no_hits() {
    for accel in [Accel::build(&[]), Accel::build(&[TriangleMesh::default()])] {
        let ray = Ray::new(Vec3::ZERO, Vec3::X);
        assert!(accel.intersect(&ray, f32::INFINITY).is_none());
        assert!(!accel.occluded(&ray, f32::INFINITY));
        assert_eq!(accel.triangle_count(), 0);
        assert!(accel.bounds().is_empty());
    }
}

#[test]
fn occluders_very_near_the_origin_are_found() {
    let mut rng = Rng::new(1, 2);
    for base in [Vec3::ZERO, Vec3::new(100.0, -50.0, 20.0)] {
        for gap in [1e-5f32, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3] {
            // Skip gaps below what f32 can resolve at this coordinate magnitude.
            if gap < 8.0 * base.abs().max_element() * f32::EPSILON {
                continue;
            }
            let mut tris: Vec<[Vec3; 3]> = square_at(base.z + gap)
                .iter()
                .map(|t| t.map(|p| p + Vec3::new(base.x, base.y, 0.0)))
                .collect();
            // Clutter so the occluder sits deep in a real tree, not alone in the root.
            tris.extend(
                soup(&mut rng, 200, 0.05)
                    .iter()
                    .map(|t| t.map(|p| p * 0.5 + base)),
            );
            let accel = Accel::build(&[mesh(&tris)]);
            let o = base + Vec3::new(0.01, 0.02, 0.0);
            // Shadow-ray lengths (t_max just under 1), and a very short direction.
            for (len, t_max) in [
                (1.0f32, 0.9999),
                (10.0, 0.9999),
                (1000.0, 0.9999),
                (1e-3, 1e9),
            ] {
                let ray = Ray::new(o, Vec3::new(0.0, 0.0, len));
                let hit = accel
                    .intersect(&ray, t_max)
                    .unwrap_or_else(|| panic!("gap {gap} len {len} base {base}: missed"));
                assert!(hit.tri < 2, "hit the occluder, not clutter");
                let want = gap / len;
                assert!(
                    (hit.t - want).abs() <= 1e-2 * want + 1e-6 / len,
                    "t {} want {}",
                    hit.t,
                    want
                );
                assert!(accel.occluded(&ray, t_max), "gap {gap} len {len}");
            }
        }
    }
}

#[test]
fn hits_at_or_beyond_t_max_are_not_reported() {
    let accel = Accel::build(&[mesh(&square_at(0.0))]);
    let ray = Ray::new(Vec3::new(0.1, 0.2, 1.0), Vec3::new(0.0, 0.0, -2.0));
    let t = accel.intersect(&ray, f32::INFINITY).expect("hits").t;
    assert!((t - 0.5).abs() < 1e-6);
    assert!(accel.intersect(&ray, t).is_none());
    assert!(!accel.occluded(&ray, t));
    assert!(accel.intersect(&ray, next_up(t)).is_some());
    assert!(accel.occluded(&ray, next_up(t)));
    assert!(!accel.occluded(&ray, 0.4));
    assert!(accel.intersect(&ray, 0.0).is_none());
    assert!(accel.intersect(&ray, -1.0).is_none());
}

#[test]
fn t_is_in_units_of_the_unnormalised_direction() {
    let accel = Accel::build(&[mesh(&square_at(-3.0))]);
    for len in [1e-3f32, 0.5, 1.0, 7.0, 1e4] {
        let ray = Ray::new(Vec3::new(0.3, -0.4, 1.0), Vec3::new(0.0, 0.0, -len));
        let hit = accel.intersect(&ray, f32::INFINITY).expect("hits");
        assert!((hit.t * len - 4.0).abs() < 4e-6 * 4.0, "{} {}", hit.t, len);
        assert!(accel.occluded(&ray, 4.01 / len));
        assert!(!accel.occluded(&ray, 3.99 / len));
    }
}

#[test]
fn triangles_behind_the_origin_are_not_hit() {
    let mut tris = square_at(-1.0).to_vec();
    tris.extend(square_at(0.0)); // through the origin itself: t = 0 is not a hit either
    let accel = Accel::build(&[mesh(&tris)]);
    let ray = Ray::new(Vec3::new(0.1, 0.1, 0.0), Vec3::Z);
    assert!(accel.intersect(&ray, f32::INFINITY).is_none());
    assert!(!accel.occluded(&ray, f32::INFINITY));
    let back = Ray::new(Vec3::new(0.1, 0.1, 0.0), -Vec3::Z);
    let hit = accel.intersect(&back, f32::INFINITY).expect("hits z = -1");
    assert!((hit.t - 1.0).abs() < 1e-6);
}

#[test]
fn degenerate_triangles_never_hit_nor_panic() {
    let a = Vec3::new(0.0, 0.0, 1.0);
    let b = Vec3::new(1.0, 1.0, 1.0);
    let bad = TriangleMesh {
        positions: vec![a, b, b * 2.0 - a, Vec3::new(f32::NAN, 0.0, 1.0)],
        // Repeated vertex, collinear, NaN vertex, out-of-range index.
        indices: vec![[0, 0, 1], [0, 1, 2], [0, 1, 3], [0, 1, 9]],
        ..Default::default()
    };
    let accel = Accel::build(std::slice::from_ref(&bad));
    assert_eq!(accel.triangle_count(), 0);
    let good = mesh(&square_at(-5.0));
    let mixed = Accel::build(&[bad, good]);
    assert_eq!(mixed.triangle_count(), 2);
    for accel in [&accel, &mixed] {
        // Rays aimed along and across the degenerate segment from a → b.
        for s in [0.0f32, 0.25, 0.5, 1.0] {
            let p = a + (b - a) * s;
            for d in [
                Vec3::new(0.0, 0.0, -1.0),
                (b - a),
                Vec3::new(1.0, -1.0, 0.0),
            ] {
                let ray = Ray::new(p - d * 0.5, d);
                if let Some(h) = accel.intersect(&ray, 10.0) {
                    assert_eq!(h.mesh, 1, "only the good mesh can be hit");
                }
                let short = 0.75; // stops before z = -5
                assert!(accel.intersect(&ray, short).is_none());
                assert!(!accel.occluded(&ray, short));
            }
        }
    }
}

#[test]
fn nan_and_degenerate_rays_return_no_hit() {
    let accel = Accel::build(&[mesh(&square_at(0.0))]);
    let o = Vec3::new(0.0, 0.0, 1.0);
    let down = Vec3::new(0.0, 0.0, -1.0);
    let nan = Vec3::new(f32::NAN, 0.0, 0.0);
    let inf = Vec3::new(f32::INFINITY, 0.0, 0.0);
    let cases = [
        (Ray::new(nan, down), 10.0),
        (Ray::new(o, nan), 10.0),
        (Ray::new(o, down), f32::NAN),
        (Ray::new(inf, down), 10.0),
        (Ray::new(o, Vec3::ZERO), 10.0),
    ];
    for (ray, t_max) in cases {
        assert!(accel.intersect(&ray, t_max).is_none(), "{ray:?}");
        assert!(!accel.occluded(&ray, t_max), "{ray:?}");
    }
    assert!(accel.occluded(&Ray::new(o, down), 10.0));
}

#[test]
fn barycentrics_reconstruct_the_hit_point() {
    let mut rng = Rng::new(5, 0);
    let meshes = [
        mesh(&soup(&mut rng, 50, 0.3)),
        mesh(&soup(&mut rng, 50, 0.3)),
    ];
    let accel = Accel::build(&meshes);
    let mut hits = 0;
    for _ in 0..500 {
        let o = random_point(&mut rng) * 3.0 - Vec3::splat(1.0);
        let ray = Ray::new(o, Vec3::splat(0.5) - o);
        if let Some(h) = accel.intersect(&ray, f32::INFINITY) {
            hits += 1;
            let [v0, v1, v2] = meshes[h.mesh as usize].vertices(h.tri as usize);
            let p = v0 * (1.0 - h.b1 - h.b2) + v1 * h.b1 + v2 * h.b2;
            assert!((p - ray.at(h.t)).length() < 1e-5);
            assert!(h.b1 >= 0.0 && h.b2 >= 0.0 && h.b1 + h.b2 <= 1.0);
        }
    }
    assert!(hits > 100, "{hits}");
}

/// The BVH must change nothing but speed: same answers as testing every triangle.
#[test]
fn matches_brute_force() {
    let mut rng = Rng::new(9, 3);
    let meshes = [
        mesh(&soup(&mut rng, 150, 0.2)),
        mesh(&soup(&mut rng, 150, 0.08)),
        mesh(&square_at(-0.25)),
    ];
    let accel = Accel::build(&meshes);
    let all: Vec<([u32; 2], PreparedTriangle)> = meshes
        .iter()
        .enumerate()
        .flat_map(|(m, mesh)| {
            (0..mesh.triangle_count()).filter_map(move |t| {
                let [a, b, c] = mesh.vertices(t);
                PreparedTriangle::new(a.into(), b.into(), c.into())
                    .map(|p| ([m as u32, t as u32], p))
            })
        })
        .collect();
    assert_eq!(accel.triangle_count(), all.len());
    let (mut hits, mut occluded) = (0, 0);
    for i in 0..4000 {
        let o = random_point(&mut rng) * 2.0 - Vec3::splat(0.5);
        let d = (random_point(&mut rng) - Vec3::splat(0.5)) * (0.1 + 10.0 * rng.next_f32());
        let t_max = if i % 2 == 0 {
            f32::INFINITY
        } else {
            2.0 * rng.next_f32()
        };
        let ray = Ray::new(o, d);
        let (od, dd) = (Vec3A::from(o), Vec3A::from(d));
        let brute = all
            .iter()
            .filter_map(|(id, tri)| tri.intersect(od, dd, t_max).map(|h| (*id, h)))
            .min_by(|a, b| a.1.t.total_cmp(&b.1.t));
        let got = accel.intersect(&ray, t_max);
        match (brute, got) {
            (None, None) => {}
            (Some((id, h)), Some(g)) => {
                hits += 1;
                assert_eq!(id, [g.mesh, g.tri], "ray {i}");
                assert!(
                    (h.t - g.t).abs() <= 1e-5 * h.t,
                    "ray {i}: {} vs {}",
                    h.t,
                    g.t
                );
            }
            (b, g) => panic!("ray {i}: brute {b:?} vs accel {g:?}"),
        }
        let any = brute.is_some();
        assert_eq!(accel.occluded(&ray, t_max), any, "ray {i}");
        occluded += any as u32;
    }
    // Both outcomes must be common for the comparison to test anything.
    assert!(hits > 400 && hits < 3600, "{hits}");
    assert_eq!(hits, occluded);
}

#[test]
fn shadow_rays_between_surfaces() {
    // Two parallel walls; rays from the offset lower wall to points above the upper wall
    // are blocked, to points between them are not.
    let mut tris = square_at(0.0).to_vec();
    tris.extend(square_at(1.0));
    let accel = Accel::build(&[mesh(&tris)]);
    let p = crate::math::offset_origin(Vec3::new(0.2, 0.1, 0.0), Vec3::Z, Vec3::Z);
    let blocked = Ray::new(p, Vec3::new(0.3, 0.1, 2.0) - p);
    let free = Ray::new(p, Vec3::new(0.3, 0.1, 0.99) - p);
    assert!(accel.occluded(&blocked, 1.0 - 1e-4));
    assert!(!accel.occluded(&free, 1.0 - 1e-4));
}

/// The call-stack traversal stack (`CallStack`): last in, first out up to its size, a push
/// beyond it overwrites the top (as obvhs's `StackStack`), and pops of an empty stack give
/// `None` (or slot 0, never an unwritten slot).
#[test]
fn call_stack_is_last_in_first_out() {
    use obvhs::faststack::FastStack;
    let mut s = CallStack::new();
    assert!(s.is_empty() && s.pop().is_none());
    assert_eq!(s.pop_fast(), UVec2::ZERO);
    let n = INLINE_STACK as u32 + 1;
    for i in 0..n {
        s.push(UVec2::new(i, 0));
    }
    assert_eq!(s.len(), n as usize);
    // Full: the next push replaces the top.
    s.push(UVec2::new(99, 0));
    assert_eq!(s.len(), n as usize);
    assert_eq!(s.pop(), Some(UVec2::new(99, 0)));
    for i in (0..n - 1).rev() {
        assert_eq!(s.pop_fast(), UVec2::new(i, 0));
    }
    assert!(s.is_empty() && s.pop().is_none());
    s.push(UVec2::new(7, 1));
    s.clear();
    assert!(s.is_empty());
}

use super::*;
use crate::lights::{DirectionalLight, OmniLight, OrientedLight, VolumeLight};

const METHODS: [BuildMethod; 2] = [BuildMethod::TopDown, BuildMethod::Agglomerative];

fn opts(method: BuildMethod, seed: u64) -> BuildOptions {
    BuildOptions {
        method,
        seed,
        scene_diagonal: 10.0,
    }
}

fn rand3(rng: &mut Rng) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
}

fn rand_dir(rng: &mut Rng) -> Vec3 {
    loop {
        let v = rand3(rng) * 2.0 - Vec3::ONE;
        if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
            return v.normalize();
        }
    }
}

fn rand_rgb(rng: &mut Rng) -> Rgb {
    Rgb::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 5.0
}

/// `n` lights of every type; `clustered` puts them in a few tight blobs with similar normals.
fn random_lights(n: usize, seed: u64, clustered: bool) -> PointLights {
    let mut rng = Rng::new(seed, 7);
    let centres: Vec<Vec3> = (0..8).map(|_| rand3(&mut rng) * 10.0).collect();
    let normals: Vec<Vec3> = (0..8).map(|_| rand_dir(&mut rng)).collect();
    let pos = |rng: &mut Rng, k: usize| {
        if clustered {
            centres[k % 8] + (rand3(rng) - Vec3::splat(0.5)) * 0.5
        } else {
            rand3(rng) * 10.0
        }
    };
    let mut lights = PointLights::default();
    for k in 0..n {
        let p = pos(&mut rng, k);
        lights.omni.push(OmniLight {
            position: p,
            intensity: rand_rgb(&mut rng),
            spot: None,
        });
        let p = pos(&mut rng, k);
        let normal = if clustered {
            (normals[k % 8] + rand_dir(&mut rng) * 0.2).normalize()
        } else {
            rand_dir(&mut rng)
        };
        lights.oriented.push(OrientedLight {
            position: p,
            normal,
            intensity: rand_rgb(&mut rng),
        });
        let direction = if clustered {
            (normals[(k + 3) % 8] + rand_dir(&mut rng) * 0.1).normalize()
        } else {
            rand_dir(&mut rng)
        };
        lights.directional.push(DirectionalLight {
            direction,
            intensity: rand_rgb(&mut rng),
        });
    }
    // VPLs: the same oriented lights in reverse order (their own tree).
    lights.indirect = lights.oriented.iter().rev().copied().collect();
    // Volume VPLs: at the omni lights' places, travelling along the oriented lights' normals,
    // with forward, backward and isotropic phases.
    let phases = [
        Phase::HenyeyGreenstein { g: 0.7 },
        Phase::HenyeyGreenstein { g: -0.7 },
        Phase::Isotropic,
    ];
    lights.volume = (0..n)
        .map(|k| VolumeLight {
            position: lights.omni[k].position,
            travel: lights.oriented[k].normal,
            intensity: lights.directional[k].intensity,
            phase: phases[k % 3],
        })
        .collect();
    lights
}

/// Volume lights where the oriented lights are, travelling along their normals.
fn volume_along(oriented: &[OrientedLight], phase: Phase) -> Vec<VolumeLight> {
    oriented
        .iter()
        .map(|l| VolumeLight {
            position: l.position,
            travel: l.normal,
            intensity: l.intensity,
            phase,
        })
        .collect()
}

/// The light's leaf data as the tree must store it: (point, normal, intensity).
fn light_data(lights: &PointLights, kind: LightType, i: usize) -> (Vec3, Vec3, Rgb) {
    match kind {
        LightType::Omni => (
            lights.omni[i].position,
            Vec3::ZERO,
            lights.omni[i].intensity,
        ),
        LightType::Oriented => {
            let l = &lights.oriented[i];
            (l.position, l.normal, l.intensity)
        }
        LightType::Indirect => {
            let l = &lights.indirect[i];
            (l.position, l.normal, l.intensity)
        }
        LightType::Directional => {
            let l = &lights.directional[i];
            (-l.direction, Vec3::ZERO, l.intensity)
        }
        LightType::Volume => {
            let l = &lights.volume[i];
            (l.position, l.phase.peak(l.travel), l.intensity)
        }
    }
}

fn type_len(lights: &PointLights, kind: LightType) -> usize {
    match kind {
        LightType::Omni => lights.omni.len(),
        LightType::Oriented => lights.oriented.len(),
        LightType::Directional => lights.directional.len(),
        LightType::Indirect => lights.indirect.len(),
        LightType::Volume => lights.volume.len(),
    }
}

fn close(a: Rgb, b: Rgb, tol: f32) -> bool {
    (0..3).all(|k| (a.0[k] - b.0[k]).abs() <= tol * (1.0 + a.0[k].abs().max(b.0[k].abs())))
}

fn node_is_finite(n: &LightNode) -> bool {
    n.intensity.is_finite()
        && n.cone_axis.is_finite()
        && n.cone_cos.is_finite()
        && (n.bounds.min.is_finite() && n.bounds.max.is_finite())
}

/// Checks every structural invariant; returns the leaf ids below each node's subtree as
/// sets were checked.
fn check_tree(tree: &LightTree, lights: &PointLights) {
    let kind = tree.kind;
    let n = type_len(lights, kind);
    if n == 0 {
        assert!(tree.nodes.is_empty());
        return;
    }
    assert_eq!(tree.nodes.len(), 2 * n - 1, "{kind:?}");
    // Post-order over an explicit stack: leaves below each node.
    let mut below: Vec<Vec<u32>> = vec![Vec::new(); tree.nodes.len()];
    let mut seen_as_child = vec![false; tree.nodes.len()];
    for i in (0..tree.nodes.len()).rev() {
        let node = &tree.nodes[i];
        assert!(node_is_finite(node), "{kind:?} node {i}: {node:?}");
        if node.is_leaf() {
            let id = node.rep as usize;
            assert!(id < n);
            let (p, normal, intensity) = light_data(lights, kind, id);
            assert_eq!(node.count, 1);
            assert!((node.bounds.min - p).abs().max_element() < 1e-6);
            assert!((node.bounds.max - p).abs().max_element() < 1e-6);
            assert_eq!(node.intensity, intensity);
            match kind {
                LightType::Oriented | LightType::Indirect | LightType::Volume => {
                    assert_eq!(node.cone_cos, 1.0);
                    assert!((node.cone_axis - normal.normalize()).length() < 1e-5);
                }
                LightType::Omni => {
                    // Isotropic lights (these tests' omni lights): unbounded emission cone.
                    assert_eq!(node.cone_cos, -1.0);
                    assert_eq!(node.cone_axis, Vec3::ZERO);
                }
                LightType::Directional => {
                    assert_eq!(node.cone_cos, 1.0);
                    assert_eq!(node.cone_axis, Vec3::ZERO);
                }
            }
            below[i] = vec![node.rep];
            continue;
        }
        let c = node.children as usize;
        assert!(
            c > i && c + 1 < tree.nodes.len(),
            "{kind:?} node {i} children {c}"
        );
        assert!(!seen_as_child[c] && !seen_as_child[c + 1]);
        seen_as_child[c] = true;
        seen_as_child[c + 1] = true;
        let (a, b) = (&tree.nodes[c], &tree.nodes[c + 1]);
        assert_eq!(node.count, a.count + b.count);
        assert!(close(node.intensity, a.intensity + b.intensity, 1e-5));
        for child in [a, b] {
            assert!(
                node.bounds.contains(child.bounds.min) && node.bounds.contains(child.bounds.max)
            );
        }
        let mut ids = std::mem::take(&mut below[c]);
        ids.extend(std::mem::take(&mut below[c + 1]));
        assert_eq!(ids.len(), node.count as usize);
        assert!(ids.contains(&node.rep), "{kind:?} node {i}: rep not below");
        if kind.is_oriented() {
            assert!((node.cone_axis.length() - 1.0).abs() < 1e-4);
            assert!(node.cone_cos >= -1.0 && node.cone_cos <= 1.0);
            for &id in &ids {
                let normal = light_data(lights, kind, id as usize).1.normalize();
                assert!(
                    normal.dot(node.cone_axis) >= node.cone_cos - 1e-4,
                    "{kind:?} node {i}: normal outside cone"
                );
            }
        } else if kind == LightType::Omni {
            // Isotropic lights below: the emission cone is unbounded.
            assert_eq!(node.cone_cos, -1.0);
        } else {
            assert_eq!((node.cone_axis, node.cone_cos), (Vec3::ZERO, 1.0));
        }
        below[i] = ids;
    }
    assert!(!seen_as_child[0]);
    assert!(seen_as_child[1..].iter().all(|&s| s));
    let mut all = std::mem::take(&mut below[0]);
    all.sort_unstable();
    assert_eq!(
        all,
        (0..n as u32).collect::<Vec<_>>(),
        "{kind:?}: each light in one leaf"
    );
}

#[test]
fn lighttree_invariants_random_sets() {
    for method in METHODS {
        for (seed, n, clustered) in [
            (1, 1, false),
            (2, 2, false),
            (3, 37, false),
            (4, 300, true),
            (5, 1000, false),
        ] {
            let lights = random_lights(n, seed, clustered);
            let trees = LightTrees::build(&lights, &opts(method, seed));
            for tree in trees.iter() {
                check_tree(tree, &lights);
            }
        }
    }
}

#[test]
fn lighttree_no_lights_gives_empty_trees() {
    for method in METHODS {
        let trees = LightTrees::build(&PointLights::default(), &opts(method, 0));
        assert!(trees
            .iter()
            .all(|t| t.nodes.is_empty() && t.root().is_none()));
        assert_eq!(trees.bytes(), 0);
    }
}

#[test]
fn lighttree_is_deterministic_for_a_seed() {
    let lights = random_lights(500, 9, false);
    for method in METHODS {
        let a = LightTrees::build(&lights, &opts(method, 42));
        let b = LightTrees::build(&lights, &opts(method, 42));
        for (ta, tb) in a.iter().zip(b.iter()) {
            assert_eq!(ta.nodes.len(), tb.nodes.len());
            for (x, y) in ta.nodes.iter().zip(&tb.nodes) {
                assert_eq!((x.rep, x.children, x.count), (y.rep, y.children, y.count));
                assert_eq!(
                    (x.bounds, x.intensity, x.cone_cos),
                    (y.bounds, y.intensity, y.cone_cos)
                );
            }
        }
        // And the seed matters: some representative differs for another seed.
        let c = LightTrees::build(&lights, &opts(method, 43));
        assert!(a
            .omni
            .nodes
            .iter()
            .zip(&c.omni.nodes)
            .any(|(x, y)| x.rep != y.rep));
    }
}

/// Root representative frequencies over many seeds against intensity / total
/// (3-sigma binomial band). Catches 50/50 picks and always-the-left-child picks.
fn check_rep_frequencies(intensities: &[f32], method: BuildMethod) {
    let positions = [
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 3.0, 0.5),
    ];
    let mut lights = PointLights::default();
    for (k, &i) in intensities.iter().enumerate() {
        lights.omni.push(OmniLight {
            position: positions[k],
            intensity: Rgb::new(i, 0.5 * i, 0.25 * i),
            spot: None,
        });
        lights.oriented.push(OrientedLight {
            position: positions[k],
            normal: Vec3::new(k as f32, 1.0, 0.0).normalize(),
            intensity: Rgb::splat(i),
        });
        lights.directional.push(DirectionalLight {
            direction: -Vec3::new(1.0, k as f32, 0.5).normalize(),
            intensity: Rgb::splat(i),
        });
    }
    lights.indirect = lights.oriented.clone();
    lights.volume = volume_along(&lights.oriented, Phase::HenyeyGreenstein { g: -0.7 });
    let trials = 6000;
    let total: f32 = intensities.iter().sum();
    let mut counts = [[0usize; 3]; 5];
    for seed in 0..trials {
        let trees = LightTrees::build(&lights, &opts(method, seed));
        for (t, tree) in trees.iter().enumerate() {
            counts[t][tree.root().unwrap().rep as usize] += 1;
        }
    }
    for (t, c) in counts.iter().enumerate() {
        for (k, &i) in intensities.iter().enumerate() {
            let p = (i / total) as f64;
            let f = c[k] as f64 / trials as f64;
            let sigma = (p * (1.0 - p) / trials as f64).sqrt();
            assert!(
                (f - p).abs() <= 3.0 * sigma + 1e-9,
                "{method:?} tree {t}: light {k} (I={i}) picked {f:.4}, expected {p:.4}"
            );
        }
    }
}

#[test]
fn lighttree_rep_probability_proportional_to_intensity() {
    for method in METHODS {
        check_rep_frequencies(&[1.0, 3.0], method);
        check_rep_frequencies(&[3.0, 1.0], method);
        check_rep_frequencies(&[1.0, 2.0, 5.0], method);
        check_rep_frequencies(&[4.0, 2.0, 1.0], method);
    }
}

#[test]
fn lighttree_zero_intensity_lights() {
    let mut lights = random_lights(64, 11, false);
    for (k, l) in lights.omni.iter_mut().enumerate() {
        if k % 2 == 0 {
            l.intensity = Rgb::ZERO;
        }
    }
    for l in lights.oriented.iter_mut() {
        l.intensity = Rgb::ZERO;
    }
    lights.directional.truncate(2);
    lights.directional[0].intensity = Rgb::ZERO;
    for method in METHODS {
        for seed in 0..50 {
            let trees = LightTrees::build(&lights, &opts(method, seed));
            for tree in trees.iter() {
                check_tree(tree, &lights);
            }
            // A zero-intensity light never represents a cluster with positive intensity.
            for n in &trees.omni.nodes {
                if n.weight() > 0.0 {
                    assert!(!lights.omni[n.rep as usize].intensity.is_black());
                }
            }
            assert_eq!(trees.directional.root().unwrap().rep, 1);
            // All-zero tree stays balanced enough (no degenerate chains).
            assert!(depth(&trees.oriented) <= 12, "{method:?}");
        }
    }
}

fn depth(tree: &LightTree) -> usize {
    let mut best = 0;
    let mut stack = vec![(0usize, 1usize)];
    while let Some((i, d)) = stack.pop() {
        best = best.max(d);
        let n = &tree.nodes[i];
        if !n.is_leaf() {
            stack.push((n.children as usize, d + 1));
            stack.push((n.children as usize + 1, d + 1));
        }
    }
    best
}

#[test]
fn lighttree_coincident_lights() {
    let mut lights = PointLights::default();
    for k in 0..1000 {
        lights.omni.push(OmniLight {
            position: Vec3::new(1.0, 2.0, 3.0),
            intensity: Rgb::splat(1.0 + (k % 3) as f32),
            spot: None,
        });
        lights.oriented.push(OrientedLight {
            position: Vec3::new(1.0, 2.0, 3.0),
            normal: Vec3::Y,
            intensity: Rgb::ONE,
        });
        lights.directional.push(DirectionalLight {
            direction: Vec3::NEG_Z,
            intensity: Rgb::ONE,
        });
    }
    lights.indirect = lights.oriented.clone();
    lights.volume = volume_along(&lights.oriented, Phase::HenyeyGreenstein { g: 0.7 });
    for method in METHODS {
        let trees = LightTrees::build(&lights, &opts(method, 3));
        for tree in trees.iter() {
            check_tree(tree, &lights);
            assert!(
                depth(tree) <= 20,
                "{method:?} {:?}: depth {}",
                tree.kind,
                depth(tree)
            );
            assert_eq!(tree.total_size(10.0), 0.0);
        }
    }
}

#[test]
fn lighttree_opposite_normals_cone() {
    // Two antiparallel normals: the union cone must still hold both (half-angle ≥ 90°).
    let mut lights = PointLights::default();
    for normal in [Vec3::Z, Vec3::NEG_Z, Vec3::X] {
        lights.oriented.push(OrientedLight {
            position: Vec3::ZERO,
            normal,
            intensity: Rgb::ONE,
        });
    }
    for method in METHODS {
        let trees = LightTrees::build(&lights, &opts(method, 0));
        check_tree(&trees.oriented, &lights);
        assert!(trees.oriented.root().unwrap().cone_cos <= 1e-4);
    }
}

#[test]
fn lighttree_cone_union_contains_both() {
    let mut rng = Rng::new(5, 5);
    for _ in 0..2000 {
        let (a, b) = (rand_dir(&mut rng), rand_dir(&mut rng));
        let (ca, cb) = (rng.next_f32() * 2.0 - 1.0, rng.next_f32() * 2.0 - 1.0);
        let (axis, cos) = common::cone_union(a, ca, b, cb);
        assert!(axis.is_finite() && cos.is_finite());
        let theta = cos.clamp(-1.0, 1.0).acos();
        if cos > -1.0 {
            // Each input cone's far edge lies within the union.
            for (x, cx) in [(a, ca), (b, cb)] {
                let far = axis.dot(x).clamp(-1.0, 1.0).acos() + cx.acos();
                // acos(x·x) of a unit f32 vector is already ~3e-4 off zero.
                assert!(
                    far <= theta + 1e-3,
                    "{far} > {theta}: {a} {ca} {b} {cb} -> {axis}"
                );
            }
            // Tight when the inputs are disjoint enough: half of the spanned angle.
            let span = a.dot(b).clamp(-1.0, 1.0).acos() + ca.acos() + cb.acos();
            assert!(theta <= 0.5 * span + 1e-4 || theta <= ca.acos().max(cb.acos()) + 1e-4);
        }
    }
}

/// Opposite normals of random directions (f32 unit vectors whose |n|² is not exactly 1, as
/// those of an emitting cube's or sphere's faces), as point cones and widened, and nearly
/// opposite ones: the union must hold both cones. It once took the rounding left by the
/// projection for the perpendicular and put its axis on one of them.
#[test]
fn cone_union_of_opposite_normals() {
    let mut rng = Rng::new(31, 7);
    let mut misses = 0;
    for k in 0..3000 {
        let a = rand_dir(&mut rng);
        let b = match k % 3 {
            0 => -a,
            1 => (-a + rand_dir(&mut rng) * 1e-6).normalize(),
            _ => (-a + rand_dir(&mut rng) * 1e-3).normalize(),
        };
        let (ca, cb) = if k % 2 == 0 { (1.0, 1.0) } else { (0.9, 0.99) };
        let (axis, cos) = common::cone_union(a, ca, b, cb);
        if cos <= -1.0 {
            continue;
        }
        let theta = cos.acos();
        for (x, cx) in [(a, ca), (b, cb)] {
            let far = axis.dot(x).clamp(-1.0, 1.0).acos() + f32::acos(cx);
            misses += (far > theta + 1e-3) as usize;
        }
    }
    assert_eq!(misses, 0, "{misses} cones left outside their union");
}

#[test]
fn lighttree_agglomerative_beats_topdown_on_clustered_set() {
    let lights = random_lights(4000, 21, true);
    let td = LightTrees::build(&lights, &opts(BuildMethod::TopDown, 1));
    let ag = LightTrees::build(&lights, &opts(BuildMethod::Agglomerative, 1));
    for (a, t) in ag.iter().zip(td.iter()) {
        let (sa, st) = (a.total_size(10.0), t.total_size(10.0));
        eprintln!(
            "{:?}: agglomerative {sa:.1} top-down {st:.1} ratio {:.3}",
            a.kind,
            sa / st
        );
        // Greedy bottom-up merging minimises each new cluster, not the sum; on the
        // directional set (points on the unit sphere) it measured 2 % above top-down.
        let slack = if a.kind == LightType::Directional {
            1.05
        } else {
            1.0
        };
        assert!(
            sa <= st * slack,
            "{:?}: agglomerative {sa} > top-down {st}",
            a.kind
        );
    }
}

/// `random_lights` with each light of every type made present at one of `instants` instants
/// (about 60%) or at all of them.
fn random_timed_lights(n: usize, seed: u64, instants: u32) -> PointLights {
    let mut lights = random_lights(n, seed, seed % 2 == 0);
    let mut rng = Rng::new(seed, 99);
    let mut draw = |len: usize| -> Vec<u32> {
        (0..len)
            .map(|_| {
                if rng.next_f32() < 0.4 {
                    crate::lights::ALWAYS
                } else {
                    rng.next_u32() % instants
                }
            })
            .collect()
    };
    lights.times.omni = draw(lights.omni.len());
    lights.times.oriented = draw(lights.oriented.len());
    lights.times.directional = draw(lights.directional.len());
    lights.times.indirect = draw(lights.indirect.len());
    lights.times.volume = draw(lights.volume.len());
    lights.times.instants = instants;
    lights
}

/// Leaf ids below each node.
fn leaves_below(tree: &LightTree) -> Vec<Vec<u32>> {
    (0..tree.nodes.len())
        .map(|start| {
            let mut out = Vec::new();
            let mut stack = vec![start as u32];
            while let Some(n) = stack.pop() {
                let node = &tree.nodes[n as usize];
                if node.is_leaf() {
                    out.push(node.rep);
                } else {
                    stack.extend([node.children, node.children + 1]);
                }
            }
            out
        })
        .collect()
}

#[test]
fn lighttree_timed_intensity_and_reps_match_the_lights_present() {
    use crate::lights::LightTimes;
    let instants = 6;
    // Tables read by index (consecutive instants) and by search both occur below.
    let mut kinds_of_table = [0usize; 2];
    for method in METHODS {
        for (seed, n) in [(1, 1), (2, 2), (3, 40), (4, 300)] {
            let lights = random_timed_lights(n, seed, instants);
            let trees = LightTrees::build(&lights, &opts(method, seed));
            for tree in trees.iter() {
                let kind = tree.kind;
                let times = common::times(&lights, kind);
                let below = leaves_below(tree);
                for (node, ids) in below.iter().enumerate() {
                    let node = node as u32;
                    if let Some(dense) = tree.time.is_dense(node) {
                        kinds_of_table[dense as usize] += 1;
                    }
                    for t in 0..instants {
                        let present: Vec<u32> = ids
                            .iter()
                            .copied()
                            .filter(|&i| LightTimes::present(times, i as usize, t))
                            .collect();
                        let sum = present.iter().fold(Rgb::ZERO, |s, &i| {
                            s + light_data(&lights, kind, i as usize).2
                        });
                        let got = tree.intensity_at(node, t);
                        assert!(
                            close(got, sum, 1e-5),
                            "{kind:?} node {node} t {t}: {got:?} vs {sum:?}"
                        );
                        let rep = tree.rep_at(node, t);
                        assert!(ids.contains(&rep), "{kind:?} node {node}: rep not below");
                        if common::weight(sum) > 0.0 {
                            assert!(
                                present.contains(&rep),
                                "{kind:?} node {node} t {t}: rep absent"
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(
        kinds_of_table.iter().all(|&k| k >= 10),
        "tables by search, by index: {kinds_of_table:?}"
    );
}

/// `matched` (Σ_t S(t) ⊙ I(node, t), the pair bounds' time-matched light) equals the sum of
/// `intensity_at` over the receivers' instants, whichever of the two lists is longer.
#[test]
fn lighttree_time_matched_sum_equals_the_per_instant_sum() {
    let instants = 40;
    let mut rng = Rng::new(7, 3);
    for (seed, n) in [(5, 3), (6, 60), (8, 400)] {
        let lights = random_timed_lights(n, seed, instants);
        let trees = LightTrees::build(&lights, &opts(BuildMethod::Agglomerative, seed));
        for tree in trees.iter() {
            for node in 0..tree.nodes.len() as u32 {
                // Receivers at 1, a few or most instants, some with zero strength.
                let k = [1usize, 3, 35][(rng.next_u32() % 3) as usize];
                let mut ts: Vec<u32> = (0..k).map(|_| rng.next_u32() % instants).collect();
                ts.sort_unstable();
                ts.dedup();
                let strengths: Vec<(u32, Rgb)> =
                    ts.iter().map(|&t| (t, rand_rgb(&mut rng))).collect();
                let total = strengths.iter().fold(Rgb::ZERO, |a, s| a + s.1);
                let want = strengths
                    .iter()
                    .fold(Rgb::ZERO, |a, &(t, s)| a + s * tree.intensity_at(node, t));
                match tree.matched(node, &strengths, total) {
                    Some(got) => assert!(
                        close(got, want, 1e-4 * (1.0 + want.max_component())),
                        "{:?} node {node}: {got:?} vs {want:?}",
                        tree.kind
                    ),
                    None => {
                        assert!(!tree.is_timed(node));
                        let plain = total * tree.intensity_at(node, 0);
                        assert!(close(plain, want, 1e-4 * (1.0 + want.max_component())));
                    }
                }
            }
        }
    }
}

#[test]
fn lighttree_static_trees_have_no_time_tables() {
    let lights = random_lights(200, 3, false);
    let trees = LightTrees::build(&lights, &opts(BuildMethod::Agglomerative, 0));
    for t in trees.iter() {
        assert_eq!(t.time_bytes(), 0);
    }
    // Timed trees: at most one entry per timed light and level (plus the node slots).
    let timed = random_timed_lights(200, 3, 16);
    let trees = LightTrees::build(&timed, &opts(BuildMethod::Agglomerative, 0));
    for t in trees.iter() {
        let extra = t.time_bytes();
        let timed_count = common::times(&timed, t.kind)
            .iter()
            .filter(|&&x| x != crate::lights::ALWAYS)
            .count();
        assert!(extra > 0);
        assert!(
            extra <= t.nodes.len() * 40 + timed_count * depth(t) * 20,
            "{extra}"
        );
    }
}

/// Per-instant representatives over many seeds ∝ the intensity of the lights present then
/// (3-sigma binomial band): light 0 static, 1 at instant 0, 2 at instant 1, 3 static.
#[test]
fn lighttree_timed_reps_are_proportional_to_intensity_present() {
    let intensity = [1.0f32, 3.0, 2.0, 0.5];
    let times = [crate::lights::ALWAYS, 0, 1, crate::lights::ALWAYS];
    let positions = [
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 3.0, 0.5),
        Vec3::new(2.0, 2.0, 0.0),
    ];
    let mut lights = PointLights::default();
    for k in 0..4 {
        lights.omni.push(OmniLight {
            position: positions[k],
            intensity: Rgb::splat(intensity[k]),
            spot: None,
        });
    }
    lights.times.omni = times.to_vec();
    lights.times.instants = 2;
    for method in METHODS {
        let trials = 5000;
        let mut counts = [[0usize; 4]; 2];
        for seed in 0..trials {
            let trees = LightTrees::build(&lights, &opts(method, seed));
            for (t, c) in counts.iter_mut().enumerate() {
                c[trees.omni.rep_at(0, t as u32) as usize] += 1;
            }
        }
        for (t, c) in counts.iter().enumerate() {
            let present = |k: usize| times[k] == crate::lights::ALWAYS || times[k] == t as u32;
            let total: f32 = (0..4).filter(|&k| present(k)).map(|k| intensity[k]).sum();
            for k in 0..4 {
                let p = if present(k) {
                    (intensity[k] / total) as f64
                } else {
                    0.0
                };
                let f = c[k] as f64 / trials as f64;
                let sigma = (p * (1.0 - p) / trials as f64).sqrt();
                assert!(
                    (f - p).abs() <= 3.0 * sigma + 1e-9,
                    "{method:?} t {t}: light {k} picked {f:.4}, expected {p:.4}"
                );
            }
        }
    }
}

/// The depth-first leaf order: each node's leaves are its children's, one after the other,
/// and a static draw below any node picks each leaf with its share of the node's weight (u on
/// a fine grid: each leaf's measure within 1/K of weight / node weight), never outside the
/// node, never a black leaf (a few lights are black).
#[test]
fn static_draws_below_every_node_follow_the_weights() {
    let mut checked = 0;
    for method in METHODS {
        let mut lights = random_lights(300, 11, true);
        for k in (0..lights.omni.len()).step_by(17) {
            lights.omni[k].intensity = Rgb::ZERO;
        }
        let trees = LightTrees::build(&lights, &opts(method, 2));
        for t in trees.iter().filter(|t| !t.nodes.is_empty()) {
            let root = t.nodes[0].count;
            for (n, nd) in t.nodes.iter().enumerate() {
                let n = n as u32;
                if nd.is_leaf() {
                    assert_eq!(t.leaf_light(t.leaf_position(n)), nd.rep);
                    continue;
                }
                let (a, b) = (nd.children, nd.children + 1);
                for pos in 0..root {
                    assert_eq!(t.holds(n, pos), t.holds(a, pos) || t.holds(b, pos));
                    assert!(!(t.holds(a, pos) && t.holds(b, pos)));
                }
            }
            // Weight of each leaf position.
            let mut w = vec![0.0f64; root as usize];
            for (n, nd) in t.nodes.iter().enumerate().filter(|(_, nd)| nd.is_leaf()) {
                w[t.leaf_position(n as u32) as usize] = nd.weight() as f64;
            }
            const K: usize = 20_000;
            for n in (0..t.nodes.len() as u32).step_by(7) {
                let total = t.nodes[n as usize].weight() as f64;
                if !(total > 0.0) {
                    continue;
                }
                let mut hits = vec![0usize; root as usize];
                for k in 0..K {
                    let pos = t.draw_static(n, (k as f32 + 0.5) / K as f32);
                    assert!(t.holds(n, pos), "node {n}: drawn outside");
                    hits[pos as usize] += 1;
                }
                for pos in (0..root).filter(|&p| t.holds(n, p)) {
                    let share = hits[pos as usize] as f64 / K as f64;
                    let want = w[pos as usize] / total;
                    assert!(
                        (share - want).abs() <= 2.0 / K as f64 + 1e-4 * want,
                        "node {n} leaf {pos}: {share} vs {want}"
                    );
                    if w[pos as usize] == 0.0 {
                        assert_eq!(hits[pos as usize], 0, "a black light was drawn");
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 5000, "{checked}");
}

/// Behind delta bounces with a bounded max_depth, `for_eye_vertex` gives VPL trees of exactly
/// the VPLs at particle vertices ≤ max_depth − 1 − eye vertex, with the per-instant sums of
/// just those, and the full trees (the same object) wherever every VPL may shine.
#[test]
fn vpl_trees_limited_to_the_eye_vertex() {
    use crate::lights::LightTimes;
    let instants = 5;
    for method in METHODS {
        for (seed, n) in [(1, 1), (2, 40), (3, 300)] {
            let mut lights = random_timed_lights(n, seed, instants);
            let mut rng = Rng::new(seed, 5);
            let mut draw = |len: usize| -> Vec<u16> {
                (0..len).map(|_| 1 + (rng.next_u32() % 4) as u16).collect()
            };
            lights.vpl_vertex.indirect = draw(lights.indirect.len());
            lights.vpl_vertex.volume = draw(lights.volume.len());
            lights.vpl_vertex.max_depth = -1;
            let deepest = lights.vpl_vertex.deepest(&lights);
            let trees = LightTrees::build(&lights, &opts(method, seed));
            for v in 1..8u16 {
                assert!(std::ptr::eq(trees.for_eye_vertex(&lights, v), &trees));
            }
            // max_depth 6: eye vertex 1 may use vertices ≤ 4, all of them.
            lights.vpl_vertex.max_depth = 6;
            assert!(std::ptr::eq(trees.for_eye_vertex(&lights, 1), &trees));
            for v in 2..7u16 {
                let k = 5usize.saturating_sub(v as usize).min(deepest);
                let limited = trees.for_eye_vertex(&lights, v);
                if k == deepest {
                    assert!(std::ptr::eq(limited, &trees));
                    continue;
                }
                assert!(std::ptr::eq(limited, trees.for_eye_vertex(&lights, v)));
                assert!(Arc::ptr_eq(&limited.omni, &trees.omni));
                assert!(Arc::ptr_eq(&limited.directional, &trees.directional));
                for (kind, vertices) in [
                    (LightType::Indirect, &lights.vpl_vertex.indirect),
                    (LightType::Volume, &lights.vpl_vertex.volume),
                ] {
                    let tree = limited.get(kind);
                    let mut kept: Vec<u32> = (0..vertices.len() as u32)
                        .filter(|&i| usize::from(vertices[i as usize]) <= k)
                        .collect();
                    let Some(root) = tree.root() else {
                        assert!(kept.is_empty(), "{kind:?} v {v}: empty tree");
                        continue;
                    };
                    let mut leaves = leaves_below(tree).swap_remove(0);
                    leaves.sort_unstable();
                    kept.sort_unstable();
                    assert_eq!(leaves, kept, "{kind:?} v {v}");
                    assert_eq!(root.count as usize, kept.len());
                    let times = common::times(&lights, kind);
                    for t in 0..instants {
                        let sum = kept
                            .iter()
                            .filter(|&&i| LightTimes::present(times, i as usize, t))
                            .fold(Rgb::ZERO, |s, &i| {
                                s + light_data(&lights, kind, i as usize).2
                            });
                        let got = tree.intensity_at(0, t);
                        assert!(
                            close(got, sum, 1e-5),
                            "{kind:?} v {v} t {t}: {got:?} vs {sum:?}"
                        );
                    }
                }
            }
        }
    }
}

/// The pair counts' lights per instant, limited to the VPLs at vertices ≤ k, counted by hand.
#[test]
fn lights_present_per_instant_within_a_vpl_depth() {
    use crate::lights::LightTimes;
    let instants = 4;
    let mut lights = random_timed_lights(50, 7, instants);
    lights.vpl_vertex.indirect = (0..lights.indirect.len())
        .map(|i| 1 + (i % 3) as u16)
        .collect();
    lights.vpl_vertex.volume = (0..lights.volume.len())
        .map(|i| 1 + (i % 2) as u16)
        .collect();
    for k in [0, 1, 2, 3, usize::MAX] {
        let got = lights.present_per_instant_within(k);
        for t in 0..instants {
            let mut want = 0;
            for kind in LightType::ALL {
                let times = common::times(&lights, kind);
                let vertices: &[u16] = match kind {
                    LightType::Indirect => &lights.vpl_vertex.indirect,
                    LightType::Volume => &lights.vpl_vertex.volume,
                    _ => &[],
                };
                want += (0..type_len(&lights, kind))
                    .filter(|&i| LightTimes::present(times, i, t))
                    .filter(|&i| vertices.get(i).is_none_or(|&v| usize::from(v) <= k))
                    .count() as u64;
            }
            assert_eq!(got[t as usize], want, "k {k} t {t}");
        }
    }
    assert_eq!(
        lights.present_per_instant(),
        lights.present_per_instant_within(usize::MAX)
    );
}

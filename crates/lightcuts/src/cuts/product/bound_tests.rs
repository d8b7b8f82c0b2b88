//! Property tests of [`pair_bound`]: over random gather clusters (diffuse, two-sided, glossy
//! plastic and metal points, normals tight to arbitrary) and random light clusters of every
//! type from the real tree builder, the bound is never below the true Σ_g Σ_l S_g M G I_l.
use super::*;
use crate::bsdfs::{
    ConductorIor, Diffuse, MicrofacetDistribution, MicrofacetType, RoughConductor, RoughPlastic,
    Roughness, TwoSided,
};
use crate::emitters::SpotProfile;
use crate::gather::GatherPoint;
use crate::integrators::ShadingPoint;
use crate::lights::{DirectionalLight, OmniLight, OrientedLight, VolumeLight};
use crate::lighttree::BuildOptions;
use crate::math::sampling::Rng;
use crate::math::{Frame, Vec2};
use crate::media::Phase;
use crate::test_util::random_unit as unit;
use crate::textures::Texture;

fn rgb(rng: &mut Rng) -> Rgb {
    Rgb::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
}

/// Diffuse, two-sided diffuse, rough plastic, rough conductor, and the HG phase function of a
/// volume gather point (indices 0..5).
fn materials() -> Vec<Bsdf> {
    let c = Texture::Constant;
    let diffuse = Bsdf::Diffuse(Diffuse {
        reflectance: c(Rgb::new(0.8, 0.5, 0.2)),
    });
    vec![
        diffuse.clone(),
        Bsdf::TwoSided(Box::new(TwoSided {
            front: diffuse,
            back: Bsdf::Diffuse(Diffuse {
                reflectance: c(Rgb::new(0.1, 0.9, 0.4)),
            }),
        })),
        Bsdf::RoughPlastic(RoughPlastic::new(
            c(Rgb::new(0.5, 0.3, 0.2)),
            c(Rgb::ONE),
            MicrofacetDistribution::isotropic(MicrofacetType::Ggx, 0.15),
            1.49,
            false,
        )),
        Bsdf::RoughConductor(RoughConductor {
            ior: ConductorIor {
                eta: c(Rgb::new(0.2, 0.9, 1.1)),
                k: c(Rgb::new(3.9, 2.4, 2.2)),
            },
            specular_reflectance: c(Rgb::ONE),
            roughness: Roughness {
                kind: MicrofacetType::Beckmann,
                alpha_u: c(Rgb::splat(0.3)),
                alpha_v: c(Rgb::splat(0.3)),
                sample_visible: true,
            },
        }),
        Bsdf::Phase(Phase::HenyeyGreenstein { g: 0.4 }),
        // Direction-free: its nodes are not glossy and bound it by its value.
        Bsdf::Phase(Phase::Isotropic),
    ]
}

/// 1 to 40 gather points around `centre`: spread from a pixel footprint to metres, normals
/// from identical to arbitrary, viewers mostly in front (some behind, for two-sided), one
/// material or a mix.
fn random_gather(rng: &mut Rng, centre: Vec3, n_bsdfs: usize) -> GatherTree {
    let n = 1 + (rng.next_u32() % 40) as usize;
    let spread = [1e-3f32, 0.05, 0.5, 2.0][(rng.next_u32() % 4) as usize];
    let base = unit(rng);
    let jitter = [0.0f32, 0.1, 0.7, 3.0][(rng.next_u32() % 4) as usize];
    let mixed = rng.next_u32() % 2 == 0;
    let one = (rng.next_u32() as usize) % n_bsdfs;
    let points = (0..n)
        .map(|_| {
            let nrm = (base + unit(rng) * jitter * rng.next_f32()).normalize();
            let frame = Frame::from_normal(nrm);
            let mut to_view = unit(rng);
            if rng.next_f32() < 0.85 {
                to_view.z = to_view.z.abs().max(1e-3);
            }
            let to_view = to_view.normalize();
            let sp = ShadingPoint {
                p: centre + unit(rng) * spread * rng.next_f32(),
                ng: nrm,
                frame,
                uv: Vec2::ZERO,
                to_view,
                to_view_world: frame.to_world(to_view),
                bsdf: if mixed {
                    (rng.next_u32() as usize) % n_bsdfs
                } else {
                    one
                },
                weight: Rgb::ONE,
                time: 0,
                medium: None,
                lobe: None,
                eye_vertex: 1,
            };
            GatherPoint {
                sp,
                strength: rgb(rng) * (1.0 / n as f32),
            }
        })
        .collect();
    GatherTree::build(points, &materials(), 10.0)
}

const VOLUME_PHASES: [Phase; 3] = [
    Phase::Isotropic,
    Phase::HenyeyGreenstein { g: 0.7 },
    Phase::HenyeyGreenstein { g: -0.7 },
];

/// 1 to 24 lights of `kind` around `centre`.
fn random_lights(rng: &mut Rng, kind: LightType, centre: Vec3) -> PointLights {
    let mut lights = PointLights::default();
    let n = 1 + (rng.next_u32() % 24) as usize;
    let spread = [0.01f32, 0.3, 1.5][(rng.next_u32() % 3) as usize];
    let base = unit(rng);
    let jitter = [0.0f32, 0.3, 3.0][(rng.next_u32() % 3) as usize];
    let (phase_pick, phase_step) = ((rng.next_u32() % 3) as usize, (rng.next_u32() % 2) as usize);
    for _ in 0..n {
        let position = centre + unit(rng) * spread * rng.next_f32();
        let normal = (base + unit(rng) * jitter * rng.next_f32()).normalize();
        let intensity = rgb(rng);
        match kind {
            LightType::Omni => lights.omni.push(OmniLight {
                position,
                intensity,
                spot: (rng.next_u32() % 2 == 0).then(|| (normal, SpotProfile::new(35.0, 20.0))),
            }),
            LightType::Oriented => lights.oriented.push(OrientedLight {
                position,
                normal,
                intensity,
            }),
            LightType::Indirect => lights.indirect.push(OrientedLight {
                position,
                normal,
                intensity,
            }),
            LightType::Directional => lights.directional.push(DirectionalLight {
                direction: -normal,
                intensity,
            }),
            // Volume VPLs travelling along the normals, one phase or a mix of isotropic and
            // HG g = ±0.7.
            LightType::Volume => lights.volume.push(VolumeLight {
                position,
                travel: normal,
                intensity,
                phase: VOLUME_PHASES[(phase_pick + lights.volume.len() * phase_step) % 3],
            }),
        }
    }
    lights.indirect_min_dist2 = [0.0f32, 0.01, 0.25][(rng.next_u32() % 3) as usize];
    lights
}

/// A random gather tree near the origin and a random light tree of `kind` 0.3 to 5.3 away.
fn random_clusters(
    rng: &mut Rng,
    kind: LightType,
    n_bsdfs: usize,
) -> (GatherTree, PointLights, LightTrees) {
    let gc = unit(rng) * 3.0 * rng.next_f32();
    let lc = gc + unit(rng) * (0.3 + 5.0 * rng.next_f32());
    let gt = random_gather(rng, gc, n_bsdfs);
    let lights = random_lights(rng, kind, lc);
    let trees = LightTrees::build(&lights, &BuildOptions::agglomerative(10.0));
    (gt, lights, trees)
}

/// Σ_g Σ_l S_g M G I_l (luminance) over the points below `g` and lights below `l`, without
/// visibility and without the same-side test (the bound must hold even so).
fn truth(
    bsdfs: &[Bsdf],
    lights: &PointLights,
    gt: &GatherTree,
    g: u32,
    lt: &LightTree,
    l: u32,
) -> f32 {
    let gn = &gt.nodes[g as usize];
    let mut stack = vec![l];
    let mut sum = Rgb::ZERO;
    while let Some(k) = stack.pop() {
        let n = &lt.nodes[k as usize];
        if !n.is_leaf() {
            stack.extend([n.children, n.children + 1]);
            continue;
        }
        for gp in &gt.points[gn.start as usize..(gn.start + gn.count) as usize] {
            let geom = light_geometry(lights, lt.kind, n.rep, gp.sp.p).map(|g| g.0);
            let Some(geom) = geom else { continue };
            let m = bsdfs[gp.sp.bsdf].eval(gp.sp.uv, gp.sp.to_view, gp.sp.frame.to_local(geom.wi));
            sum += gp.strength * m * n.intensity * geom.g;
        }
    }
    sum.luminance()
}

#[test]
fn pair_bound_holds_for_random_gather_and_light_clusters() {
    let bsdfs = materials();
    let mut rng = Rng::new(2006, 7);
    let mut lit = [0usize; 5];
    let mut interior_both = 0;
    for trial in 0..1500 {
        let kind = LightType::ALL[trial % 5];
        let (gt, lights, trees) = random_clusters(&mut rng, kind, bsdfs.len());
        let lt = trees.get(kind);
        for _ in 0..12 {
            let g = rng.next_u32() % gt.nodes.len() as u32;
            let l = rng.next_u32() % lt.nodes.len() as u32;
            let bound = pair_bound(&bsdfs, lights.indirect_min_dist2, &gt, g, lt, l);
            let (gn, ln) = (&gt.nodes[g as usize], &lt.nodes[l as usize]);
            if gn.is_leaf() && ln.is_leaf() {
                continue; // exact: bound 0 by definition
            }
            let t = truth(&bsdfs, &lights, &gt, g, lt, l);
            assert!(
                t <= bound * (1.0 + 1e-4) + 1e-12,
                "{kind:?} trial {trial}: truth {t} > bound {bound} (gather {} pts, glossy {}, \
                 lights {})",
                gn.count,
                gn.glossy,
                ln.count
            );
            if t > 0.0 {
                lit[trial % 5] += 1;
                interior_both += (!gn.is_leaf() && !ln.is_leaf()) as usize;
            }
        }
    }
    // Every light type had many non-zero cases, many of them with both sides clustered.
    assert!(lit.iter().all(|&n| n > 400), "{lit:?}");
    assert!(interior_both > 1000, "{interior_both}");
}

/// The bound is not vacuous: for a far, small pair of clusters it is within a small factor
/// of the truth.
#[test]
fn pair_bound_is_tight_for_small_far_clusters() {
    let bsdfs = materials();
    let mut rng = Rng::new(3, 3);
    let mut ratios = vec![];
    for _ in 0..200 {
        let n = Vec3::Y;
        let frame = Frame::from_normal(n);
        let points = (0..16)
            .map(|_| {
                let to_view = Vec3::new(0.3, 0.2, 0.93).normalize();
                GatherPoint {
                    sp: ShadingPoint {
                        p: unit(&mut rng) * 0.01,
                        ng: n,
                        frame,
                        uv: Vec2::ZERO,
                        to_view,
                        to_view_world: frame.to_world(to_view),
                        bsdf: 0,
                        weight: Rgb::ONE,
                        time: 0,
                        medium: None,
                        lobe: None,
                        eye_vertex: 1,
                    },
                    strength: Rgb::splat(1.0 / 16.0),
                }
            })
            .collect();
        let gt = GatherTree::build(points, &bsdfs, 10.0);
        let mut lights = PointLights::default();
        let c = Vec3::new(rng.next_f32() * 2.0 - 1.0, 3.0, rng.next_f32() * 2.0 - 1.0);
        for _ in 0..8 {
            lights.omni.push(OmniLight {
                position: c + unit(&mut rng) * 0.05,
                intensity: Rgb::ONE,
                spot: None,
            });
        }
        let trees = LightTrees::build(&lights, &BuildOptions::agglomerative(10.0));
        let b = pair_bound(&bsdfs, 0.0, &gt, 0, &trees.omni, 0);
        let t = truth(&bsdfs, &lights, &gt, 0, &trees.omni, 0);
        ratios.push(b / t);
    }
    let worst = ratios.iter().cloned().fold(0.0f32, f32::max);
    assert!(
        ratios.iter().all(|&r| r >= 1.0) && worst < 1.2,
        "worst bound/truth {worst}"
    );
}

/// With motion blur: gather points at random instants, lights of moving emitters present at
/// one instant each (a third static). The time-matched bound (Σ_t S_G(t) ⊙ I_L(t)) is never
/// below Σ_g Σ_{l present at t_g} S_g M G I_l.
#[test]
fn pair_bound_holds_with_moving_lights() {
    const T: u32 = 8;
    let bsdfs = materials();
    let mut rng = Rng::new(2006, 11);
    let mut lit = 0usize;
    let mut matched = 0usize;
    for trial in 0..1000 {
        let kind = LightType::ALL[trial % 5];
        let gc = unit(&mut rng) * 3.0 * rng.next_f32();
        let lc = gc + unit(&mut rng) * (0.3 + 5.0 * rng.next_f32());
        let gt0 = random_gather(&mut rng, gc, bsdfs.len());
        let points: Vec<GatherPoint> = gt0
            .points
            .iter()
            .map(|g| {
                let mut g = *g;
                g.sp.time = rng.next_u32() % T;
                g
            })
            .collect();
        let gt = GatherTree::build(points, &bsdfs, 10.0);
        let mut lights = random_lights(&mut rng, kind, lc);
        let n = match kind {
            LightType::Omni => lights.omni.len(),
            LightType::Oriented => lights.oriented.len(),
            LightType::Directional => lights.directional.len(),
            LightType::Indirect => lights.indirect.len(),
            LightType::Volume => lights.volume.len(),
        };
        let times: Vec<u32> = (0..n)
            .map(|_| match rng.next_u32() % 3 {
                0 => crate::lights::ALWAYS,
                _ => rng.next_u32() % T,
            })
            .collect();
        lights.times.instants = T;
        match kind {
            LightType::Omni => lights.times.omni = times,
            LightType::Oriented => lights.times.oriented = times,
            LightType::Directional => lights.times.directional = times,
            LightType::Indirect => lights.times.indirect = times,
            LightType::Volume => lights.times.volume = times,
        }
        let trees = LightTrees::build(&lights, &BuildOptions::agglomerative(10.0));
        let lt = trees.get(kind);
        for _ in 0..12 {
            let g = rng.next_u32() % gt.nodes.len() as u32;
            let l = rng.next_u32() % lt.nodes.len() as u32;
            let (gn, ln) = (&gt.nodes[g as usize], &lt.nodes[l as usize]);
            if gn.is_leaf() && ln.is_leaf() {
                continue;
            }
            matched += time_matched(&gt, g, lt, l).is_some() as usize;
            let bound = pair_bound(&bsdfs, lights.indirect_min_dist2, &gt, g, lt, l);
            // The truth over the lights present at each gather point's instant.
            let mut stack = vec![l];
            let mut sum = Rgb::ZERO;
            while let Some(k) = stack.pop() {
                let nk = &lt.nodes[k as usize];
                if !nk.is_leaf() {
                    stack.extend([nk.children, nk.children + 1]);
                    continue;
                }
                for gp in &gt.points[gn.start as usize..(gn.start + gn.count) as usize] {
                    let geom = light_geometry(&lights, kind, nk.rep, gp.sp.p).map(|g| g.0);
                    let Some(geom) = geom else { continue };
                    let m = bsdfs[gp.sp.bsdf].eval(
                        gp.sp.uv,
                        gp.sp.to_view,
                        gp.sp.frame.to_local(geom.wi),
                    );
                    sum += gp.strength * m * lt.intensity_at(k, gp.sp.time) * geom.g;
                }
            }
            let t = sum.luminance();
            assert!(
                t <= bound * (1.0 + 1e-4) + 1e-12,
                "{kind:?} trial {trial}: truth {t} > bound {bound} ({} points, {} lights)",
                gn.count,
                ln.count
            );
            lit += (t > 0.0) as usize;
        }
    }
    // Coverage: many non-zero cases, most of them through the time-matched bound.
    assert!(
        lit > 1500 && matched > 2000,
        "lit {lit}, time-matched {matched}"
    );
}

/// The refinement rule for spots (`spot_spread`): 16 spots at one point, either turning over
/// 90° (a spot animated over the shutter: one light per instant) or all aimed alike. Seen from
/// a small gather cluster, the turning ones are split on the light side (their union cone is
/// what the bound pays for, and only a light split narrows it); the aligned ones on the gather
/// side, as before (a light split would leave each child the same cone).
#[test]
fn turning_spots_are_refined_on_the_light_side() {
    // Eight diffuse points within a centimetre on a floor (a pixel's footprint).
    let frame = Frame::from_normal(Vec3::Y);
    let points = (0..8)
        .map(|i| GatherPoint {
            sp: ShadingPoint {
                p: Vec3::new(0.001 * i as f32, 0.0, 0.002 * (i % 3) as f32),
                ng: Vec3::Y,
                frame,
                uv: Vec2::ZERO,
                to_view: Vec3::Z,
                to_view_world: Vec3::Y,
                bsdf: 0,
                weight: Rgb::ONE,
                time: 0,
                medium: None,
                lobe: None,
                eye_vertex: 1,
            },
            strength: Rgb::splat(0.125),
        })
        .collect();
    let gt = GatherTree::build(points, &materials(), 10.0);
    let build = |turn: f32| {
        let mut lights = PointLights::default();
        for i in 0..16 {
            let a = turn * i as f32 / 15.0;
            lights.omni.push(OmniLight {
                position: Vec3::new(0.0, 3.0, 0.0),
                intensity: Rgb::ONE,
                spot: Some((
                    Vec3::new(a.sin(), -a.cos(), 0.0),
                    SpotProfile::new(20.0, 10.0),
                )),
            });
        }
        LightTrees::build(&lights, &BuildOptions::agglomerative(10.0)).omni
    };
    let root = &gt.nodes[0];
    assert!(!root.is_leaf(), "a gather cluster of several points");
    let turning = build(std::f32::consts::FRAC_PI_2);
    assert!(!refine_gather(
        RefineRule::Angular,
        &turning,
        root,
        &turning.nodes[0]
    ));
    let aligned = build(0.0);
    assert!(refine_gather(
        RefineRule::Angular,
        &aligned,
        root,
        &aligned.nodes[0]
    ));
}

/// What the deferred bounds of `Cutter::pair` rest on: a pair's bound factors (M_ub, G_ub)
/// also bound each of its four children (a gather or a light split), with the child's own
/// light: over random clusters of every light type, never below the child's truth. (Not
/// always above the child's own bound: the two may come from different material bounds, the
/// cone's and the point-by-point one; `Cutter::tighten` keeps the smaller.)
#[test]
fn a_parents_bound_factors_bound_its_children() {
    let bsdfs = materials();
    let mut rng = Rng::new(2005, 9);
    let mut checked = [0usize; 5];
    for trial in 0..1000 {
        let kind = LightType::ALL[trial % 5];
        let (gt, lights, trees) = random_clusters(&mut rng, kind, bsdfs.len());
        let lt = trees.get(kind);
        let min_d2 = lights.indirect_min_dist2;
        for _ in 0..12 {
            let g = rng.next_u32() % gt.nodes.len() as u32;
            let l = rng.next_u32() % lt.nodes.len() as u32;
            let Some((m_ub, g_ub)) = bound_factors(&bsdfs, min_d2, &gt, g, lt, l) else {
                continue;
            };
            let (gn, ln) = (&gt.nodes[g as usize], &lt.nodes[l as usize]);
            let mut children = vec![];
            if !gn.is_leaf() {
                children.extend([(gn.children, l), (gn.children + 1, l)]);
            }
            if !ln.is_leaf() {
                children.extend([(g, ln.children), (g, ln.children + 1)]);
            }
            for (cg, cl) in children {
                let loose = combine(m_ub, g_ub, met_light(&gt, cg, lt, cl));
                let t = truth(&bsdfs, &lights, &gt, cg, lt, cl);
                assert!(
                    t <= loose * (1.0 + 1e-4) + 1e-12,
                    "{kind:?} trial {trial}: child ({cg}, {cl}) of ({g}, {l}): truth {t}, \
                     parent's factors {loose}; parent: truth {}, bound {}; child bound {}; \
                     counts {} {} light {}",
                    truth(&bsdfs, &lights, &gt, g, lt, l),
                    pair_bound(&bsdfs, min_d2, &gt, g, lt, l),
                    pair_bound(&bsdfs, min_d2, &gt, cg, lt, cl),
                    gn.count,
                    gt.nodes[cg as usize].count,
                    ln.count
                );
                checked[trial % 5] += (t > 0.0) as usize;
            }
        }
    }
    assert!(checked.iter().all(|&n| n > 300), "{checked:?}");
}

//! The same scene, seed and options give bitwise-identical images whatever the thread count.

mod common;

#[test]
fn brute_render_is_bitwise_identical_across_thread_counts() {
    let scene = common::load(
        &common::repo_root().join("scenes/cornell-box/scene.xml"),
        &[],
        Some((48, 40)),
    );
    let a = common::render_brute(&scene, 3, 64, 1);
    let b = common::render_brute(&scene, 3, 64, 2);
    let c = common::render_brute(&scene, 3, 64, 5);
    for name in ["R", "G", "B", "shadow_rays"] {
        let (ca, cb, cc) = (
            a.channel(name).unwrap(),
            b.channel(name).unwrap(),
            c.channel(name).unwrap(),
        );
        assert!(
            ca.iter().any(|v| *v > 0.0),
            "{name} is all zero: the test would prove nothing"
        );
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(ca),
            bits(cb),
            "channel {name} differs between 1 and 2 threads"
        );
        assert_eq!(
            bits(ca),
            bits(cc),
            "channel {name} differs between 1 and 5 threads"
        );
    }
}

//! Helpers shared by the library's unit tests.

use std::path::PathBuf;

/// The public test scenes (`LIGHTCUTS_SCENES`, default `../shared/scenes` beside the repo),
/// or `None` after saying so when the folder is absent, so that such tests skip.
pub fn scenes_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("LIGHTCUTS_SCENES")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/scenes")
        });
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "skipping: scenes folder {} not found (set LIGHTCUTS_SCENES)",
            dir.display()
        );
        None
    }
}

/// A uniformly random unit vector (rejection sampling in the cube).
pub fn random_unit(rng: &mut crate::math::sampling::Rng) -> crate::math::Vec3 {
    loop {
        let v = crate::math::Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0
            - crate::math::Vec3::ONE;
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

/// A `<tag type="kind">` plugin from `test.xml` with these properties, none read yet.
pub fn plugin(
    tag: &str,
    kind: &str,
    props: Vec<(&str, crate::scene_description::Value)>,
) -> crate::scene_description::Plugin {
    use crate::error::Location;
    use crate::scene_description::{Plugin, Property};
    let loc = Location::file(std::path::Path::new("test.xml"));
    let mut p = Plugin::new(tag, kind, loc.clone());
    for (name, value) in props {
        p.props.push(Property {
            name: name.into(),
            value,
            loc: loc.clone(),
            used: std::cell::Cell::new(false),
        });
    }
    p
}

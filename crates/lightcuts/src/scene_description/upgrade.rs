//! Scene-format versions and the in-memory upgrade Mitsuba 3 applies to files written for
//! Mitsuba 0.5/0.6 (`version` < 2.0): camelCase parameter names become snake_case, `<lookAt>`
//! becomes `<lookat>`, identifiers with a reserved leading underscore are renamed, the diffuse
//! BSDF's `diffuse_reflectance` becomes `reflectance`, and texture `uoffset`/`voffset`/`uscale`/
//! `vscale` become a `to_uv` transform (the last two are applied by the parser once the element
//! is read).

/// A `major.minor.patch` scene version; missing parts are 0 (`"1.0"` is 1.0.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Version(pub u32, pub u32, pub u32);

impl Version {
    /// The format this parser speaks natively.
    pub const CURRENT: Version = Version(3, 0, 0);

    pub fn parse(s: &str) -> Option<Version> {
        let parts: Vec<&str> = s.trim().split('.').collect();
        if parts.is_empty() || parts.len() > 3 {
            return None;
        }
        let mut v = [0u32; 3];
        for (i, p) in parts.iter().enumerate() {
            v[i] = p.trim().parse().ok()?;
        }
        Some(Version(v[0], v[1], v[2]))
    }

    /// Files older than 2.0 use Mitsuba 0.x names and need [`camel_to_snake`] etc.
    pub fn needs_upgrade(&self) -> bool {
        *self < Version(2, 0, 0)
    }
}

/// Mitsuba 3's renaming rule: at each lower→upper boundary insert `_` and lower-case the run of
/// capitals that follows (`toWorld` → `to_world`, `intIOR` → `int_ior`).
pub fn camel_to_snake(name: &str) -> String {
    let mut s: Vec<char> = name.chars().collect();
    let mut i = 0;
    while i + 1 < s.len() {
        if s[i].is_ascii_lowercase() && s[i + 1].is_ascii_uppercase() {
            s.insert(i + 1, '_');
            i += 2;
            while i < s.len() && s[i].is_ascii_uppercase() {
                s[i] = s[i].to_ascii_lowercase();
                i += 1;
            }
        }
        i += 1;
    }
    s.into_iter().collect()
}

/// Identifiers starting with `_` are reserved in Mitsuba 3; old files get them renamed.
pub fn upgrade_id(id: &str) -> String {
    if id.starts_with('_') {
        format!("ID{id}__UPGR")
    } else {
        id.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camel_case_names() {
        for (old, new) in [
            ("toWorld", "to_world"),
            ("sampleCount", "sample_count"),
            ("intIOR", "int_ior"),
            ("extIOR", "ext_ior"),
            ("specularReflectance", "specular_reflectance"),
            ("maxDepth", "max_depth"),
            ("fovAxis", "fov_axis"),
            ("already_snake", "already_snake"),
            ("radiance", "radiance"),
            ("", ""),
        ] {
            assert_eq!(camel_to_snake(old), new);
        }
    }

    #[test]
    fn versions() {
        assert_eq!(Version::parse("0.5.0"), Some(Version(0, 5, 0)));
        assert_eq!(Version::parse("1.0"), Some(Version(1, 0, 0)));
        assert_eq!(Version::parse("3.0.0"), Some(Version(3, 0, 0)));
        assert_eq!(Version::parse("x.1"), None);
        assert!(Version(0, 6, 0).needs_upgrade());
        assert!(!Version(2, 1, 0).needs_upgrade());
        assert_eq!(upgrade_id("_a"), "ID_a__UPGR");
        assert_eq!(upgrade_id("a"), "a");
    }
}

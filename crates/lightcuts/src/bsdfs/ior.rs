//! Indices of refraction: Mitsuba's named dielectric IORs (`ior.h`), and RGB approximations
//! of the complex IORs of common conductors.

use crate::color::Rgb;
use crate::error::Result;
use crate::scene_description::{Plugin, Value};

/// Mitsuba 3's table of named dielectric IORs (at ~589 nm).
pub const DIELECTRIC_IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.00004),
    ("hydrogen", 1.00013),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

pub fn dielectric_ior(name: &str) -> Option<f32> {
    let name = name.to_ascii_lowercase();
    DIELECTRIC_IORS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, v)| *v)
}

/// Reads an IOR property that may be a number or a name from [`DIELECTRIC_IORS`], as
/// Mitsuba's `lookup_ior`; `default` is a name from the table.
pub fn lookup_ior(plugin: &Plugin, name: &str, default: &str) -> Result<f32> {
    let v = match plugin.prop(name) {
        None => dielectric_ior(default)
            .ok_or_else(|| plugin.error(format!("unknown default IOR \"{default}\"")))?,
        Some(p) => match &p.value {
            Value::Float(v) => *v as f32,
            Value::Integer(v) => *v as f32,
            Value::String(s) => dielectric_ior(s).ok_or_else(|| {
                let names: Vec<&str> = DIELECTRIC_IORS.iter().map(|(n, _)| *n).collect();
                plugin.error(format!(
                    "unknown IOR name \"{s}\" for \"{name}\" (known: {})",
                    names.join(", ")
                ))
            })?,
            other => {
                return Err(plugin.error(format!(
                    "property \"{name}\" should be a float or an IOR name, found {}",
                    other.type_name()
                )))
            }
        },
    };
    if !(v > 0.0 && v.is_finite()) {
        return Err(plugin.error(format!("\"{name}\" must be a positive IOR, found {v}")));
    }
    Ok(v)
}

/// RGB (eta, k) for named conductors. Mitsuba ships spectral data (from pbrt / Palik); these
/// are that data reduced to linear sRGB primaries, the values other RGB renderers (e.g.
/// Tungsten) use for the same presets.
pub const CONDUCTOR_IORS: &[(&str, [f32; 3], [f32; 3])] = &[
    (
        "Ag",
        [0.155265, 0.116723, 0.138342],
        [4.82835, 3.12225, 2.14696],
    ),
    (
        "Al",
        [1.65746, 0.880369, 0.521229],
        [9.22387, 6.26952, 4.837],
    ),
    (
        "Au",
        [0.143119, 0.374957, 1.44248],
        [3.98316, 2.38572, 1.60322],
    ),
    ("Cr", [4.36968, 2.9167, 1.6547], [5.20643, 4.23136, 3.75495]),
    (
        "Cu",
        [0.200438, 0.924033, 1.10221],
        [3.91295, 2.45285, 2.14219],
    ),
];

/// (eta, k) of a named conductor; `None` for names not tabulated.
pub fn conductor_ior(name: &str) -> Option<(Rgb, Rgb)> {
    CONDUCTOR_IORS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, e, k)| (Rgb(*e), Rgb(*k)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::textures::test_util::*;

    #[test]
    fn lookup_numbers_names_and_defaults() {
        let p = plugin("bsdf", "dielectric");
        assert_eq!(lookup_ior(&p, "int_ior", "bk7").unwrap(), 1.5046);
        assert_eq!(lookup_ior(&p, "ext_ior", "air").unwrap(), 1.000277);
        let p = with(p, "int_ior", Value::String("diamond".into()));
        assert_eq!(lookup_ior(&p, "int_ior", "bk7").unwrap(), 2.419);
        let p = with(p, "ext_ior", Value::Float(1.33));
        assert_eq!(lookup_ior(&p, "ext_ior", "air").unwrap(), 1.33);
        let bad = with(
            plugin("bsdf", "dielectric"),
            "int_ior",
            Value::String("unobtainium".into()),
        );
        let e = lookup_ior(&bad, "int_ior", "bk7").unwrap_err().to_string();
        assert!(e.contains("unobtainium") && e.contains("test.xml"), "{e}");
        let neg = with(plugin("bsdf", "dielectric"), "int_ior", Value::Float(-1.0));
        assert!(lookup_ior(&neg, "int_ior", "bk7").is_err());
    }

    #[test]
    fn conductor_presets_are_metallic() {
        for (name, _, _) in CONDUCTOR_IORS {
            let (eta, k) = conductor_ior(name).unwrap();
            let r = crate::bsdfs::fresnel::fresnel_conductor(1.0, eta, k);
            // Metals reflect most light at normal incidence.
            assert!(r.0.iter().all(|&c| c > 0.3 && c < 1.0), "{name}: {r:?}");
        }
        // Gold and copper are red/yellow: red reflects more than blue.
        for name in ["Au", "Cu"] {
            let (eta, k) = conductor_ior(name).unwrap();
            let r = crate::bsdfs::fresnel::fresnel_conductor(1.0, eta, k);
            assert!(r.r() > r.b(), "{name}");
        }
        assert!(conductor_ior("Xx").is_none());
    }
}

//! `<integrator>`: what the scene asks to be computed, in our terms. Every integrator here
//! sums point lights; of Mitsuba's integrators only the longest light path they trace
//! (`max_depth`) changes what that sum is, so the type decides the default `max_depth`.

use super::IntegratorSpec;
use crate::error::{Diagnostics, Result};
use crate::scene_description::Plugin;

/// Integrators that only wrap others (the image is their first nested integrator's).
const WRAPPERS: [&str; 6] = [
    "aov",
    "moment",
    "stokes",
    "multichannel",
    "irrcache",
    "adaptive",
];

/// Integrators whose image is not light transport at all (ambient occlusion, Mitsuba 3's
/// depth, Mitsuba 0.6's `field`): rendered as `path`, with a warning. Other types are taken as
/// path tracers with Mitsuba's `max_depth` (default −1): Mitsuba's own `path`, `volpath`,
/// `ptracer`, `bdpt`, … and custom ones, such as Bitterli's scenes' `path_guiding_integrator`.
const NOT_LIGHT: [&str; 3] = ["ao", "depth", "field"];

/// Integrators of direct light only (Mitsuba 3's `direct`, its differentiable variants, and
/// 0.6's `direct`): light paths of two segments.
const DIRECT: [&str; 3] = ["direct", "direct_projective", "direct_reparam"];

/// Mitsuba 3's differentiable path tracers, whose `max_depth` defaults to 6.
const PRB: [&str; 4] = ["prb", "prb_basic", "prb_projective", "prb_reparam"];

/// Parameters of Mitsuba's integrators that do not change what we compute.
const IGNORED: [&str; 6] = [
    "rr_depth",
    "hide_emitters",
    "samples_per_pass",
    "timeout",
    "emitter_samples",
    "bsdf_samples",
];

/// The spec of `<integrator>` element `p`; `consumed` collects the elements read (for the
/// unused-property warnings), wrappers' nested integrators included.
pub(super) fn spec<'a>(
    p: &'a Plugin,
    consumed: &mut Vec<&'a Plugin>,
    diag: &Diagnostics,
) -> Result<IntegratorSpec> {
    consumed.push(p);
    for known in IGNORED {
        p.prop(known);
    }
    let kind = p.kind.as_str();
    if WRAPPERS.contains(&kind) {
        if let Some(inner) = p.child_tagged("integrator") {
            return spec(inner, consumed, diag);
        }
        diag.warn_at(
            &p.loc,
            format!(
                "{}: no nested integrator; rendering as `path` (max_depth -1)",
                p.describe()
            ),
        )?;
        return Ok(path(kind, -1));
    }
    let max_depth = if DIRECT.contains(&kind) {
        // Direct light has no path length to choose: Mitsuba's `direct` takes no max_depth.
        2
    } else if PRB.contains(&kind) {
        p.int("max_depth", 6)?
    } else if kind == "vpl" {
        // Mitsuba 0.6's instant radiosity (maxDepth, upgraded to max_depth, defaults to 5).
        p.int("max_depth", 5)?
    } else {
        let d = p.int("max_depth", -1)?;
        if NOT_LIGHT.contains(&kind) {
            diag.warn_at(
                &p.loc,
                format!(
                    "{}: not a light transport integrator; rendering the scene's light as \
                     `path` with max_depth {d}",
                    p.describe()
                ),
            )?;
        }
        d
    };
    Ok(path(kind, max_depth))
}

fn path(kind: &str, max_depth: i64) -> IntegratorSpec {
    IntegratorSpec {
        kind: kind.into(),
        max_depth,
    }
}

#[cfg(test)]
mod tests {
    use crate::error::Diagnostics;
    use crate::scene::{load_str, LoadOptions};
    use std::path::Path;

    /// The scene with integrator element `integrator`: its max_depth and the warnings.
    fn max_depth(integrator: &str) -> (i64, Vec<String>) {
        max_depth_in("3.0.0", integrator)
    }

    fn max_depth_in(version: &str, integrator: &str) -> (i64, Vec<String>) {
        let xml = format!(
            r#"<scene version="{version}">{integrator}
            <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
            <integer name="height" value="4"/></film></sensor></scene>"#
        );
        let diag = Diagnostics::default();
        let s = load_str(&xml, Path::new("."), &LoadOptions::default(), &diag).unwrap();
        (s.integrator.max_depth, diag.warnings())
    }

    #[test]
    fn direct_is_direct_light_only() {
        let (d, w) = max_depth(
            r#"<integrator type="direct"><integer name="emitter_samples" value="4"/></integrator>"#,
        );
        assert_eq!((d, w.len()), (2, 0), "{w:?}");
        assert_eq!(max_depth(r#"<integrator type="direct_projective"/>"#).0, 2);
    }

    #[test]
    fn path_tracers_default_to_mitsubas_depths() {
        assert_eq!(max_depth("").0, -1);
        // A custom plugin (Bitterli's scenes' path guiding): a path tracer, no warning.
        let (d, w) = max_depth(
            r#"<integrator type="path_guiding_integrator"><integer name="max_depth" value="30"/></integrator>"#,
        );
        assert_eq!((d, w.len()), (30, 0), "{w:?}");
        assert_eq!(max_depth(r#"<integrator type="path"/>"#).0, -1);
        assert_eq!(max_depth(r#"<integrator type="volpath"/>"#).0, -1);
        assert_eq!(max_depth(r#"<integrator type="prb"/>"#).0, 6);
        let (d, w) = max_depth(
            r#"<integrator type="path"><integer name="max_depth" value="3"/></integrator>"#,
        );
        assert_eq!((d, w.len()), (3, 0), "{w:?}");
    }

    /// Mitsuba 0.6's camelCase parameters reach the same place.
    #[test]
    fn mitsuba_06_vpl_and_max_depth() {
        let old = |body: &str| max_depth_in("0.6.0", body).0;
        assert_eq!(old(r#"<integrator type="vpl"/>"#), 5);
        assert_eq!(
            old(r#"<integrator type="path"><integer name="maxDepth" value="4"/></integrator>"#),
            4
        );
        assert_eq!(old(r#"<integrator type="direct"/>"#), 2);
    }

    /// A wrapper renders its nested integrator's image: `aov` around a direct-only path.
    #[test]
    fn wrappers_take_the_nested_integrator() {
        let (d, w) = max_depth(
            r#"<integrator type="aov"><string name="aovs" value="dd.y:depth"/>
               <integrator type="path" name="image"><integer name="max_depth" value="2"/></integrator>
               </integrator>"#,
        );
        assert_eq!(d, 2);
        // The AOVs themselves are not written: said, not silently dropped.
        assert!(w.len() == 1 && w[0].contains("aovs"), "{w:?}");
        let (d, w) = max_depth(r#"<integrator type="moment"/>"#);
        assert!(
            d == -1 && w.len() == 1 && w[0].contains("no nested integrator"),
            "{w:?}"
        );
    }

    /// An integrator that is not light transport (ambient occlusion, depth) warns, naming the
    /// file position and the element.
    #[test]
    fn non_lighting_integrators_warn() {
        for kind in ["ao", "depth"] {
            let (d, w) = max_depth(&format!(r#"<integrator type="{kind}"/>"#));
            assert_eq!(d, -1);
            assert!(
                w.len() == 1 && w[0].contains(&format!(r#"<integrator type="{kind}">"#)),
                "{w:?}"
            );
            assert!(w[0].contains(":1:"), "{w:?}");
        }
    }
}

//! Shapes: every Mitsuba shape plugin becomes a [`TriangleMesh`] in world space.
//! One file per plugin (`obj`, `ply`, `serialized`, `rectangle`, `cube`, `sphere`, `disk`,
//! `cylinder`).

mod cube;
mod cylinder;
mod disk;
mod mesh;
mod obj;
mod ply;
mod rectangle;
mod serialized;
mod sphere;

use std::path::{Path, PathBuf};

use crate::error::{Diagnostics, Error, Result};
use crate::scene_description::Plugin;

pub use cube::cube;
pub use cylinder::{cylinder, CYLINDER_SEGMENTS};
pub use disk::{disk, DISK_SEGMENTS};
pub(crate) use mesh::{face_normal_of, shading_normal_of};
pub use mesh::{AreaSampler, SurfacePoint, TriangleMesh};
pub use obj::read_obj;
pub use ply::read_ply;
pub use rectangle::rectangle;
pub use serialized::{read_serialized, serialized_shape_count, SerializedMesh};
pub use sphere::{sphere, SPHERE_RINGS, SPHERE_SEGMENTS};

/// Builds the world-space mesh for a `<shape>` plugin. Ok(None) (after `diag.warn_at`) for
/// shape kinds we do not support (e.g. `bsplinecurve`, `sdfgrid`). `shapegroup` and
/// `instance` are the scene loader's: it places a group's meshes per instance.
pub fn load(plugin: &Plugin, diag: &Diagnostics) -> Result<Option<TriangleMesh>> {
    let mesh = match plugin.kind.as_str() {
        "obj" => obj::load(plugin)?,
        "ply" => ply::load(plugin)?,
        "serialized" => serialized::load(plugin)?,
        "rectangle" => rectangle::load(plugin)?,
        "cube" => cube::load(plugin)?,
        "sphere" => sphere::load(plugin)?,
        "disk" => disk::load(plugin)?,
        "cylinder" => cylinder::load(plugin)?,
        other => {
            diag.warn_at(
                &plugin.loc,
                format!(
                    "{}: shape type \"{other}\" is not supported; it is left out of the scene",
                    plugin.describe()
                ),
            )?;
            return Ok(None);
        }
    };
    Ok(Some(mesh))
}

/// True for the analytic shapes, whose normals stay outward under mirroring transforms (see
/// `finish_analytic`); a moving shape is transformed per instant with the same rule.
pub fn keeps_outward(kind: &str) -> bool {
    matches!(kind, "rectangle" | "cube" | "sphere" | "disk" | "cylinder")
}

/// The `filename` of a file-based shape (already absolute: the XML parser resolves it).
fn filename(plugin: &Plugin) -> Result<PathBuf> {
    match plugin.string_opt("filename")? {
        Some(f) => Ok(PathBuf::from(f)),
        None => Err(plugin.error("missing the \"filename\" property")),
    }
}

/// Reads a whole mesh file (regular files only, see [`crate::files`]).
pub(crate) fn read_regular_file(path: &Path) -> Result<Vec<u8>> {
    crate::files::read(path)
}

/// Wraps an error from reading a mesh file so that it also names the scene element.
fn in_element(plugin: &Plugin, e: Error) -> Error {
    plugin.error(e)
}

/// The common tail of the file-based loaders: check the data, move it to world space, then
/// settle the shading normals the way Mitsuba does (computed when absent, dropped with
/// `face_normals`, zero-length ones repaired).
fn finish_loaded(
    plugin: &Plugin,
    path: &Path,
    mut mesh: TriangleMesh,
    file_wants_face_normals: bool,
) -> Result<TriangleMesh> {
    mesh.validate()
        .map_err(|m| in_element(plugin, Error::format(path, m)))?;
    let to_world = plugin.transform("to_world")?;
    let face_normals = plugin.bool("face_normals", false)? || file_wants_face_normals;
    let flip_normals = plugin.bool("flip_normals", false)?;
    mesh.transform(&to_world, false);
    if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(plugin.error(format!(
            "vertex {i} of \"{}\" is not finite after applying to_world",
            path.display()
        )));
    }
    if face_normals {
        mesh.normals = None;
    } else if mesh.normals.is_none() {
        mesh.compute_vertex_normals();
    } else {
        mesh.repair_normals();
    }
    mesh.flip_normals = flip_normals;
    Ok(mesh)
}

/// The common tail of the analytic shapes: Mitsuba keeps their normals outward under
/// mirroring transforms.
fn finish_analytic(
    plugin: &Plugin,
    mut mesh: TriangleMesh,
    to_world: &crate::math::Transform,
) -> Result<TriangleMesh> {
    let flip_normals = plugin.bool("flip_normals", false)?;
    mesh.transform(to_world, true);
    if mesh.positions.iter().any(|p| !p.is_finite()) {
        return Err(plugin.error("to_world gives non-finite vertex positions"));
    }
    mesh.flip_normals = flip_normals;
    Ok(mesh)
}

#[cfg(test)]
pub(crate) mod test_util {
    use std::path::PathBuf;

    use crate::scene_description::{Plugin, Value};

    pub fn plugin(kind: &str, props: Vec<(&str, Value)>) -> Plugin {
        crate::test_util::plugin("shape", kind, props)
    }

    /// A fresh file under the system temp dir, unique per process and name.
    pub fn temp_file(name: &str, contents: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lightcuts-shapes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join(name);
        std::fs::write(&path, contents).expect("temp file");
        path
    }

    pub use crate::test_util::scenes_dir;
}

#[cfg(test)]
mod tests {
    use super::test_util::plugin;
    use super::*;
    use crate::scene_description::Value;

    #[test]
    fn unsupported_kind_warns_and_is_skipped() {
        let diag = Diagnostics::new(false);
        let p = plugin("bsplinecurve", vec![]);
        assert!(load(&p, &diag).unwrap().is_none());
        assert_eq!(diag.warnings().len(), 1);
        assert!(diag.warnings()[0].contains("bsplinecurve"));
        let strict = Diagnostics::new(true);
        assert!(load(&p, &strict).is_err());
    }

    #[test]
    fn missing_file_names_file_and_element() {
        let diag = Diagnostics::new(false);
        for kind in ["obj", "ply", "serialized"] {
            let p = plugin(
                kind,
                vec![(
                    "filename",
                    Value::String("/nonexistent/dir/mesh.file".into()),
                )],
            );
            let msg = load(&p, &diag).unwrap_err().to_string();
            assert!(msg.contains("/nonexistent/dir/mesh.file"), "{msg}");
            assert!(msg.contains(&format!("<shape type=\"{kind}\">")), "{msg}");
            assert!(msg.contains("test.xml"), "{msg}");
        }
    }

    #[test]
    fn missing_filename_is_an_error() {
        let diag = Diagnostics::new(false);
        let msg = load(&plugin("ply", vec![]), &diag).unwrap_err().to_string();
        assert!(msg.contains("filename"), "{msg}");
    }
}

//! Mitsuba's `obj`: Wavefront OBJ meshes. Polygons are fan-triangulated and vertices are
//! deduplicated per (v, vt, vn) triple, as Mitsuba does; `vt` is flipped vertically unless
//! `flip_tex_coords` is false.

use std::collections::HashMap;
use std::path::Path;

use crate::error::{Error, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// Reads an OBJ file into an object-space mesh (normals and uvs as in the file; a vertex
/// lacking the `vn`/`vt` that others have gets zero, which the caller repairs).
pub fn read_obj(path: &Path, flip_tex_coords: bool) -> Result<TriangleMesh> {
    let bytes = super::read_regular_file(path)?;
    parse(&String::from_utf8_lossy(&bytes), path, flip_tex_coords)
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let path = super::filename(plugin)?;
    let flip = plugin.bool("flip_tex_coords", true)?;
    let mesh = read_obj(&path, flip).map_err(|e| super::in_element(plugin, e))?;
    super::finish_loaded(plugin, &path, mesh, false)
}

/// (v, vt, vn) as 0-based indices into the file's arrays.
type Corner = (u32, Option<u32>, Option<u32>);

struct Parser<'a> {
    path: &'a Path,
    line: usize,
}

impl Parser<'_> {
    fn err(&self, msg: impl std::fmt::Display) -> Error {
        Error::format(self.path, format!("line {}: {msg}", self.line))
    }

    fn float(&self, tok: Option<&str>, what: &str) -> Result<f32> {
        let tok = tok.ok_or_else(|| self.err(format!("missing {what}")))?;
        let v: f32 = tok
            .parse()
            .map_err(|_| self.err(format!("malformed number \"{tok}\" for {what}")))?;
        if !v.is_finite() {
            return Err(self.err(format!("{what} is not finite (\"{tok}\")")));
        }
        Ok(v)
    }

    /// Resolves a 1-based or negative (relative) index against `count` elements.
    fn index(&self, tok: &str, count: usize, what: &str) -> Result<u32> {
        let i: i64 = tok
            .parse()
            .map_err(|_| self.err(format!("malformed {what} index \"{tok}\"")))?;
        let resolved = if i > 0 {
            i - 1
        } else if i < 0 {
            count as i64 + i
        } else {
            return Err(self.err(format!("{what} index 0 (OBJ indices start at 1)")));
        };
        if resolved < 0 || resolved >= count as i64 {
            return Err(self.err(format!(
                "{what} index {i} is out of range ({count} defined so far)"
            )));
        }
        Ok(resolved as u32)
    }
}

fn parse(text: &str, path: &Path, flip_tex_coords: bool) -> Result<TriangleMesh> {
    let mut p = Parser { path, line: 0 };
    let (mut v, mut vt, mut vn) = (Vec::new(), Vec::new(), Vec::new());
    let mut mesh = TriangleMesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    let (mut any_vn, mut any_vt) = (false, false);
    let mut seen: HashMap<Corner, u32> = HashMap::new();
    let mut face: Vec<u32> = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        p.line = n + 1;
        let line = raw.split('#').next().unwrap_or("");
        let mut toks = line.split_whitespace();
        match toks.next() {
            Some("v") => {
                let x = p.float(toks.next(), "vertex x")?;
                let y = p.float(toks.next(), "vertex y")?;
                let z = p.float(toks.next(), "vertex z")?;
                v.push(Vec3::new(x, y, z));
            }
            Some("vt") => {
                let s = p.float(toks.next(), "texture u")?;
                // A 1D texture coordinate is allowed; v defaults to 0.
                let t = match toks.next() {
                    Some(t) => p.float(Some(t), "texture v")?,
                    None => 0.0,
                };
                vt.push(Vec2::new(s, if flip_tex_coords { 1.0 - t } else { t }));
            }
            Some("vn") => {
                let x = p.float(toks.next(), "normal x")?;
                let y = p.float(toks.next(), "normal y")?;
                let z = p.float(toks.next(), "normal z")?;
                vn.push(Vec3::new(x, y, z));
            }
            Some("f") => {
                face.clear();
                for tok in toks {
                    let mut parts = tok.split('/');
                    let iv = p.index(parts.next().unwrap_or(""), v.len(), "vertex")?;
                    let it = match parts.next() {
                        Some("") | None => None,
                        Some(s) => Some(p.index(s, vt.len(), "texture coordinate")?),
                    };
                    let in_ = match parts.next() {
                        Some("") | None => None,
                        Some(s) => Some(p.index(s, vn.len(), "normal")?),
                    };
                    if parts.next().is_some() {
                        return Err(p.err(format!("malformed face vertex \"{tok}\"")));
                    }
                    let key = (iv, it, in_);
                    let next = mesh.positions.len() as u32;
                    let id = *seen.entry(key).or_insert(next);
                    if id == next {
                        mesh.positions.push(v[iv as usize]);
                        uvs.push(it.map_or(Vec2::ZERO, |i| vt[i as usize]));
                        normals.push(in_.map_or(Vec3::ZERO, |i| vn[i as usize]));
                        any_vt |= it.is_some();
                        any_vn |= in_.is_some();
                    }
                    face.push(id);
                }
                // Faces with fewer than three corners (points, edges) produce no triangles.
                for k in 2..face.len() {
                    mesh.indices.push([face[0], face[k - 1], face[k]]);
                }
            }
            // o, g, s, usemtl, mtllib, l, p, ...: nothing to build.
            _ => {}
        }
    }
    if mesh.positions.len() > u32::MAX as usize {
        return Err(Error::format(path, "more than 2^32 distinct vertices"));
    }
    mesh.normals = any_vn.then_some(normals);
    mesh.uvs = any_vt.then_some(uvs);
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::shapes::test_util::{plugin, scenes_dir, temp_file};

    fn parse_str(s: &str) -> Result<TriangleMesh> {
        parse(s, Path::new("t.obj"), true)
    }

    #[test]
    fn quad_with_all_index_forms() {
        let m = parse_str(
            "# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
             vn 0 0 1\ng quad\nf 1/1/1 2/2/1 -2/-2/-1 -1/-1/-1\n",
        )
        .unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.normals.as_ref().unwrap(), &vec![Vec3::Z; 4]);
        // flip_tex_coords: v → 1 - v.
        let uvs = m.uvs.as_ref().unwrap();
        assert_eq!(uvs[0], Vec2::new(0.0, 1.0));
        assert_eq!(uvs[2], Vec2::new(1.0, 0.0));
        let m = parse(
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0.25\nf 1/1 2/1 3/1\n",
            Path::new("t"),
            false,
        )
        .unwrap();
        assert_eq!(m.uvs.as_ref().unwrap()[0], Vec2::new(0.0, 0.25));
        assert!(m.normals.is_none());
    }

    #[test]
    fn dedup_per_triple() {
        // Shared position with different normals gives two vertices; v//vn form.
        let m = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 1//2 3//2 2//2\nf 1//1 2//1 3//1\n")
            .unwrap();
        assert_eq!(m.positions.len(), 6);
        assert_eq!(m.indices, vec![[0, 1, 2], [3, 4, 5], [0, 1, 2]]);
        assert!(m.uvs.is_none());
    }

    #[test]
    fn pentagon_fan() {
        let m = parse_str("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n").unwrap();
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse_str("v 0 0 0\nv 1 x 0\n").unwrap_err().to_string();
        assert!(
            e.contains("t.obj") && e.contains("line 2") && e.contains("\"x\""),
            "{e}"
        );
        let e = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 4") && e.contains("out of range"), "{e}");
        let e = parse_str("v 0 0 0\nf 0 1 1\n").unwrap_err().to_string();
        assert!(e.contains("index 0"), "{e}");
        let e = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("out of range"), "{e}");
        let e = parse_str("v 0 nan 0\n").unwrap_err().to_string();
        assert!(e.contains("t.obj") && e.contains("not finite"), "{e}");
        let e = parse_str("v 0 inf 0\n").unwrap_err().to_string();
        assert!(e.contains("not finite"), "{e}");
        let e = parse_str("v 0 0\n").unwrap_err().to_string();
        assert!(e.contains("missing vertex z"), "{e}");
        let e = parse_str("v 0 0 0\nvt 0 0\nf 1/2 1 1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("texture coordinate index 2"), "{e}");
    }

    #[test]
    fn plugin_options() {
        let path = temp_file(
            "tri.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 1\nf 1//1 2//2 3//2\n",
        );
        let file = Value::String(path.to_string_lossy().into());
        let m = load(&plugin("obj", vec![("filename", file.clone())])).unwrap();
        // The zero-length normal is replaced by the face normal.
        assert_eq!(m.normals.as_ref().unwrap()[0], Vec3::Z);
        let m = load(&plugin(
            "obj",
            vec![
                ("filename", file.clone()),
                ("face_normals", Value::Boolean(true)),
                ("flip_normals", Value::Boolean(true)),
            ],
        ))
        .unwrap();
        assert!(m.normals.is_none());
        assert!(m.flip_normals);
        assert!(m.face_normal(0).normalize().abs_diff_eq(-Vec3::Z, 1e-6));
        // A mirror flips a loaded mesh's face normal (Mitsuba takes it from the winding).
        let mirror =
            crate::math::Transform::new(crate::math::Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0)));
        let m = load(&plugin(
            "obj",
            vec![("filename", file), ("to_world", Value::Transform(mirror))],
        ))
        .unwrap();
        assert!(m.face_normal(0).normalize().abs_diff_eq(Vec3::Z, 1e-6));
        assert!(m.normals.as_ref().unwrap()[1].abs_diff_eq(-Vec3::Z, 1e-6));
    }

    #[test]
    fn real_cornell_boxes() {
        let Some(dir) = scenes_dir() else { return };
        let cbox = dir.join("mitsuba3-cbox/scenes/cbox/meshes");
        let expect = [
            ("cbox_floor.obj", 2),
            ("cbox_ceiling.obj", 4),
            ("cbox_back.obj", 2),
            ("cbox_greenwall.obj", 2),
            ("cbox_redwall.obj", 2),
            ("cbox_luminaire.obj", 2),
            ("cbox_smallbox.obj", 12),
            ("cbox_largebox.obj", 12),
        ];
        for (name, tris) in expect {
            let m = read_obj(&cbox.join(name), true).unwrap();
            assert_eq!(m.triangle_count(), tris, "{name}");
            assert!(m.validate().is_ok());
            let b = m.bounds();
            // The box spans about 0..560 units on each axis.
            assert!(
                b.min.min_element() >= -1.0 && b.max.max_element() <= 560.0,
                "{name}: {b:?}"
            );
            assert!(b.max.max_element() > 100.0, "{name}: {b:?}");
        }
        let m = read_obj(
            &dir.join("meshes-standard/copper/obj/CornellBox-Original.obj"),
            true,
        )
        .unwrap();
        assert!(m.validate().is_ok());
        assert!(m.triangle_count() >= 30, "{}", m.triangle_count());
        let b = m.bounds();
        assert!(
            (b.min.x + 1.02).abs() < 0.05 && (b.max.y - 1.99).abs() < 0.01,
            "{b:?}"
        );
    }
}

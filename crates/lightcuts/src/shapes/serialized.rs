//! Mitsuba's `serialized`: its own mesh format. Little endian: a `0x041C` tag and version
//! (3 or 4), then a zlib stream (flags, v4: a name, counts, positions, optional normals,
//! uvs and colours, u32 triangles). Several meshes may be concatenated; a table of their
//! offsets ends the file and `shape_index` picks one.

use std::io::Read;
use std::path::Path;

use flate2::read::ZlibDecoder;

use crate::error::{Error, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

const FORMAT_TAG: u16 = 0x041C;
const HAS_NORMALS: u32 = 0x0001;
const HAS_TEXCOORDS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const FACE_NORMALS: u32 = 0x0010;
const DOUBLE_PRECISION: u32 = 0x2000;
/// DEFLATE cannot expand data by more than about 1032:1; a header claiming more data than
/// that is corrupt, and we refuse it before allocating.
const MAX_DEFLATE_RATIO: u128 = 1032;

/// One mesh of a `.serialized` file, in object space.
#[derive(Clone, Debug)]
pub struct SerializedMesh {
    /// The shape's name (version 4 files), else empty.
    pub name: String,
    pub mesh: TriangleMesh,
    /// The file asks for face normals (flag `0x0010`).
    pub face_normals: bool,
}

/// Reads mesh number `shape_index` of a `.serialized` file.
pub fn read_serialized(path: &Path, shape_index: u32) -> Result<SerializedMesh> {
    let bytes = super::read_regular_file(path)?;
    parse(&bytes, path, shape_index)
}

/// How many meshes a `.serialized` file holds (from its end-of-file table).
pub fn serialized_shape_count(path: &Path) -> Result<u32> {
    let bytes = super::read_regular_file(path)?;
    header_version(&bytes, 0, path)?;
    shape_count(&bytes, path)
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let path = super::filename(plugin)?;
    let index = plugin.int("shape_index", 0)?;
    let index = u32::try_from(index)
        .map_err(|_| plugin.error(format!("shape_index must be non-negative, found {index}")))?;
    let s = read_serialized(&path, index).map_err(|e| super::in_element(plugin, e))?;
    super::finish_loaded(plugin, &path, s.mesh, s.face_normals)
}

fn u32_at(bytes: &[u8], pos: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        bytes.get(pos..pos + 4)?.try_into().ok()?,
    ))
}

fn u64_at(bytes: &[u8], pos: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        bytes.get(pos..pos + 8)?.try_into().ok()?,
    ))
}

/// Checks the uncompressed tag at `pos` and returns the version.
fn header_version(bytes: &[u8], pos: usize, path: &Path) -> Result<u16> {
    let Some(h) = bytes.get(pos..pos + 4) else {
        return Err(Error::format(
            path,
            format!("file is truncated: no mesh header at byte {pos}"),
        ));
    };
    let tag = u16::from_le_bytes([h[0], h[1]]);
    let version = u16::from_le_bytes([h[2], h[3]]);
    if tag != FORMAT_TAG {
        return Err(Error::format(
            path,
            format!(
                "not a Mitsuba serialized mesh (tag {tag:#06x} at byte {pos}, expected 0x041c)"
            ),
        ));
    }
    if version != 3 && version != 4 {
        return Err(Error::format(
            path,
            format!("unsupported serialized version {version} (expected 3 or 4)"),
        ));
    }
    Ok(version)
}

fn shape_count(bytes: &[u8], path: &Path) -> Result<u32> {
    let len = bytes.len();
    len.checked_sub(4)
        .and_then(|p| u32_at(bytes, p))
        .ok_or_else(|| Error::format(path, "file is too short for the table of meshes at its end"))
}

/// Byte offset of mesh `index`, from the table at the end of the file.
fn mesh_offset(bytes: &[u8], path: &Path, version: u16, index: u32) -> Result<usize> {
    if index == 0 {
        return Ok(0);
    }
    let count = shape_count(bytes, path)?;
    if index >= count {
        return Err(Error::format(
            path,
            format!("shape_index {index} is out of range: the file holds {count} meshes"),
        ));
    }
    let entry = if version == 4 { 8 } else { 4 };
    let table = 4 + entry as u64 * count as u64;
    if table > bytes.len() as u64 {
        return Err(Error::format(
            path,
            format!("the table of {count} meshes does not fit in the file"),
        ));
    }
    let pos = bytes.len() - 4 - entry * (count - index) as usize;
    let offset = if version == 4 {
        u64_at(bytes, pos)
    } else {
        u32_at(bytes, pos).map(u64::from)
    }
    .unwrap_or(u64::MAX);
    if offset >= bytes.len() as u64 {
        return Err(Error::format(
            path,
            format!("mesh {index} starts at byte {offset}, past the end of the file"),
        ));
    }
    Ok(offset as usize)
}

fn parse(bytes: &[u8], path: &Path, index: u32) -> Result<SerializedMesh> {
    let version = header_version(bytes, 0, path)?;
    let offset = mesh_offset(bytes, path, version, index)?;
    if header_version(bytes, offset, path)? != version {
        return Err(Error::format(
            path,
            format!("mesh {index} has a different version"),
        ));
    }
    let compressed = &bytes[offset + 4..];
    let mut z = ZlibDecoder::new(compressed);
    let zerr = |e: std::io::Error| {
        Error::format(
            path,
            format!("mesh {index}: corrupt or truncated compressed data ({e})"),
        )
    };
    let mut word = [0u8; 8];
    z.read_exact(&mut word[..4]).map_err(zerr)?;
    let flags = u32::from_le_bytes([word[0], word[1], word[2], word[3]]);
    let mut name = Vec::new();
    if version == 4 {
        loop {
            let mut c = [0u8; 1];
            z.read_exact(&mut c).map_err(zerr)?;
            if c[0] == 0 {
                break;
            }
            name.push(c[0]);
            if name.len() > 1 << 16 {
                return Err(Error::format(
                    path,
                    format!("mesh {index}: unterminated name"),
                ));
            }
        }
    }
    z.read_exact(&mut word).map_err(zerr)?;
    let vertex_count = u64::from_le_bytes(word);
    z.read_exact(&mut word).map_err(zerr)?;
    let face_count = u64::from_le_bytes(word);
    if vertex_count > u32::MAX as u64 {
        return Err(Error::format(
            path,
            format!("mesh {index}: {vertex_count} vertices is more than 2^32"),
        ));
    }
    let fsize: u128 = if flags & DOUBLE_PRECISION != 0 { 8 } else { 4 };
    let mut per_vertex: u128 = 3;
    for (flag, n) in [(HAS_NORMALS, 3), (HAS_TEXCOORDS, 2), (HAS_COLORS, 3)] {
        if flags & flag != 0 {
            per_vertex += n;
        }
    }
    let need = vertex_count as u128 * per_vertex * fsize + face_count as u128 * 12;
    if need > compressed.len() as u128 * MAX_DEFLATE_RATIO + 1024 {
        return Err(Error::format(
            path,
            format!(
                "mesh {index} claims {vertex_count} vertices and {face_count} triangles, \
                 more than its {} compressed bytes can hold",
                compressed.len()
            ),
        ));
    }
    let mut data = Vec::new();
    (&mut z)
        .take(need as u64)
        .read_to_end(&mut data)
        .map_err(zerr)?;
    if (data.len() as u128) < need {
        return Err(Error::format(
            path,
            format!(
                "mesh {index} is truncated: {} of the {need} bytes of vertex and triangle data",
                data.len()
            ),
        ));
    }
    let nv = vertex_count as usize;
    let mut reader = Floats {
        data: &data,
        pos: 0,
        double: fsize == 8,
    };
    let positions: Vec<Vec3> = (0..nv).map(|_| reader.vec3()).collect();
    let normals = (flags & HAS_NORMALS != 0).then(|| (0..nv).map(|_| reader.vec3()).collect());
    let uvs = (flags & HAS_TEXCOORDS != 0).then(|| {
        (0..nv)
            .map(|_| Vec2::new(reader.next(), reader.next()))
            .collect()
    });
    if flags & HAS_COLORS != 0 {
        // Vertex colours are not used by the renderer.
        reader.pos += nv * 3 * fsize as usize;
    }
    let indices = data[reader.pos..]
        .chunks_exact(12)
        .map(|c| {
            let i = |k: usize| u32::from_le_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
            [i(0), i(4), i(8)]
        })
        .collect();
    let mesh = TriangleMesh {
        positions,
        normals,
        uvs,
        indices,
        flip_normals: false,
    };
    mesh.validate()
        .map_err(|m| Error::format(path, format!("mesh {index}: {m}")))?;
    Ok(SerializedMesh {
        name: String::from_utf8_lossy(&name).into_owned(),
        mesh,
        face_normals: flags & FACE_NORMALS != 0,
    })
}

/// Little-endian floats from a buffer already checked to be long enough.
struct Floats<'a> {
    data: &'a [u8],
    pos: usize,
    double: bool,
}

impl Floats<'_> {
    fn next(&mut self) -> f32 {
        let d = &self.data[self.pos..];
        if self.double {
            self.pos += 8;
            f64::from_le_bytes([d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]]) as f32
        } else {
            self.pos += 4;
            f32::from_le_bytes([d[0], d[1], d[2], d[3]])
        }
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next())
    }
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use flate2::write::ZlibEncoder;
    use flate2::Compression;

    use super::*;
    use crate::scene_description::Value;
    use crate::shapes::test_util::{plugin, scenes_dir, temp_file};

    /// One mesh record: tag, version, then the zlib stream.
    fn record(
        version: u16,
        flags: u32,
        name: &str,
        verts: &[[f64; 8]],
        tris: &[[u32; 3]],
    ) -> Vec<u8> {
        let double = flags & DOUBLE_PRECISION != 0;
        let mut raw = flags.to_le_bytes().to_vec();
        if version == 4 {
            raw.extend(name.bytes());
            raw.push(0);
        }
        raw.extend((verts.len() as u64).to_le_bytes());
        raw.extend((tris.len() as u64).to_le_bytes());
        let put = |raw: &mut Vec<u8>, range: std::ops::Range<usize>| {
            for v in verts {
                for &x in &v[range.clone()] {
                    if double {
                        raw.extend(x.to_le_bytes());
                    } else {
                        raw.extend((x as f32).to_le_bytes());
                    }
                }
            }
        };
        put(&mut raw, 0..3);
        if flags & HAS_NORMALS != 0 {
            put(&mut raw, 3..6);
        }
        if flags & HAS_TEXCOORDS != 0 {
            put(&mut raw, 6..8);
        }
        if flags & HAS_COLORS != 0 {
            put(&mut raw, 0..3);
        }
        for t in tris {
            for i in t {
                raw.extend(i.to_le_bytes());
            }
        }
        let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
        z.write_all(&raw).unwrap();
        let mut out = FORMAT_TAG.to_le_bytes().to_vec();
        out.extend(version.to_le_bytes());
        out.extend(z.finish().unwrap());
        out
    }

    fn file(version: u16, records: &[Vec<u8>]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut offsets = Vec::new();
        for r in records {
            offsets.push(out.len() as u64);
            out.extend(r);
        }
        for o in offsets {
            if version == 4 {
                out.extend(o.to_le_bytes());
            } else {
                out.extend((o as u32).to_le_bytes());
            }
        }
        out.extend((records.len() as u32).to_le_bytes());
        out
    }

    const QUAD: [[f64; 8]; 4] = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0],
        [1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        [0.0, 1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 1.0],
    ];
    const TRIS: [[u32; 3]; 2] = [[0, 1, 2], [0, 2, 3]];

    fn two_meshes(version: u16) -> Vec<u8> {
        file(
            version,
            &[
                record(version, HAS_NORMALS | HAS_TEXCOORDS, "quad", &QUAD, &TRIS),
                record(
                    version,
                    DOUBLE_PRECISION | HAS_COLORS | HAS_TEXCOORDS | FACE_NORMALS,
                    "tri",
                    &QUAD[1..],
                    &[[2, 1, 0]],
                ),
            ],
        )
    }

    #[test]
    fn both_versions_and_shape_indices() {
        for version in [3, 4] {
            let bytes = two_meshes(version);
            let p = Path::new("t.serialized");
            let a = parse(&bytes, p, 0).unwrap();
            assert_eq!(a.name, if version == 4 { "quad" } else { "" });
            assert_eq!(a.mesh.positions[3], Vec3::new(0.0, 1.0, 0.5));
            assert_eq!(a.mesh.indices, TRIS.to_vec());
            assert_eq!(a.mesh.normals.as_ref().unwrap(), &vec![Vec3::Z; 4]);
            assert_eq!(a.mesh.uvs.as_ref().unwrap()[2], Vec2::ONE);
            assert!(!a.face_normals);
            let b = parse(&bytes, p, 1).unwrap();
            assert_eq!(
                b.mesh.positions,
                vec![Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.5)]
            );
            assert_eq!(b.mesh.uvs.as_ref().unwrap()[0], Vec2::new(1.0, 0.0));
            assert_eq!(b.mesh.indices, vec![[2, 1, 0]]);
            assert!(b.mesh.normals.is_none());
            assert!(b.face_normals);
            let e = parse(&bytes, p, 2).unwrap_err().to_string();
            assert!(
                e.contains("t.serialized") && e.contains("out of range") && e.contains("2 meshes"),
                "{e}"
            );
        }
    }

    #[test]
    fn face_normals_flag_reaches_the_plugin() {
        let path = temp_file("two.serialized", &two_meshes(4));
        let file = Value::String(path.to_string_lossy().into());
        let m = load(&plugin(
            "serialized",
            vec![
                ("filename", file.clone()),
                ("shape_index", Value::Integer(1)),
            ],
        ))
        .unwrap();
        assert!(m.normals.is_none());
        let m = load(&plugin("serialized", vec![("filename", file.clone())])).unwrap();
        assert!(m.normals.is_some());
        let e = load(&plugin(
            "serialized",
            vec![("filename", file), ("shape_index", Value::Integer(-1))],
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("shape_index") && e.contains("<shape type=\"serialized\">"),
            "{e}"
        );
    }

    #[test]
    fn corrupt_and_truncated_files_are_errors() {
        let bytes = two_meshes(4);
        let p = Path::new("bad.serialized");
        // Flip bits throughout the first compressed stream: never a panic, and with zlib's
        // checksum, never silently accepted unless the result is a valid mesh.
        for k in 4..40 {
            let mut b = bytes.clone();
            b[k] ^= 0x5a;
            if let Err(e) = parse(&b, p, 0) {
                assert!(e.to_string().contains("bad.serialized"), "{e}");
            }
        }
        let mut b = bytes.clone();
        b[6] ^= 0xff;
        b[7] ^= 0xff;
        let e = parse(&b, p, 0).unwrap_err().to_string();
        assert!(e.contains("corrupt") || e.contains("mesh 0"), "{e}");
        for cut in [0, 3, 10, 30] {
            assert!(parse(&bytes[..cut], p, 0).is_err(), "cut {cut}");
        }
        let mut b = bytes.clone();
        b[0] = 0;
        assert!(parse(&b, p, 0)
            .unwrap_err()
            .to_string()
            .contains("not a Mitsuba"));
        // An absurd vertex count is refused before allocating.
        let huge = record(4, 0, "", &[], &[]);
        let mut raw = 0u32.to_le_bytes().to_vec();
        raw.push(0);
        raw.extend(1_000_000_000u64.to_le_bytes());
        raw.extend(0u64.to_le_bytes());
        let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
        z.write_all(&raw).unwrap();
        let mut big = huge[..4].to_vec();
        big.extend(z.finish().unwrap());
        let e = parse(&big, p, 0).unwrap_err().to_string();
        assert!(e.contains("more than its"), "{e}");
        // Out-of-range triangle indices.
        let bad = file(4, &[record(4, 0, "", &QUAD, &[[0, 1, 4]])]);
        let e = parse(&bad, p, 0).unwrap_err().to_string();
        assert!(e.contains("vertex 4"), "{e}");
        // Non-finite positions.
        let mut nan = QUAD;
        nan[1][1] = f64::NAN;
        let e = parse(&file(4, &[record(4, 0, "", &nan, &TRIS)]), p, 0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("non-finite") && e.contains("bad.serialized"),
            "{e}"
        );
    }

    #[test]
    fn matpreview_all_shapes() {
        let Some(dir) = scenes_dir() else { return };
        let path = dir.join("mitsuba3-matpreview/scenes/matpreview/matpreview.serialized");
        let count = serialized_shape_count(&path).unwrap();
        assert!(count >= 3, "{count}");
        for i in 0..count {
            let s = read_serialized(&path, i).unwrap();
            assert!(s.mesh.triangle_count() > 0, "mesh {i}");
            let b = s.mesh.bounds();
            assert!(
                b.max.max_element() < 100.0 && b.min.min_element() > -100.0,
                "{i}: {b:?}"
            );
            println!(
                "matpreview mesh {i} \"{}\": {} vertices, {} triangles, {b:?}",
                s.name,
                s.mesh.positions.len(),
                s.mesh.triangle_count()
            );
        }
        assert!(read_serialized(&path, count).is_err());
    }
}

//! Mitsuba's `ply`: Stanford PLY meshes, ASCII or binary (either endianness), any scalar
//! types. Reads vertex positions, normals (`nx ny nz`) and uvs (`u v`, `s t`,
//! `texture_u texture_v`, `texture_s texture_t`) and the face list (`vertex_indices` or
//! `vertex_index`), fan-triangulating polygons; everything else is skipped.

use std::path::Path;

use crate::error::{Error, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// Reads a PLY file into an object-space mesh.
pub fn read_ply(path: &Path) -> Result<TriangleMesh> {
    let bytes = super::read_regular_file(path)?;
    parse(&bytes, path)
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let path = super::filename(plugin)?;
    let mesh = read_ply(&path).map_err(|e| super::in_element(plugin, e))?;
    super::finish_loaded(plugin, &path, mesh, false)
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn from_name(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Prop {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Prop>,
}

impl Element {
    /// The fewest bytes (binary) or tokens (ASCII) one instance can take: lists may be empty.
    fn min_units(&self, binary: bool) -> u64 {
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) | Kind::List { count: s, .. } => {
                    if binary {
                        s.size() as u64
                    } else {
                        1
                    }
                }
            })
            .sum()
    }
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Format {
    Ascii,
    Binary { big_endian: bool },
}

struct Header {
    format: Format,
    elements: Vec<Element>,
    /// Byte offset of the body, and the number of header lines before it.
    body: usize,
    lines: usize,
}

fn parse_header(bytes: &[u8], path: &Path) -> Result<Header> {
    let err = |line: usize, msg: String| Error::format(path, format!("line {line}: {msg}"));
    let mut pos = 0;
    let mut line_no = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let rest = &bytes[pos..];
        let Some(nl) = rest.iter().position(|&b| b == b'\n') else {
            return Err(Error::format(
                path,
                "not a complete PLY header (no \"end_header\" line)",
            ));
        };
        line_no += 1;
        pos += nl + 1;
        let line = String::from_utf8_lossy(&rest[..nl]);
        let line = line.trim_end_matches('\r');
        let toks: Vec<&str> = line.split_whitespace().collect();
        if line_no == 1 {
            if toks != ["ply"] {
                return Err(Error::format(
                    path,
                    "not a PLY file (it does not start with \"ply\")",
                ));
            }
            continue;
        }
        match toks.as_slice() {
            [] => {}
            ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, _version] => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Binary { big_endian: false },
                    "binary_big_endian" => Format::Binary { big_endian: true },
                    other => return Err(err(line_no, format!("unknown PLY format \"{other}\""))),
                })
            }
            ["element", name, count] => {
                let count = count
                    .parse::<u64>()
                    .map_err(|_| err(line_no, format!("malformed element count \"{count}\"")))?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            ["property", "list", c, i, name] => {
                let ty = |s: &str| {
                    Scalar::from_name(s)
                        .ok_or_else(|| err(line_no, format!("unknown property type \"{s}\"")))
                };
                let kind = Kind::List {
                    count: ty(c)?,
                    item: ty(i)?,
                };
                push_prop(&mut elements, name, kind).map_err(|m| err(line_no, m))?;
            }
            ["property", t, name] => {
                let s = Scalar::from_name(t)
                    .ok_or_else(|| err(line_no, format!("unknown property type \"{t}\"")))?;
                push_prop(&mut elements, name, Kind::Scalar(s)).map_err(|m| err(line_no, m))?;
            }
            ["end_header"] => break,
            _ => return Err(err(line_no, format!("unexpected header line \"{line}\""))),
        }
    }
    let format = format.ok_or_else(|| Error::format(path, "PLY header has no \"format\" line"))?;
    Ok(Header {
        format,
        elements,
        body: pos,
        lines: line_no,
    })
}

fn push_prop(elements: &mut [Element], name: &str, kind: Kind) -> Result<(), String> {
    let el = elements
        .last_mut()
        .ok_or_else(|| "property before any element".to_string())?;
    el.props.push(Prop {
        name: name.into(),
        kind,
    });
    Ok(())
}

/// Where a value is being read, for messages.
struct Ctx<'a> {
    element: &'a str,
    index: u64,
    prop: &'a str,
}

impl Ctx<'_> {
    fn describe(&self) -> String {
        format!(
            "property \"{}\" of {} {}",
            self.prop, self.element, self.index
        )
    }
}

/// A source of body values: binary or ASCII.
trait Body {
    fn value(&mut self, ty: Scalar, ctx: &Ctx) -> Result<f64>;
}

struct Binary<'a> {
    data: &'a [u8],
    pos: usize,
    big_endian: bool,
    path: &'a Path,
}

impl Body for Binary<'_> {
    fn value(&mut self, ty: Scalar, ctx: &Ctx) -> Result<f64> {
        let n = ty.size();
        let Some(b) = self.data.get(self.pos..self.pos + n) else {
            return Err(Error::format(
                self.path,
                format!(
                    "file is truncated: expected {n} more bytes for {} at byte {}",
                    ctx.describe(),
                    self.pos
                ),
            ));
        };
        self.pos += n;
        let mut buf = [0u8; 8];
        buf[..n].copy_from_slice(b);
        if self.big_endian {
            buf[..n].reverse();
        }
        Ok(match ty {
            Scalar::I8 => buf[0] as i8 as f64,
            Scalar::U8 => buf[0] as f64,
            Scalar::I16 => i16::from_le_bytes([buf[0], buf[1]]) as f64,
            Scalar::U16 => u16::from_le_bytes([buf[0], buf[1]]) as f64,
            Scalar::I32 => i32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
            Scalar::U32 => u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
            Scalar::F32 => f32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
            Scalar::F64 => f64::from_le_bytes(buf),
        })
    }
}

struct Ascii<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
    path: &'a Path,
}

impl Body for Ascii<'_> {
    fn value(&mut self, ty: Scalar, ctx: &Ctx) -> Result<f64> {
        while let Some(&b) = self.data.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self
            .data
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(Error::format(
                self.path,
                format!("file ends early: expected {}", ctx.describe()),
            ));
        }
        let tok = String::from_utf8_lossy(&self.data[start..self.pos]);
        let bad = || {
            Error::format(
                self.path,
                format!(
                    "line {}: malformed number \"{tok}\" for {}",
                    self.line,
                    ctx.describe()
                ),
            )
        };
        match ty {
            Scalar::F32 | Scalar::F64 => tok.parse::<f64>().map_err(|_| bad()),
            _ => tok.parse::<i64>().map(|v| v as f64).map_err(|_| bad()),
        }
    }
}

/// What a vertex property feeds.
#[derive(Clone, Copy, PartialEq)]
enum Slot {
    Pos(usize),
    Normal(usize),
    Uv(usize),
    Skip,
}

fn vertex_slots(el: &Element) -> (Vec<Slot>, bool, bool) {
    let names: Vec<&str> = el.props.iter().map(|p| p.name.as_str()).collect();
    let has = |n: &str| names.contains(&n);
    let has_normals = has("nx") && has("ny") && has("nz");
    let uv_names = [
        ("u", "v"),
        ("s", "t"),
        ("texture_u", "texture_v"),
        ("texture_s", "texture_t"),
    ]
    .into_iter()
    .find(|(u, v)| has(u) && has(v));
    let slots = el
        .props
        .iter()
        .map(|p| {
            if matches!(p.kind, Kind::List { .. }) {
                return Slot::Skip;
            }
            match p.name.as_str() {
                "x" => Slot::Pos(0),
                "y" => Slot::Pos(1),
                "z" => Slot::Pos(2),
                "nx" if has_normals => Slot::Normal(0),
                "ny" if has_normals => Slot::Normal(1),
                "nz" if has_normals => Slot::Normal(2),
                n if uv_names.is_some_and(|(u, _)| u == n) => Slot::Uv(0),
                n if uv_names.is_some_and(|(_, v)| v == n) => Slot::Uv(1),
                _ => Slot::Skip,
            }
        })
        .collect();
    (slots, has_normals, uv_names.is_some())
}

fn parse(bytes: &[u8], path: &Path) -> Result<TriangleMesh> {
    let header = parse_header(bytes, path)?;
    let body = &bytes[header.body..];
    let binary = header.format != Format::Ascii;
    // Check the claimed sizes against the file before allocating anything.
    let mut need: u128 = 0;
    for el in &header.elements {
        need += el.count as u128 * el.min_units(binary) as u128;
    }
    // An ASCII token takes at least one byte plus a separator.
    let available = if binary {
        body.len() as u128
    } else {
        body.len() as u128 / 2 + 1
    };
    if need > available {
        let what = header
            .elements
            .iter()
            .map(|e| format!("{} {}", e.count, e.name))
            .collect::<Vec<_>>()
            .join(", ");
        return Err(Error::format(
            path,
            format!(
                "the header claims {what}, which needs at least {need} {} but the file has only {} bytes after the header",
                if binary { "bytes" } else { "values" },
                body.len()
            ),
        ));
    }
    let mut src: Box<dyn Body> = match header.format {
        Format::Ascii => Box::new(Ascii {
            data: body,
            pos: 0,
            line: header.lines + 1,
            path,
        }),
        Format::Binary { big_endian } => Box::new(Binary {
            data: body,
            pos: 0,
            big_endian,
            path,
        }),
    };
    let mut mesh = TriangleMesh::default();
    let (mut normals, mut uvs) = (None::<Vec<Vec3>>, None::<Vec<Vec2>>);
    let mut seen_vertex = false;
    let mut corners: Vec<u32> = Vec::new();
    for el in &header.elements {
        if el.props.is_empty() {
            continue;
        }
        match el.name.as_str() {
            "vertex" if !seen_vertex => {
                seen_vertex = true;
                if el.count > u32::MAX as u64 {
                    return Err(Error::format(
                        path,
                        format!("{} vertices is more than 2^32", el.count),
                    ));
                }
                let (slots, has_n, has_uv) = vertex_slots(el);
                if !(slots.contains(&Slot::Pos(0))
                    && slots.contains(&Slot::Pos(1))
                    && slots.contains(&Slot::Pos(2)))
                {
                    return Err(Error::format(path, "the vertex element lacks x, y or z"));
                }
                let n = el.count as usize;
                mesh.positions.reserve_exact(n);
                if has_n {
                    normals = Some(Vec::with_capacity(n));
                }
                if has_uv {
                    uvs = Some(Vec::with_capacity(n));
                }
                for i in 0..el.count {
                    let (mut p, mut nn, mut t) = ([0.0f32; 3], [0.0f32; 3], [0.0f32; 2]);
                    for (prop, slot) in el.props.iter().zip(&slots) {
                        let ctx = Ctx {
                            element: &el.name,
                            index: i,
                            prop: &prop.name,
                        };
                        match (prop.kind, *slot) {
                            (Kind::Scalar(ty), Slot::Pos(k)) => p[k] = src.value(ty, &ctx)? as f32,
                            (Kind::Scalar(ty), Slot::Normal(k)) => {
                                nn[k] = src.value(ty, &ctx)? as f32
                            }
                            (Kind::Scalar(ty), Slot::Uv(k)) => t[k] = src.value(ty, &ctx)? as f32,
                            (kind, _) => skip(src.as_mut(), kind, &ctx, path)?,
                        }
                    }
                    let p = Vec3::from(p);
                    if !p.is_finite() {
                        return Err(Error::format(
                            path,
                            format!("vertex {i} has a non-finite position {p:?}"),
                        ));
                    }
                    mesh.positions.push(p);
                    if let Some(ns) = &mut normals {
                        ns.push(Vec3::from(nn));
                    }
                    if let Some(uvs) = &mut uvs {
                        uvs.push(Vec2::from(t));
                    }
                }
            }
            "face" => {
                mesh.indices.reserve(el.count as usize);
                let list = el.props.iter().position(|p| {
                    matches!(p.kind, Kind::List { .. })
                        && (p.name == "vertex_indices" || p.name == "vertex_index")
                });
                if list.is_none() {
                    return Err(Error::format(
                        path,
                        "the face element has no \"vertex_indices\" list",
                    ));
                }
                for i in 0..el.count {
                    for (k, prop) in el.props.iter().enumerate() {
                        let ctx = Ctx {
                            element: &el.name,
                            index: i,
                            prop: &prop.name,
                        };
                        match prop.kind {
                            Kind::List { count, item } if Some(k) == list => {
                                let n = src.value(count, &ctx)?;
                                let n = list_len(n, &ctx, path)?;
                                corners.clear();
                                for _ in 0..n {
                                    let v = src.value(item, &ctx)?;
                                    let nv = mesh.positions.len();
                                    if !(v >= 0.0 && v < nv as f64 && v.fract() == 0.0) {
                                        return Err(Error::format(
                                            path,
                                            format!(
                                                "face {i} refers to vertex {v}, but there are {nv} vertices"
                                            ),
                                        ));
                                    }
                                    corners.push(v as u32);
                                }
                                for c in 2..corners.len() {
                                    mesh.indices.push([corners[0], corners[c - 1], corners[c]]);
                                }
                            }
                            kind => skip(src.as_mut(), kind, &ctx, path)?,
                        }
                    }
                }
            }
            _ => {
                for i in 0..el.count {
                    for prop in &el.props {
                        let ctx = Ctx {
                            element: &el.name,
                            index: i,
                            prop: &prop.name,
                        };
                        skip(src.as_mut(), prop.kind, &ctx, path)?;
                    }
                }
            }
        }
    }
    mesh.normals = normals;
    mesh.uvs = uvs;
    mesh.validate().map_err(|m| Error::format(path, m))?;
    Ok(mesh)
}

fn list_len(n: f64, ctx: &Ctx, path: &Path) -> Result<u64> {
    if n >= 0.0 && n.fract() == 0.0 && n < u32::MAX as f64 {
        Ok(n as u64)
    } else {
        Err(Error::format(
            path,
            format!("bad list length {n} for {}", ctx.describe()),
        ))
    }
}

fn skip(src: &mut dyn Body, kind: Kind, ctx: &Ctx, path: &Path) -> Result<()> {
    match kind {
        Kind::Scalar(ty) => {
            src.value(ty, ctx)?;
        }
        Kind::List { count, item } => {
            let n = list_len(src.value(count, ctx)?, ctx, path)?;
            for _ in 0..n {
                src.value(item, ctx)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::shapes::test_util::{plugin, scenes_dir, temp_file};

    const HEADER_BODY: &str = "comment synthetic\n\
        element vertex 4\n\
        property double x\nproperty float y\nproperty int z\nproperty uchar alpha\n\
        property float nx\nproperty float ny\nproperty float nz\n\
        property float s\nproperty float t\n\
        element edge 1\nproperty int a\nproperty list uchar short b\n\
        element face 2\n\
        property list ushort uint vertex_index\nproperty int flags\n\
        end_header\n";

    /// Rows of (type, value) that match HEADER_BODY.
    fn rows() -> Vec<Vec<(Scalar, f64)>> {
        use Scalar::*;
        let v = |x: f64, y: f64, z: f64, s: f64, t: f64| {
            vec![
                (F64, x),
                (F32, y),
                (I32, z),
                (U8, 255.0),
                (F32, 0.0),
                (F32, 0.0),
                (F32, 1.0),
                (F32, s),
                (F32, t),
            ]
        };
        vec![
            v(0.0, 0.0, 0.0, 0.0, 0.0),
            v(1.5, 0.0, 0.0, 1.0, 0.0),
            v(1.5, 2.0, 0.0, 1.0, 1.0),
            v(0.0, 2.0, -3.0, 0.0, 1.0),
            vec![(I32, 7.0), (U8, 2.0), (I16, -1.0), (I16, 5.0)],
            vec![
                (U16, 4.0),
                (U32, 0.0),
                (U32, 1.0),
                (U32, 2.0),
                (U32, 3.0),
                (I32, -9.0),
            ],
            vec![(U16, 3.0), (U32, 3.0), (U32, 2.0), (U32, 1.0), (I32, 0.0)],
        ]
    }

    fn encode(ty: Scalar, v: f64, big: bool) -> Vec<u8> {
        let mut b = match ty {
            Scalar::I8 => vec![v as i8 as u8],
            Scalar::U8 => vec![v as u8],
            Scalar::I16 => (v as i16).to_le_bytes().to_vec(),
            Scalar::U16 => (v as u16).to_le_bytes().to_vec(),
            Scalar::I32 => (v as i32).to_le_bytes().to_vec(),
            Scalar::U32 => (v as u32).to_le_bytes().to_vec(),
            Scalar::F32 => (v as f32).to_le_bytes().to_vec(),
            Scalar::F64 => v.to_le_bytes().to_vec(),
        };
        if big {
            b.reverse();
        }
        b
    }

    fn file(format: &str) -> Vec<u8> {
        let mut out = format!("ply\nformat {format} 1.0\n{HEADER_BODY}").into_bytes();
        for row in rows() {
            match format {
                "ascii" => {
                    let line: Vec<String> = row.iter().map(|(_, v)| v.to_string()).collect();
                    out.extend(format!("{}\n", line.join(" ")).bytes());
                }
                f => {
                    for (ty, v) in row {
                        out.extend(encode(ty, v, f == "binary_big_endian"));
                    }
                }
            }
        }
        out
    }

    fn check_quad(m: &TriangleMesh) {
        assert_eq!(
            m.positions,
            vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.5, 0.0, 0.0),
                Vec3::new(1.5, 2.0, 0.0),
                Vec3::new(0.0, 2.0, -3.0)
            ]
        );
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3], [3, 2, 1]]);
        assert_eq!(m.normals.as_ref().unwrap(), &vec![Vec3::Z; 4]);
        assert_eq!(
            m.uvs.as_ref().unwrap(),
            &vec![
                Vec2::ZERO,
                Vec2::new(1.0, 0.0),
                Vec2::ONE,
                Vec2::new(0.0, 1.0)
            ]
        );
    }

    #[test]
    fn all_three_encodings_give_the_same_mesh() {
        for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
            let m = parse(&file(format), Path::new("t.ply"))
                .unwrap_or_else(|e| panic!("{format}: {e}"));
            check_quad(&m);
        }
        // CRLF line endings in the header too.
        let crlf = String::from_utf8(file("ascii"))
            .unwrap()
            .replace('\n', "\r\n");
        check_quad(&parse(crlf.as_bytes(), Path::new("t.ply")).unwrap());
    }

    #[test]
    fn truncated_binary_is_an_error_not_a_panic() {
        let full = file("binary_little_endian");
        let body_start = full.len()
            - rows()
                .iter()
                .flatten()
                .map(|(t, _)| t.size())
                .sum::<usize>();
        // Every cut inside the body must fail cleanly (the size check or the reader).
        for cut in body_start..full.len() {
            let e = parse(&full[..cut], Path::new("cut.ply"))
                .unwrap_err()
                .to_string();
            assert!(e.contains("cut.ply"), "{e}");
            assert!(
                e.contains("truncated") || e.contains("needs at least"),
                "{e}"
            );
        }
        let e = parse(&full[..full.len() - 2], Path::new("cut.ply"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("4 more bytes") && e.contains("flags") && e.contains("face 1"),
            "{e}"
        );
        for cut in [0, 3, 20, body_start - 1] {
            assert!(parse(&full[..cut], Path::new("cut.ply")).is_err());
        }
    }

    #[test]
    fn huge_claimed_counts_are_rejected_before_allocating() {
        for format in ["ascii", "binary_little_endian"] {
            let ply = format!(
                "ply\nformat {format} 1.0\nelement vertex 1000000000000\nproperty float x\n\
                 property float y\nproperty float z\nend_header\n0 0 0\n"
            );
            let e = parse(ply.as_bytes(), Path::new("big.ply"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("big.ply") && e.contains("1000000000000 vertex"),
                "{e}"
            );
        }
    }

    #[test]
    fn malformed_ascii_names_the_line() {
        let text = String::from_utf8(file("ascii"))
            .unwrap()
            .replacen("1.5 2 0", "1.5 2x 0", 1);
        let e = parse(text.as_bytes(), Path::new("m.ply"))
            .unwrap_err()
            .to_string();
        // The header has 20 lines; the third vertex is on line 23.
        assert!(
            e.contains("m.ply") && e.contains("line 23") && e.contains("\"2x\""),
            "{e}"
        );
        assert!(e.contains("\"y\" of vertex 2"), "{e}");
    }

    #[test]
    fn bad_indices_and_coordinates() {
        let text = String::from_utf8(file("ascii"))
            .unwrap()
            .replacen("3 3 2 1 0", "3 3 2 4 0", 1);
        let e = parse(text.as_bytes(), Path::new("i.ply"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("face 1 refers to vertex 4"), "{e}");
        let text = String::from_utf8(file("ascii"))
            .unwrap()
            .replacen("1.5 0 0", "1.5 nan 0", 1);
        let e = parse(text.as_bytes(), Path::new("n.ply"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("n.ply") && e.contains("vertex 1") && e.contains("non-finite"),
            "{e}"
        );
        let text = String::from_utf8(file("ascii"))
            .unwrap()
            .replacen("1.5 0 0", "inf 0 0", 1);
        assert!(parse(text.as_bytes(), Path::new("n.ply")).is_err());
        assert!(parse(b"plyx\n", Path::new("x.ply")).is_err());
        assert!(parse(
            b"ply\nformat ascii 1.0\nelement vertex 1\n",
            Path::new("x.ply")
        )
        .is_err());
        let e = parse(
            b"ply\nformat ascii 1.0\nproperty float x\nend_header\n",
            Path::new("x.ply"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 3"), "{e}");
    }

    #[test]
    fn plugin_load_computes_normals_when_absent() {
        let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
                   property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
                   end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        let path = temp_file("tri.ply", ply.as_bytes());
        let file = Value::String(path.to_string_lossy().into());
        let m = load(&plugin("ply", vec![("filename", file.clone())])).unwrap();
        assert_eq!(m.normals.as_ref().unwrap(), &vec![Vec3::Z; 3]);
        let m = load(&plugin(
            "ply",
            vec![("filename", file), ("face_normals", Value::Boolean(true))],
        ))
        .unwrap();
        assert!(m.normals.is_none());
        // A parse error names the scene element as well as the file.
        let bad = temp_file("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 q 0\n");
        let e = load(&plugin(
            "ply",
            vec![("filename", Value::String(bad.to_string_lossy().into()))],
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("<shape type=\"ply\">") && e.contains("bad.ply") && e.contains("line 8"),
            "{e}"
        );
    }

    #[test]
    fn real_meshes() {
        let Some(dir) = scenes_dir() else { return };
        let start = std::time::Instant::now();
        let bunny = read_ply(&dir.join("meshes-standard/common/meshes/bunny.ply")).unwrap();
        println!("bunny.ply (binary) read in {:?}", start.elapsed());
        assert_eq!(bunny.positions.len(), 35947);
        assert_eq!(bunny.triangle_count(), 69451);
        let b = bunny.bounds();
        // The Stanford bunny is about 0.15 units across.
        let size = b.max - b.min;
        assert!(
            size.max_element() > 0.1 && size.max_element() < 0.2,
            "{b:?}"
        );
        for (name, verts, tris) in [
            ("bunny_lowres.ply", 453, 948),
            ("teapot.ply", 1177, 2256),
            ("sphere.ply", 422, 840),
        ] {
            let m = read_ply(&dir.join("meshes-standard/common/meshes").join(name)).unwrap();
            assert_eq!(
                (m.positions.len(), m.triangle_count()),
                (verts, tris),
                "{name}"
            );
        }
        let m = read_ply(&dir.join("meshes-standard/bunny/reconstruction/bun_zipper_res4.ply"))
            .unwrap();
        let start = std::time::Instant::now();
        let full =
            read_ply(&dir.join("meshes-standard/bunny/reconstruction/bun_zipper.ply")).unwrap();
        println!("bun_zipper.ply (ASCII) read in {:?}", start.elapsed());
        assert_eq!(full.triangle_count(), 69451);
        assert_eq!((m.positions.len(), m.triangle_count()), (453, 948));
        let s = read_ply(&dir.join("meshes-standard/common/meshes/sphere.ply")).unwrap();
        let sb = s.bounds();
        assert!(
            sb.max.max_element() > 0.5 && sb.min.min_element() < -0.5,
            "{sb:?}"
        );
    }
}

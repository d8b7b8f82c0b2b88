//! Per-instant cluster data for trees that hold lights of moving emitters (motion blur).
//!
//! A light of a moving emitter exists at one time instant; lights of static emitters at all.
//! A receiver at instant t sees of a cluster only the lights present at t: their summed
//! intensity, and a representative drawn among them ∝ intensity. Nodes with no timed light
//! below keep their own fields (`LightNode::intensity`, `rep`); only the others get a table:
//! the sums and representatives of their static lights, and one entry per instant at which a
//! timed light below exists, sorted by instant. Built bottom-up, choosing each instant's
//! representative between the two children's ∝ their intensity at that instant (so the
//! choice is ∝ intensity among the lights present). A timed light appears in the tables of
//! its ancestors only, and entries of one instant merge: at most (timed lights × depth)
//! entries. Static trees have empty tables.

use super::common::{pick_rep, weight};
use super::LightNode;
use crate::color::Rgb;
use crate::lights::ALWAYS;
use crate::math::sampling::Rng;

/// "No such light" in [`Span::static_rep`], and "no table" in `TimeTables::slot`.
const NONE: u32 = u32::MAX;

/// The first instant of entries that hold consecutive instants (first, first + 1, …), where
/// instant t is entry t − first and needs no search: clusters of one moving emitter's lights
/// over a stretch of the shutter, and their ancestors once every instant is present.
#[inline]
fn dense_start(e: &[TimeEntry]) -> Option<u32> {
    let (a, b) = (e.first()?, e.last()?);
    ((b.instant - a.instant) as usize + 1 == e.len()).then_some(a.instant)
}

/// The entry of `time` in `e`, by index where `dense` is `e`'s [`dense_start`], else by a
/// search.
#[inline]
fn find(e: &[TimeEntry], dense: Option<u32>, time: u32) -> Option<&TimeEntry> {
    match dense {
        Some(first) => e.get(time.checked_sub(first)? as usize),
        None => e
            .binary_search_by_key(&time, |e| e.instant)
            .ok()
            .map(|i| &e[i]),
    }
}

/// One instant of a node's table: the lights below present then (static ones included).
#[derive(Clone, Copy, Debug)]
struct TimeEntry {
    instant: u32,
    rep: u32,
    intensity: Rgb,
}

/// A node's table: its entries and what holds at instants without an entry.
#[derive(Clone, Copy, Debug)]
struct Span {
    first: u32,
    len: u32,
    /// Sum and representative of the static lights below ([`NONE`]: there are none).
    static_intensity: Rgb,
    static_rep: u32,
}

/// The tables of one tree (see the module notes); empty for a static tree.
#[derive(Clone, Debug, Default)]
pub(crate) struct TimeTables {
    /// Per node: index into `spans`, or [`NONE`]; empty when no light is timed.
    slot: Vec<u32>,
    spans: Vec<Span>,
    entries: Vec<TimeEntry>,
}

/// A node as its parent sees it while the tables are built.
struct View {
    static_intensity: Rgb,
    static_rep: u32,
    first: usize,
    len: usize,
}

impl TimeTables {
    /// Builds the tables of `nodes` (root 0): `times[id]` is light `id`'s instant or
    /// [`ALWAYS`], `intensity[id]` its true intensity (the nodes' own sums may be scaled).
    pub fn build(nodes: &[LightNode], times: &[u32], intensity: &[Rgb], rng: &mut Rng) -> Self {
        let mut t = TimeTables::default();
        if nodes.is_empty() || times.iter().all(|&x| x == ALWAYS) {
            return t;
        }
        t.slot = vec![NONE; nodes.len()];
        // Post-order: children before their parent.
        let mut stack = vec![(0u32, false)];
        while let Some((n, done)) = stack.pop() {
            let node = &nodes[n as usize];
            if node.is_leaf() {
                let id = node.rep as usize;
                let instant = times.get(id).copied().unwrap_or(ALWAYS);
                if instant != ALWAYS {
                    let i = intensity[id];
                    t.push_span(
                        n,
                        Rgb::ZERO,
                        NONE,
                        vec![TimeEntry {
                            instant,
                            rep: node.rep,
                            intensity: i,
                        }],
                    );
                }
                continue;
            }
            if !done {
                stack.push((n, true));
                stack.push((node.children, false));
                stack.push((node.children + 1, false));
                continue;
            }
            let (a, b) = (node.children, node.children + 1);
            if t.slot[a as usize] == NONE && t.slot[b as usize] == NONE {
                continue;
            }
            let (va, vb) = (t.view(nodes, a), t.view(nodes, b));
            let static_rep = pick(
                (va.static_rep, va.static_intensity),
                (vb.static_rep, vb.static_intensity),
                rng,
            );
            let ea = &t.entries[va.first..va.first + va.len];
            let eb = &t.entries[vb.first..vb.first + vb.len];
            let (mut i, mut j) = (0, 0);
            let mut merged = Vec::with_capacity(ea.len() + eb.len());
            while i < ea.len() || j < eb.len() {
                let ta = ea.get(i).map_or(u32::MAX, |e| e.instant);
                let tb = eb.get(j).map_or(u32::MAX, |e| e.instant);
                let instant = ta.min(tb);
                // Each side at this instant: its entry, or its static lights.
                let side = |v: &View, e: Option<&TimeEntry>, here: bool| match (here, e) {
                    (true, Some(e)) => (e.rep, e.intensity),
                    _ => (v.static_rep, v.static_intensity),
                };
                let sa = side(&va, ea.get(i), ta == instant);
                let sb = side(&vb, eb.get(j), tb == instant);
                merged.push(TimeEntry {
                    instant,
                    rep: pick(sa, sb, rng),
                    intensity: sa.1 + sb.1,
                });
                i += usize::from(ta == instant);
                j += usize::from(tb == instant);
            }
            t.push_span(
                n,
                va.static_intensity + vb.static_intensity,
                static_rep,
                merged,
            );
        }
        t
    }

    fn push_span(&mut self, node: u32, static_intensity: Rgb, static_rep: u32, e: Vec<TimeEntry>) {
        self.slot[node as usize] = self.spans.len() as u32;
        self.spans.push(Span {
            first: self.entries.len() as u32,
            len: e.len() as u32,
            static_intensity,
            static_rep,
        });
        self.entries.extend(e);
    }

    fn view(&self, nodes: &[LightNode], n: u32) -> View {
        match self.span(n) {
            Some(s) => View {
                static_intensity: s.static_intensity,
                static_rep: s.static_rep,
                first: s.first as usize,
                len: s.len as usize,
            },
            // No timed light below: all its lights are static, its own fields are exact.
            None => View {
                static_intensity: nodes[n as usize].intensity,
                static_rep: nodes[n as usize].rep,
                first: 0,
                len: 0,
            },
        }
    }

    #[inline]
    fn span(&self, node: u32) -> Option<&Span> {
        let s = *self.slot.get(node as usize)?;
        self.spans.get(s as usize)
    }

    fn entry(&self, s: &Span, time: u32) -> Option<&TimeEntry> {
        let e = &self.entries[s.first as usize..(s.first + s.len) as usize];
        find(e, dense_start(e), time)
    }

    /// Intensity of the lights below `node` present at `time`; `None`: the node's own.
    #[inline]
    pub fn intensity_at(&self, node: u32, time: u32) -> Option<Rgb> {
        let s = self.span(node)?;
        Some(
            self.entry(s, time)
                .map_or(s.static_intensity, |e| e.intensity),
        )
    }

    /// Whether `node`'s table is read by index ([`dense_start`]); `None` without a table.
    #[cfg(test)]
    pub fn is_dense(&self, node: u32) -> Option<bool> {
        let s = self.span(node)?;
        let e = &self.entries[s.first as usize..(s.first + s.len) as usize];
        Some(dense_start(e).is_some())
    }

    /// True when `node` has lights of moving emitters below (a table).
    #[inline]
    pub fn is_timed(&self, node: u32) -> bool {
        self.span(node).is_some()
    }

    /// Representative at `time`; `None`: the node's own (also where no light below is
    /// present then, which has zero intensity there).
    #[inline]
    pub fn rep_at(&self, node: u32, time: u32) -> Option<u32> {
        let s = self.span(node)?;
        match self.entry(s, time) {
            Some(e) => Some(e.rep),
            None => (s.static_rep != NONE).then_some(s.static_rep),
        }
    }

    /// Σ_t S(t) ⊙ I(node, t) for receivers with strength S(t) at instant t (`strengths`
    /// sorted by instant, `total` = Σ_t S(t)); `None`: the node's own intensity holds at
    /// every instant. The shorter of the two sorted lists is searched in the longer, so a
    /// pair costs min(k log m, m log k) rather than a table lookup per instant.
    pub fn matched(&self, node: u32, strengths: &[(u32, Rgb)], total: Rgb) -> Option<Rgb> {
        let s = self.span(node)?;
        let e = &self.entries[s.first as usize..(s.first + s.len) as usize];
        // Instants with an entry: S(t) · entry; the rest see the static lights only.
        let (mut timed, mut covered) = (Rgb::ZERO, Rgb::ZERO);
        // Look each receiver instant up (by index in a dense table), unless a sparse table
        // is the shorter list: then search each entry's instant among the receivers.
        let dense = dense_start(e);
        if strengths.len() <= e.len() || dense.is_some() {
            for &(t, st) in strengths {
                if let Some(x) = find(e, dense, t) {
                    timed += st * x.intensity;
                    covered += st;
                }
            }
        } else {
            for x in e {
                if let Ok(i) = strengths.binary_search_by_key(&x.instant, |p| p.0) {
                    timed += strengths[i].1 * x.intensity;
                    covered += strengths[i].1;
                }
            }
        }
        if s.static_intensity.is_black() {
            return Some(timed);
        }
        let rest = total - covered;
        let rest = Rgb::new(rest.r().max(0.0), rest.g().max(0.0), rest.b().max(0.0));
        Some(timed + rest * s.static_intensity)
    }

    pub fn bytes(&self) -> usize {
        self.slot.capacity() * 4
            + self.spans.capacity() * std::mem::size_of::<Span>()
            + self.entries.capacity() * std::mem::size_of::<TimeEntry>()
    }
}

/// A child's representative ∝ the children's intensities; a side without lights
/// ([`NONE`]) is never chosen.
fn pick((rep_a, i_a): (u32, Rgb), (rep_b, i_b): (u32, Rgb), rng: &mut Rng) -> u32 {
    match (rep_a == NONE, rep_b == NONE) {
        (true, _) => rep_b,
        (_, true) => rep_a,
        _ => pick_rep(rep_a, weight(i_a), rep_b, weight(i_b), rng),
    }
}

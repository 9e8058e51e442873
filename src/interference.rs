//! Cable interference at one pose (issue 10, §3): which cables touch each other, and which
//! cables cross a rigid platform.
//!
//! Entry points: [`Interference::new`] compiles a design once; then, at a pose,
//! [`Interference::free_at`] (the fast path for maps: stops at the first contact),
//! [`Interference::at`] (everything, into a reusable [`Report`], no allocation), or
//! [`Interference::pairs`] and [`Interference::platform_crossing`] (the lists `cdpr pose`
//! prints, cable numbers from 1). Over a grid: [`interference_rows`] (a band of rows of the
//! interference-free map), [`interference_map`], and the usable workspace (wrench closure and
//! interference-free) [`usable_map`] / [`usable_boundary`].
//!
//! # The model
//!
//! At the pose (x, y, phi), cable j is the segment from its anchor a_j to its platform point
//! p + R(phi) b_j.
//!
//! - Two cables **interfere** when their segments have a common point other than an endpoint
//!   they share. Cables from the same anchor (or to the same platform point) meet there and
//!   do not interfere at that point; they interfere only when they also overlap beyond it,
//!   which straight segments do only when they are collinear and point the same way. Two
//!   cables with the same anchor *and* the same platform point (a parallelogram pair collapsed
//!   onto one line, as on the paper's point platform) never interfere with each other. Cables
//!   on different `layer`s run in parallel planes and never interfere with each other.
//! - A cable **crosses the platform** (rigid platforms only, whatever its layer) when its
//!   segment enters the interior of the platform's outline: the convex hull of the b_j placed
//!   at the pose. A hull with no interior (one or two distinct b_j, or all of them collinear)
//!   is crossed by nothing; a cable that leaves a hull vertex outwards, or runs along a hull
//!   edge, stays on the boundary and does not cross.
//!
//! A point where the platform sits on another cable's anchor is not a shared endpoint (the
//! two cables share nothing in the design): it counts as a contact.
//!
//! # Tolerance
//!
//! Every test is a distance test against one length, `tol` = [`TOUCH`] times the largest
//! absolute coordinate of the design (anchors, platform points, workspace bounds), the scale of
//! [`crate::robot::ZERO_LENGTH`]. Coordinates carry rounding errors of about 1e-16 of that
//! size, so 1e-9 sits seven orders above them and far below any physical cable diameter.
//!
//! - Two cables interfere when their segments come within `tol` of each other (touching
//!   within the tolerance counts as a common point). Endpoints within `tol` of each other in
//!   the design count as shared.
//! - A cable crosses the platform when some point of it lies deeper than `tol` inside the
//!   outline (the boundary band counts as outside, so a cable attached at a vertex is not
//!   reported because of rounding).
//!
//! # Exactness
//!
//! The segment test uses orientation predicates only where their sign is certain: an endpoint
//! is said to be on one side of the other cable's line only when it is farther than `tol`
//! from that line (a rounding error of the predicate is 1e-16 of the frame size, far below
//! `tol`). When some endpoint is within `tol` of the other line, the test falls back to the
//! four endpoint-to-segment distances, which then decide exactly: if two segments cross and
//! an endpoint of one is within `tol` of the other's line, some endpoint is within `tol` of
//! the other segment. Platform crossing clips the cable (in the platform frame) against the
//! hull's edges moved `tol` inwards (Cyrus-Beck).
//!
//! # Cost
//!
//! Cables with the same anchor, platform point and layer are one *strand*; pairs of strands
//! that can interfere are listed once at compile time, with the kind of endpoint they share.
//! At a pose: one rotation per strand into the platform frame (where the b_j are constants),
//! then O(k^2) pair tests of a few multiplications each, most rejected by the first two
//! orientations, and O(k h) clipping steps for a hull of h edges.

use crate::design::{Design, Platform, limits};
use crate::error::Result;
use crate::grid::Grid;
use std::ops::Range;

/// Relative (to the largest coordinate of the design) distance within which two cables touch.
pub const TOUCH: f64 = 1.0e-9;

// Report keeps one u64 bit mask per cable.
const _: () = assert!(limits::MAX_CABLES <= 64);

/// A hull edge in the platform frame: inside is `n . x >= c`, `n` the unit inward normal.
#[derive(Debug, Clone, Copy)]
struct Edge {
    n: [f64; 2],
    c: f64,
}

/// A design compiled for interference tests (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct Interference {
    rigid: bool,
    /// Per strand: anchor a_g (fixed frame) and platform point b_g (platform frame).
    anchor: Vec<[f64; 2]>,
    plat: Vec<[f64; 2]>,
    /// Per strand: the cables it stands for, as a bit mask over cable indices.
    cables: Vec<u64>,
    /// Pairs of strands (g < h) that share no endpoint: their segments must keep `tol` apart.
    apart: Vec<[usize; 2]>,
    /// Pairs of strands that share one endpoint (anchor or platform point), a fan: they may
    /// meet there only.
    fans: Vec<[usize; 2]>,
    /// Per strand: the hull edge to clip against first (one through b_g, so that a cable
    /// leaving the outline is rejected at once).
    first_edge: Vec<usize>,
    /// Edges of the platform outline, counter-clockwise; empty when it has no interior.
    hull: Vec<Edge>,
    k: usize,
    tol: f64,
    tol2: f64,
}

/// The strands at one pose, in the platform frame: anchor a', direction e = b - a' and
/// |e|^2, in arrays of `N` >= strands (sized to the design, so that nothing of the cap's 64
/// is cleared at every pose).
struct Placed<const N: usize> {
    a: [[f64; 2]; N],
    e: [[f64; 2]; N],
    l: [f64; N],
    /// Bounding box: smallest x, y and largest x, y plus `tol`.
    lo: [[f64; 2]; N],
    hi: [[f64; 2]; N],
}

/// Everything [`Interference::at`] finds at one pose, in fixed-size storage (no allocation).
#[derive(Debug, Clone)]
pub struct Report {
    /// Bit j of `rows[i]`: cables i and j interfere (both ways).
    rows: [u64; limits::MAX_CABLES],
    /// Bit j: cable j crosses the platform.
    crossing: u64,
    k: usize,
}

impl Default for Report {
    fn default() -> Self {
        Report::new()
    }
}

impl Report {
    /// An empty report.
    pub fn new() -> Report {
        Report {
            rows: [0; limits::MAX_CABLES],
            crossing: 0,
            k: 0,
        }
    }

    /// Neither an interfering pair nor a cable crossing the platform.
    pub fn is_free(&self) -> bool {
        self.crossing == 0 && self.rows[..self.k].iter().all(|&r| r == 0)
    }

    /// Whether cables `i` and `j` (indices into `design.cables`) interfere.
    pub fn interferes(&self, i: usize, j: usize) -> bool {
        i < self.k && j < 64 && self.rows[i] >> j & 1 == 1
    }

    /// Whether cable `j` (an index into `design.cables`) crosses the platform.
    pub fn crosses(&self, j: usize) -> bool {
        j < 64 && self.crossing >> j & 1 == 1
    }

    /// The interfering pairs `[i, j]`, cable numbers from 1, i < j, in lexicographic order.
    pub fn pairs(&self) -> impl Iterator<Item = [usize; 2]> + '_ {
        (0..self.k).flat_map(move |i| {
            let above = if i >= 63 { 0 } else { !0u64 << (i + 1) };
            bits(self.rows[i] & above).map(move |j| [i + 1, j + 1])
        })
    }

    /// The cables crossing the platform, numbers from 1, ascending.
    pub fn platform_crossing(&self) -> impl Iterator<Item = usize> + '_ {
        bits(self.crossing).map(|j| j + 1)
    }

    fn clear(&mut self, k: usize) {
        self.rows[..k].fill(0);
        self.crossing = 0;
        self.k = k;
    }
}

/// The indices of the set bits of `mask`, ascending.
fn bits(mut mask: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        if mask == 0 {
            return None;
        }
        let j = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        Some(j)
    })
}

#[inline]
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

#[inline]
fn norm2(a: [f64; 2]) -> f64 {
    dot(a, a)
}

/// Squared distance from `c` to the segment from `a` along `e` (`l2` = |e|^2).
#[inline]
fn point_segment2(c: [f64; 2], a: [f64; 2], e: [f64; 2], l2: f64) -> f64 {
    let v = sub(c, a);
    let t = if l2 > 0.0 {
        (dot(v, e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm2([v[0] - t * e[0], v[1] - t * e[1]])
}

/// Whether the segments from `p1` along `e1` and from `p2` along `e2` (`l1`, `l2` their
/// squared lengths) come within `tol` (`tol2` = tol^2) of each other. See the module docs,
/// "Exactness".
#[inline(always)]
fn segments_touch(
    p1: [f64; 2],
    e1: [f64; 2],
    l1: f64,
    p2: [f64; 2],
    e2: [f64; 2],
    l2: f64,
    tol2: f64,
) -> bool {
    let w = sub(p2, p1);
    let c = cross(e1, e2);
    // sides of p2, q2 = p2 + e2 against the line of cable 1: "far" = beyond tol from it
    let d3 = cross(e1, w);
    let d4 = d3 + c;
    let t1 = tol2 * l1;
    let (far3, far4) = (d3 * d3 > t1, d4 * d4 > t1);
    if far3 & far4 & ((d3 > 0.0) == (d4 > 0.0)) {
        return false;
    }
    // sides of p1, q1 = p1 + e1 against the line of cable 2
    let d1 = cross(w, e2);
    let d2 = d1 - c;
    let t2 = tol2 * l2;
    let (far1, far2) = (d1 * d1 > t2, d2 * d2 > t2);
    if far1 & far2 & ((d1 > 0.0) == (d2 > 0.0)) {
        return false;
    }
    if far1 & far2 & far3 & far4 {
        // each cable strictly straddles the other's line: a proper crossing
        return true;
    }
    let (q1, q2) = (
        [p1[0] + e1[0], p1[1] + e1[1]],
        [p2[0] + e2[0], p2[1] + e2[1]],
    );
    point_segment2(p1, p2, e2, l2) <= tol2
        || point_segment2(q1, p2, e2, l2) <= tol2
        || point_segment2(p2, p1, e1, l1) <= tol2
        || point_segment2(q2, p1, e1, l1) <= tol2
}

/// Whether two segments along `e1` and `e2` (squared lengths `l1`, `l2`) from a shared
/// endpoint have a common point other than it: the shorter one's far end lies within `tol`
/// of the longer one and beyond `tol` from the shared end. With |e_s| <= |e_l| and
/// e_s . e_l > 0 its projection falls on the longer segment, so the distance is the one to
/// the line, |e_s x e_l| / |e_l|; with e_s . e_l <= 0 it is |e_s| > tol.
#[inline(always)]
fn fan_overlap(e1: [f64; 2], l1: f64, e2: [f64; 2], l2: f64, tol2: f64) -> bool {
    let c = cross(e1, e2);
    // `&`, not `&&`: no branch on the (unpredictable) signs
    (dot(e1, e2) > 0.0) & (l1.min(l2) > tol2) & (c * c <= tol2 * l1.max(l2))
}

/// Convex hull of `points`, counter-clockwise, without collinear vertices (monotone chain).
fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    half_hull(p.iter(), &mut hull);
    half_hull(p.iter().rev(), &mut hull);
    hull
}

/// Appends the lower (points in ascending order) or upper (descending) chain of a monotone
/// chain hull, keeping strict left turns only, without its last point (the other's first).
fn half_hull<'a>(points: impl Iterator<Item = &'a [f64; 2]>, hull: &mut Vec<[f64; 2]>) {
    let start = hull.len();
    for &v in points {
        while hull.len() >= start + 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            if cross(sub(b, a), sub(v, a)) > 0.0 {
                break;
            }
            hull.pop();
        }
        hull.push(v);
    }
    hull.pop();
}

/// The edges of the outline with unit inward normals; empty when the hull has no interior.
fn hull_edges(points: &[[f64; 2]]) -> Vec<Edge> {
    let hull = convex_hull(points);
    if hull.len() < 3 {
        return Vec::new();
    }
    (0..hull.len())
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            let d = sub(b, a);
            let len = norm2(d).sqrt();
            let n = [-d[1] / len, d[0] / len];
            Edge { n, c: dot(n, a) }
        })
        .collect()
}

/// The edge to clip a cable ending at `b` against first: one whose line passes within `tol`
/// of `b`, the earlier of two at a vertex (counter-clockwise, edge i - 1 then i), else 0.
fn first_edge(hull: &[Edge], b: [f64; 2], tol: f64) -> usize {
    let on = |i: usize| (dot(hull[i].n, b) - hull[i].c).abs() <= tol;
    let h = hull.len();
    (0..h)
        .find(|&i| on(i) && !on((i + h - 1) % h))
        .or_else(|| (0..h).find(|&i| on(i)))
        .unwrap_or(0)
}

impl Interference {
    /// Validates and compiles a design (its cables' layers included).
    pub fn new(design: &Design) -> Result<Interference> {
        design.validate()?;
        let tol = TOUCH * design.extent();
        let tol2 = tol * tol;
        let (mut anchor, mut plat, mut layer, mut cables) = (vec![], vec![], vec![], vec![]);
        for (j, c) in design.cables.iter().enumerate() {
            let (a, b, l) = (c.base, c.platform_point(), c.layer);
            let found =
                (0..anchor.len()).find(|&g| anchor[g] == a && plat[g] == b && layer[g] == l);
            let g = found.unwrap_or_else(|| {
                anchor.push(a);
                plat.push(b);
                layer.push(l);
                cables.push(0u64);
                anchor.len() - 1
            });
            cables[g] |= 1u64 << j;
        }
        let (mut apart, mut fans) = (Vec::new(), Vec::new());
        for g in 0..anchor.len() {
            for h in g + 1..anchor.len() {
                let same_anchor = norm2(sub(anchor[g], anchor[h])) <= tol2;
                let same_plat = norm2(sub(plat[g], plat[h])) <= tol2;
                if layer[g] != layer[h] || (same_anchor && same_plat) {
                    continue;
                }
                if same_anchor || same_plat {
                    fans.push([g, h]);
                } else {
                    apart.push([g, h]);
                }
            }
        }
        let rigid = design.platform == Platform::Rigid;
        let hull = if rigid { hull_edges(&plat) } else { Vec::new() };
        let first_edge = plat.iter().map(|&b| first_edge(&hull, b, tol)).collect();
        Ok(Interference {
            rigid,
            anchor,
            plat,
            cables,
            apart,
            fans,
            first_edge,
            hull,
            k: design.cables.len(),
            tol,
            tol2,
        })
    }

    /// The contact distance `tol`, metres (see the module docs).
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// Whether the platform's outline has an interior (a rigid platform whose b_j are not all
    /// on one line); only then can a cable cross it.
    pub fn has_outline(&self) -> bool {
        !self.hull.is_empty()
    }

    /// The strands at the pose in the platform frame: a' = R(phi)^T (a_g - p), e = b_g - a'.
    #[inline(always)]
    fn place<const N: usize>(&self, x: f64, y: f64, phi: f64) -> Placed<N> {
        let (s, c) = if self.rigid {
            phi.sin_cos()
        } else {
            (0.0, 1.0)
        };
        let mut p = Placed {
            a: [[0.0; 2]; N],
            e: [[0.0; 2]; N],
            l: [0.0; N],
            lo: [[0.0; 2]; N],
            hi: [[0.0; 2]; N],
        };
        for g in 0..self.anchor.len() {
            let (dx, dy) = (self.anchor[g][0] - x, self.anchor[g][1] - y);
            let a = [c * dx + s * dy, c * dy - s * dx];
            let e = sub(self.plat[g], a);
            p.a[g] = a;
            p.e[g] = e;
            p.l[g] = norm2(e);
            let b = self.plat[g];
            p.lo[g] = [a[0].min(b[0]), a[1].min(b[1])];
            p.hi[g] = [a[0].max(b[0]) + self.tol, a[1].max(b[1]) + self.tol];
        }
        p
    }

    /// Whether strands g and h, sharing no endpoint, touch.
    #[inline(always)]
    fn apart_touch<const N: usize>(&self, [g, h]: [usize; 2], p: &Placed<N>) -> bool {
        // boxes more than tol apart: no contact (one branch for the four comparisons)
        let boxes_apart = (p.lo[h][0] > p.hi[g][0])
            | (p.lo[g][0] > p.hi[h][0])
            | (p.lo[h][1] > p.hi[g][1])
            | (p.lo[g][1] > p.hi[h][1]);
        !boxes_apart && segments_touch(p.a[g], p.e[g], p.l[g], p.a[h], p.e[h], p.l[h], self.tol2)
    }

    /// Whether strands g and h, sharing an endpoint, overlap beyond it (from a shared
    /// platform point the directions are -e, which changes neither e_g . e_h nor e_g x e_h).
    #[inline(always)]
    fn fan_touch<const N: usize>(&self, [g, h]: [usize; 2], p: &Placed<N>) -> bool {
        fan_overlap(p.e[g], p.l[g], p.e[h], p.l[h], self.tol2)
    }

    /// Whether strand `g`, from `s` to b_g (platform frame), goes deeper than `tol` into the
    /// outline: Cyrus-Beck clipping against the edges moved `tol` inwards, open interval.
    #[inline(always)]
    fn enters(&self, g: usize, s: [f64; 2]) -> bool {
        if self.hull.is_empty() {
            return false;
        }
        let e = self.plat[g];
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let first = self.first_edge[g];
        for edge in self.hull[first..].iter().chain(&self.hull[..first]) {
            let fs = dot(edge.n, s) - edge.c - self.tol;
            let fe = dot(edge.n, e) - edge.c - self.tol;
            if fs <= 0.0 && fe <= 0.0 {
                return false;
            }
            if fs <= 0.0 {
                t0 = t0.max(fs / (fs - fe));
            } else if fe <= 0.0 {
                t1 = t1.min(fs / (fs - fe));
            }
            if t0 >= t1 {
                return false;
            }
        }
        true
    }

    /// Everything at the pose (x, y, phi) into `out` (cleared first); no allocation.
    pub fn at(&self, x: f64, y: f64, phi: f64, out: &mut Report) {
        match self.anchor.len() {
            0..=8 => self.at_n::<8>(x, y, phi, out),
            9..=16 => self.at_n::<16>(x, y, phi, out),
            _ => self.at_n::<{ limits::MAX_CABLES }>(x, y, phi, out),
        }
    }

    fn at_n<const N: usize>(&self, x: f64, y: f64, phi: f64, out: &mut Report) {
        out.clear(self.k);
        let p = self.place::<N>(x, y, phi);
        let touching = (self.apart.iter().filter(|&&t| self.apart_touch(t, &p)))
            .chain(self.fans.iter().filter(|&&t| self.fan_touch(t, &p)));
        for &[g, h] in touching {
            let (cg, ch) = (self.cables[g], self.cables[h]);
            for i in bits(cg) {
                out.rows[i] |= ch;
            }
            for j in bits(ch) {
                out.rows[j] |= cg;
            }
        }
        for g in 0..self.anchor.len() {
            if self.enters(g, p.a[g]) {
                out.crossing |= self.cables[g];
            }
        }
    }

    /// Whether the pose (x, y, phi) has neither an interfering pair nor a cable crossing the
    /// platform; stops at the first contact found.
    pub fn free_at(&self, x: f64, y: f64, phi: f64) -> bool {
        match self.anchor.len() {
            0..=8 => self.free_at_n::<8>(x, y, phi),
            9..=16 => self.free_at_n::<16>(x, y, phi),
            _ => self.free_at_n::<{ limits::MAX_CABLES }>(x, y, phi),
        }
    }

    fn free_at_n<const N: usize>(&self, x: f64, y: f64, phi: f64) -> bool {
        let p = self.place::<N>(x, y, phi);
        if self.fans.iter().any(|&t| self.fan_touch(t, &p))
            || self.apart.iter().any(|&t| self.apart_touch(t, &p))
        {
            return false;
        }
        !(0..self.anchor.len()).any(|g| self.enters(g, p.a[g]))
    }

    /// The interfering pairs `[i, j]` at the pose, cable numbers from 1, i < j, sorted.
    pub fn pairs(&self, x: f64, y: f64, phi: f64) -> Vec<[usize; 2]> {
        let mut r = Report::new();
        self.at(x, y, phi, &mut r);
        r.pairs().collect()
    }

    /// The cables crossing the platform at the pose, numbers from 1, ascending.
    pub fn platform_crossing(&self, x: f64, y: f64, phi: f64) -> Vec<usize> {
        let mut r = Report::new();
        self.at(x, y, phi, &mut r);
        r.platform_crossing().collect()
    }
}

/// Poses of a grid counted by [`interference_rows`], mergeable across row bands.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FreeCount {
    /// Poses counted.
    pub poses: usize,
    /// Poses with neither an interfering pair nor a cable crossing the platform.
    pub free: usize,
}

impl FreeCount {
    /// Adds another band's counts.
    pub fn merge(&mut self, o: &FreeCount) {
        self.poses += o.poses;
        self.free += o.free;
    }

    /// `global.interference_free`: free poses over poses (0 for no pose).
    pub fn ratio(&self) -> f64 {
        if self.poses > 0 {
            self.free as f64 / self.poses as f64
        } else {
            0.0
        }
    }
}

/// The interference-free map on rows `rows` of `grid`, at the grid's `phi`: 1 where the pose
/// has neither an interfering pair nor a cable crossing the platform
/// ([`Interference::free_at`]), 0 elsewhere, into `out` (row-major, x fastest, indexed from
/// the band's first row, at least `rows.len() * grid.nx` entries). Bands are independent.
pub fn interference_rows(
    f: &Interference,
    grid: &Grid,
    rows: Range<usize>,
    out: &mut [u8],
) -> FreeCount {
    let xs: Vec<f64> = (0..grid.nx).map(|i| grid.x_at(i)).collect();
    let mut count = FreeCount::default();
    for (band_row, r) in rows.enumerate() {
        let y = grid.y_at(r);
        let row = &mut out[band_row * grid.nx..(band_row + 1) * grid.nx];
        for (o, &x) in row.iter_mut().zip(&xs) {
            let free = f.free_at(x, y, grid.phi);
            *o = free as u8;
            count.free += free as usize;
        }
        count.poses += grid.nx;
    }
    count
}

/// The interference-free map of the whole grid and its counts, single-threaded.
pub fn interference_map(f: &Interference, grid: &Grid) -> (Vec<u8>, FreeCount) {
    let mut map = vec![0u8; grid.poses()];
    let count = interference_rows(f, grid, 0..grid.ny, &mut map);
    (map, count)
}

/// The usable workspace: 1 where the pose is wrench-closure and interference-free (both maps
/// of the same grid, 0/1 or non-zero = inside).
pub fn usable_map(wrench_closure: &[u8], interference_free: &[u8]) -> Vec<u8> {
    wrench_closure
        .iter()
        .zip(interference_free)
        .map(|(&w, &f)| (w != 0 && f != 0) as u8)
        .collect()
}

/// The boundary of the usable workspace as segments in metres, for a dashed outline: the
/// marching squares of [`crate::render::contour::wcw_boundary`] on [`usable_map`].
pub fn usable_boundary(
    wrench_closure: &[u8],
    interference_free: &[u8],
    grid: &Grid,
) -> Vec<[[f64; 2]; 2]> {
    crate::render::contour::wcw_boundary(&usable_map(wrench_closure, interference_free), grid)
}

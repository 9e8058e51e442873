//! Cable interference at one pose (issue 10, §3): which cables touch each other, and which
//! cables cross a rigid platform.
//!
//! Entry points: [`Interference::new`] compiles a design once; then, at a pose,
//! [`Interference::free_at`] (the fast path for maps: stops at the first contact),
//! [`Interference::at`] (everything, into a reusable [`Report`], no allocation), or
//! [`Interference::pairs`] and [`Interference::platform_crossing`] (the lists `cdpr pose`
//! prints, cable numbers from 1). Over a grid: [`interference_rows`] (a band of rows of the
//! interference-free map), [`interference_map`], and the usable workspace (wrench closure and
//! interference-free) [`usable_map`] (its outline: [`crate::render::contour::usable_boundary`]).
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
//! orientations, and O(k h) clipping steps for a hull of h edges. A map decides most poses a
//! row at a time instead (next section): 512 x 512 of rigid8p or rigid4x in well under 1 ms,
//! against about 10 ms pose by pose.
//!
//! # Maps
//!
//! [`interference_rows`] gives at every cell centre exactly the answer of
//! [`Interference::free_at`], bit for bit, but decides most cells a row at a time. Along a
//! row (y and phi fixed) the anchor in the platform frame is a' = a0 + x (-cos phi, sin phi),
//! and e = b - a'; so w = a'_h - a'_g is constant, and every quantity whose sign the per-pose
//! test takes is affine in x: a pair's four orientations, a fan's e_g x e_h, and for the
//! platform crossing the depths fs_i of a' inside the hull's edges moved `tol` inwards and the
//! clipping comparisons Q_ij = fs_j fe_i - fs_i fe_j (entry parameter t_i below exit
//! parameter t_j exactly when Q_ij > 0; fe_i, the same depth of b_g, is a constant). For each
//! such function the row filter finds the cells where it may lie within a threshold of 0 (one
//! division, widened by 1/16 of a cell); on the other cells its sign is known, and the
//! test's answer follows from the signs. A cell where some pair touches or some cable crosses
//! for certain is 0, one where every test is certainly free is 1, and every other cell goes
//! through `free_at` itself. That leaves exact contacts (collinear cables, a cable along a
//! hull edge, a tangency) to the per-pose test: there the answer is the rounding's, and the
//! filter never guesses it.
//!
//! Thresholds, with X the largest absolute coordinate of the design and of the grid's bounds
//! (so |a'| < 3 X, |e| < 4.5 X, and the per-pose lengths and depths stay below 10 X):
//! orientations and cross products 8 TOUCH X^2, which is 3.5 TOUCH X^2 beyond the per-pose
//! test's own band tol |e| < 4.5 TOUCH X^2; depths TOUCH X; clipping comparisons TOUCH X^2,
//! and an entry edge needs fe_i > TOUCH X (so that t_i rounds below 1). Rounding errors are
//! below 10^3 eps X^2 (eps = 2.2e-16) in the per-pose products and the filter's coefficients,
//! below 10^2 eps X in depths, and the rounded t_i, t_j compare right once |Q_ij| exceeds
//! 4 eps (7.5 X)^2. Every margin is four or more orders above the error it covers: a sign the
//! filter takes as known is the one the per-pose test computes, beyond the test's own
//! threshold. A grid with coordinates outside 1e-60..1e60 or cells narrower than 1e-6 X
//! (where a band's end could be placed 1/16 of a cell off) goes pose by pose.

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
    /// The largest absolute coordinate of the design ([`Design::extent`]).
    extent: f64,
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
            extent: design.extent(),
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

    /// (sin phi, cos phi) of the platform's orientation; (0, 1) for a point platform.
    fn rotation(&self, phi: f64) -> (f64, f64) {
        if self.rigid {
            phi.sin_cos()
        } else {
            (0.0, 1.0)
        }
    }

    /// The strands at the pose in the platform frame: a' = R(phi)^T (a_g - p), e = b_g - a',
    /// with (s, c) = [`Self::rotation`].
    #[inline(always)]
    fn place<const N: usize>(&self, x: f64, y: f64, (s, c): (f64, f64)) -> Placed<N> {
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

    /// How far `v` (platform frame) lies inside `edge` moved `tol` inwards (negative outside).
    #[inline(always)]
    fn inside(&self, edge: &Edge, v: [f64; 2]) -> f64 {
        dot(edge.n, v) - edge.c - self.tol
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
            let fs = self.inside(edge, s);
            let fe = self.inside(edge, e);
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
        let sc = self.rotation(phi);
        match self.anchor.len() {
            0..=8 => self.at_n::<8>(x, y, sc, out),
            9..=16 => self.at_n::<16>(x, y, sc, out),
            _ => self.at_n::<{ limits::MAX_CABLES }>(x, y, sc, out),
        }
    }

    fn at_n<const N: usize>(&self, x: f64, y: f64, sc: (f64, f64), out: &mut Report) {
        out.clear(self.k);
        let p = self.place::<N>(x, y, sc);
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
        self.free_rotated(x, y, self.rotation(phi))
    }

    /// [`Self::free_at`] with the rotation (s, c) = [`Self::rotation`] of phi given.
    fn free_rotated(&self, x: f64, y: f64, sc: (f64, f64)) -> bool {
        match self.anchor.len() {
            0..=8 => self.free_at_n::<8>(x, y, sc),
            9..=16 => self.free_at_n::<16>(x, y, sc),
            _ => self.free_at_n::<{ limits::MAX_CABLES }>(x, y, sc),
        }
    }

    fn free_at_n<const N: usize>(&self, x: f64, y: f64, sc: (f64, f64)) -> bool {
        let p = self.place::<N>(x, y, sc);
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

// ---------------------------------------------------------------------------------------
// The map a row at a time: see "Maps" in the module docs.

/// Bit of a row's flags: some pair touches, or some cable crosses the platform, for certain.
const CONTACT: u8 = 1;
/// Bit of a row's flags: some test the filter cannot decide; the per-pose test decides.
const UNSURE: u8 = 2;

/// The affine function a + b x along a row.
#[derive(Debug, Clone, Copy)]
struct Affine {
    a: f64,
    b: f64,
}

impl Affine {
    fn plus(self, o: Affine) -> Affine {
        Affine {
            a: self.a + o.a,
            b: self.b + o.b,
        }
    }

    fn minus(self, o: Affine) -> Affine {
        Affine {
            a: self.a - o.a,
            b: self.b - o.b,
        }
    }
}

/// The cells [lo, hi) of a row where an affine function may lie within its threshold of 0;
/// its sign (+1 or -1) on the cells before them (`left`) and after them (`right`).
#[derive(Debug, Clone, Copy)]
struct Band {
    lo: usize,
    hi: usize,
    left: i8,
    right: i8,
}

impl Band {
    /// The function's sign on the cells [s0, s1), which lie either all in the band (0) or all
    /// on one side of it (the stretches between [`cuts`]).
    #[inline]
    fn sign(&self, s0: usize, s1: usize) -> i8 {
        if s1 <= self.lo {
            self.left
        } else if s0 >= self.hi {
            self.right
        } else {
            0
        }
    }
}

/// The ends of `bands` strictly between `from` and `to`, with `from` and `to`, sorted and
/// distinct, into `out`: on each stretch between two of them every band's sign is one.
fn cuts(bands: &[Band], from: usize, to: usize, out: &mut Vec<usize>) {
    out.clear();
    out.extend([from, to]);
    for b in bands {
        out.extend([b.lo, b.hi].into_iter().filter(|&v| v > from && v < to));
    }
    out.sort_unstable();
    out.dedup();
}

/// Sets `bit` in `flags[s0..s1]`; keeps the stretch in `unsure` when the bit is [`UNSURE`].
fn mark(flags: &mut [u8], unsure: &mut Vec<[usize; 2]>, s0: usize, s1: usize, bit: u8) {
    if bit == UNSURE && s0 < s1 {
        unsure.push([s0, s1]);
    }
    for f in &mut flags[s0..s1] {
        *f |= bit;
    }
}

/// What the signs of a pair's four orientations d3, d4 (the ends of cable h against cable g's
/// line), d1, d2 (the ends of g against h's line) say, as [`segments_touch`] decides: both
/// ends of one cable on one side of the other's line, free; each cable across the other's
/// line, a proper crossing; an unknown sign (0) otherwise.
fn apart_verdict([s3, s4, s1, s2]: [i8; 4]) -> u8 {
    let same = |a: i8, b: i8| a != 0 && a == b;
    if same(s3, s4) || same(s1, s2) {
        0
    } else if s1 != 0 && s2 != 0 && s3 != 0 && s4 != 0 {
        CONTACT
    } else {
        UNSURE
    }
}

/// Reused storage of [`Sweep::row`].
#[derive(Default)]
struct Scratch {
    flags: Vec<u8>,
    /// The stretches of cells marked [`UNSURE`] (they may overlap).
    unsure: Vec<[usize; 2]>,
    /// Per strand: the placed anchor at x = 0 of the row (platform frame).
    a0: Vec<[f64; 2]>,
    bands: Vec<Band>,
    cuts: Vec<usize>,
    signs: Vec<i8>,
    clip_bands: Vec<Band>,
    clip_cuts: Vec<usize>,
}

/// A grid's interference-free map, a row at a time (see "Maps" in the module docs).
struct Sweep<'a> {
    f: &'a Interference,
    /// (sin phi, cos phi), as [`Interference::rotation`] gives it.
    sc: (f64, f64),
    /// x of the grid's left edge, of the first and last cell centres, cells per metre along
    /// x, cells in a row.
    x0: f64,
    ends: [f64; 2],
    per_x: f64,
    nx: usize,
    /// Thresholds of the filter: orientations and cross products (m^2), distances to hull
    /// edges (m), clipping comparisons (m^2).
    t_cross: f64,
    t_len: f64,
    t_clip: f64,
    /// Per strand g and hull edge i (at g * hull + i): how far b_g lies inside the edge
    /// moved `tol` inwards, as [`Interference::enters`] computes it.
    fe: Vec<f64>,
}

impl<'a> Sweep<'a> {
    /// The sweep of `grid`, or None where the filter's error bounds do not hold (coordinates
    /// beyond 1e-60..1e60 m, cells narrower than 1e-6 of the largest coordinate).
    fn new(f: &'a Interference, grid: &Grid) -> Option<Sweep<'a>> {
        let [x0, x1] = grid.x;
        let ends = [x0, x1, grid.y[0], grid.y[1]];
        let xe = ends.iter().fold(f.extent, |m, v| m.max(v.abs()));
        let width = x1 - x0;
        // a sampled grid's cells are not equally spaced: the per-pose test alone
        let usable = grid.nx > 0
            && grid.sample_of.is_none()
            && (1e-60..1e60).contains(&xe)
            && width >= 1e-6 * xe * grid.nx as f64
            && ends.iter().all(|v| v.is_finite());
        if !usable {
            return None;
        }
        let fe = f
            .plat
            .iter()
            .flat_map(|&b| f.hull.iter().map(move |edge| f.inside(edge, b)))
            .collect();
        Some(Sweep {
            f,
            sc: f.rotation(grid.phi),
            x0,
            ends: [grid.x_at(0), grid.x_at(grid.nx - 1)],
            per_x: grid.nx as f64 / width,
            nx: grid.nx,
            t_cross: 8.0 * TOUCH * xe * xe,
            t_len: TOUCH * xe,
            t_clip: TOUCH * xe * xe,
            fe,
        })
    }

    /// The sign of f on the whole row when |f| > t at both end cells with one sign (f is
    /// affine: so on every cell between), else 0.
    #[inline]
    fn row_sign(&self, f: Affine, t: f64) -> i8 {
        let (u, v) = (f.a + f.b * self.ends[0], f.a + f.b * self.ends[1]);
        if u > t && v > t {
            1
        } else if u < -t && v < -t {
            -1
        } else {
            0
        }
    }

    /// The cell coordinate of x (cell i's centre at i), clamped to a little beyond the row.
    fn cell(&self, x: f64) -> f64 {
        ((x - self.x0) * self.per_x - 0.5).clamp(-4.0, self.nx as f64 + 4.0)
    }

    /// The cells where |f| <= t may hold: those whose coordinate lies within 1/16 of a cell
    /// of the band (a band's ends and the cell centres are placed to 1e-8 of a cell: relative
    /// errors of a few eps on coordinates up to 10 X, cells of 1e-6 X or more).
    fn band(&self, f: Affine, t: f64) -> Band {
        let whole = Band {
            lo: 0,
            hi: self.nx,
            left: 0,
            right: 0,
        };
        if f.b == 0.0 {
            let s = if f.a > 0.0 { 1 } else { -1 };
            let none = Band {
                lo: 0,
                hi: 0,
                left: s,
                right: s,
            };
            return if f.a.abs() > t { none } else { whole };
        }
        let (p, q) = ((-t - f.a) / f.b, (t - f.a) / f.b);
        let lo = (self.cell(p.min(q)) - 0.0625).ceil();
        let hi = (self.cell(p.max(q)) + 0.0625).floor() + 1.0;
        if lo.is_nan() || hi.is_nan() {
            return whole;
        }
        let r = if f.b > 0.0 { 1 } else { -1 };
        Band {
            lo: (lo.max(0.0) as usize).min(self.nx),
            hi: (hi.max(0.0) as usize).min(self.nx),
            left: -r,
            right: r,
        }
    }

    /// One row of the map: 0/1 per cell of the row at `y` (cell centres `xs`) into `out`; the
    /// number of free cells.
    fn row(&self, y: f64, xs: &[f64], out: &mut [u8], sc: &mut Scratch) -> usize {
        let (s, c) = self.sc;
        sc.a0.clear();
        sc.a0.extend(self.f.anchor.iter().map(|a| {
            let dy = a[1] - y;
            [c * a[0] + s * dy, c * dy - s * a[0]]
        }));
        sc.flags.clear();
        sc.flags.resize(self.nx, 0);
        sc.unsure.clear();
        let crossings = if self.f.hull.is_empty() {
            0
        } else {
            self.f.plat.len()
        };
        let everywhere = self.pairs(sc) || (0..crossings).any(|g| self.crossing(g, sc));
        if everywhere {
            out.fill(0);
            return 0;
        }
        // no branch per cell; then the per-pose test where the filter could not decide
        for (o, &flag) in out.iter_mut().zip(&sc.flags) {
            *o = (flag == 0) as u8;
        }
        for &[s0, s1] in &sc.unsure {
            for i in (s0..s1).filter(|&i| sc.flags[i] == UNSURE) {
                out[i] = self.f.free_rotated(xs[i], y, self.sc) as u8;
            }
        }
        out.iter().map(|&o| o as usize).sum()
    }

    /// Cable g's direction e = b_g - a' at x = 0 of the row (platform frame).
    fn e0(&self, g: usize, a0: &[[f64; 2]]) -> [f64; 2] {
        sub(self.f.plat[g], a0[g])
    }

    /// Flags the row's cells by the pairs of strands; true when one pair touches on all of
    /// them. Along the row a' = a0 + x (-c, s) and e = e0 + x u, u = (c, -s), so w = a'_h - a'_g
    /// is constant and every orientation (and e_g x e_h) is affine in x.
    fn pairs(&self, sc: &mut Scratch) -> bool {
        let Scratch {
            flags,
            unsure,
            a0,
            cuts: cut,
            ..
        } = sc;
        let (s, c) = self.sc;
        let u = [c, -s];
        let cross_of = |g: usize, h: usize| {
            let (eg, eh) = (self.e0(g, a0), self.e0(h, a0));
            Affine {
                a: cross(eg, eh),
                b: cross(sub(eg, eh), u),
            }
        };
        for &[g, h] in &self.f.fans {
            // e_g x e_h beyond the threshold: no overlap; otherwise the per-pose test decides
            let eg_x_eh = cross_of(g, h);
            if self.row_sign(eg_x_eh, self.t_cross) != 0 {
                continue;
            }
            let b = self.band(eg_x_eh, self.t_cross);
            mark(flags, unsure, b.lo, b.hi.max(b.lo), UNSURE);
        }
        for &[g, h] in &self.f.apart {
            let (eg, eh) = (self.e0(g, a0), self.e0(h, a0));
            let w = sub(a0[h], a0[g]);
            let eg_x_eh = cross_of(g, h);
            let d3 = Affine {
                a: cross(eg, w),
                b: cross(u, w),
            };
            let d1 = Affine {
                a: cross(w, eh),
                b: cross(w, u),
            };
            let d = [d3, d3.plus(eg_x_eh), d1, d1.minus(eg_x_eh)];
            // one cable on one side of the other's line all along the row: free (the common case)
            let whole = |k: usize| self.row_sign(d[k], self.t_cross);
            let same = |k: usize| whole(k) != 0 && whole(k) == whole(k + 1);
            if same(0) || same(2) {
                continue;
            }
            let bands = d.map(|d| self.band(d, self.t_cross));
            cuts(&bands, 0, self.nx, cut);
            for k in 1..cut.len() {
                let (s0, s1) = (cut[k - 1], cut[k]);
                let verdict = apart_verdict(bands.map(|b| b.sign(s0, s1)));
                if verdict == CONTACT && s0 == 0 && s1 == self.nx {
                    return true;
                }
                mark(flags, unsure, s0, s1, verdict);
            }
        }
        false
    }

    /// Flags the row's cells where strand g crosses the platform; true when it does on all of
    /// them. With fs_i = how far a' lies inside edge i moved `tol` inwards (affine in x) and
    /// fe_i the same for b_g (constant), [`Interference::enters`] says no when some edge has
    /// fs_i <= 0 and fe_i <= 0; otherwise yes exactly when every entry parameter
    /// t_i = fs_i / (fs_i - fe_i) (fs_i <= 0) is below every exit parameter t_j (fe_j <= 0),
    /// that is when every Q_ij = fs_j fe_i - fs_i fe_j (affine in x) is positive.
    fn crossing(&self, g: usize, sc: &mut Scratch) -> bool {
        let h = self.f.hull.len();
        let (s, c) = self.sc;
        let (a0, fe) = (sc.a0[g], &self.fe[g * h..(g + 1) * h]);
        let fs = |i: usize| Affine {
            a: self.f.inside(&self.f.hull[i], a0),
            b: dot(self.f.hull[i].n, [-c, s]),
        };
        // outside an edge that b_g is not inside all along the row: no crossing (the common
        // case: a cable leaving its vertex outwards)
        if (0..h).any(|i| fe[i] <= 0.0 && self.row_sign(fs(i), self.t_len) < 0) {
            return false;
        }
        sc.bands.clear();
        sc.bands
            .extend((0..h).map(|i| self.band(fs(i), self.t_len)));
        cuts(&sc.bands, 0, self.nx, &mut sc.cuts);
        for k in 1..sc.cuts.len() {
            let (s0, s1) = (sc.cuts[k - 1], sc.cuts[k]);
            sc.signs.clear();
            sc.signs.extend(sc.bands.iter().map(|b| b.sign(s0, s1)));
            let signs = &sc.signs;
            if (0..h).any(|i| signs[i] < 0 && fe[i] <= 0.0) {
                continue;
            }
            if signs.contains(&0) || (0..h).any(|i| signs[i] < 0 && fe[i] <= self.t_len) {
                mark(&mut sc.flags, &mut sc.unsure, s0, s1, UNSURE);
                continue;
            }
            sc.clip_bands.clear();
            for i in (0..h).filter(|&i| signs[i] < 0) {
                for j in (0..h).filter(|&j| signs[j] > 0 && fe[j] <= 0.0) {
                    let (fi, fj) = (fs(i), fs(j));
                    let q = Affine {
                        a: fj.a * fe[i] - fi.a * fe[j],
                        b: fj.b * fe[i] - fi.b * fe[j],
                    };
                    sc.clip_bands.push(self.band(q, self.t_clip));
                }
            }
            cuts(&sc.clip_bands, s0, s1, &mut sc.clip_cuts);
            for m in 1..sc.clip_cuts.len() {
                let (u0, u1) = (sc.clip_cuts[m - 1], sc.clip_cuts[m]);
                let q = sc.clip_bands.iter().map(|b| b.sign(u0, u1));
                let (mut out, mut unsure) = (false, false);
                for sign in q {
                    out |= sign < 0;
                    unsure |= sign == 0;
                }
                if out {
                    continue;
                }
                if !unsure && u0 == 0 && u1 == self.nx {
                    return true;
                }
                let bit = if unsure { UNSURE } else { CONTACT };
                mark(&mut sc.flags, &mut sc.unsure, u0, u1, bit);
            }
        }
        false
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
/// ([`Interference::free_at`], the same answer at every cell: see "Maps" in the module docs),
/// 0 elsewhere, into `out` (row-major, x fastest, indexed from the band's first row, at
/// least `rows.len() * grid.nx` entries). Bands are independent.
pub fn interference_rows(
    f: &Interference,
    grid: &Grid,
    rows: Range<usize>,
    out: &mut [u8],
) -> FreeCount {
    let xs: Vec<f64> = (0..grid.nx).map(|i| grid.x_at(i)).collect();
    let sweep = Sweep::new(f, grid);
    let sc = f.rotation(grid.phi);
    let mut scratch = Scratch::default();
    let mut count = FreeCount::default();
    for (band_row, r) in rows.enumerate() {
        let y = grid.y_at(r);
        let row = &mut out[band_row * grid.nx..(band_row + 1) * grid.nx];
        count.free += match &sweep {
            Some(s) => s.row(y, &xs, row, &mut scratch),
            None => row_per_pose(f, y, &xs, sc, row),
        };
        count.poses += grid.nx;
    }
    count
}

/// One row of the map by the per-pose test alone; the number of free cells.
fn row_per_pose(f: &Interference, y: f64, xs: &[f64], sc: (f64, f64), row: &mut [u8]) -> usize {
    let mut free = 0;
    for (o, &x) in row.iter_mut().zip(xs) {
        let ok = f.free_rotated(x, y, sc);
        *o = ok as u8;
        free += ok as usize;
    }
    free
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

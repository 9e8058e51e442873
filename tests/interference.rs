#![cfg(not(target_arch = "wasm32"))]
//! Cable interference against hand-made contacts, against an independent method on random
//! designs, and under the invariants of the geometry (translation, relabelling, mirroring).
//!
//! Tolerances: the hand-made cases put contacts either exactly on (within rounding, ~1e-16) or
//! 1e-6 m away from each other in a frame of 1 m, so they sit 1000 tolerances (1e-9 m) from the
//! band where the answer may go either way. The random comparison skips the few cases whose
//! independent distance lies within a factor of 10 of the tolerance.

mod common;

use cdpr::Grid;
use cdpr::design::{Design, Platform};
use cdpr::interference::{self, FreeCount, Interference, Report};
use cdpr::presets;
use common::Rng;
use serde_json::json;

/// A rigid design of these (anchor, platform point) cables, C = I, workspace [-1, 1]^2 (so
/// the tolerance is 1e-9 m for coordinates up to 1).
fn rigid(cables: &[([f64; 2], [f64; 2])]) -> Design {
    let cs: Vec<_> = cables
        .iter()
        .map(|(a, b)| json!({ "base": a, "platform": b }))
        .collect();
    design_json("rigid", cs, [-1.0, 1.0], [-1.0, 1.0])
}

fn design_json(platform: &str, cables: Vec<serde_json::Value>, x: [f64; 2], y: [f64; 2]) -> Design {
    let k = cables.len();
    let c: Vec<Vec<u8>> = (0..k)
        .map(|i| (0..k).map(|j| (i == j) as u8).collect())
        .collect();
    let mut v = json!({
        "platform": platform,
        "cables": cables,
        "transmission": c,
        "workspace": { "x": x, "y": y, "nx": 11, "ny": 11 },
    });
    if platform == "rigid" {
        // lets a test put every b_j at the origin
        v["characteristic_length"] = json!(0.1);
    }
    Design::from_json(&v.to_string()).expect("valid test design")
}

const NO_PAIRS: Vec<[usize; 2]> = Vec::new();

fn compile(d: &Design) -> Interference {
    Interference::new(d).expect("compiles")
}

/// Pairs at the pose (0, 0, 0), where the platform points are the b_j themselves.
fn pairs0(cables: &[([f64; 2], [f64; 2])]) -> Vec<[usize; 2]> {
    compile(&rigid(cables)).pairs(0.0, 0.0, 0.0)
}

fn crossing0(cables: &[([f64; 2], [f64; 2])]) -> Vec<usize> {
    compile(&rigid(cables)).platform_crossing(0.0, 0.0, 0.0)
}

// ---------------------------------------------------------------------------------------
// hand-made cable contacts (platform points on the x axis: the outline has no interior)

#[test]
fn two_cables_crossing_at_a_known_point() {
    // cable 1 from (-1, 1) to (0.5, 0) and its mirror image cross at (0, 1/3)
    let c1 = ([-1.0, 1.0], [0.5, 0.0]);
    assert_eq!(pairs0(&[c1, ([1.0, 1.0], [-0.5, 0.0])]), vec![[1, 2]]);
    // the crossing is at (0, 1/3): a vertical cable ending there touches (T), ending 1e-6
    // below does not, ending 1e-6 above crosses
    let third = 1.0 / 3.0;
    assert_eq!(pairs0(&[c1, ([0.0, -1.0], [0.0, third])]), vec![[1, 2]]);
    assert_eq!(pairs0(&[c1, ([0.0, -1.0], [0.0, third - 1e-6])]), NO_PAIRS);
    assert_eq!(
        pairs0(&[c1, ([0.0, -1.0], [0.0, third + 1e-6])]),
        vec![[1, 2]]
    );
    // the same with the anchor as the touching end
    assert_eq!(pairs0(&[c1, ([0.0, third], [0.0, -1.0])]), vec![[1, 2]]);
    assert_eq!(pairs0(&[c1, ([0.0, third - 1e-6], [0.0, -1.0])]), NO_PAIRS);
}

#[test]
fn cables_sharing_an_anchor_touch_only_there() {
    // a fan from one anchor: no interference, at any angle, however small
    assert_eq!(
        pairs0(&[([0.0, 1.0], [0.5, 0.0]), ([0.0, 1.0], [-0.5, 0.0])]),
        NO_PAIRS
    );
    assert_eq!(
        pairs0(&[([0.0, 1.0], [0.0, 0.0]), ([0.0, 1.0], [1e-6, 0.0])]),
        NO_PAIRS
    );
    // sharing the platform point: the same
    assert_eq!(
        pairs0(&[([-1.0, 1.0], [0.0, 0.0]), ([1.0, 1.0], [0.0, 0.0])]),
        NO_PAIRS
    );
    // collinear, opposite directions from the shared anchor: only the anchor in common
    assert_eq!(
        pairs0(&[([0.0, 0.0], [0.0, 0.5]), ([0.0, 0.0], [0.0, -0.5])]),
        NO_PAIRS
    );
}

#[test]
fn collinear_overlaps_interfere() {
    // shared anchor, one platform point on the other cable
    assert_eq!(
        pairs0(&[([0.0, 1.0], [0.0, 0.0]), ([0.0, 1.0], [0.0, -0.5])]),
        vec![[1, 2]]
    );
    // shared platform point, one anchor on the other cable
    assert_eq!(
        pairs0(&[([0.0, 1.0], [0.0, 0.0]), ([0.0, 2.0], [0.0, 0.0])]),
        vec![[1, 2]]
    );
    // nothing shared, overlapping on [0.5, 1]
    assert_eq!(
        pairs0(&[([0.0, 2.0], [0.0, 0.5]), ([0.0, 1.0], [0.0, -0.5])]),
        vec![[1, 2]]
    );
    // nothing shared, collinear with a gap of 0.5, or of 1e-6
    assert_eq!(
        pairs0(&[([0.0, 2.0], [0.0, 1.5]), ([0.0, 1.0], [0.0, -0.5])]),
        NO_PAIRS
    );
    assert_eq!(
        pairs0(&[([0.0, 2.0], [0.0, 1.0 + 1e-6]), ([0.0, 1.0], [0.0, -0.5])]),
        NO_PAIRS
    );
    // end to end: cable 1's platform point on cable 2's anchor is a contact (they share no
    // endpoint in the design)
    assert_eq!(
        pairs0(&[([0.0, 2.0], [0.0, 1.0]), ([0.0, 1.0], [0.0, -0.5])]),
        vec![[1, 2]]
    );
}

#[test]
fn parallel_cables_touch_within_the_tolerance_only() {
    // cable 1 on the line y = 0.25 - 0.25 x; cable 2 on the same line lifted by `dy`, over
    // x in [-0.5, 0.5] (no shared endpoint)
    let one = |scale: f64, dy: f64| {
        let s = scale;
        rigid(&[
            ([-s, 0.5 * s], [s, 0.0]),
            ([-0.5 * s, 0.375 * s + dy], [0.5 * s, 0.125 * s + dy]),
        ])
    };
    // distance dy cos(atan 0.25) = 0.97 dy against a tolerance of 1e-9 m
    assert_eq!(compile(&one(1.0, 1e-6)).pairs(0.0, 0.0, 0.0), NO_PAIRS);
    assert_eq!(compile(&one(1.0, 1e-8)).pairs(0.0, 0.0, 0.0), NO_PAIRS);
    assert_eq!(compile(&one(1.0, 1e-10)).pairs(0.0, 0.0, 0.0), vec![[1, 2]]);
    // the tolerance scales with the design: in a frame 1000 times larger it is 1e-6 m, and
    // 1e-8 m apart is a contact
    let big = compile(&one(1000.0, 1e-8));
    assert_eq!(big.tolerance(), 1e-9 * 1000.0);
    assert_eq!(big.pairs(0.0, 0.0, 0.0), vec![[1, 2]]);
    assert_eq!(compile(&one(1000.0, 1e-4)).pairs(0.0, 0.0, 0.0), NO_PAIRS);
    // endpoints within the tolerance of each other count as shared: a pair whose anchors and
    // platform points are 1e-10 m apart is a collapsed parallelogram pair, never a contact
    let collapsed = rigid(&[
        ([-1.0, 0.5], [1.0, 0.0]),
        ([-1.0, 0.5 + 1e-10], [1.0, 1e-10]),
    ]);
    assert_eq!(compile(&collapsed).pairs(0.0, 0.0, 0.0), NO_PAIRS);
}

#[test]
fn paper_point_presets_pairs_share_anchor_and_platform_point() {
    // fig3a: cables 1-2, 3-4, 5-6, 7-8 share anchor and platform point; every cable shares
    // the platform point: inside the frame nothing interferes
    for id in ["fig3a", "fig3b", "fig4a", "fig4b"] {
        let d = presets::get(id).unwrap();
        let f = compile(&d);
        assert!(!f.has_outline());
        for i in 0..=20 {
            for j in 0..=20 {
                let (x, y) = (0.01 + 0.049 * i as f64, 0.01 + 0.049 * j as f64);
                assert!(f.free_at(x, y, 0.0), "{id} at ({x}, {y})");
            }
        }
    }
    // above anchor (0, 1) on its vertical, the cables to (0, 0) run through (0, 1), along
    // the cables to (0, 1): cables 1, 2 and 7, 8 overlap; 1-2 and 7-8 never among themselves
    let f = compile(&presets::fig3a());
    assert_eq!(f.pairs(0.0, 2.0, 0.0), vec![[1, 7], [1, 8], [2, 7], [2, 8]]);
    assert_eq!(f.platform_crossing(0.0, 2.0, 0.0), Vec::<usize>::new());
    assert!(!f.free_at(0.0, 2.0, 0.0));
    // on the diagonal the cables to (0, 0) and (1, 1) are collinear but opposite: free
    assert!(f.free_at(0.3, 0.3, 0.0));
}

// ---------------------------------------------------------------------------------------
// platform crossing: a 0.2 m square platform, b = (+-0.1, +-0.1), pose (0, 0, 0)

const SQUARE: [[f64; 2]; 4] = [[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]];

/// The square platform held by three outward cables and, as cable 4, `anchor` to (0.1, 0.1).
fn square_with(anchor: [f64; 2]) -> Vec<([f64; 2], [f64; 2])> {
    vec![
        ([-1.0, 1.0], SQUARE[1]),
        ([-1.0, -1.0], SQUARE[2]),
        ([1.0, -1.0], SQUARE[3]),
        (anchor, SQUARE[0]),
    ]
}

#[test]
fn cable_through_the_middle_crosses_the_platform() {
    // from vertex (0.1, 0.1) to (-1, -1): along the diagonal through the centre
    assert_eq!(crossing0(&square_with([-1.0, -1.0])), vec![4]);
    // from vertex (0.1, 0.1) through the centre to (-1, -0.7) (it misses cable 2's anchor
    // and its platform point by far)
    assert_eq!(crossing0(&square_with([-1.0, -0.7])), vec![4]);
    // a cable whose platform point is on an edge, going in
    let mut cs = square_with([1.0, 1.0]);
    cs.push(([0.0, -1.0], [0.0, 0.1]));
    assert_eq!(crossing0(&cs), vec![5]);
}

#[test]
fn cable_leaving_a_vertex_crosses_only_inwards() {
    // outward (the normal case): no crossing anywhere
    assert_eq!(crossing0(&square_with([1.0, 1.0])), Vec::<usize>::new());
    assert_eq!(
        crossing0(&square_with([1.0, 0.1 - 1e-6])),
        Vec::<usize>::new()
    );
    // inward by a small angle (depth 0.009 m at the far edge)
    assert_eq!(crossing0(&square_with([-1.0, 0.05])), vec![4]);
    // just outside the top edge's line: no
    assert_eq!(
        crossing0(&square_with([-1.0, 0.1 + 1e-6])),
        Vec::<usize>::new()
    );
    // and 1e-6 inside it: yes
    assert_eq!(crossing0(&square_with([-1.0, 0.1 - 1e-6])), vec![4]);
}

#[test]
fn cable_along_a_hull_edge_does_not_cross() {
    // cable 4 from (-1, 0.1) to (0.1, 0.1) runs along the top edge (and through cable 1's
    // platform point, which is a contact between the cables, not a platform crossing)
    let cs = square_with([-1.0, 0.1]);
    assert_eq!(crossing0(&cs), Vec::<usize>::new());
    assert_eq!(pairs0(&cs), vec![[1, 4]]);
    // along the right edge, downwards past (0.1, -0.1)
    let cs = square_with([0.1, -1.0]);
    assert_eq!(crossing0(&cs), Vec::<usize>::new());
}

#[test]
fn outline_without_interior_is_never_crossed() {
    // two distinct platform points (a parallelogram pair collapsed), three collinear, one
    let through = ([-1.0, -1.0], [0.1, 0.1]);
    for bs in [
        vec![[-0.1, -0.1], [0.1, 0.1]],
        vec![[-0.1, -0.1], [0.0, 0.0], [0.1, 0.1]],
        vec![[0.1, 0.1]],
    ] {
        let mut cs: Vec<_> = bs.iter().map(|&b| ([1.0, -1.0], b)).collect();
        cs.push(through);
        let f = compile(&rigid(&cs));
        assert!(!f.has_outline());
        assert_eq!(f.platform_crossing(0.0, 0.0, 0.0), Vec::<usize>::new());
    }
    // a triangle has an interior
    let cs = [
        ([1.0, 1.0], [0.1, 0.1]),
        ([-1.0, 1.0], [-0.1, 0.1]),
        ([-1.0, -1.0], [0.0, -0.1]),
        ([-1.0, -0.5], [0.1, 0.1]),
    ];
    let f = compile(&rigid(&cs));
    assert!(f.has_outline());
    assert_eq!(f.platform_crossing(0.0, 0.0, 0.0), vec![4]);
}

#[test]
fn crossing_follows_the_pose() {
    // the square platform at (0.3, -0.2), so placed on [0.2, 0.4] x [-0.3, -0.1]. A quarter
    // turn takes b_4 = (0.1, 0.1) to (-0.1, 0.1), placed at the top-left vertex (0.2, -0.1);
    // its anchor (1, 1) is up and to the right: outwards. The other three leave their
    // vertices outwards too (cable 1 from the bottom-left vertex to (-1, 1), and so on).
    let d = rigid(&square_with([1.0, 1.0]));
    let f = compile(&d);
    let q = std::f64::consts::FRAC_PI_2;
    assert_eq!(f.platform_crossing(0.3, -0.2, q), Vec::<usize>::new());
    // a half turn: b_4 is placed at the bottom-left vertex (0.2, -0.3) and its anchor (1, 1)
    // is up and to the right, through the square; every cable is now attached at the vertex
    // opposite its anchor
    assert_eq!(f.platform_crossing(0.3, -0.2, 2.0 * q), vec![1, 2, 3, 4]);
    let mut r = Report::new();
    f.at(0.3, -0.2, 2.0 * q, &mut r);
    assert!(r.crosses(3) && !r.crosses(4) && !r.is_free());
}

#[test]
fn report_is_cleared_and_agrees_with_free_at() {
    let f = compile(&presets::fig3a());
    let mut r = Report::new();
    f.at(0.0, 2.0, 0.0, &mut r);
    assert!(!r.is_free() && r.interferes(0, 6) && r.interferes(6, 0) && !r.interferes(0, 1));
    f.at(0.5, 0.5, 0.0, &mut r);
    assert!(r.is_free());
    assert_eq!(r.pairs().count(), 0);
}

#[test]
fn cables_on_different_layers_never_interfere() {
    // the crossing of two_cables_crossing_at_a_known_point, on two layers
    let mut d = rigid(&[([-1.0, 1.0], [0.5, 0.0]), ([1.0, 1.0], [-0.5, 0.0])]);
    assert_eq!(compile(&d).pairs(0.0, 0.0, 0.0), vec![[1, 2]]);
    d.cables[1].layer = 1;
    assert_eq!(compile(&d).pairs(0.0, 0.0, 0.0), NO_PAIRS);
    // rigid4x on one layer: at the centre cable 1 (from (0, 1) to (0.55, 0.55)) crosses
    // cable 2 (from (1, 1) to (0.45, 0.55)), cable 3 crosses cable 4; cables 1 and 3 are
    // parallel, and so are 2 and 4. With 1 and 3 on layer 1 (the preset's own layers) the
    // platform is free there.
    let mut d = presets::get("rigid4x").unwrap();
    let layers: Vec<u32> = d.cables.iter().map(|c| c.layer).collect();
    assert_eq!(layers, [1, 0, 1, 0]);
    for c in &mut d.cables {
        c.layer = 0;
    }
    let f = compile(&d);
    assert_eq!(f.pairs(0.5, 0.5, 0.0), vec![[1, 2], [3, 4]]);
    assert_eq!(f.platform_crossing(0.5, 0.5, 0.0), Vec::<usize>::new());
    d.cables[0].layer = 1;
    d.cables[2].layer = 1;
    let f = compile(&d);
    assert_eq!(f.pairs(0.5, 0.5, 0.0), NO_PAIRS);
    assert!(f.free_at(0.5, 0.5, 0.0));
    // a layer does not keep a cable from crossing the platform
    let mut cs = rigid(&square_with([-1.0, -1.0]));
    cs.cables[3].layer = 7;
    assert_eq!(compile(&cs).platform_crossing(0.0, 0.0, 0.0), vec![4]);
}

// ---------------------------------------------------------------------------------------
// an independent method on random designs

type Seg = ([f64; 2], [f64; 2]);

fn lerp(s: Seg, t: f64) -> [f64; 2] {
    [
        s.0[0] + t * (s.1[0] - s.0[0]),
        s.0[1] + t * (s.1[1] - s.0[1]),
    ]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Minimises a convex function of t on [lo, hi] by ternary search (100 steps shrink the
/// interval by (2/3)^100 = 2.5e-18).
fn ternary(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..100 {
        let (m1, m2) = (a + (b - a) / 3.0, b - (b - a) / 3.0);
        if f(m1) <= f(m2) {
            b = m2;
        } else {
            a = m1;
        }
    }
    f(0.5 * (a + b))
}

/// Distance between the part of `s1` with parameter in [lo, 1] and `s2`: |x1(s) - x2(t)|
/// is convex in (s, t), so is its minimum over t, and nested ternary searches find it.
/// Checked against dense sampling of both segments, which can never do better.
fn seg_dist(s1: Seg, lo: f64, s2: Seg) -> f64 {
    let d = ternary(
        |s| ternary(|t| dist(lerp(s1, s), lerp(s2, t)), 0.0, 1.0),
        lo,
        1.0,
    );
    let n = 64;
    let mut sampled = f64::INFINITY;
    for i in 0..=n {
        let p = lerp(s1, lo + (1.0 - lo) * i as f64 / n as f64);
        for j in 0..=n {
            sampled = sampled.min(dist(p, lerp(s2, j as f64 / n as f64)));
        }
    }
    assert!(
        sampled >= d - 1e-12,
        "sampling {sampled} beat the search {d}"
    );
    d
}

/// The platform outline by brute force: the ordered pairs (i, j) with every other point
/// strictly on the left of i -> j, as (unit inward normal, offset).
fn brute_hull(points: &[[f64; 2]]) -> Vec<([f64; 2], f64)> {
    let mut edges = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        for (j, &q) in points.iter().enumerate() {
            let e = [q[0] - p[0], q[1] - p[1]];
            if i == j || e == [0.0, 0.0] {
                continue;
            }
            let left = |r: [f64; 2]| e[0] * (r[1] - p[1]) - e[1] * (r[0] - p[0]);
            if points.iter().all(|&r| r == p || r == q || left(r) > 0.0) {
                let l = e[0].hypot(e[1]);
                let n = [-e[1] / l, e[0] / l];
                edges.push((n, n[0] * p[0] + n[1] * p[1]));
            }
        }
    }
    edges
}

/// Deepest point of the segment in the outline: depth is concave along it (a minimum of
/// affine functions), so a ternary search on -depth finds it.
fn brute_depth(edges: &[([f64; 2], f64)], s: Seg) -> f64 {
    let depth = |t: f64| {
        let x = lerp(s, t);
        edges
            .iter()
            .map(|(n, c)| n[0] * x[0] + n[1] * x[1] - c)
            .fold(f64::INFINITY, f64::min)
    };
    -ternary(|t| -depth(t), 0.0, 1.0)
}

struct Random {
    design: Design,
    anchors: Vec<[f64; 2]>,
    plats: Vec<[f64; 2]>,
    layers: Vec<u32>,
    rigid: bool,
}

/// A cable of a random design as JSON.
fn cable_json(r_rigid: bool, a: [f64; 2], b: [f64; 2], layer: u32) -> serde_json::Value {
    let mut c = json!({ "base": a });
    if r_rigid {
        c["platform"] = json!(b);
    }
    if layer != 0 {
        c["layer"] = json!(layer);
    }
    c
}

/// The random design of cables from `anchors` to `plats`, each on layer 1 with probability
/// `share` (drawn from `rng`, in cable order), else on layer 0.
fn with_layers(
    rng: &mut Rng,
    rigid: bool,
    anchors: Vec<[f64; 2]>,
    plats: Vec<[f64; 2]>,
    share: f64,
) -> Random {
    let layers: Vec<u32> = (0..anchors.len())
        .map(|_| (rng.next() < share) as u32)
        .collect();
    let cables = (0..anchors.len())
        .map(|j| cable_json(rigid, anchors[j], plats[j], layers[j]))
        .collect();
    let platform = if rigid { "rigid" } else { "point" };
    let design = design_json(platform, cables, [0.0, 1.0], [0.0, 1.0]);
    Random {
        design,
        anchors,
        plats,
        layers,
        rigid,
    }
}

/// Up to 8 cables; anchors and platform points are now and then reused, to make fans and
/// parallelogram pairs; one cable in five on layer 1.
fn random_design(rng: &mut Rng) -> Random {
    let k = 2 + (rng.next() * 7.0) as usize;
    let rigid = rng.next() < 0.7;
    let (mut anchors, mut plats) = (Vec::<[f64; 2]>::new(), Vec::<[f64; 2]>::new());
    for _ in 0..k {
        let a = match anchors.len() {
            n if n > 0 && rng.next() < 0.3 => anchors[(rng.next() * n as f64) as usize],
            _ => rng.vector(0.0, 1.0),
        };
        let b = match plats.len() {
            _ if !rigid => [0.0, 0.0],
            n if n > 0 && rng.next() < 0.3 => plats[(rng.next() * n as f64) as usize],
            _ => rng.vector(-0.15, 0.15),
        };
        anchors.push(a);
        plats.push(b);
    }
    with_layers(rng, rigid, anchors, plats, 0.2)
}

/// What the independent method says for cables i, j at the segments `seg`: Some(answer), or
/// None within a factor of 10 of the tolerance.
fn brute_pair(r: &Random, seg: &[Seg], i: usize, j: usize, tol: f64) -> Option<bool> {
    let same_a = r.anchors[i] == r.anchors[j];
    let same_b = r.plats[i] == r.plats[j];
    if r.layers[i] != r.layers[j] {
        return Some(false);
    }
    let d = match (same_a, same_b) {
        (true, true) => return Some(false),
        (false, false) => seg_dist(seg[i], 0.0, seg[j]),
        _ => {
            // orient both from the shared end, leave out a ball of 1e-3 m around it
            let flip = |s: Seg| if same_a { s } else { (s.1, s.0) };
            let (s1, s2) = (flip(seg[i]), flip(seg[j]));
            let l1 = dist(s1.0, s1.1);
            let l2 = dist(s2.0, s2.1);
            seg_dist(s1, (1e-3 / l1).min(1.0), s2).min(seg_dist(s2, (1e-3 / l2).min(1.0), s1))
        }
    };
    if d <= tol / 10.0 {
        Some(true)
    } else if d >= tol * 10.0 {
        Some(false)
    } else {
        None
    }
}

#[test]
fn random_designs_agree_with_an_independent_method() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let (mut yes, mut no, mut cross_yes, mut cross_no, mut skipped) = (0, 0, 0, 0, 0);
    for _ in 0..150 {
        let r = random_design(&mut rng);
        let f = compile(&r.design);
        let tol = f.tolerance();
        let (x, y, phi) = (
            rng.range(0.25, 0.75),
            rng.range(0.25, 0.75),
            rng.range(-0.6, 0.6),
        );
        let (s, c) = phi.sin_cos();
        let seg: Vec<Seg> = (0..r.anchors.len())
            .map(|j| {
                let b = r.plats[j];
                (
                    r.anchors[j],
                    [x + c * b[0] - s * b[1], y + s * b[0] + c * b[1]],
                )
            })
            .collect();
        let mut report = Report::new();
        f.at(x, y, phi, &mut report);
        for i in 0..seg.len() {
            for j in i + 1..seg.len() {
                match brute_pair(&r, &seg, i, j, tol) {
                    Some(want) => {
                        assert_eq!(report.interferes(i, j), want, "cables {i}, {j} of {r:?}");
                        if want { yes += 1 } else { no += 1 }
                    }
                    None => skipped += 1,
                }
            }
        }
        let placed: Vec<[f64; 2]> = seg.iter().map(|s| s.1).collect();
        let edges = if r.rigid {
            brute_hull(&placed)
        } else {
            Vec::new()
        };
        for (j, &sj) in seg.iter().enumerate() {
            let depth = if edges.len() >= 3 {
                brute_depth(&edges, sj)
            } else {
                f64::NEG_INFINITY
            };
            if (depth - tol).abs() < tol / 2.0 {
                skipped += 1;
                continue;
            }
            assert_eq!(
                report.crosses(j),
                depth > tol,
                "cable {j} of {r:?}: depth {depth}"
            );
            if depth > tol {
                cross_yes += 1
            } else {
                cross_no += 1
            }
        }
        assert_eq!(f.free_at(x, y, phi), report.is_free());
    }
    println!(
        "pairs: {yes} interfere, {no} free; crossing: {cross_yes} yes, {cross_no} no; {skipped} skipped"
    );
    assert!(yes > 50 && no > 50 && cross_yes > 20 && cross_no > 50 && skipped < 20);
}

#[test]
fn random_touches_within_and_beyond_the_tolerance() {
    // cable 2 starts at a point X of cable 1 (or `delta` off its line, on the side cable 2
    // goes), so the distance between the cables is exactly delta: 0 and 0.1 tol touch,
    // 10 tol does not; either end of cable 2 may be the one at X
    let mut rng = Rng(0x5eed_0000_1111_2222);
    for case in 0..400 {
        let a1 = rng.vector(-1.0, 1.0);
        let b1 = rng.vector(-1.0, 1.0);
        let e = [b1[0] - a1[0], b1[1] - a1[1]];
        let l = e[0].hypot(e[1]);
        let n = [-e[1] / l, e[0] / l];
        let t = rng.range(0.05, 0.95);
        let x = lerp((a1, b1), t);
        // away from cable 1's line, at an angle of 0.1 to 3 rad to it
        let ang = rng.range(0.1, std::f64::consts::PI - 0.1);
        let (u, v) = (e[0] / l, e[1] / l);
        let dir = [
            u * ang.cos() + n[0] * ang.sin(),
            v * ang.cos() + n[1] * ang.sin(),
        ];
        let len = rng.range(0.1, 0.5);
        for (delta, want) in [(0.0, true), (1e-10, true), (1e-8, false)] {
            let p = [x[0] + delta * n[0], x[1] + delta * n[1]];
            let q = [p[0] + len * dir[0], p[1] + len * dir[1]];
            let c2 = if case % 2 == 0 { (p, q) } else { (q, p) };
            let got = pairs0(&[(a1, b1), c2]);
            assert_eq!(
                got.len() == 1,
                want,
                "case {case}, delta {delta}: {a1:?} {b1:?} {c2:?}"
            );
        }
    }
}

impl std::fmt::Debug for Random {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "anchors {:?} platform points {:?}",
            self.anchors, self.plats
        )
    }
}

// ---------------------------------------------------------------------------------------
// invariants

/// The design with every point (anchors, and for a rigid platform, b_j rotated by `turn`)
/// mapped, its cables reordered by `order` (new cable i is old cable order[i]).
fn remap(
    r: &Random,
    point: impl Fn([f64; 2]) -> [f64; 2],
    flip_b: bool,
    order: &[usize],
) -> Design {
    let cables = order
        .iter()
        .map(|&j| {
            let b = r.plats[j];
            let b = if flip_b { [-b[0], b[1]] } else { b };
            cable_json(r.rigid, point(r.anchors[j]), b, r.layers[j])
        })
        .collect();
    let (p0, p1) = (point([0.0, 0.0]), point([1.0, 1.0]));
    let platform = if r.rigid { "rigid" } else { "point" };
    design_json(
        platform,
        cables,
        [p0[0].min(p1[0]), p0[0].max(p1[0])],
        [p0[1].min(p1[1]), p0[1].max(p1[1])],
    )
}

fn report_of(f: &Interference, x: f64, y: f64, phi: f64) -> (Vec<[usize; 2]>, Vec<usize>) {
    (f.pairs(x, y, phi), f.platform_crossing(x, y, phi))
}

#[test]
fn translating_relabelling_and_mirroring_change_nothing() {
    let mut rng = Rng(0x0bad_cafe_f00d_1234);
    let mut contacts = 0;
    for _ in 0..150 {
        let r = random_design(&mut rng);
        let k = r.anchors.len();
        let (x, y, phi) = (
            rng.range(0.25, 0.75),
            rng.range(0.25, 0.75),
            rng.range(-0.6, 0.6),
        );
        let identity: Vec<usize> = (0..k).collect();
        let (pairs, crossing) = report_of(&compile(&r.design), x, y, phi);
        contacts += pairs.len() + crossing.len();
        // translation of the anchors, the workspace and the pose
        let (tx, ty) = (3.25, -7.5);
        let moved = compile(&remap(&r, |p| [p[0] + tx, p[1] + ty], false, &identity));
        assert_eq!(
            report_of(&moved, x + tx, y + ty, phi),
            (pairs.clone(), crossing.clone())
        );
        // mirror x -> -x: anchors, platform points, pose, and the orientation
        let mirrored = compile(&remap(&r, |p| [-p[0], p[1]], true, &identity));
        assert_eq!(
            report_of(&mirrored, -x, y, -phi),
            (pairs.clone(), crossing.clone())
        );
        // relabelling: reverse, then rotate by one
        let order: Vec<usize> = (0..k).map(|i| (k - 1 - i + 1) % k).collect();
        let relabelled = compile(&remap(&r, |p| p, false, &order));
        let new_of = |old: usize| order.iter().position(|&o| o == old).unwrap() + 1;
        let mut want: Vec<[usize; 2]> = pairs
            .iter()
            .map(|&[i, j]| {
                let (a, b) = (new_of(i - 1), new_of(j - 1));
                [a.min(b), a.max(b)]
            })
            .collect();
        want.sort();
        let mut want_c: Vec<usize> = crossing.iter().map(|&j| new_of(j - 1)).collect();
        want_c.sort();
        assert_eq!(report_of(&relabelled, x, y, phi), (want, want_c));
    }
    assert!(contacts > 100, "{contacts}");
}

// ---------------------------------------------------------------------------------------
// the map (a row filter, see the module docs' "Maps") against the per-pose test
//
// No tolerance here: the map must equal free_at at every cell centre bit for bit, including
// the poses the filter cannot decide (contacts and crossings exactly on a cell centre, which
// the lattice designs below produce by the hundred: coordinates and cell centres are
// multiples of 1/16, exact in binary, so collinear cables and cables along a hull edge are
// exactly so).

/// The map by the per-pose test, cell centre by cell centre.
fn per_pose_map(f: &Interference, g: &Grid) -> Vec<u8> {
    let mut map = Vec::with_capacity(g.poses());
    for r in 0..g.ny {
        for i in 0..g.nx {
            map.push(f.free_at(g.x_at(i), g.y_at(r), g.phi) as u8);
        }
    }
    map
}

/// Asserts that interference_map is the per-pose map with its counts; the free poses.
fn same_map(f: &Interference, g: &Grid, what: &str) -> usize {
    let (map, count) = interference::interference_map(f, g);
    let want = per_pose_map(f, g);
    if let Some(p) = (0..want.len()).find(|&p| map[p] != want[p]) {
        let (i, r) = (p % g.nx, p / g.nx);
        panic!(
            "{what}, {g:?}: cell ({i}, {r}) at ({}, {}): map {} per pose {}",
            g.x_at(i),
            g.y_at(r),
            map[p],
            want[p]
        );
    }
    let free = want.iter().filter(|&&v| v == 1).count();
    assert_eq!(
        count,
        FreeCount {
            poses: g.poses(),
            free
        },
        "{what}"
    );
    free
}

/// The grid of `d`'s workspace with nx x ny cells at phi.
fn grid_of(d: &Design, nx: usize, ny: usize, phi: f64) -> Grid {
    let w = &d.workspace;
    Grid {
        x: w.x,
        y: w.y,
        nx,
        ny,
        phi,
        sample_of: None,
    }
}

/// A grid whose cell centres are the multiples of `step` from `from` to `to` (both included),
/// along x and y.
fn lattice_grid(from: f64, to: f64, step: f64, phi: f64) -> Grid {
    let n = ((to - from) / step).round() as usize + 1;
    let ends = [from - step / 2.0, to + step / 2.0];
    Grid {
        x: ends,
        y: ends,
        nx: n,
        ny: n,
        phi,
        sample_of: None,
    }
}

#[test]
fn map_is_the_per_pose_test_on_every_preset() {
    let mut mixed = 0;
    for p in presets::all() {
        let d = &p.design;
        let f = compile(d);
        let rigid = d.platform == Platform::Rigid;
        // the page's size at the preset's phi; then other orientations (a point platform
        // ignores phi), and a grid reaching beyond the frame, over the anchors
        let n = if rigid { 512 } else { 128 };
        same_map(&f, &grid_of(d, n, n, d.workspace.phi), p.id);
        for phi in [0.3, -0.7, std::f64::consts::FRAC_PI_2, 2.5] {
            let free = same_map(&f, &grid_of(d, 96, 80, phi), p.id);
            let wide = Grid {
                x: [-0.6, 1.6],
                y: [-0.5, 1.7],
                ..grid_of(d, 91, 77, phi)
            };
            let free_wide = same_map(&f, &wide, p.id);
            mixed += (free > 0 && free < 96 * 80) as usize;
            mixed += (free_wide > 0 && free_wide < wide.poses()) as usize;
        }
        // every cell centre on the 1/16 lattice, the anchors' own coordinates included
        same_map(&f, &lattice_grid(-0.25, 1.25, 1.0 / 16.0, 0.0), p.id);
    }
    // rigid8p and rigid4x touch everywhere or nowhere on their workspace, but the other
    // orientations and the wide grids give maps of both kinds
    assert!(mixed >= 10, "{mixed}");
}

#[test]
fn map_is_the_per_pose_test_on_random_designs() {
    let mut rng = Rng(0x00c0_ffee_2026_1216);
    let (mut mixed, mut all_free, mut point) = (0, 0, 0);
    for case in 0..300 {
        let r = random_design(&mut rng);
        let f = compile(&r.design);
        let phi = match case % 3 {
            0 => 0.0,
            _ => rng.range(-3.2, 3.2),
        };
        // a grid over part of the frame, or beyond it, from 1 to 40 cells a side
        let (x0, y0) = (rng.range(-0.5, 0.6), rng.range(-0.5, 0.6));
        let (w, h) = (rng.range(0.3, 1.5), rng.range(0.3, 1.5));
        let g = Grid {
            x: [x0, x0 + w],
            y: [y0, y0 + h],
            nx: 1 + rng.below(40),
            ny: 1 + rng.below(40),
            phi,
            sample_of: None,
        };
        let free = same_map(
            &f,
            &g,
            &format!("case {case}: {r:?}, layers {:?}", r.layers),
        );
        mixed += (free > 0 && free < g.poses()) as usize;
        all_free += (free == g.poses()) as usize;
        point += !r.rigid as usize;
    }
    // the rest of the maps are contact everywhere (random cables cross often)
    println!("{mixed} mixed maps, {all_free} free everywhere, {point} point platforms");
    assert!(mixed > 40 && all_free > 20 && point > 50);
}

/// Up to 8 cables with anchors on the 1/8 lattice of [0, 1]^2 and platform points on the 1/16
/// lattice of [-3/16, 3/16]^2, reused now and then (fans, collapsed pairs, coincident
/// anchors); one cable in four on layer 1.
fn lattice_design(rng: &mut Rng) -> Random {
    let k = 2 + rng.below(7);
    let rigid = rng.next() < 0.75;
    let on = |rng: &mut Rng, n: usize, step: f64, lo: f64| lo + step * rng.below(n) as f64;
    let (mut anchors, mut plats) = (Vec::<[f64; 2]>::new(), Vec::<[f64; 2]>::new());
    for _ in 0..k {
        let a = match anchors.len() {
            n if n > 0 && rng.next() < 0.25 => anchors[rng.below(n)],
            _ => [on(rng, 9, 0.125, 0.0), on(rng, 9, 0.125, 0.0)],
        };
        let b = match plats.len() {
            _ if !rigid => [0.0, 0.0],
            n if n > 0 && rng.next() < 0.25 => plats[rng.below(n)],
            _ => [on(rng, 7, 0.0625, -0.1875), on(rng, 7, 0.0625, -0.1875)],
        };
        anchors.push(a);
        plats.push(b);
    }
    with_layers(rng, rigid, anchors, plats, 0.25)
}

#[test]
fn map_is_the_per_pose_test_where_contacts_fall_on_cell_centres() {
    // cell centres on the 1/16 lattice, like every coordinate: collinear cables, platform
    // points on other cables, cables along hull edges and anchors on the outline occur at
    // cell centres exactly, where the filter must leave the pose to the per-pose test
    let mut rng = Rng(0x1a77_1ce0_0000_0016);
    let mut mixed = 0;
    for case in 0..200 {
        let r = lattice_design(&mut rng);
        let f = compile(&r.design);
        // phi = 0 (exact), a half turn (sin pi is 1.2e-16, not 0) or a quarter turn
        let phi = [0.0, 0.0, std::f64::consts::PI, std::f64::consts::FRAC_PI_2][case % 4];
        let g = lattice_grid(-0.25, 1.25, 1.0 / 16.0, phi);
        let free = same_map(
            &f,
            &g,
            &format!("case {case}: {r:?}, layers {:?}", r.layers),
        );
        mixed += (free > 0 && free < g.poses()) as usize;
    }
    assert!(mixed > 100, "{mixed}");
}

#[test]
fn symmetric_square_crossing_boundary_on_cell_centres() {
    // the square platform b = (+-1/8, +-1/8) held from the frame's corners, each cable to the
    // vertex nearest its anchor. Cable 1, from (0, 1) to the top-left vertex
    // (x - 1/8, y + 1/8), crosses the platform exactly when its anchor lies strictly right of
    // the left edge and below the top edge: x < 1/8 and y > 7/8. On x = 1/8 or y = 7/8 it
    // runs along an edge (no crossing). By symmetry the other corners are the same.
    let e = 0.125;
    let d = rigid(&[
        ([0.0, 1.0], [-e, e]),
        ([1.0, 1.0], [e, e]),
        ([1.0, 0.0], [e, -e]),
        ([0.0, 0.0], [-e, -e]),
    ]);
    let f = compile(&d);
    let g = lattice_grid(0.0, 1.0, 1.0 / 16.0, 0.0);
    assert_eq!(g.nx, 17);
    same_map(&f, &g, "square");
    let (map, _) = interference::interference_map(&f, &g);
    for r in 0..g.ny {
        for i in 0..g.nx {
            let (x, y) = (g.x_at(i), g.y_at(r));
            assert_eq!((x, y), (i as f64 / 16.0, r as f64 / 16.0));
            let corner = |v: f64| v < e || v > 1.0 - e;
            // at the four anchors themselves the cables have length 1/8 sqrt(2) and cross
            // the platform from its centre outwards: the same rule
            let want = !(corner(x) && corner(y));
            assert_eq!(map[r * g.nx + i] == 1, want, "({x}, {y})");
        }
    }
    // contacts along a whole row: cable 1 from (0, 0) to the platform's centre (x, y), cable
    // 2 from (1, 0) to (x + 1/4, y), always right of cable 1 off the row y = 0 (free there).
    // On y = 0 both lie on the x axis, on [x, 0] (or [0, x]) and [x + 1/4, 1] (or [1, x + 1/4]):
    // they meet for x <= -1/4 and x >= 1, the ends included (a platform point on the other
    // cable's anchor). No outline: two platform points.
    let d = rigid(&[([0.0, 0.0], [0.0, 0.0]), ([1.0, 0.0], [0.25, 0.0])]);
    let f = compile(&d);
    let g = lattice_grid(-0.5, 1.25, 1.0 / 16.0, 0.0);
    same_map(&f, &g, "collinear row");
    let (map, _) = interference::interference_map(&f, &g);
    for r in 0..g.ny {
        let y = g.y_at(r);
        for i in 0..g.nx {
            let x = g.x_at(i);
            let want = y != 0.0 || (x > -0.25 && x < 1.0);
            assert_eq!(map[r * g.nx + i] == 1, want, "({x}, {y})");
        }
    }
}

#[test]
fn map_is_the_per_pose_test_for_cables_tangent_to_the_outline() {
    // the square platform (+-0.1, +-0.1) at the origin; cable 4 (on layer 1, so that it meets
    // no other cable) leaves the top-right vertex b = (0.1, 0.1) leftwards on the line through
    // (-0.1 + tol, 0.1 - tol), the top-left corner of the outline moved tol inwards: tangent
    // to the region a crossing cable must enter, so its entry and exit parameters t_i, t_j
    // are equal and the answer is the rounding's (about a third enter). The row filter cannot
    // tell t_i < t_j there and must leave the pose to the per-pose test. Cables 1-3 leave
    // their vertices outwards, off the diagonals (no two of them collinear at the origin).
    let tol = 1e-9;
    let v = [-0.1 + tol, 0.1 - tol];
    let slope = (v[1] - 0.1) / (v[0] - 0.1);
    let g = Grid {
        x: [-1e-3, 1e-3],
        y: [-1e-3, 1e-3],
        nx: 1,
        ny: 1,
        phi: 0.0,
        sample_of: None,
    };
    assert_eq!((g.x_at(0), g.y_at(0)), (0.0, 0.0));
    let (mut enter, mut free) = (0, 0);
    for k in 0..200 {
        let ax = -1.0 + 0.004 * k as f64;
        let mut d = rigid(&[
            ([-1.0, 0.9], SQUARE[1]),
            ([-0.9, -1.0], SQUARE[2]),
            ([1.0, -0.8], SQUARE[3]),
            ([ax, 0.1 + slope * (ax - 0.1)], SQUARE[0]),
        ]);
        d.cables[3].layer = 1;
        let f = compile(&d);
        assert_eq!(f.pairs(0.0, 0.0, 0.0), NO_PAIRS);
        match same_map(&f, &g, &format!("anchor x {ax}")) {
            0 => enter += 1,
            _ => free += 1,
        }
    }
    assert!(enter > 20 && free > 20, "{enter} enter, {free} free");
}

#[test]
fn map_with_cells_too_fine_for_the_filter_is_the_per_pose_test() {
    // cells 1e-12 m wide: below the filter's 1e-6 of the frame, the per-pose test runs alone
    // (rigid4x at phi = 0 is free over its workspace, on one layer nowhere)
    let f = compile(&presets::get("rigid4x").unwrap());
    let d = presets::get("rigid4x").unwrap();
    let mut g = grid_of(&d, 16, 16, 0.0);
    g.x = [0.5, 0.5 + 16e-12];
    assert_eq!(same_map(&f, &g, "fine"), 256);
    let flat = {
        let mut d = d.clone();
        d.cables.iter_mut().for_each(|c| c.layer = 0);
        compile(&d)
    };
    assert_eq!(same_map(&flat, &g, "fine, one layer"), 0);
}

#[test]
fn bench_prints_the_interference_map_of_rigid_presets() {
    // rigid4x is free over its whole workspace (both layers used), rigid8p nowhere (its crossed
    // pairs share a layer); a point preset gets no interference line
    for (id, free) in [("rigid4x", 256), ("rigid8p", 0)] {
        let (code, out, err) = common::cdpr(
            &["bench", "--n", "16", "--preset", id, "--repeat", "2"],
            b"",
        );
        assert_eq!(code, 0, "{err}");
        let line = out
            .lines()
            .find(|l| l.contains("interference"))
            .expect("an interference line");
        assert!(
            line.starts_with(id) && line.contains(" interference 16 x 16: "),
            "{line}"
        );
        assert!(
            line.contains(" ms per map") && line.ends_with(&format!("[{free} free poses]")),
            "{line}"
        );
    }
    let (code, out, _) = common::cdpr(
        &["bench", "--n", "16", "--preset", "fig4a", "--repeat", "1"],
        b"",
    );
    assert_eq!(code, 0);
    assert!(
        out.contains("M poses/s") && !out.contains("interference"),
        "{out}"
    );
}

// ---------------------------------------------------------------------------------------
// cost per pose (cargo test --release --test interference -- --ignored --nocapture)

/// The fastest of 15 runs of `f` over every pose of an n x n grid, ns per pose.
fn ns_per_pose(n: usize, mut f: impl FnMut(usize, usize)) -> f64 {
    (0..15)
        .map(|_| {
            let t = std::time::Instant::now();
            for j in 0..n {
                for i in 0..n {
                    f(i, j);
                }
            }
            t.elapsed().as_nanos() as f64 / (n * n) as f64
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
#[ignore]
fn print_ns_per_pose() {
    // rigid8p uncrossed: the platform points mirrored to the anchors' side (and swapped
    // within each pair, which stays a parallelogram), so that most poses are free and
    // free_at runs every test
    let mut uncrossed = presets::get("rigid8p").unwrap();
    let bs: Vec<[f64; 2]> = uncrossed
        .cables
        .iter()
        .map(|c| c.platform.unwrap())
        .collect();
    for (j, c) in uncrossed.cables.iter_mut().enumerate() {
        let b = bs[j ^ 1];
        c.platform = Some([-b[0], b[1]]);
    }
    let only = std::env::var("ONLY").unwrap_or_default();
    let designs = ["fig3a", "fig4b", "rigid8p", "rigid4x"]
        .map(|id| (id, presets::get(id).unwrap()))
        .into_iter()
        .chain([("rigid8p uncrossed", uncrossed)]);
    for (id, d) in designs.filter(|(id, _)| id.contains(only.as_str())) {
        let f = compile(&d);
        let n = 256;
        let (w, phi) = (&d.workspace, d.workspace.phi);
        let xs: Vec<f64> = (0..n)
            .map(|i| w.x[0] + (w.x[1] - w.x[0]) * (i as f64 + 0.5) / n as f64)
            .collect();
        let ys: Vec<f64> = (0..n)
            .map(|j| w.y[0] + (w.y[1] - w.y[0]) * (j as f64 + 0.5) / n as f64)
            .collect();
        let mut r = Report::new();
        let mut busy = 0usize;
        let at_ns = ns_per_pose(n, |i, j| {
            f.at(xs[i], ys[j], phi, &mut r);
            busy += !r.is_free() as usize;
        });
        let mut free = 0usize;
        let free_ns = ns_per_pose(n, |i, j| free += f.free_at(xs[i], ys[j], phi) as usize);
        assert_eq!(busy + free, 15 * n * n);
        println!(
            "{id}: {} cables, at {at_ns:.1} ns/pose, free_at {free_ns:.1} ns/pose, {:.1} % free",
            d.cables.len(),
            100.0 * free as f64 / (15 * n * n) as f64
        );
        // the map (row filter) on 512 x 512: the workspace at phi 0 and 0.4, and a grid
        // beyond the frame (over the anchors), against free_at pose by pose
        for (what, g) in [
            ("phi 0", grid_of(&d, 512, 512, phi)),
            ("phi 0.4", grid_of(&d, 512, 512, 0.4)),
            (
                "wide",
                Grid {
                    x: [-0.5, 1.5],
                    y: [-0.5, 1.5],
                    ..grid_of(&d, 512, 512, phi)
                },
            ),
        ] {
            let best = |run: &mut dyn FnMut() -> usize| {
                let mut free = 0;
                let t = (0..5)
                    .map(|_| {
                        let t = std::time::Instant::now();
                        free = run();
                        t.elapsed().as_secs_f64() * 1e3
                    })
                    .fold(f64::INFINITY, f64::min);
                (t, free)
            };
            let (map_ms, free) = best(&mut || interference::interference_map(&f, &g).1.free);
            let (pose_ms, _) = best(&mut || per_pose_map(&f, &g).iter().map(|&v| v as usize).sum());
            println!(
                "  map 512 x 512 {what}: {map_ms:.2} ms, pose by pose {pose_ms:.2} ms, {:.1} % free",
                100.0 * free as f64 / g.poses() as f64
            );
        }
    }
}

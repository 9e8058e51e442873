#![cfg(not(target_arch = "wasm32"))]
//! Orientation workspaces (issue 10, §2) against the single-phi evaluation repeated at each
//! sample and against the per-pose path, on hand-worked designs, and under the invariants of
//! the geometry (translation, relabelling cables).
//!
//! Everything here is a count of 0/1 decisions, so the comparisons are exact: the orientation
//! counts must equal, pose by pose, the sum of the single-phi wrench-closure maps.

mod common;

use cdpr::design::Design;
use cdpr::grid::{self, Grid};
use cdpr::orientation::{self, OrientationCounts, OrientationRows, Tally};
use cdpr::{Robot, presets};
use common::Rng;
use serde_json::json;

fn robot(d: &Design) -> Robot {
    Robot::new(d).expect("valid design")
}

/// The sum over `phis` of the single-phi wrench-closure maps of `grid::evaluate`.
fn summed_maps(r: &Robot, g: &Grid, phis: &[f64]) -> Vec<u32> {
    let mut sum = vec![0u32; g.poses()];
    for &phi in phis {
        let (maps, _) = grid::evaluate(r, &Grid { phi, ..*g });
        for (s, &w) in sum.iter_mut().zip(&maps.wrench_closure) {
            *s += w as u32;
        }
    }
    sum
}

/// The tallies recounted from per-pose counts.
fn tally(counts: &[u32], nphi: usize) -> Tally {
    Tally {
        total: counts.iter().filter(|&&c| c as usize == nphi).count(),
        maximal: counts.iter().filter(|&&c| c > 0).count(),
    }
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|s| lo + (hi - lo) * s as f64 / (n - 1) as f64)
        .collect()
}

/// The rigid presets on their own grid and on a wider one reaching past the frame, over the
/// preset range and a wide one: the counts are the summed single-phi maps, and (an
/// independent path) the per-pose `indices_at` at every pose and sample.
#[test]
fn counts_are_the_single_phi_maps_summed_over_the_samples() {
    let mut partial = 0;
    for id in ["rigid8p", "rigid4x"] {
        let r = robot(&presets::get(id).unwrap());
        let own = Grid {
            nx: 23,
            ny: 19,
            ..Grid::of(&r)
        };
        let wide = Grid {
            x: [-0.2, 1.2],
            y: [-0.1, 1.1],
            nx: 17,
            ny: 15,
            phi: 0.3,
            sample_of: None,
        };
        for (g, phis) in [
            (own, linspace(-0.5, 0.5, 21)),
            (own, linspace(-1.5, 1.5, 7)),
            (wide, linspace(-0.8, 0.4, 5)),
        ] {
            let (maps, counts) = orientation::evaluate(&r, &g, &phis);
            let want = summed_maps(&r, &g, &phis);
            assert_eq!(maps.closure, want, "{id} {g:?}");
            for row in 0..g.ny {
                for col in 0..g.nx {
                    let by_pose = phis
                        .iter()
                        .filter(|&&phi| r.indices_at(g.x_at(col), g.y_at(row), phi).wrench_closure)
                        .count();
                    assert_eq!(maps.closure[row * g.nx + col] as usize, by_pose, "{id}");
                }
            }
            assert_eq!(counts.poses, g.poses());
            assert_eq!(counts.closure, tally(&want, phis.len()), "{id}");
            assert_eq!(counts.feasible, None);
            partial += want
                .iter()
                .filter(|&&c| c > 0 && (c as usize) < phis.len())
                .count();
            // the 0/1 maps and the fraction follow from the counts
            let n = phis.len() as u32;
            for p in 0..g.poses() {
                let c = maps.closure[p];
                assert_eq!(maps.total()[p], (c == n) as u8);
                assert_eq!(maps.maximal()[p], (c > 0) as u8);
                assert_eq!(maps.fraction()[p], (c as f64 / n as f64) as f32);
            }
        }
    }
    // poses where closure holds at some samples but not all: the test can tell them apart
    assert!(partial > 200, "{partial}");
}

/// Bands of rows computed alone (as Web Workers would) give the whole grid's counts, and their
/// tallies merge to the whole grid's.
#[test]
fn row_bands_merge_to_the_whole_grid() {
    let r = robot(&presets::get("rigid4x").unwrap());
    let g = Grid {
        nx: 13,
        ny: 11,
        ..Grid::of(&r)
    };
    let phis = linspace(-0.9, 0.9, 9);
    let (whole, whole_counts) = orientation::evaluate(&r, &g, &phis);
    assert!(whole_counts.closure.total < whole_counts.closure.maximal);
    let mut merged = OrientationCounts::default();
    let mut got = vec![u32::MAX; g.poses()];
    for band in [0..1, 1..4, 4..4, 4..11] {
        let out = OrientationRows {
            closure: &mut got[band.start * g.nx..band.end * g.nx],
            feasible: None,
        };
        merged.merge(&orientation::orientation_rows(
            &r,
            &g,
            &phis,
            band.clone(),
            out,
        ));
    }
    assert_eq!(got, whole.closure);
    assert_eq!(merged, whole_counts);
    assert_eq!(merged.global(), whole_counts.global());
}

/// A square frame [0, 1]^2 with anchors at its corners and a square platform of half-side
/// h = 0.05; `crossed` sends each cable to the platform corner across (rigid4x), else to the
/// nearest one. Grid [0.1, 0.9]^2.
fn square(crossed: bool, nx: usize) -> Design {
    let h = 0.05;
    let s = if crossed { -1.0 } else { 1.0 };
    let cables: Vec<_> = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]
        .iter()
        .map(|&a: &[f64; 2]| {
            let b = [s * (2.0 * a[0] - 1.0) * h, (2.0 * a[1] - 1.0) * h];
            json!({ "base": a, "platform": b })
        })
        .collect();
    let v = json!({
        "platform": "rigid",
        "cables": cables,
        "transmission": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
        "workspace": { "x": [0.1, 0.9], "y": [0.1, 0.9], "nx": nx, "ny": nx },
    });
    Design::from_json(&v.to_string()).unwrap()
}

/// Hand-worked, on the square frame with a square platform of half-side h:
///
/// - crossed (rigid4x's geometry), phi = 0, centre: the four unit pulls times their common
///   length are (-0.55, 0.45, h), (0.55, 0.45, -h), (0.55, -0.45, h), (-0.55, -0.45, -h)
///   (force, moment b x u): they sum to zero, null vector (1, 1, 1, 1), rank 3: closure.
/// - crossed, phi = pi/2, centre: the platform points become (-h, h), (-h, -h), (h, -h),
///   (h, h), each on the line from p to its anchor: every moment is zero, rank 2, no closure.
///   At the other poses of the grid closure fails too at pi/2 (computed: the grid map and the
///   per-pose path agree). So a range with that sample has an empty total-orientation
///   workspace while its maximal workspace is the whole grid (closure everywhere at phi = 0).
/// - uncrossed (each cable to the nearest platform corner: the platform is the frame shrunk
///   by k = 0.1 about its centre), phi = 0: every cable's line passes through the centre of
///   that homothety, so the three rows of A have rank 2 at every pose: no closure anywhere.
#[test]
fn hand_worked_square_platforms() {
    use std::f64::consts::FRAC_PI_2;
    let x = robot(&square(true, 9));
    let g = Grid::of(&x);
    assert_eq!(g.cell_of(0.5, 0.5), Some((4, 4)));
    assert!((g.x_at(4) - 0.5).abs() < 1e-15);
    assert!(x.indices_at(0.5, 0.5, 0.0).wrench_closure);
    let a = x.analyse(0.5, 0.5, FRAC_PI_2).unwrap();
    for j in 0..4 {
        assert!(a.wrench_matrix[(2, j)].abs() < 1e-15, "{}", a.wrench_matrix);
    }
    assert!(!x.indices_at(0.5, 0.5, FRAC_PI_2).wrench_closure);
    let (at_zero, acc0) = grid::evaluate(&x, &g);
    assert_eq!(acc0.wcw.poses, 81);
    let (at_quarter, acc1) = grid::evaluate(
        &x,
        &Grid {
            phi: FRAC_PI_2,
            ..g
        },
    );
    assert_eq!(acc1.wcw.poses, 0);
    // [0, pi/2] in 2 samples: the two ends
    let (maps, counts) = orientation::evaluate(&x, &g, &[0.0, FRAC_PI_2]);
    assert_eq!((counts.closure.total, counts.closure.maximal), (0, 81));
    assert_eq!(counts.global().total, 0.0);
    assert_eq!(counts.global().maximal, 1.0);
    let sum: Vec<u32> = (at_zero
        .wrench_closure
        .iter()
        .zip(&at_quarter.wrench_closure))
    .map(|(&a, &b)| a as u32 + b as u32)
    .collect();
    assert_eq!(maps.closure, sum);
    assert_eq!(maps.fraction()[4 * 9 + 4], 0.5);
    // the design's own range ending at pi/2, finer: still empty, whole maximal workspace
    let mut e = square(true, 9);
    e.workspace.phi_range = Some([-0.3, FRAC_PI_2]);
    e.workspace.nphi = Some(8);
    let (_, c) = orientation::of_design(&robot(&e)).unwrap();
    assert_eq!((c.closure.total, c.closure.maximal), (0, 81));
    // without the quarter turn the total workspace is not empty
    e.workspace.phi_range = Some([-0.3, 0.3]);
    let (_, c) = orientation::of_design(&robot(&e)).unwrap();
    assert!(c.closure.total > 40, "{c:?}");
    // the uncrossed square at phi = 0: rank 2 everywhere
    let u = robot(&square(false, 9));
    let (m, acc) = grid::evaluate(&u, &Grid::of(&u));
    assert_eq!(acc.wcw.poses, 0);
    assert!(m.wrench_closure.iter().all(|&w| w == 0));
}

/// nphi = 2 samples the two ends of the range exactly (also where the formula's rounding would
/// miss the upper end by an ulp), and the counts are the maps at lo and at hi.
#[test]
fn two_samples_are_the_two_ends() {
    let mut d = presets::get("rigid4x").unwrap();
    (d.workspace.nx, d.workspace.ny) = (15, 13);
    for range in [
        [-0.5, 0.5],
        [-1.7e-4, -1.2e-5],
        [-0.00016875056913014412, -1.2436624920990106e-05],
        [0.1, 2.9],
        [-6.0, -1.0],
    ] {
        d.workspace.phi_range = Some(range);
        d.workspace.nphi = Some(2);
        let phis = d.workspace.phi_samples().unwrap();
        assert_eq!(
            phis.iter().map(|p| p.to_bits()).collect::<Vec<_>>(),
            range.map(f64::to_bits),
            "{range:?}"
        );
        let r = robot(&d);
        let (maps, counts) = orientation::of_design(&r).unwrap();
        let g = Grid::of(&r);
        assert_eq!(maps.closure, summed_maps(&r, &g, &range));
        assert_eq!(counts.closure, tally(&maps.closure, 2));
    }
    // the preset's range, 21 samples: ends and middle exact
    let p = presets::get("rigid4x")
        .unwrap()
        .workspace
        .phi_samples()
        .unwrap();
    assert_eq!((p.len(), p[0], p[10], p[20]), (21, -0.5, 0.0, 0.5));
    assert_eq!(orientation::of_design(&robot(&presets::fig3a())), None);
}

/// A random rigid design: four to six cables from the frame's edges to a platform of points
/// within 0.1 m, C = I.
fn random_rigid(rng: &mut Rng) -> Design {
    let k = 4 + (rng.next() * 3.0) as usize;
    let cables: Vec<_> = (0..k)
        .map(|_| {
            let t = rng.next();
            let a = match (rng.next() * 4.0) as usize {
                0 => [t, 0.0],
                1 => [1.0, t],
                2 => [t, 1.0],
                _ => [0.0, t],
            };
            let b: [f64; 2] = rng.vector(-0.1, 0.1);
            json!({ "base": a, "platform": b })
        })
        .collect();
    let c: Vec<Vec<u8>> = (0..k)
        .map(|i| (0..k).map(|j| (i == j) as u8).collect())
        .collect();
    let v = json!({
        "platform": "rigid",
        "cables": cables,
        "transmission": c,
        "workspace": { "x": [0.1, 0.9], "y": [0.1, 0.9], "nx": 12, "ny": 10 },
    });
    Design::from_json(&v.to_string()).unwrap()
}

/// total <= closure at each sample <= maximal, pose by pose and in the tallies, on random
/// designs and ranges.
#[test]
fn total_within_each_sample_within_maximal() {
    let mut rng = Rng(0x5eed_0010);
    let (mut some_closure, mut strict) = (0, 0);
    for _ in 0..40 {
        let d = random_rigid(&mut rng);
        let r = robot(&d);
        let g = Grid::of(&r);
        let lo = rng.range(-1.5, 0.5);
        let phis = linspace(
            lo,
            lo + rng.range(0.05, 1.5),
            2 + (rng.next() * 6.0) as usize,
        );
        let (maps, counts) = orientation::evaluate(&r, &g, &phis);
        let (total, maximal) = (maps.total(), maps.maximal());
        for &phi in &phis {
            let (m, acc) = grid::evaluate(&r, &Grid { phi, ..g });
            for p in 0..g.poses() {
                assert!(total[p] <= m.wrench_closure[p] && m.wrench_closure[p] <= maximal[p]);
            }
            assert!(counts.closure.total <= acc.wcw.poses);
            assert!(acc.wcw.poses <= counts.closure.maximal);
        }
        let gl = counts.global();
        assert!(0.0 <= gl.total && gl.total <= gl.maximal && gl.maximal <= 1.0);
        some_closure += (counts.closure.maximal > 0) as usize;
        strict += (counts.closure.total < counts.closure.maximal) as usize;
    }
    assert!(some_closure >= 10 && strict >= 5, "{some_closure} {strict}");
}

/// Translating the whole design (anchors and workspace) by (3, -2): with dyadic coordinates
/// (frame [0, 1], platform half-side 1/16, cells of 1/16) every difference a_j - p is the same
/// double before and after, so the counts are the same to the pose.
#[test]
fn translating_the_whole_design_keeps_the_counts() {
    let h = 0.0625;
    let make = |t: [f64; 2]| {
        let cables: Vec<_> = [([0.0, 1.0], [h, h]), ([1.0, 1.0], [-h, h])]
            .into_iter()
            .chain([([1.0, 0.0], [-h, -h]), ([0.0, 0.0], [h, -h])])
            .chain([([0.5, 1.0], [0.0, h])])
            .map(|(a, b)| json!({ "base": [a[0] + t[0], a[1] + t[1]], "platform": b }))
            .collect();
        let v = json!({
            "platform": "rigid",
            "cables": cables,
            "transmission": [[1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0],
                             [0, 0, 0, 0, 1]],
            "workspace": { "x": [0.125 + t[0], 0.875 + t[0]], "y": [0.125 + t[1], 0.875 + t[1]],
                           "nx": 12, "ny": 12, "phi_range": [-0.75, 0.75], "nphi": 13 },
        });
        Design::from_json(&v.to_string()).unwrap()
    };
    let (m0, c0) = orientation::of_design(&robot(&make([0.0, 0.0]))).unwrap();
    let (m1, c1) = orientation::of_design(&robot(&make([3.0, -2.0]))).unwrap();
    assert_eq!(m0.closure, m1.closure);
    assert_eq!(c0, c1);
    assert!(
        c0.closure.total > 0 && c0.closure.total < c0.closure.maximal,
        "{c0:?}"
    );
}

/// Relabelling cables: rigid8p with its pairs in another order (each pair's two cables kept in
/// their order, the columns of C moved with them) and rigid4x with its cables reversed have the
/// same orientation counts.
#[test]
fn relabelling_cables_keeps_the_counts() {
    for (id, order) in [
        ("rigid8p", vec![4, 5, 0, 1, 6, 7, 2, 3]),
        ("rigid4x", vec![3, 2, 1, 0]),
    ] {
        let d = presets::get(id).unwrap();
        let mut e = d.clone();
        e.cables = order.iter().map(|&j| d.cables[j].clone()).collect();
        for (row, old) in e.transmission.iter_mut().zip(&d.transmission) {
            *row = order.iter().map(|&j| old[j]).collect();
        }
        let g = Grid {
            nx: 21,
            ny: 21,
            ..Grid::of(&robot(&d))
        };
        let phis = linspace(-0.7, 0.7, 15);
        let (a, ca) = orientation::evaluate(&robot(&d), &g, &phis);
        let (b, cb) = orientation::evaluate(&robot(&e), &g, &phis);
        assert_eq!(a.closure, b.closure, "{id}");
        assert_eq!(ca, cb);
        assert!(ca.closure.total < ca.closure.maximal, "{id} {ca:?}");
    }
}

/// With a `forces` section the wrench-feasible counts come along: against the force analysis
/// of `cdpr pose` (`statics::pose_forces`) at every pose and sample.
#[test]
fn wrench_feasible_counts_with_forces() {
    use cdpr::forces::ForceSpec;
    use cdpr::statics;
    let mut d = presets::get("rigid4x").unwrap();
    let v = json!({
        "tension": { "min": 1.0, "max": 40.0 },
        "load": { "force": [0.0, -9.81] },
    });
    d.forces = Some(serde_json::from_value(v).unwrap());
    (d.workspace.nx, d.workspace.ny) = (11, 9);
    d.workspace.nphi = Some(5);
    let r = robot(&d);
    let spec = ForceSpec::new(&d).unwrap().unwrap();
    let (maps, counts) = orientation::of_design(&r).unwrap();
    let phis = d.workspace.phi_samples().unwrap();
    let g = Grid::of(&r);
    let mut want = vec![0u32; g.poses()];
    for &phi in &phis {
        for row in 0..g.ny {
            for col in 0..g.nx {
                let a = r.analyse(g.x_at(col), g.y_at(row), phi).unwrap();
                want[row * g.nx + col] +=
                    statics::pose_forces(&r, &spec, &a, phi).wrench_feasible as u32;
            }
        }
    }
    assert_eq!(maps.feasible, want);
    let t = counts.feasible.unwrap();
    assert_eq!(t, tally(&want, phis.len()));
    assert!(t.total < t.maximal && t.maximal > 0, "{t:?}");
    let gl = counts.global().wrench_feasible.unwrap();
    assert_eq!(gl.total, t.total as f64 / g.poses() as f64);
    // asking for no feasibility, or a design without forces, leaves it out
    let mut closure = vec![0; g.poses()];
    let out = OrientationRows {
        closure: &mut closure,
        feasible: None,
    };
    let c = orientation::orientation_rows(&r, &g, &phis, 0..g.ny, out);
    assert_eq!((c.feasible, c.closure), (None, counts.closure));
}

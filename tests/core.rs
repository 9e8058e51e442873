//! The core against numbers worked out by hand, the closed forms against nalgebra, exact
//! wrench closure against independent criteria, invariants, and the paper's Table 1.
//!
//! Tolerances: quantities computed in a handful of f64 operations from exact inputs are
//! compared to 1e-12 (a few hundred ulps of numbers of order 1-10); comparisons with nalgebra's
//! iterative SVD / eigen-decomposition use 1e-10 (its own convergence threshold is ~1e-15
//! relative, and lambda_min of a 2 x 2 from det / lambda_max carries an absolute error of
//! order eps * lambda_max).
// native only: proptest and the bitmap backend do not build for wasm32, and `wasm-pack test`
// builds every file in tests/ for the browser
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/cells.rs"]
mod cells;
use cdpr::design::{AxialStiffness, Cable, Design, Platform, Workspace};
use cdpr::grid::{self, AverageOver, Grid};
use cdpr::presets;
use cdpr::robot::{self, LocalIndices, Robot};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix3};

const S2: f64 = std::f64::consts::SQRT_2;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[track_caller]
fn assert_close(a: f64, b: f64, tol: f64) {
    assert!(close(a, b, tol), "{a} vs {b} (tol {tol})");
}

#[track_caller]
fn assert_indices_close(a: &LocalIndices, b: &LocalIndices, tol: f64) {
    let pairs = [
        (a.dexterity, b.dexterity),
        (a.stiffness_index, b.stiffness_index),
        (a.stiffness_magnitude, b.stiffness_magnitude),
    ];
    for (x, y) in pairs {
        match (x, y) {
            (Some(x), Some(y)) => assert!(close(x, y, tol * y.abs().max(1.0)), "{a:?} vs {b:?}"),
            (None, None) => {}
            _ => panic!("{a:?} vs {b:?}"),
        }
    }
    assert_eq!(a.wrench_closure, b.wrench_closure, "{a:?} vs {b:?}");
}

/// A small deterministic generator (xorshift64), uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn robot(id: &str) -> Robot {
    Robot::new(&presets::get(id).unwrap()).unwrap()
}

// ---------------------------------------------------------------- poses worked by hand

/// Fig. 4b at its centre: u_j = (+-1, +-1)/sqrt 2 towards the four corners, l_j = sqrt 0.5,
/// C = I so A = U, G = A A^T = 4 * (1/2) I... = 2 I (dexterity 1), k_j = 1/sqrt 0.5 = sqrt 2,
/// K = sqrt 2 * 2 I = 2 sqrt 2 I (stiffness index 1), M = lambda^4 / (2 lambda^2) =
/// lambda^2 / 2 = 4, and tau = (1, 1, 1, 1) > 0 solves A tau = 0.
#[test]
fn fig4b_centre_by_hand() {
    let r = robot("fig4b");
    let a = r.analyse(0.5, 0.5, 0.0).unwrap();
    let h = 0.5f64.sqrt();
    for l in &a.lengths {
        assert_close(*l, h, 1e-15);
    }
    for l in &a.total_lengths {
        assert_close(*l, h, 1e-15);
    }
    let u = [[-1.0, 1.0], [1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]];
    for (j, uj) in u.iter().enumerate() {
        assert_close(a.unit_vectors[j][0], uj[0] / S2, 1e-15);
        assert_close(a.unit_vectors[j][1], uj[1] / S2, 1e-15);
        // A = U C^T = U (eq. 8), J = -A^T (eq. 9)
        assert_close(a.wrench_matrix[(0, j)], uj[0] / S2, 1e-15);
        assert_close(a.wrench_matrix[(1, j)], uj[1] / S2, 1e-15);
        assert_close(a.jacobian[(j, 0)], -uj[0] / S2, 1e-15);
        assert_close(a.jacobian[(j, 1)], -uj[1] / S2, 1e-15);
    }
    let k = a.stiffness_matrix;
    assert_close(k[(0, 0)], 2.0 * S2, 1e-14);
    assert_close(k[(1, 1)], 2.0 * S2, 1e-14);
    assert_close(k[(0, 1)], 0.0, 1e-14);
    assert_close(k[(1, 0)], 0.0, 1e-14);
    let tau = DVector::from_element(4, 1.0);
    assert!((&a.wrench_matrix * tau).norm() < 1e-15);
    let li = a.indices;
    assert_close(li.dexterity.unwrap(), 1.0, 1e-15);
    assert_close(li.stiffness_index.unwrap(), 1.0, 1e-15);
    assert_close(li.stiffness_magnitude.unwrap(), 4.0, 1e-14);
    assert!(li.wrench_closure);
    assert_eq!(a.characteristic_length, None);
    assert_eq!(r.indices_at(0.5, 0.5, 0.0), li);
}

/// Fig. 3a at its centre. Legs: u1 = u2 = (-1, 1)/sqrt 2 (anchor (0, 1)), u3 = u4 = (1, 1)/sqrt 2,
/// u5 = u6 = (1, -1)/sqrt 2, u7 = u8 = (-1, -1)/sqrt 2, every l_j = sqrt 0.5. With eq. 6:
/// a1 = u1 + u2 + u3 = (-1, 3)/sqrt 2, a2 = u4 + u5 + u6 = (3, -1)/sqrt 2, a3 = u7 + u8 =
/// (-sqrt 2, -sqrt 2); l_T = (3, 3, 2) sqrt 0.5 (eq. 20).
/// G = sum a a^T = [[7, -1], [-1, 7]]: eigenvalues 8 and 6, dexterity sqrt(6/8) = sqrt 3 / 2.
/// k = (sqrt 2 / 3, sqrt 2 / 3, 1 / sqrt 2); K = (sqrt 2/6) [[10, -6], [-6, 10]] +
/// (1/sqrt 2) [[2, 2], [2, 2]] = (8 sqrt 2 / 3) I: stiffness index 1 and
/// M = lambda^2 / 2 = 64 / 9. Null space (eq. of the sign test): (a2 x a3, a3 x a1, a1 x a2)
/// = (-4, -4, -8) / 2, all one sign: wrench closure.
#[test]
fn fig3a_centre_by_hand() {
    let r = robot("fig3a");
    let a = r.analyse(0.5, 0.5, 0.0).unwrap();
    let h = 0.5f64.sqrt();
    assert_eq!(a.lengths.len(), 8);
    for l in &a.lengths {
        assert_close(*l, h, 1e-15);
    }
    for (got, want) in a.total_lengths.iter().zip([3.0 * h, 3.0 * h, 2.0 * h]) {
        assert_close(*got, want, 1e-15);
    }
    let cols = [[-1.0 / S2, 3.0 / S2], [3.0 / S2, -1.0 / S2], [-S2, -S2]];
    for (i, c) in cols.iter().enumerate() {
        assert_close(a.wrench_matrix[(0, i)], c[0], 1e-15);
        assert_close(a.wrench_matrix[(1, i)], c[1], 1e-15);
    }
    let g = &a.wrench_matrix * a.wrench_matrix.transpose();
    assert_close(g[(0, 0)], 7.0, 1e-14);
    assert_close(g[(0, 1)], -1.0, 1e-14);
    assert_close(g[(1, 1)], 7.0, 1e-14);
    let kk = 8.0 * S2 / 3.0;
    assert_close(a.stiffness_matrix[(0, 0)], kk, 1e-14);
    assert_close(a.stiffness_matrix[(1, 1)], kk, 1e-14);
    assert_close(a.stiffness_matrix[(0, 1)], 0.0, 1e-14);
    let li = a.indices;
    assert_close(li.dexterity.unwrap(), 3f64.sqrt() / 2.0, 1e-15);
    assert_close(li.stiffness_index.unwrap(), 1.0, 1e-14);
    assert_close(li.stiffness_magnitude.unwrap(), 64.0 / 9.0, 1e-13);
    assert!(li.wrench_closure);
}

/// Fig. 3b at its centre. With eq. 7: a1 = u2 + u3 = (0, sqrt 2), a2 = u4 + u5 = (sqrt 2, 0),
/// a3 = u6 + u7 = (0, -sqrt 2), a4 = u1 + u8 = (-sqrt 2, 0); l_T = sqrt 2 each (eq. 23).
/// G = 4 I (dexterity 1), K = G / sqrt 2 = 2 sqrt 2 I (stiffness index 1, M = 8 / 2 = 4);
/// tau = (1, 1, 1, 1) balances.
#[test]
fn fig3b_centre_by_hand() {
    let r = robot("fig3b");
    let a = r.analyse(0.5, 0.5, 0.0).unwrap();
    let cols = [[0.0, S2], [S2, 0.0], [0.0, -S2], [-S2, 0.0]];
    for (i, c) in cols.iter().enumerate() {
        assert_close(a.wrench_matrix[(0, i)], c[0], 1e-15);
        assert_close(a.wrench_matrix[(1, i)], c[1], 1e-15);
        assert_close(a.total_lengths[i], S2, 1e-15);
    }
    assert_close(a.stiffness_matrix[(0, 0)], 2.0 * S2, 1e-14);
    assert_close(a.stiffness_matrix[(1, 1)], 2.0 * S2, 1e-14);
    assert_close(a.stiffness_matrix[(0, 1)], 0.0, 1e-14);
    let li = a.indices;
    assert_close(li.dexterity.unwrap(), 1.0, 1e-15);
    assert_close(li.stiffness_index.unwrap(), 1.0, 1e-15);
    assert_close(li.stiffness_magnitude.unwrap(), 4.0, 1e-14);
    assert!(li.wrench_closure);
}

/// Fig. 4a at (0.5, 0.5): u1 = (-1, 1)/sqrt 2, u2 = (1, 1)/sqrt 2, u3 = (0, -1); l = (sqrt 0.5,
/// sqrt 0.5, 0.5). G = [[1, 0], [0, 2]]: dexterity 1/sqrt 2. k = (sqrt 2, sqrt 2, 2), K =
/// diag(sqrt 2, sqrt 2 + 2): stiffness index sqrt 2 / (2 + sqrt 2) = sqrt 2 - 1 and
/// M = 2 (2 + sqrt 2)^2 / (2 + (2 + sqrt 2)^2) = 1 + sqrt 2 / 2. Null space (eq. 21 columns):
/// (a2 x a3, a3 x a1, a1 x a2) = (-1/sqrt 2, -1/sqrt 2, -1): one sign, wrench closure.
#[test]
fn fig4a_pose_by_hand() {
    let r = robot("fig4a");
    let a = r.analyse(0.5, 0.5, 0.0).unwrap();
    let h = 0.5f64.sqrt();
    for (got, want) in a.lengths.iter().zip([h, h, 0.5]) {
        assert_close(*got, want, 1e-15);
    }
    let cols = [[-1.0 / S2, 1.0 / S2], [1.0 / S2, 1.0 / S2], [0.0, -1.0]];
    for (i, c) in cols.iter().enumerate() {
        assert_close(a.wrench_matrix[(0, i)], c[0], 1e-15);
        assert_close(a.wrench_matrix[(1, i)], c[1], 1e-15);
    }
    assert_close(a.stiffness_matrix[(0, 0)], S2, 1e-14);
    assert_close(a.stiffness_matrix[(1, 1)], S2 + 2.0, 1e-14);
    assert_close(a.stiffness_matrix[(0, 1)], 0.0, 1e-14);
    let li = a.indices;
    assert_close(li.dexterity.unwrap(), 1.0 / S2, 1e-15);
    assert_close(li.stiffness_index.unwrap(), S2 - 1.0, 1e-15);
    assert_close(li.stiffness_magnitude.unwrap(), 1.0 + S2 / 2.0, 1e-14);
    assert!(li.wrench_closure);
}

// ---------------------------------------------------------------- closed forms vs nalgebra

/// eig2 against nalgebra's symmetric eigen-decomposition on random symmetric 2 x 2 matrices
/// over many scales, including nearly singular ones, where lambda_min (from det / lambda_max)
/// must keep its relative accuracy.
#[test]
fn eig2_matches_nalgebra_symmetric_eigen() {
    let mut rng = Rng(0x5eed);
    for t in 0..20000 {
        let scale = 10f64.powf(rng.range(-6.0, 6.0));
        let (a, b, c) = if t % 4 == 0 {
            // rank one plus a tiny part: lambda_min / lambda_max ~ 1e-8
            let (p, q) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let e = 1e-8 * (p * p + q * q);
            (p * p + e, p * q, q * q + e)
        } else {
            let (p, q, s) = (
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            // a Gram matrix: positive semi-definite like G and K
            (p * p + s * s, p * q, q * q + s * s * 0.3)
        };
        let (a, b, c) = (a * scale, b * scale, c * scale);
        let (lo, hi) = robot::eig2(a, b, c);
        let e = Matrix2::new(a, b, b, c).symmetric_eigenvalues();
        let (elo, ehi) = (e[0].min(e[1]), e[0].max(e[1]));
        assert!(close(hi, ehi, 1e-13 * ehi), "{a} {b} {c}: {hi} vs {ehi}");
        // nalgebra's own lambda_min is only accurate to ~eps lambda_max
        assert!(close(lo, elo, 1e-13 * ehi), "{a} {b} {c}: {lo} vs {elo}");
        assert!(lo <= hi && lo >= 0.0);
        // independent exact relation: lambda_min lambda_max = det
        let det = a * c - b * b;
        if det > 1e-6 * hi * hi {
            assert!(close(lo * hi, det, 1e-12 * det), "{lo} {hi} {det}");
        }
    }
}

/// eig3 (closed form) against nalgebra on random symmetric positive semi-definite 3 x 3
/// matrices over many scales, and on exact cases: a diagonal matrix, a multiple of I, and a
/// matrix with two equal eigenvalues (where acos is taken at +-1).
#[test]
fn eig3_matches_nalgebra_symmetric_eigen() {
    let mut rng = Rng(0xe163);
    for _ in 0..20000 {
        let scale = 10f64.powf(rng.range(-6.0, 6.0));
        let v: Vec<f64> = (0..9).map(|_| rng.range(-1.0, 1.0)).collect();
        let b = Matrix3::from_row_slice(&v);
        let m = b * b.transpose() * scale;
        let (lo, hi) = robot::eig3(
            m[(0, 0)],
            m[(1, 1)],
            m[(2, 2)],
            m[(0, 1)],
            m[(0, 2)],
            m[(1, 2)],
        );
        let e = m.symmetric_eigenvalues();
        let (elo, ehi) = (e.min(), e.max());
        assert!(close(hi, ehi, 1e-12 * ehi), "{m}: {hi} vs {ehi}");
        assert!(close(lo, elo, 1e-12 * ehi), "{m}: {lo} vs {elo}");
    }
    assert_eq!(robot::eig3(3.0, 1.0, 2.0, 0.0, 0.0, 0.0), (1.0, 3.0));
    assert_eq!(robot::eig3(2.5, 2.5, 2.5, 0.0, 0.0, 0.0), (2.5, 2.5));
    // [[2, 1, 0], [1, 2, 0], [0, 0, 1]]: eigenvalues 1, 1, 3
    let (lo, hi) = robot::eig3(2.0, 2.0, 1.0, 1.0, 0.0, 0.0);
    assert_close(lo, 1.0, 1e-15);
    assert_close(hi, 3.0, 1e-15);
    assert!(robot::eig3(f64::NAN, 1.0, 1.0, 0.0, 0.0, 0.0).0.is_nan());
}

/// `cubic_extreme_roots` (eig3's trigonometry-free roots of beta^3 - 3 beta = 2r) against
/// libm's: the largest 2 cos(acos(r) / 3), the smallest -(cos + sqrt(3) sin)(acos(r) / 3), over 2^20 + 1 evenly spaced r in [-1, 1], the 2 x 20,000
/// doubles next to each end and r = +-(1 - 2^-k): relative difference at most 1e-15. Both are
/// in [1, 2], where an ulp is 2.2e-16 absolute; against the exact roots (50-digit decimal
/// arithmetic on a sample of 20,000 of these r) this function is within 1.4e-16 relative and
/// libm's composition within 3.3e-16, so their difference stays below about 5e-16; the
/// maximum found here is printed. The lane form gives the same bits lane by lane.
#[test]
fn cubic_extreme_roots_match_libm() {
    use cdpr::lanes::Real;
    let mut rs: Vec<f64> = (0..=1 << 20)
        .map(|i| -1.0 + i as f64 / f64::from(1 << 19))
        .collect();
    for k in 0..20000 {
        let step = f64::EPSILON / 2.0 * k as f64;
        rs.extend([1.0 - step, -1.0 + step]);
    }
    for k in 1..=53 {
        let v = 1.0 - 2f64.powi(-k);
        rs.extend([v, -v]);
    }
    let (mut worst_max, mut worst_min) = (0.0f64, 0.0f64);
    for &r in &rs {
        let angle = r.acos() / 3.0;
        let (sin, cos) = angle.sin_cos();
        let (libm_max, libm_min) = (2.0 * cos, -(cos + sin * 3f64.sqrt()));
        let (ours_max, ours_min) = robot::cubic_extreme_roots(r);
        let (e_max, e_min) = (
            (ours_max - libm_max).abs() / libm_max,
            (ours_min - libm_min).abs() / libm_min.abs(),
        );
        assert!(e_max <= 1e-15, "r = {r:e}: {ours_max} vs libm {libm_max}");
        assert!(e_min <= 1e-15, "r = {r:e}: {ours_min} vs libm {libm_min}");
        worst_max = worst_max.max(e_max);
        worst_min = worst_min.max(e_min);
    }
    println!(
        "cubic_extreme_roots vs libm over {} r: largest root {worst_max:.2e}, smallest \
         {worst_min:.2e} relative",
        rs.len()
    );
    // the ends exactly: r = 1 gives the roots 2, -1, -1; r = -1 gives 1, 1, -2
    assert_eq!(robot::cubic_extreme_roots(1.0), (2.0, -1.0));
    assert_eq!(robot::cubic_extreme_roots(-1.0), (1.0, -2.0));
    let (a, b) = robot::cubic_extreme_roots(f64::NAN);
    assert!(a.is_nan() && b.is_nan());
    for chunk in rs.chunks_exact(cdpr::lanes::LANES).step_by(997) {
        let (top, bottom) = robot::cubic_extreme_roots(Real::from_fn(|p| chunk[p]));
        for (p, &r) in chunk.iter().enumerate() {
            let (a, b) = robot::cubic_extreme_roots(r);
            assert_eq!(top.lane(p).to_bits(), a.to_bits());
            assert_eq!(bottom.lane(p).to_bits(), b.to_bits());
        }
    }
}

/// A random point-platform design: k cables at random anchors, m actuators with random C
/// (every row and column non-empty), random E S.
fn random_point_design(rng: &mut Rng, k: usize, m: usize) -> Design {
    let cables = (0..k)
        .map(|_| Cable {
            base: [rng.range(-1.0, 2.0), rng.range(-1.0, 2.0)],
            platform: None,
            layer: 0,
        })
        .collect();
    let mut c = vec![vec![0u8; k]; m];
    for j in 0..k {
        c[if j < m {
            j
        } else {
            (rng.next() * m as f64) as usize
        }][j] = 1;
    }
    Design {
        name: "random".into(),
        platform: Platform::Point,
        cables,
        transmission: c,
        axial_stiffness: AxialStiffness::PerActuator((0..m).map(|_| rng.range(0.5, 5.0)).collect()),
        workspace: Workspace {
            x: [0.0, 1.0],
            y: [0.0, 1.0],
            phi: 0.0,
            nx: 11,
            ny: 11,
            phi_range: None,
            nphi: None,
        },
        characteristic_length: None,
        forces: None,
        trajectory: None,
        synthesis: None,
    }
}

/// Dexterity from nalgebra's SVD of J, the stiffness index and M from its symmetric eigen
/// decomposition of K, for the matrices `analyse` returns (rows scaled by `scale` first).
fn indices_by_nalgebra(j: &DMatrix<f64>, k: &DMatrix<f64>) -> (f64, f64, f64) {
    let sv = j.clone().svd(false, false).singular_values;
    let (smin, smax) = (sv.min(), sv.max());
    let ev = k.clone().symmetric_eigen().eigenvalues;
    let (lmin, lmax) = (ev.min(), ev.max());
    let m = lmax * lmax * lmin * lmin / (lmax * lmax + lmin * lmin); // eq. 17
    (smin / smax, lmin / lmax, m)
}

/// The indices of `analyse` (closed form) against nalgebra's SVD of J and eigen-decomposition
/// of K on random point-platform designs and poses (2 x 2 closed form).
#[test]
fn point_indices_match_nalgebra_svd_and_eigen() {
    let mut rng = Rng(77);
    let mut checked = 0;
    for t in 0..600 {
        let k = 3 + t % 6;
        let m = 3 + (t / 6) % (k - 2);
        let d = random_point_design(&mut rng, k, m.min(k));
        let r = Robot::new(&d).unwrap();
        for _ in 0..5 {
            let (x, y) = (rng.range(0.0, 1.0), rng.range(0.0, 1.0));
            let a = r.analyse(x, y, 0.0).unwrap();
            let (dex, si, mag) = indices_by_nalgebra(&a.jacobian, &a.stiffness_matrix);
            if dex < 1e-6 {
                continue; // near-singular: covered by the rank test elsewhere
            }
            let li = a.indices;
            assert_close(li.dexterity.unwrap(), dex, 1e-10);
            assert_close(li.stiffness_index.unwrap(), si, 1e-10);
            assert!(close(
                li.stiffness_magnitude.unwrap(),
                mag,
                1e-10 * mag.max(1.0)
            ));
            // K = J^T Omega J (eq. 13) with Omega = diag(E S / l_T) (eq. 14)
            let es = d.axial_stiffness.values(d.actuator_count());
            let omega = DMatrix::from_fn(m.min(k), m.min(k), |p, q| {
                if p == q {
                    es[p] / a.total_lengths[p]
                } else {
                    0.0
                }
            });
            let kk = a.jacobian.transpose() * omega * &a.jacobian;
            assert!((kk - &a.stiffness_matrix).norm() < 1e-12 * a.stiffness_matrix.norm());
            checked += 1;
        }
    }
    assert!(checked > 2500, "{checked}");
}

// ---------------------------------------------------------------- rigid platform, independently

/// U (eq. 4), A = U C^T (eq. 8), l_T = C l (eq. 10) and K (eq. 13-14) of a rigid design built
/// here from the geometry with nalgebra, against `analyse`; then the indices from the scaled
/// matrices (the moment row divided by L) by SVD / eigen-decomposition, and wrench closure
/// from the sign of the one-dimensional null space of A (m = n + 1 = 4) found by SVD.
#[test]
fn rigid_presets_match_an_independent_nalgebra_computation() {
    let mut rng = Rng(4242);
    for id in ["rigid8p", "rigid4x"] {
        let d = presets::get(id).unwrap();
        let r = Robot::new(&d).unwrap();
        let l_char = r.characteristic_length();
        assert_close(l_char, d.characteristic_length(), 0.0);
        let (k, m) = (d.cable_count(), d.actuator_count());
        let c = DMatrix::from_fn(m, k, |i, j| d.transmission[i][j] as f64);
        let mut wc_seen = [0, 0];
        for t in 0..200 {
            let (x, y, phi) = if t == 0 {
                (0.55, 0.45, 0.1)
            } else {
                (
                    rng.range(0.1, 0.9),
                    rng.range(0.1, 0.9),
                    rng.range(-0.6, 0.6),
                )
            };
            let (co, si) = (phi.cos(), phi.sin());
            let mut u = DMatrix::zeros(3, k);
            let mut l = DVector::zeros(k);
            for (j, cab) in d.cables.iter().enumerate() {
                let b = cab.platform_point();
                let rb = [co * b[0] - si * b[1], si * b[0] + co * b[1]]; // R b (eq. 1)
                let v = [cab.base[0] - x - rb[0], cab.base[1] - y - rb[1]];
                let n = v[0].hypot(v[1]);
                let uj = [v[0] / n, v[1] / n]; // eq. 2
                u[(0, j)] = uj[0];
                u[(1, j)] = uj[1];
                u[(2, j)] = rb[0] * uj[1] - rb[1] * uj[0]; // (R b) x u, eq. 4
                l[j] = n;
            }
            let a_mat = &u * c.transpose();
            let lt = &c * &l;
            let es = d.axial_stiffness.values(m);
            let omega = DMatrix::from_fn(m, m, |p, q| if p == q { es[p] / lt[p] } else { 0.0 });
            let j_mat = -a_mat.transpose();
            let k_mat = j_mat.transpose() * &omega * &j_mat;
            let got = r.analyse(x, y, phi).unwrap();
            assert!((&got.wrench_matrix - &a_mat).norm() < 1e-13);
            assert!((&got.jacobian - &j_mat).norm() < 1e-13);
            assert!((&got.stiffness_matrix - &k_mat).norm() < 1e-12 * k_mat.norm());
            for i in 0..m {
                assert_close(got.total_lengths[i], lt[i], 1e-14);
            }
            assert_eq!(got.characteristic_length, Some(l_char));
            // the rotation coordinate as a length: moment row / L
            let s = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 1.0 / l_char));
            let s = DMatrix::from_fn(3, 3, |p, q| s[(p, q)]);
            let a_s = &s * &a_mat;
            let k_s = &s * &k_mat * &s;
            let (dex, sidx, mag) = indices_by_nalgebra(&a_s.transpose(), &k_s);
            let li = got.indices;
            assert_close(li.dexterity.unwrap(), dex, 1e-10);
            assert_close(li.stiffness_index.unwrap(), sidx, 1e-10);
            assert!(close(li.stiffness_magnitude.unwrap(), mag, 1e-10 * mag));
            // A has full rank 3 (nalgebra's SVD), so its null space is one-dimensional,
            // spanned by the signed 3 x 3 minors
            let sv = a_mat.clone().svd(false, false).singular_values;
            assert!(sv.min() > 1e-6 * sv.max(), "{id}: {sv:?}");
            let null = null_vector_3x4(&a_mat);
            assert!((&a_mat * &null).norm() < 1e-12);
            let one_sign = null.iter().all(|&v| v > 1e-9) || null.iter().all(|&v| v < -1e-9);
            assert_eq!(li.wrench_closure, one_sign, "{id} at ({x}, {y}, {phi})");
            wc_seen[li.wrench_closure as usize] += 1;
        }
        assert!(wc_seen[1] > 0, "{id}: {wc_seen:?}");
    }
}

/// The null vector of a full-rank 3 x 4 matrix by cofactors, normalised.
fn null_vector_3x4(a: &DMatrix<f64>) -> DVector<f64> {
    let minor = |skip: usize| {
        let cols: Vec<usize> = (0..4).filter(|&c| c != skip).collect();
        Matrix3::from_fn(|r, c| a[(r, cols[c])]).determinant()
    };
    let v = DVector::from_fn(4, |i, _| if i % 2 == 0 { minor(i) } else { -minor(i) });
    let n = v.norm();
    v / n
}

// ---------------------------------------------------------------- wrench closure

/// Fig. 4a: a point is wrench-closure exactly when it lies strictly inside the triangle of
/// the three anchors (0, 1), (1, 1), (0.5, 0). Checked at points just inside and just outside
/// each edge, exactly on an edge (tau > 0 fails: not wrench-closure), and on every cell of the
/// 101 x 101 grid (none of whose centres lies on an edge).
#[test]
fn wrench_closure_is_the_inside_of_the_fig4a_triangle() {
    let r = robot("fig4a");
    let wc = |x: f64, y: f64| r.indices_at(x, y, 0.0).wrench_closure;
    assert!(wc(0.5, 0.5));
    assert!(wc(0.5, 0.99));
    assert!(!wc(0.1, 0.3));
    assert!(!wc(0.9, 0.3));
    assert!(!wc(0.5, 1.2));
    // left edge x = (1 - y)/2 and right edge x = (1 + y)/2 at y = 0.5: x = 0.25 and 0.75
    for e in [1e-3, 1e-6] {
        assert!(wc(0.25 + e, 0.5), "{e}");
        assert!(!wc(0.25 - e, 0.5), "{e}");
        assert!(wc(0.75 - e, 0.5), "{e}");
        assert!(!wc(0.75 + e, 0.5), "{e}");
        // top edge y = 1
        assert!(wc(0.5, 1.0 - e), "{e}");
        assert!(!wc(0.5, 1.0 + e), "{e}");
    }
    // exactly on the left edge: u1 and u3 are opposite, no tau > 0 balances a force along
    // the edge's normal
    assert!(!wc(0.25, 0.5));
    assert!(!wc(0.5, 1.0));
    let g = Grid::of(&r);
    let (maps, acc) = grid::evaluate(&r, &g);
    let mut inside = 0;
    for row in 0..g.ny {
        for col in 0..g.nx {
            let (x, y) = (g.x_at(col), g.y_at(row));
            let strictly_inside = y < 1.0 && x > (1.0 - y) / 2.0 && x < (1.0 + y) / 2.0;
            assert_eq!(
                maps.wrench_closure[row * g.nx + col] == 1,
                strictly_inside,
                "({x}, {y})"
            );
            inside += strictly_inside as usize;
        }
    }
    assert_eq!(acc.wcw.poses, inside);
    // the triangle covers half the square (Table 1: WCW 0.50)
    assert_close(inside as f64 / g.poses() as f64, 0.5, 0.005);
}

/// m = 4 > n + 1 = 3 (Fig. 4b): the null space of the 2 x 4 wrench matrix is two-dimensional
/// (nalgebra's SVD: rank 2), so the sign test of m = n + 1 does not apply. The exact test must
/// agree with an independent criterion: unit columns positively span the plane iff no angular
/// gap between consecutive directions reaches pi. Checked at random poses inside and outside
/// the frame, and at poses where two columns are exactly opposite (on the frame's edges).
#[test]
fn two_dimensional_null_space_fig4b() {
    let r = robot("fig4b");
    let mut rng = Rng(99);
    let mut counts = [0, 0];
    for t in 0..4000 {
        let (x, y) = if t < 3000 {
            (rng.range(-0.5, 1.5), rng.range(-0.5, 1.5))
        } else {
            // on an edge of the frame: cables 1 and 2 (or 3 and 4, ...) opposite
            let s = rng.range(0.05, 0.95);
            [(s, 1.0), (s, 0.0), (0.0, s), (1.0, s)][t % 4]
        };
        let a = r.analyse(x, y, 0.0).unwrap();
        let svd = a.wrench_matrix.clone().svd(false, false);
        let rank = svd.singular_values.iter().filter(|&&s| s > 1e-9).count();
        assert_eq!(rank, 2);
        assert_eq!(4 - rank, 2, "null space dimension");
        let mut ang: Vec<f64> = (0..4)
            .map(|i| a.wrench_matrix[(1, i)].atan2(a.wrench_matrix[(0, i)]))
            .collect();
        ang.sort_by(f64::total_cmp);
        let mut gap = ang[0] + std::f64::consts::TAU - ang[3];
        for w in ang.windows(2) {
            gap = gap.max(w[1] - w[0]);
        }
        let spans = gap < std::f64::consts::PI - 1e-9;
        assert_eq!(a.indices.wrench_closure, spans, "({x}, {y}) gap {gap}");
        counts[spans as usize] += 1;
        // strictly inside the frame every pose is wrench-closure (Table 1: WCW = 1)
        let interior = x > 0.0 && x < 1.0 && y > 0.0 && y < 1.0;
        assert_eq!(spans, interior, "({x}, {y})");
    }
    assert!(counts[0] > 1000 && counts[1] > 500, "{counts:?}");
}

// ---------------------------------------------------------------- undefined poses

/// A cable of zero length (the platform point on an anchor) makes every index undefined:
/// `None`, NaN only as the f32 maps' marker, and the pose is left out of the averages.
/// The grid x, y in {-1, 0, 1} puts four cell centres of Fig. 4b exactly on its anchors.
#[test]
fn zero_length_cable_is_undefined_and_does_not_poison_averages() {
    let mut d = presets::get("fig4b").unwrap();
    d.workspace = Workspace {
        x: [-1.5, 1.5],
        y: [-1.5, 1.5],
        phi: 0.0,
        nx: 3,
        ny: 3,
        phi_range: None,
        nphi: None,
    };
    let r = Robot::new(&d).unwrap();
    assert_eq!(r.indices_at(0.0, 1.0, 0.0), LocalIndices::UNDEFINED);
    let err = r.analyse(1.0, 1.0, 0.0).unwrap_err().to_string();
    assert!(err.contains("cable 2 has zero length"), "{err}");
    let g = Grid::of(&r);
    assert_eq!((g.x_at(1), g.y_at(2)), (0.0, 1.0));
    let (maps, acc) = grid::evaluate(&r, &g);
    let gi = acc.global(AverageOver::Grid);
    assert_eq!(gi.undefined, [4, 4, 4]);
    let mut sum = [0.0; 3];
    let mut n = 0;
    for row in 0..3 {
        for col in 0..3 {
            let (x, y) = (g.x_at(col), g.y_at(row));
            let p = row * 3 + col;
            let anchor = d.cables.iter().any(|c| c.base == [x, y]);
            assert_eq!(maps.dexterity[p].is_nan(), anchor);
            assert_eq!(
                maps.get(grid::MapKind::StiffnessMagnitude, p).is_none(),
                anchor
            );
            if !anchor {
                let li = r.indices_at(x, y, 0.0);
                sum[0] += li.dexterity.unwrap();
                sum[1] += li.stiffness_index.unwrap();
                sum[2] += li.stiffness_magnitude.unwrap();
                n += 1;
            }
        }
    }
    assert_eq!(n, 5);
    assert_close(gi.gdi.unwrap(), sum[0] / 5.0, 1e-15);
    assert_close(gi.gsi.unwrap(), sum[1] / 5.0, 1e-15);
    assert_close(gi.gsm.unwrap(), sum[2] / 5.0, 1e-14);
    // every defined pose is outside the frame: no wrench closure, nothing to average over W
    let w = acc.global(AverageOver::Wcw);
    assert_eq!((w.gdi, w.gsi, w.gsm, w.wcw), (None, None, None, 0.0));
}

// ---------------------------------------------------------------- invariants

fn map_design(d: &Design, f: impl Fn([f64; 2]) -> [f64; 2]) -> Design {
    let mut e = d.clone();
    for c in &mut e.cables {
        c.base = f(c.base);
    }
    e
}

/// Translating the design and its workspace changes nothing: per pose to 1e-12, global
/// indices to 1e-12, the wrench-closure count exactly.
#[test]
fn translating_design_and_workspace_changes_nothing() {
    let (tx, ty) = (3.25, -1.5);
    for p in presets::all() {
        let d = &p.design;
        let mut e = map_design(d, |a| [a[0] + tx, a[1] + ty]);
        e.workspace.x = [d.workspace.x[0] + tx, d.workspace.x[1] + tx];
        e.workspace.y = [d.workspace.y[0] + ty, d.workspace.y[1] + ty];
        let (r, s) = (Robot::new(d).unwrap(), Robot::new(&e).unwrap());
        let (g, h) = (Grid::of(&r), Grid::of(&s));
        for row in (0..g.ny).step_by(7) {
            for col in (0..g.nx).step_by(7) {
                let a = r.indices_at(g.x_at(col), g.y_at(row), g.phi);
                let b = s.indices_at(g.x_at(col) + tx, g.y_at(row) + ty, g.phi);
                assert_indices_close(&a, &b, 1e-12);
            }
        }
        let (ga, gb) = (
            grid::global_indices(&r, &g, AverageOver::Wcw),
            grid::global_indices(&s, &h, AverageOver::Wcw),
        );
        assert_eq!(ga.wrench_closure_poses, gb.wrench_closure_poses, "{}", p.id);
        for (a, b) in [(ga.gdi, gb.gdi), (ga.gsi, gb.gsi), (ga.gsm, gb.gsm)] {
            assert!(
                close(a.unwrap(), b.unwrap(), 1e-12 * b.unwrap()),
                "{}",
                p.id
            );
        }
    }
}

/// A quarter turn (x, y) -> (-y, x) of a point-platform design is exact in floating point
/// (a swap and a negation): lengths, G and the cross products of the wrench-closure test come
/// out the same to the bit (G's diagonal swaps, its off-diagonal changes sign), so wrench
/// closure is identical; K's off-diagonal k c_x c_y is rounded in another order, hence 1e-12
/// for the indices. Global indices over the turned workspace (nx and ny swapped): 1e-12.
#[test]
fn quarter_turn_of_a_point_design_changes_nothing() {
    for id in ["fig3a", "fig3b", "fig4a", "fig4b"] {
        let d = presets::get(id).unwrap();
        let mut e = map_design(&d, |a| [-a[1], a[0]]);
        e.workspace.x = [-d.workspace.y[1], -d.workspace.y[0]];
        e.workspace.y = d.workspace.x;
        (e.workspace.nx, e.workspace.ny) = (d.workspace.ny, d.workspace.nx);
        let (r, s) = (Robot::new(&d).unwrap(), Robot::new(&e).unwrap());
        let mut rng = Rng(5);
        for _ in 0..2000 {
            let (x, y) = (rng.range(-0.2, 1.2), rng.range(-0.2, 1.2));
            let (a, b) = (r.indices_at(x, y, 0.0), s.indices_at(-y, x, 0.0));
            assert_indices_close(&a, &b, 1e-12);
            // G, hence the dexterity, is the same to the bit
            assert_eq!(a.dexterity, b.dexterity, "{id} ({x}, {y})");
        }
        let ga = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw);
        let gb = grid::global_indices(&s, &Grid::of(&s), AverageOver::Wcw);
        assert_eq!(ga.wrench_closure_poses, gb.wrench_closure_poses, "{id}");
        for (a, b) in [(ga.gdi, gb.gdi), (ga.gsi, gb.gsi), (ga.gsm, gb.gsm)] {
            assert!(close(a.unwrap(), b.unwrap(), 1e-12 * b.unwrap()), "{id}");
        }
    }
}

/// Rotating the whole design by a general angle theta (anchors a -> R a, pose p -> R p,
/// orientation phi -> phi + theta, platform points b unchanged in the platform frame) leaves
/// every pose-level index unchanged (to rounding): lengths, K's eigenvalues and the moment
/// row (R b) x u are invariant.
#[test]
fn rotating_by_any_angle_keeps_pose_indices() {
    let theta: f64 = 0.7;
    let (c, s) = (theta.cos(), theta.sin());
    let rot = |a: [f64; 2]| [c * a[0] - s * a[1], s * a[0] + c * a[1]];
    for p in presets::all() {
        let d = &p.design;
        let e = map_design(d, rot);
        let (r, q) = (Robot::new(d).unwrap(), Robot::new(&e).unwrap());
        let mut rng = Rng(11);
        for _ in 0..500 {
            let (x, y, phi) = (
                rng.range(0.1, 0.9),
                rng.range(0.1, 0.9),
                rng.range(-0.3, 0.3),
            );
            let phi = if d.platform == Platform::Point {
                0.0
            } else {
                phi
            };
            let t = rot([x, y]);
            let (a, b) = (
                r.indices_at(x, y, phi),
                q.indices_at(t[0], t[1], phi + theta),
            );
            assert_indices_close(&a, &b, 1e-9);
        }
    }
}

/// Reordering the cables together with the columns of C is the same robot.
#[test]
fn reordering_cables_with_the_columns_of_c_changes_nothing() {
    for p in presets::all() {
        let d = &p.design;
        let k = d.cable_count();
        let perm: Vec<usize> = (0..k).map(|j| (j * 5 + 3) % k).collect();
        if k % 5 == 0 {
            continue; // not a permutation
        }
        let mut e = d.clone();
        e.cables = perm.iter().map(|&j| d.cables[j].clone()).collect();
        e.transmission = d
            .transmission
            .iter()
            .map(|row| perm.iter().map(|&j| row[j]).collect())
            .collect();
        let (r, s) = (Robot::new(d).unwrap(), Robot::new(&e).unwrap());
        let mut rng = Rng(3);
        for _ in 0..500 {
            let (x, y) = (rng.range(0.1, 0.9), rng.range(0.1, 0.9));
            let phi = d.workspace.phi + 0.1;
            let (a, b) = (r.analyse(x, y, phi).unwrap(), s.analyse(x, y, phi).unwrap());
            assert_indices_close(&a.indices, &b.indices, 1e-12);
            for (n, &j) in perm.iter().enumerate() {
                assert_eq!(a.lengths[j], b.lengths[n]);
            }
        }
    }
}

/// Scaling every E S by s: Omega -> s Omega (eq. 14), so K -> s K (eq. 13) and every
/// eigenvalue scales by s: 1/kappa(K) is unchanged, and eq. 17 gives
/// M(sK) = s^4 l1^2 l2^2 / (s^2 (l1^2 + l2^2)) = s^2 M, so GSM -> s^2 GSM exactly (a mean of
/// M's). J does not involve E S: dexterity, GDI and the WCW are unchanged.
/// Scaling the geometry by g instead: l -> g l, Omega -> Omega / g, K -> K / g, M -> M / g^2.
#[test]
fn scaling_axial_stiffness_scales_gsm_by_its_square() {
    for id in ["fig3a", "fig3b", "fig4a", "fig4b", "rigid8p"] {
        let d = presets::get(id).unwrap();
        let base = grid::global_indices(
            &Robot::new(&d).unwrap(),
            &Grid::of(&Robot::new(&d).unwrap()),
            AverageOver::Wcw,
        );
        let s = 3.0;
        let mut e = d.clone();
        e.axial_stiffness = AxialStiffness::Uniform(s);
        let re = Robot::new(&e).unwrap();
        let gi = grid::global_indices(&re, &Grid::of(&re), AverageOver::Wcw);
        assert_eq!(gi.wcw, base.wcw, "{id}");
        assert_close(gi.gdi.unwrap(), base.gdi.unwrap(), 1e-15);
        assert_close(gi.gsi.unwrap(), base.gsi.unwrap(), 1e-12);
        let ratio = gi.gsm.unwrap() / base.gsm.unwrap();
        assert_close(ratio, s * s, 1e-11);
        if d.platform == Platform::Point {
            // the geometry by g = 2, the workspace with it
            let g = 2.0;
            let mut f = map_design(&d, |a| [a[0] * g, a[1] * g]);
            f.workspace.x = d.workspace.x.map(|v| v * g);
            f.workspace.y = d.workspace.y.map(|v| v * g);
            let rf = Robot::new(&f).unwrap();
            let gf = grid::global_indices(&rf, &Grid::of(&rf), AverageOver::Wcw);
            assert_eq!(gf.wrench_closure_poses, base.wrench_closure_poses, "{id}");
            assert_close(gf.gdi.unwrap(), base.gdi.unwrap(), 1e-12);
            assert_close(gf.gsi.unwrap(), base.gsi.unwrap(), 1e-12);
            assert_close(gf.gsm.unwrap() * g * g / base.gsm.unwrap(), 1.0, 1e-12);
        }
    }
}

// ---------------------------------------------------------------- Table 1

/// Table 1 under the documented reading (cell centres of a 101 x 101 grid over the square,
/// E S = 1 N, GDI/GSI/GSM averaged over the wrench-closure poses). The paper prints two
/// decimals, so a faithful value lies within 0.005 of the printed one: GDI, GSI and WCW do
/// (worst: fig3b GSM -0.0056, fig3a GSI +0.0043). GSM is given 0.02: M grows steeply towards
/// the anchors, so its mean depends on how the grid meets the corners. For fig4b our 2.7825
/// converges to 2.783 as the grid is refined (2.7820 at 51, 2.7827 at 401 cells a side), so it
/// is not a resolution effect; sampling the nodes of a 0.01 m lattice (nodes on the frame,
/// the edges of which are not wrench-closure under tau > 0) gives 2.8015 and fig3b 3.096, i.e.
/// the printed 2.80 and 3.10, but the WCW ratios 0.96 / 0.65 / 0.48 instead of the printed
/// 1.00 / 0.66 / 0.50, so no single grid reproduces every printed number and we keep the one
/// that reproduces 15 of the 16.
#[test]
fn table1_within_the_stated_tolerance() {
    for row in presets::TABLE1 {
        let r = robot(row.id);
        let g = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw);
        let ours = [g.gdi.unwrap(), g.gsi.unwrap(), g.gsm.unwrap(), g.wcw];
        for (q, tol) in [(0, 0.005), (1, 0.005), (2, 0.02), (3, 0.005)] {
            assert!(
                (ours[q] - row.values[q]).abs() <= tol,
                "{} index {q}: ours {} paper {}",
                row.id,
                ours[q],
                row.values[q]
            );
        }
        if row.id != "fig4b" {
            assert!(
                (ours[2] - row.values[2]).abs() <= 0.006,
                "{}: GSM {}",
                row.id,
                ours[2]
            );
        }
    }
}

// ---------------------------------------------------------------- the fast grid kernel

/// The grid kernels (the lane-parallel point-platform kernel, the per-pose rigid path) give
/// at every cell the bits of `Robot::indices_at`, and sums equal to those of the per-pose
/// values to 1e-12 relative (only the order of summation differs).
#[test]
fn grid_kernel_equals_per_pose_path_on_every_preset() {
    for p in presets::all() {
        let r = Robot::new(&p.design).unwrap();
        let mut g = Grid::of(&r);
        // an odd size, so that the last chunk of a row is partial
        g.nx = 37;
        g.ny = 29;
        let (maps, acc) = grid::evaluate(&r, &g);
        let mut sum = [0.0f64; 3];
        let mut wsum = [0.0f64; 3];
        let mut defined = [0usize; 3];
        let mut wc_count = 0;
        for row in 0..g.ny {
            for col in 0..g.nx {
                let li = r.indices_at(g.x_at(col), g.y_at(row), g.phi);
                let q = row * g.nx + col;
                let f = |v: Option<f64>| v.map_or(f32::NAN, |v| v as f32).to_bits();
                assert_eq!(maps.dexterity[q].to_bits(), f(li.dexterity), "{} {q}", p.id);
                assert_eq!(
                    maps.stiffness_index[q].to_bits(),
                    f(li.stiffness_index),
                    "{} {q}",
                    p.id
                );
                assert_eq!(
                    maps.stiffness_magnitude[q].to_bits(),
                    f(li.stiffness_magnitude),
                    "{} {q}",
                    p.id
                );
                assert_eq!(
                    maps.wrench_closure[q], li.wrench_closure as u8,
                    "{} {q}",
                    p.id
                );
                let v = [li.dexterity, li.stiffness_index, li.stiffness_magnitude];
                for k in 0..3 {
                    if let Some(v) = v[k] {
                        sum[k] += v;
                        defined[k] += 1;
                        if li.wrench_closure {
                            wsum[k] += v;
                        }
                    }
                }
                wc_count += li.wrench_closure as usize;
            }
        }
        assert_eq!(acc.grid.defined, defined, "{}", p.id);
        assert_eq!(acc.wcw.poses, wc_count, "{}", p.id);
        for k in 0..3 {
            assert!(
                (acc.grid.sum[k] - sum[k]).abs() <= 1e-12 * sum[k].abs(),
                "{}",
                p.id
            );
            assert!(
                (acc.wcw.sum[k] - wsum[k]).abs() <= 1e-12 * wsum[k].abs(),
                "{}",
                p.id
            );
        }
    }
}

/// CPU time of this thread, s (from /proc/thread-self/schedstat: time spent on a CPU, so that
/// a benchmark on a shared machine is not charged for the time other processes ran).
fn thread_cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    s.split_whitespace()
        .next()
        .and_then(|v| v.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

/// Not a timed test (it asserts nothing about time): prints each preset's poses per second of
/// CPU time on a 512 x 512 grid (all four maps, one thread), in the portable build and the
/// widest this machine runs, over 20 runs (the CPU time a thread has run is only updated at
/// scheduler ticks, so one run is too short to time alone). Run it with
/// `cargo test --release --test core -- --ignored --nocapture grid_benchmark`.
#[test]
#[ignore]
fn grid_benchmark() {
    use cdpr::lanes::Kernel;
    for kernel in [Kernel::Portable, Kernel::best()] {
        for p in presets::all() {
            let r = Robot::new(&p.design).unwrap();
            let mut g = Grid::of(&r);
            g.nx = 512;
            g.ny = 512;
            let mut check = 0.0;
            let runs = 20;
            let t = thread_cpu_seconds();
            for _ in 0..runs {
                let (maps, acc) = grid::evaluate_with_kernel(&r, &g, kernel).unwrap();
                check += acc.grid.sum[0] + maps.wrench_closure[1000] as f64;
            }
            let dt = thread_cpu_seconds() - t;
            println!(
                "grid {kernel:8} {:8} {:6.1} M poses/s of CPU time [{:.3}]",
                p.id,
                (runs * g.poses()) as f64 / dt / 1e6,
                check / runs as f64
            );
        }
    }
}

/// Every build of the lane kernel gives random rigid designs the bits of the per-pose path
/// (`Robot::indices_at`) at every cell, at several orientations phi: k = 4..8 cables with
/// random anchors and platform points, m = 3..6 actuators (m = 3: never wrench closure;
/// m = 4: the null-space sign test; m = 5, 6: the facet test of wrench_closure_3d), on a
/// grid reaching outside the anchors' hull (poses that are not wrench-closure, and poses
/// near singular where the eigenvalues fall back to the iterative solver).
#[test]
fn rigid_lane_kernel_equals_per_pose_path_on_random_designs() {
    use cdpr::lanes::Kernel;
    let mut rng = Rng(0x51d3);
    let (mut wc, mut cells) = (0, 0);
    for case in 0..12 {
        let (k, m) = (4 + case % 5, 3 + case % 4);
        let mut d = random_point_design(&mut rng, k.max(m), m);
        d.platform = Platform::Rigid;
        for c in &mut d.cables {
            c.platform = Some([rng.range(-0.1, 0.1), rng.range(-0.1, 0.1)]);
        }
        for phi in [-1.2, 0.0, 0.4, 2.9] {
            d.workspace = Workspace {
                x: [-0.2, 1.2],
                y: [-0.2, 1.2],
                phi,
                nx: 37,
                ny: 9,
                phi_range: None,
                nphi: None,
            };
            let r = Robot::new(&d).unwrap();
            let g = Grid::of(&r);
            for kernel in Kernel::ALL.into_iter().filter(|k| k.available()) {
                let (maps, _) = grid::evaluate_with_kernel(&r, &g, kernel).unwrap();
                for row in 0..g.ny {
                    for col in 0..g.nx {
                        let li = r.indices_at(g.x_at(col), g.y_at(row), phi);
                        let q = row * g.nx + col;
                        let at = format!("case {case} phi {phi} {kernel} cell {q}");
                        cells::assert_cell_bits(&maps, q, &li, &at);
                        wc += li.wrench_closure as usize;
                        cells += 1;
                    }
                }
            }
        }
    }
    // both outcomes are exercised
    assert!(wc > 100 && wc < cells - 1000, "{wc} of {cells}");
}

/// A map's largest value (the colour scale's top for M) is the largest defined cell, NaN
/// cells left out, 0 for a map with none: checked cell by cell on every preset.
#[test]
fn a_maps_largest_value_is_its_largest_defined_cell() {
    use cdpr::grid::MapKind;
    for p in presets::all() {
        let mut d = p.design;
        (d.workspace.nx, d.workspace.ny) = (41, 37);
        let r = Robot::new(&d).unwrap();
        let (mut maps, _) = grid::evaluate(&r, &Grid::of(&r));
        for kind in MapKind::ALL {
            let want = (0..maps.grid.poses())
                .filter_map(|c| maps.get(kind, c))
                .fold(0.0, f64::max);
            assert_eq!(maps.max(kind), want, "{} {kind}", p.id);
        }
        maps.stiffness_magnitude[..100].fill(f32::NAN);
        maps.stiffness_magnitude[100..].fill(-1.0);
        assert_eq!(maps.max(MapKind::StiffnessMagnitude), 0.0, "none above 0");
        maps.stiffness_magnitude[7] = 2.5;
        assert_eq!(maps.max(MapKind::StiffnessMagnitude), 2.5);
    }
}

#![cfg(not(target_arch = "wasm32"))]
//! The force analysis (issue 9): the `forces` section of the design file and its validation,
//! and the new `layer`, `phi_range` and `nphi` fields (issue 10).

mod common;

use cdpr::design::{Forces, Load, PerActuator, TensionBounds, Tolerance};
use cdpr::{Design, Error, presets};

/// The field and message of a validation error (panics on success or another kind).
fn field_error(d: &Design) -> (String, String) {
    match d.validate() {
        Err(Error::Field { field, message, .. }) => (field, message),
        other => panic!("expected a field error, got {other:?}"),
    }
}

fn assert_field(d: &Design, field: &str, words: &[&str]) {
    let (f, m) = field_error(d);
    assert_eq!(f, field, "{m}");
    for w in words {
        assert!(m.contains(w), "{f}: {m} (wanted {w:?})");
    }
}

fn bounds(min: f64, max: f64) -> Forces {
    Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::Uniform(min),
            max: PerActuator::Uniform(max),
        },
        load: Load::default(),
        tolerance: Tolerance::default(),
    }
}

fn with_forces(mut d: Design, f: Forces) -> Design {
    d.forces = Some(f);
    d
}

/// The issue's example section, on a rigid preset and (without `at`, `moment`) on a point one.
const EXAMPLE: &str = r#""forces": {
    "tension":   { "min": 5.0, "max": 50.0 },
    "load":      { "force": [0.0, -49.05], "at": [0.0, 0.0], "moment": 0.0 },
    "tolerance": { "force": [2.0, 2.0], "moment": 0.0 }
  }"#;

fn json_with(d: &Design, section: &str) -> String {
    let text = d.to_json();
    let end = text.rfind('}').unwrap();
    format!("{},\n  {section}\n}}", text[..end].trim_end())
}

#[test]
fn the_issue_example_parses_and_round_trips() {
    let d = Design::from_json(&json_with(&presets::rigid_parallelogram(), EXAMPLE)).unwrap();
    let f = d.forces.clone().unwrap();
    assert_eq!(f.tension.min, PerActuator::Uniform(5.0));
    assert_eq!(f.tension.max.values(4), vec![50.0; 4]);
    assert_eq!(f.load.force, [0.0, -49.05]);
    assert_eq!(f.load.at, Some([0.0, 0.0]));
    assert_eq!(f.load.moment, Some(0.0));
    assert_eq!(f.tolerance.force, [2.0, 2.0]);
    assert_eq!(Design::from_json(&d.to_json()).unwrap(), d);
    // a point platform: only the force parts; per-actuator lists
    let point = r#""forces": { "tension": { "min": [1, 2, 3, 4], "max": 50 },
                               "load": { "force": [0, -9.81] } }"#;
    let d = Design::from_json(&json_with(&presets::fig3b(), point)).unwrap();
    let f = d.forces.clone().unwrap();
    assert_eq!(f.tension.min.values(4), vec![1.0, 2.0, 3.0, 4.0]);
    assert_eq!(f.tolerance, Tolerance::default());
    let text = d.to_json();
    assert!(
        !text.contains("tolerance") && !text.contains("\"at\""),
        "{text}"
    );
    assert_eq!(Design::from_json(&text).unwrap(), d);
}

#[test]
fn designs_without_the_new_fields_write_none_of_them() {
    // rigid4x carries layers and an orientation range (issue 10), and writes them only
    let rigid4x = presets::rigid_traditional().to_json();
    for word in ["layer", "phi_range", "nphi"] {
        assert!(rigid4x.contains(word), "rigid4x: {word}");
    }
    assert!(!rigid4x.contains("forces"));
    for p in presets::all().into_iter().filter(|p| p.id != "rigid4x") {
        let text = p.design.to_json();
        for word in ["forces", "layer", "phi_range", "nphi"] {
            let has_forces = word == "forces" && p.design.forces.is_some();
            assert_eq!(text.contains(word), has_forces, "{}: {word}", p.id);
        }
        assert_eq!(Design::from_json(&text).unwrap(), p.design);
    }
}

#[test]
fn tension_bounds_are_checked_per_actuator() {
    let d = presets::fig3b();
    assert!(with_forces(d.clone(), bounds(0.0, 1.0)).validate().is_ok());
    assert_field(
        &with_forces(d.clone(), bounds(50.0, 5.0)),
        "forces.tension.max",
        &[
            "actuator 1",
            "max 5 N is not above min 50 N",
            "make max larger",
        ],
    );
    assert_field(
        &with_forces(d.clone(), bounds(5.0, 5.0)),
        "forces.tension.max",
        &["make max larger"],
    );
    let mut f = bounds(5.0, 50.0);
    f.tension.max = PerActuator::List(vec![50.0, 50.0, 4.0, 50.0]);
    assert_field(
        &with_forces(d.clone(), f.clone()),
        "forces.tension.max[2]",
        &["actuator 3", "make max larger"],
    );
    f.tension.max = PerActuator::Uniform(50.0);
    f.tension.min = PerActuator::List(vec![1.0, 60.0, 1.0, 1.0]);
    assert_field(
        &with_forces(d.clone(), f.clone()),
        "forces.tension.min[1]",
        &["actuator 2"],
    );
    f.tension.min = PerActuator::List(vec![1.0, 1.0, 1.0]);
    assert_field(
        &with_forces(d.clone(), f.clone()),
        "forces.tension.min",
        &[
            "has 3 values but there are 4 actuators",
            "one tension per actuator",
        ],
    );
    assert_field(
        &with_forces(d.clone(), bounds(-1.0, 5.0)),
        "forces.tension.min",
        &["cannot be negative", "give 0 or more"],
    );
    for bad in [f64::NAN, f64::INFINITY, 2.0e9] {
        assert_field(
            &with_forces(d.clone(), bounds(1.0, bad)),
            "forces.tension.max",
            &["is not a usable force", "newtons"],
        );
    }
    f.tension.min = PerActuator::List(vec![1.0, 1.0, f64::NAN, 1.0]);
    assert_field(&with_forces(d, f), "forces.tension.min[2]", &["usable"]);
}

#[test]
fn load_and_tolerance_are_checked() {
    let point = presets::fig3b();
    let rigid = presets::rigid_parallelogram();
    let mut f = bounds(1.0, 10.0);
    f.load.force = [0.0, -1.0e10];
    assert_field(
        &with_forces(point.clone(), f.clone()),
        "forces.load.force[1]",
        &["usable force"],
    );
    f.load.force = [f64::NAN, 0.0];
    assert_field(
        &with_forces(point.clone(), f.clone()),
        "forces.load.force[0]",
        &["usable force"],
    );
    f.load.force = [-3.0, -4.0]; // a load may point anywhere
    assert!(with_forces(point.clone(), f.clone()).validate().is_ok());
    for (field, g) in [
        ("forces.load.at", {
            let mut g = f.clone();
            g.load.at = Some([0.0, 0.0]);
            g
        }),
        ("forces.load.moment", {
            let mut g = f.clone();
            g.load.moment = Some(1.0);
            g
        }),
        ("forces.tolerance.moment", {
            let mut g = f.clone();
            g.tolerance.moment = Some(0.5);
            g
        }),
    ] {
        assert_field(
            &with_forces(point.clone(), g.clone()),
            field,
            &["point platform", "set platform to \"rigid\""],
        );
        assert!(with_forces(rigid.clone(), g).validate().is_ok(), "{field}");
    }
    let mut g = f.clone();
    g.load.at = Some([2.0e6, 0.0]);
    assert_field(
        &with_forces(rigid.clone(), g),
        "forces.load.at[0]",
        &["beyond the limit"],
    );
    let mut g = f.clone();
    g.load.moment = Some(f64::INFINITY);
    assert_field(
        &with_forces(rigid.clone(), g),
        "forces.load.moment",
        &["usable"],
    );
    let mut g = f.clone();
    g.tolerance.force = [1.0, -0.5];
    assert_field(
        &with_forces(point.clone(), g),
        "forces.tolerance.force[1]",
        &["cannot be negative"],
    );
    let mut g = f.clone();
    g.tolerance.moment = Some(-0.5);
    assert_field(
        &with_forces(rigid.clone(), g),
        "forces.tolerance.moment",
        &["cannot be negative"],
    );
    g = f;
    g.tolerance.moment = Some(-0.0); // negative zero is zero
    assert!(with_forces(rigid, g).validate().is_ok());
}

/// A parse error's text (panics on success).
fn parse_error(text: &str) -> String {
    match Design::from_json(text) {
        Err(Error::Parse { message, .. }) => message,
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn malformed_force_sections_are_parse_errors_that_say_what_to_do() {
    let d = presets::fig3b();
    let m = parse_error(&json_with(
        &d,
        r#""forces": { "tension": { "min": 1, "max": 9 }, "payload": 3 }"#,
    ));
    assert!(
        m.contains("unknown field `payload`") && m.contains("remove it"),
        "{m}"
    );
    let m = parse_error(&json_with(
        &d,
        r#""forces": { "load": { "force": [0, -1] } }"#,
    ));
    assert!(
        m.contains("missing field `tension`") && m.contains("add it"),
        "{m}"
    );
    let m = parse_error(&json_with(
        &d,
        r#""forces": { "tension": { "min": "five", "max": 9 } }"#,
    ));
    assert!(m.starts_with("forces.tension.min: give one tension"), "{m}");
    let m = parse_error(&json_with(
        &d,
        r#""forces": { "tension": { "min": 1, "max": 9 }, "load": { "force": [0] } }"#,
    ));
    assert!(m.contains("forces.load.force"), "{m}");
    let m = parse_error(&json_with(
        &d,
        r#""forces": { "tension": { "min": 1, "max": 9 }, "tolerance": { "torque": 1 } }"#,
    ));
    assert!(m.contains("unknown field `torque`"), "{m}");
}

#[test]
fn cable_layers_are_checked_and_round_trip() {
    let mut d = presets::rigid_traditional();
    for c in &mut d.cables {
        c.layer = 0;
    }
    d.cables[1].layer = 3;
    d.validate().unwrap();
    let text = d.to_json();
    assert_eq!(text.matches("\"layer\"").count(), 1, "{text}");
    assert_eq!(Design::from_json(&text).unwrap(), d);
    d.cables[1].layer = 65;
    assert_field(&d, "cables[1].layer", &["is 65", "between 0 and 64"]);
    let text = d.to_json().replace("\"layer\": 65", "\"layer\": -1");
    let m = parse_error(&text);
    assert!(
        m.contains("cables[1].layer") && m.contains("whole number"),
        "{m}"
    );
}

#[test]
fn orientation_ranges_are_checked() {
    let mut d = presets::rigid_parallelogram();
    d.workspace.phi_range = Some([-0.5, 0.5]);
    d.workspace.nphi = Some(21);
    d.validate().unwrap();
    let s = d.workspace.phi_samples().unwrap();
    assert_eq!(s.len(), 21);
    assert_eq!((s[0], s[10], s[20]), (-0.5, 0.0, 0.5));
    assert_eq!(Design::from_json(&d.to_json()).unwrap(), d);
    assert_eq!(presets::rigid_parallelogram().workspace.phi_samples(), None);

    let mut e = d.clone();
    e.workspace.nphi = None;
    assert_field(&e, "workspace.nphi", &["is missing", "or remove phi_range"]);
    let mut e = d.clone();
    e.workspace.phi_range = None;
    assert_field(&e, "workspace.phi_range", &["is missing", "or remove nphi"]);
    let mut e = d.clone();
    e.workspace.phi_range = Some([0.5, 0.5]);
    assert_field(&e, "workspace.phi_range", &["is empty"]);
    for (bad, a) in [([-7.0, 0.0], 0), ([0.0, f64::NAN], 1)] {
        e.workspace.phi_range = Some(bad);
        assert_field(
            &e,
            &format!("workspace.phi_range[{a}]"),
            &["-2 pi and 2 pi"],
        );
    }
    e.workspace.phi_range = Some([-6.2, 6.2]);
    e.validate().unwrap();
    e.workspace.nphi = Some(1);
    assert_field(&e, "workspace.nphi", &["is 1", "at least 2"]);
    // 101 x 101 poses: 4194304 / 10201 = 411 orientations at most
    e.workspace.nphi = Some(412);
    assert_field(&e, "workspace.nphi", &["is 412", "at most 411"]);
    e.workspace.nphi = Some(411);
    e.validate().unwrap();
    e.workspace.nphi = Some(usize::MAX);
    assert_field(&e, "workspace.nphi", &["at most 411"]);
    e.workspace.nphi = Some(2);
    (e.workspace.nx, e.workspace.ny) = (2048, 2048);
    assert_field(
        &e,
        "workspace",
        &["no room for 2 orientations", "use fewer cells"],
    );
    // a point platform has no orientation
    let mut p = presets::fig3a();
    p.workspace.phi_range = Some([-0.5, 0.5]);
    p.workspace.nphi = Some(3);
    assert_field(&p, "workspace.phi_range", &["point platform", "\"rigid\""]);
}

// ---------------------------------------------------------------------------------------------
// The force analysis core

use cdpr::Robot;
use cdpr::forces::{self, ForceSpec};
use common::Rng;
use nalgebra::DMatrix;

/// The columns of A at a pose through the robot (moment row over L for a rigid platform).
fn columns2(d: &Design, x: f64, y: f64) -> Vec<[f64; 2]> {
    let a = Robot::new(d)
        .unwrap()
        .analyse(x, y, 0.0)
        .unwrap()
        .wrench_matrix;
    (0..a.ncols()).map(|i| [a[(0, i)], a[(1, i)]]).collect()
}

fn columns3(d: &Design, x: f64, y: f64, phi: f64) -> Vec<[f64; 3]> {
    let r = Robot::new(d).unwrap();
    let l = r.characteristic_length();
    let a = r.analyse(x, y, phi).unwrap().wrench_matrix;
    (0..a.ncols())
        .map(|i| [a[(0, i)], a[(1, i)], a[(2, i)] / l])
        .collect()
}

fn margin2(c: &[[f64; 2]], lo: &[f64], hi: &[f64], w: [f64; 2], d: [f64; 2]) -> Option<f64> {
    forces::capacity_margin_2d(c, lo, hi, w, d)
}

/// Fig. 4b's square (anchors at the corners of the unit square, C = I) at its centre: the
/// columns are (-1, 1), (1, 1), (1, -1), (-1, -1) over sqrt 2, so A tau = (tau2 - tau4) e1 +
/// (tau3 - tau1) e2 with e1 = (1, 1)/sqrt 2, e2 = (1, -1)/sqrt 2: W is the square
/// {alpha e1 + beta e2 : |alpha|, |beta| <= D}, D = max - min, its facet normals +-e1, +-e2
/// with h_W = D, and the margin is D - max(|w.e1|, |w.e2|) - (dx + dy)/sqrt 2.
/// The minimum-norm tensions: tau2 - tau4 = w.e1 = 49.05/sqrt 2 = c, so tau4 = min and
/// tau2 = min + c (the unconstrained c/2, -c/2 violates the bound), likewise tau1 = min + c,
/// tau3 = min; the tension margin is 0.
#[test]
fn the_centre_of_the_square_robot_in_closed_form() {
    let text = json_with(
        &presets::fig4b(),
        EXAMPLE
            .replace(r#", "at": [0.0, 0.0], "moment": 0.0"#, "")
            .replace(r#", "moment": 0.0 }"#, " }")
            .as_str(),
    );
    let d = Design::from_json(&text).unwrap();
    let spec = ForceSpec::new(&d).unwrap().unwrap();
    let cols = columns2(&d, 0.5, 0.5);
    let s = 0.5f64.sqrt();
    let c = 49.05 * s;
    let expected = 45.0 - c - 4.0 * s;
    let got = spec.margin_2d(&cols).unwrap();
    // rounding of unit vectors and sums of a few terms of size 50: 1e-12 is ample
    assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
    assert!(forces::wrench_feasible(Some(got)));
    let r = spec.required(0.0);
    assert_eq!(r.centre2(), [0.0, 49.05]);
    let tau = forces::tensions(&cols, &spec.tmin, &spec.tmax, r.centre2()).unwrap();
    let want = [5.0 + c, 5.0 + c, 5.0, 5.0];
    for (t, e) in tau.iter().zip(want) {
        assert!((t - e).abs() < 1e-10, "{tau:?} vs {want:?}");
    }
    assert!(forces::tension_margin(&tau, &spec.tmin, &spec.tmax).abs() < 1e-10);
    // the polygon W: the square of half-diagonal D sqrt 2 along the axes... its vertices are
    // +-D e1 +-D e2 = (+-D sqrt 2, 0), (0, +-D sqrt 2)
    let poly = forces::wrench_polygon_2d(&cols, &spec.tmin, &spec.tmax);
    assert_eq!(poly.len(), 4, "{poly:?}");
    let r2 = 45.0 / s;
    for v in [[r2, 0.0], [0.0, r2], [-r2, 0.0], [0.0, -r2]] {
        assert!(
            poly.iter()
                .any(|p| (p[0] - v[0]).hypot(p[1] - v[1]) < 1e-10),
            "{v:?} not in {poly:?}"
        );
    }
    // a load beyond: w.e1 = 44 + tolerance pushes the box out by exactly the margin's sign
    let big = [0.0, (45.0 - 4.0 * s + 1.0) / s];
    let m = margin2(&cols, &spec.tmin, &spec.tmax, big, [2.0, 2.0]).unwrap();
    assert!((m + 1.0).abs() < 1e-12, "{m}");
    assert!(!forces::wrench_feasible(Some(m)));
}

/// Two cables on one actuator from the same anchor double its column: W is then the same as
/// for one cable with twice the bounds. Two parallel columns on two actuators (a parallelogram
/// pair on two motors) add their ranges; antiparallel ones give the range [min - max, max - min].
#[test]
fn merged_parallel_and_antiparallel_columns() {
    let d = presets::fig3a(); // cables 1-3 on actuator 1: anchors (0, 1), (0, 1), (1, 1)
    let cols = columns2(&d, 0.3, 0.6);
    let u = |a: [f64; 2]| {
        let (dx, dy) = (a[0] - 0.3, a[1] - 0.6);
        let l = dx.hypot(dy);
        [dx / l, dy / l]
    };
    let (u1, u3) = (u([0.0, 1.0]), u([1.0, 1.0]));
    for r in 0..2 {
        assert!((cols[0][r] - (2.0 * u1[r] + u3[r])).abs() < 1e-15);
    }
    let mut rng = Rng(7);
    for _ in 0..200 {
        let a: Vec<[f64; 2]> = (0..3).map(|_| rng.vector(-1.0, 1.0)).collect();
        let (lo, hi) = (rng.range(0.0, 5.0), rng.range(6.0, 40.0));
        let w = rng.vector(-20.0, 20.0);
        let dd = rng.vector(0.0, 3.0);
        let reference = margin2(&a, &[2.0 * lo, lo, lo], &[2.0 * hi, hi, hi], w, dd).unwrap();
        let doubled = margin2(
            &[[2.0 * a[0][0], 2.0 * a[0][1]], a[1], a[2]],
            &[lo; 3],
            &[hi; 3],
            w,
            dd,
        )
        .unwrap();
        let pair = margin2(&[a[0], a[0], a[1], a[2]], &[lo; 4], &[hi; 4], w, dd).unwrap();
        let anti = margin2(
            &[a[0], [-a[0][0], -a[0][1]], a[1], a[2]],
            &[lo; 4],
            &[hi; 4],
            w,
            dd,
        )
        .unwrap();
        let anti_ref = margin2(&a, &[lo - hi, lo, lo], &[hi - lo, hi, hi], w, dd).unwrap();
        // sums of a dozen terms of size <= 100: 1e-12
        assert!((doubled - reference).abs() < 1e-12, "{doubled} {reference}");
        assert!((pair - reference).abs() < 1e-12, "{pair} {reference}");
        assert!((anti - anti_ref).abs() < 1e-12, "{anti} {anti_ref}");
        // n = 3: a parallel pair of columns on two actuators, and a doubled one
        let b: Vec<[f64; 3]> = (0..4).map(|_| rng.vector(-1.0, 1.0)).collect();
        let w3 = [w[0], w[1], rng.range(-5.0, 5.0)];
        let d3 = [dd[0], dd[1], rng.range(0.0, 1.0)];
        let m3 = |c: &[[f64; 3]], l: &[f64], h: &[f64]| {
            forces::capacity_margin_3d(c, l, h, w3, d3).unwrap()
        };
        let reference = m3(&b, &[2.0 * lo, lo, lo, lo], &[2.0 * hi, hi, hi, hi]);
        let pair = m3(&[b[0], b[0], b[1], b[2], b[3]], &[lo; 5], &[hi; 5]);
        let twice = m3(
            &[b[0].map(|v| 2.0 * v), b[1], b[2], b[3]],
            &[lo; 4],
            &[hi; 4],
        );
        assert!((pair - reference).abs() < 1e-12, "{pair} {reference}");
        assert!((twice - reference).abs() < 1e-12, "{twice} {reference}");
    }
}

#[test]
fn zero_columns_count_for_nothing() {
    let mut rng = Rng(99);
    for _ in 0..200 {
        let a: Vec<[f64; 2]> = (0..3).map(|_| rng.vector(-1.0, 1.0)).collect();
        let w = rng.vector(-5.0, 5.0);
        let base = margin2(&a, &[1.0; 3], &[20.0; 3], w, [0.5, 0.5]).unwrap();
        for z in [[0.0, 0.0], [1e-13, -1e-13]] {
            let mut b = a.clone();
            b.insert(1, z);
            let m = margin2(&b, &[1.0; 4], &[20.0; 4], w, [0.5, 0.5]).unwrap();
            // the tiny column changes h_W by at most 2e-13 * 20
            assert!((m - base).abs() < 1e-11, "{m} {base}");
        }
        let b: Vec<[f64; 3]> = (0..4).map(|_| rng.vector(-1.0, 1.0)).collect();
        let w3 = [w[0], w[1], 0.3];
        let base = forces::capacity_margin_3d(&b, &[1.0; 4], &[20.0; 4], w3, [0.0; 3]).unwrap();
        let mut c = b.clone();
        c.push([0.0; 3]);
        let m = forces::capacity_margin_3d(&c, &[1.0; 5], &[20.0; 5], w3, [0.0; 3]).unwrap();
        assert!((m - base).abs() < 1e-12);
    }
    // only zero columns: undefined
    assert_eq!(
        margin2(&[[0.0, 0.0]; 3], &[0.0; 3], &[1.0; 3], [0.0; 2], [0.0; 2]),
        None
    );
}

/// rank A < n: W is flat, so no box of positive width fits, and even a zero box on the flat
/// set is reported undefined, never feasible.
#[test]
fn rank_deficient_poses_are_undefined() {
    let line = [[1.0, 0.0], [-2.0, 0.0], [3.0, 1e-10]];
    assert_eq!(
        margin2(&line, &[0.0; 3], &[10.0; 3], [0.0, 0.0], [0.0, 0.0]),
        None
    );
    assert_eq!(
        forces::tensions(&line, &[0.0; 3], &[10.0; 3], [1.0, 0.0]),
        None
    );
    assert!(!forces::wrench_feasible(None));
    // just above the angle tolerance: defined
    let thin = [[1.0, 0.0], [-2.0, 0.0], [3.0, 1e-7]];
    assert!(margin2(&thin, &[0.0; 3], &[10.0; 3], [0.0, 0.0], [0.0, 0.0]).unwrap() < 1e-5);
    // through the robot: three anchors on the x axis, the platform on that axis
    let mut d = presets::fig4a();
    for (c, x) in d.cables.iter_mut().zip([0.0, 1.0, 2.0]) {
        c.base = [x, 0.0];
    }
    let cols = columns2(&d, 0.5, 0.0);
    assert_eq!(
        margin2(&cols, &[0.0; 3], &[10.0; 3], [0.0, 0.0], [0.0, 0.0]),
        None
    );
    // n = 3: all columns on one line; all in one plane (and within 1e-10 of it)
    let m3 = |c: &[[f64; 3]]| {
        forces::capacity_margin_3d(
            c,
            &vec![1.0; c.len()],
            &vec![9.0; c.len()],
            [0.0; 3],
            [0.0; 3],
        )
    };
    assert_eq!(
        m3(&[[1.0, 2.0, 3.0], [-2.0, -4.0, -6.0], [0.5, 1.0, 1.5]]),
        None
    );
    let plane = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-1.0, -1.0, 1e-10],
        [0.3, -0.7, 0.0],
    ];
    assert_eq!(m3(&plane), None);
    let mut lifted = plane;
    lifted[2][2] = 1e-6;
    assert!(m3(&lifted).is_some());
    // a parallel pair plus two more columns that all lie in one plane: still rank 2
    assert_eq!(
        m3(&[
            [1.0, 1.0, 0.0],
            [2.0, 2.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, -3.0, 0.0]
        ]),
        None
    );
    // through the robot: the rigid preset with every platform point on the reference point
    // gives zero moments, rank 2
    let mut r = presets::rigid_traditional();
    r.characteristic_length = Some(0.1);
    for c in &mut r.cables {
        c.platform = Some([0.0, 0.0]);
    }
    let cols = columns3(&r, 0.4, 0.5, 0.0);
    assert_eq!(m3(&cols), None);
    assert_eq!(
        forces::tensions(&cols, &[1.0; 4], &[9.0; 4], [0.0; 3]),
        None
    );
}

/// Vertices of W: every combination of bounds (2^m).
fn zonotope_vertices<const N: usize>(c: &[[f64; N]], lo: &[f64], hi: &[f64]) -> Vec<[f64; N]> {
    (0..1usize << c.len())
        .map(|bits| {
            let mut v = [0.0; N];
            for (i, a) in c.iter().enumerate() {
                let t = if bits >> i & 1 == 1 { hi[i] } else { lo[i] };
                for r in 0..N {
                    v[r] += a[r] * t;
                }
            }
            v
        })
        .collect()
}

/// Andrew's monotone chain, collinear points dropped: the hull counter-clockwise.
fn hull_2d(mut p: Vec<[f64; 2]>, eps: f64) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let pts: Vec<[f64; 2]> = if pass == 0 {
            p.clone()
        } else {
            p.iter().rev().copied().collect()
        };
        for q in pts {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= eps {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

/// The margin from the convex hull of the 2^m vertices: for each hull edge its outward unit
/// normal n and offset n.p, less the box's support.
fn margin_brute_2d(
    c: &[[f64; 2]],
    lo: &[f64],
    hi: &[f64],
    w: [f64; 2],
    d: [f64; 2],
    eps: f64,
) -> f64 {
    let h = hull_2d(zonotope_vertices(c, lo, hi), eps);
    assert!(h.len() >= 3);
    (0..h.len())
        .map(|k| {
            let (p, q) = (h[k], h[(k + 1) % h.len()]);
            let (ex, ey) = (q[0] - p[0], q[1] - p[1]);
            let l = ex.hypot(ey);
            let n = [ey / l, -ex / l];
            n[0] * p[0] + n[1] * p[1]
                - n[0] * w[0]
                - n[1] * w[1]
                - n[0].abs() * d[0]
                - n[1].abs() * d[1]
        })
        .fold(f64::INFINITY, f64::min)
}

/// The margin from the facets found among the planes through three vertices that leave every
/// vertex on one side.
fn margin_brute_3d(
    c: &[[f64; 3]],
    lo: &[f64],
    hi: &[f64],
    w: [f64; 3],
    d: [f64; 3],
    eps: f64,
) -> f64 {
    let v = zonotope_vertices(c, lo, hi);
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mut best = f64::INFINITY;
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            for k in j + 1..v.len() {
                let (p, q) = (sub(v[j], v[i]), sub(v[k], v[i]));
                let n = [
                    p[1] * q[2] - p[2] * q[1],
                    p[2] * q[0] - p[0] * q[2],
                    p[0] * q[1] - p[1] * q[0],
                ];
                let nn = dot(n, n).sqrt();
                if nn <= eps * (dot(p, p) * dot(q, q)).sqrt().max(eps) {
                    continue;
                }
                let n = n.map(|x| x / nn);
                let h = dot(n, v[i]);
                let (mut above, mut below) = (false, false);
                for x in &v {
                    let s = dot(n, *x) - h;
                    above |= s > eps;
                    below |= s < -eps;
                }
                for (sign, outside) in [(1.0, above), (-1.0, below)] {
                    if !outside {
                        let n = n.map(|x| sign * x);
                        let hb = dot(n, w) + (0..3).map(|r| n[r].abs() * d[r]).sum::<f64>();
                        best = best.min(sign * h - hb);
                    }
                }
            }
        }
    }
    best
}

/// A random set of columns with the degenerate cases parallelogram designs produce: repeated,
/// opposite and zero columns.
fn random_columns<const N: usize>(rng: &mut Rng, m: usize) -> Vec<[f64; N]> {
    let mut c: Vec<[f64; N]> = Vec::with_capacity(m);
    for i in 0..m {
        let fresh: [f64; N] = rng.vector(-2.0, 2.0);
        let pick = rng.next();
        c.push(if i >= N && pick < 0.15 {
            let s = [2.0, -1.0, 0.5][rng.below(3)];
            c[rng.below(i)].map(|v| s * v)
        } else if i >= N && pick < 0.2 {
            [0.0; N]
        } else {
            fresh
        });
    }
    c
}

fn random_bounds(rng: &mut Rng, m: usize) -> (Vec<f64>, Vec<f64>) {
    let lo: Vec<f64> = (0..m).map(|_| rng.range(0.0, 10.0)).collect();
    let hi = lo.iter().map(|l| l + rng.range(1.0, 50.0)).collect();
    (lo, hi)
}

#[test]
fn the_margin_agrees_with_the_hull_of_all_vertices() {
    let mut rng = Rng(2024);
    let (mut pos, mut neg) = (0, 0);
    for case in 0..600 {
        let m = 2 + case % 7;
        let c = random_columns::<2>(&mut rng, m);
        let (lo, hi) = random_bounds(&mut rng, m);
        let w = rng.vector(-60.0, 60.0);
        let d = rng.vector(0.0, 5.0);
        let scale: f64 = c
            .iter()
            .zip(&hi)
            .map(|(a, h)| a[0].hypot(a[1]) * h)
            .sum::<f64>()
            + 100.0;
        let Some(s) = margin2(&c, &lo, &hi, w, d) else {
            continue;
        };
        // both sides are sums of O(m) terms of size <= scale: 1e-11 of it
        let b = margin_brute_2d(&c, &lo, &hi, w, d, 1e-12 * scale * scale);
        assert!((s - b).abs() < 1e-11 * scale, "m {m}: {s} vs {b} for {c:?}");
        if s > 0.0 {
            pos += 1
        } else {
            neg += 1
        }
        // and the polygon W has the hull's vertices
        let poly = forces::wrench_polygon_2d(&c, &lo, &hi);
        let hull = hull_2d(zonotope_vertices(&c, &lo, &hi), 1e-12 * scale * scale);
        assert_eq!(poly.len(), hull.len(), "{poly:?} {hull:?}");
        for p in &poly {
            assert!(
                hull.iter()
                    .any(|q| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-10 * scale)
            );
        }
    }
    assert!(pos > 50 && neg > 50, "{pos} {neg}");
    for case in 0..150 {
        let m = 3 + case % 3;
        let c = random_columns::<3>(&mut rng, m);
        let (lo, hi) = random_bounds(&mut rng, m);
        let w = rng.vector(-40.0, 40.0);
        let d = rng.vector(0.0, 3.0);
        let scale: f64 = c
            .iter()
            .zip(&hi)
            .map(|(a, h)| a.iter().map(|x| x * x).sum::<f64>().sqrt() * h)
            .sum::<f64>()
            + 100.0;
        let Some(s) = forces::capacity_margin_3d(&c, &lo, &hi, w, d) else {
            continue;
        };
        let b = margin_brute_3d(&c, &lo, &hi, w, d, 1e-9 * scale);
        assert!((s - b).abs() < 1e-9 * scale, "m {m}: {s} vs {b} for {c:?}");
    }
}

/// The minimum-norm tensions by brute force over the 3^m active sets: for each choice of lower
/// bound, upper bound or free per actuator, the free tensions of least norm solving the
/// equations (pseudo-inverse, nalgebra's SVD); the feasible candidate of least norm is the QP's
/// solution (the optimum's own active set gives it, every other feasible candidate is no
/// shorter).
fn tensions_brute<const N: usize>(
    c: &[[f64; N]],
    lo: &[f64],
    hi: &[f64],
    w: [f64; N],
) -> Option<Vec<f64>> {
    let m = c.len();
    let scale: f64 = hi.iter().sum::<f64>() + 1.0;
    let mut best: Option<(f64, Vec<f64>)> = None;
    for code in 0..3usize.pow(m as u32) {
        let mut tau = vec![0.0; m];
        let mut free = Vec::new();
        let mut rest = w;
        let mut k = code;
        for i in 0..m {
            match k % 3 {
                0 => tau[i] = lo[i],
                1 => tau[i] = hi[i],
                _ => free.push(i),
            }
            k /= 3;
            if !free.contains(&i) {
                for r in 0..N {
                    rest[r] -= c[i][r] * tau[i];
                }
            }
        }
        if !free.is_empty() {
            let af = DMatrix::from_fn(N, free.len(), |r, q| c[free[q]][r]);
            let Ok(pinv) = af.clone().pseudo_inverse(1e-12) else {
                continue;
            };
            let x = pinv * DMatrix::from_column_slice(N, 1, &rest);
            for (q, &i) in free.iter().enumerate() {
                tau[i] = x[q];
            }
        }
        let residual: f64 = (0..N)
            .map(|r| (0..m).map(|i| c[i][r] * tau[i]).sum::<f64>() - w[r])
            .map(f64::abs)
            .sum();
        let inside = (0..m).all(|i| tau[i] >= lo[i] - 1e-9 && tau[i] <= hi[i] + 1e-9);
        if residual < 1e-9 * scale && inside {
            let n2: f64 = tau.iter().map(|t| t * t).sum();
            if best.as_ref().is_none_or(|(b, _)| n2 < *b) {
                best = Some((n2, tau));
            }
        }
    }
    best.map(|(_, t)| t)
}

fn check_qp<const N: usize>(rng: &mut Rng, m: usize, stats: &mut [usize; 2]) {
    let c = random_columns::<N>(rng, m);
    let (lo, hi) = random_bounds(rng, m);
    let w: [f64; N] = rng.vector(-40.0, 40.0);
    let qp = forces::tensions(&c, &lo, &hi, w);
    let scale: f64 = hi.iter().sum::<f64>() + 1.0;
    let margin = match N {
        2 => margin2(
            &c.iter().map(|a| [a[0], a[1]]).collect::<Vec<_>>(),
            &lo,
            &hi,
            [w[0], w[1]],
            [0.0; 2],
        ),
        _ => forces::capacity_margin_3d(
            &c.iter().map(|a| [a[0], a[1], a[N - 1]]).collect::<Vec<_>>(),
            &lo,
            &hi,
            [w[0], w[1], w[N - 1]],
            [0.0; 3],
        ),
    };
    let Some(s) = margin else {
        assert_eq!(qp, None, "rank deficient");
        return;
    };
    if s.abs() < 1e-6 * scale {
        return; // within a band of the boundary
    }
    assert_eq!(qp.is_some(), s > 0.0, "QP {qp:?}, margin {s}");
    let brute = tensions_brute(&c, &lo, &hi, w);
    assert_eq!(brute.is_some(), qp.is_some(), "{brute:?} {qp:?}");
    if let (Some(a), Some(b)) = (qp, brute) {
        stats[0] += 1;
        // the optimum is unique; both solve it to rounding (the brute force's 1e-9 tolerance
        // on bounds is the loosest step): 1e-7 of the largest bound
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-7 * scale, "{a:?} vs {b:?}");
        }
        let tm = forces::tension_margin(&a, &lo, &hi);
        assert!(tm >= 0.0);
        let res: f64 = (0..N)
            .map(|r| (0..m).map(|i| c[i][r] * a[i]).sum::<f64>() - w[r])
            .map(f64::abs)
            .sum();
        assert!(res < 1e-9 * scale, "{res}");
    } else {
        stats[1] += 1;
    }
}

#[test]
fn the_qp_agrees_with_brute_force_over_active_sets() {
    let mut rng = Rng(31337);
    let mut stats = [0; 2];
    for case in 0..400 {
        check_qp::<2>(&mut rng, 2 + case % 5, &mut stats);
    }
    for case in 0..200 {
        check_qp::<3>(&mut rng, 3 + case % 4, &mut stats);
    }
    assert!(stats[0] > 60 && stats[1] > 60, "{stats:?}");
}

/// For m = n + 2 the QP's point is the feasible polygon's point nearest the origin, found here
/// independently (zero if the origin is inside, else the nearest point of an edge).
#[test]
fn the_tension_polygon_holds_the_chosen_tensions() {
    let mut rng = Rng(4242);
    let mut seen = [0; 2];
    for case in 0..300 {
        let (poly, tau, lo, hi) = if case % 2 == 0 {
            let c = random_columns::<2>(&mut rng, 4);
            let (lo, hi) = random_bounds(&mut rng, 4);
            let w = rng.vector(-30.0, 30.0);
            (
                forces::tension_polygon(&c, &lo, &hi, w),
                forces::tensions(&c, &lo, &hi, w),
                lo,
                hi,
            )
        } else {
            let c = random_columns::<3>(&mut rng, 5);
            let (lo, hi) = random_bounds(&mut rng, 5);
            let w = rng.vector(-30.0, 30.0);
            (
                forces::tension_polygon(&c, &lo, &hi, w),
                forces::tensions(&c, &lo, &hi, w),
                lo,
                hi,
            )
        };
        let Some(poly) = poly else {
            assert_eq!(tau, None);
            continue;
        };
        let scale = hi.iter().sum::<f64>();
        match tau {
            None => {
                // empty, or (within rounding) a sliver at the boundary
                assert!(
                    poly.vertices.len() < 3 || polygon_area(&poly.vertices) < 1e-9 * scale * scale
                );
                seen[1] += 1;
            }
            Some(t) => {
                seen[0] += 1;
                let z = poly.coordinates(&t);
                let back = poly.tensions_at(z);
                for (a, b) in back.iter().zip(&t) {
                    assert!((a - b).abs() < 1e-9 * scale);
                }
                let nearest = nearest_to_origin(&poly.vertices);
                assert!(
                    (z[0].hypot(z[1]) - nearest).abs() < 1e-8 * scale,
                    "{z:?} {nearest}"
                );
                for v in &poly.vertices {
                    let tv = poly.tensions_at(*v);
                    for i in 0..tv.len() {
                        assert!(tv[i] > lo[i] - 1e-9 * scale && tv[i] < hi[i] + 1e-9 * scale);
                    }
                }
            }
        }
    }
    assert!(seen[0] > 30 && seen[1] > 30, "{seen:?}");
}

fn polygon_area(p: &[[f64; 2]]) -> f64 {
    (0..p.len())
        .map(|k| {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        / 2.0
}

fn nearest_to_origin(p: &[[f64; 2]]) -> f64 {
    let inside = (0..p.len()).all(|k| {
        let (a, b) = (p[k], p[(k + 1) % p.len()]);
        a[0] * b[1] - a[1] * b[0] >= 0.0
    });
    if inside {
        return 0.0;
    }
    (0..p.len())
        .map(|k| {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            let e = [b[0] - a[0], b[1] - a[1]];
            let t = (-(a[0] * e[0] + a[1] * e[1]) / (e[0] * e[0] + e[1] * e[1]).max(1e-300))
                .clamp(0.0, 1.0);
            (a[0] + t * e[0]).hypot(a[1] + t * e[1])
        })
        .fold(f64::INFINITY, f64::min)
}

/// The slice of W at a moment against the QP's feasibility test: random forces well inside the
/// slice are held, those well outside are not.
#[test]
fn the_wrench_slice_agrees_with_the_qp() {
    let d = presets::rigid_parallelogram();
    let mut rng = Rng(5);
    let mut seen = [0; 2];
    for _ in 0..20 {
        let (x, y, phi) = (
            rng.range(0.3, 0.7),
            rng.range(0.3, 0.7),
            rng.range(-0.2, 0.2),
        );
        let cols = columns3(&d, x, y, phi);
        let (lo, hi) = ([2.0; 4], [40.0; 4]);
        let moment = rng.range(-3.0, 3.0);
        let slice = forces::wrench_slice_3d(&cols, &lo, &hi, moment);
        for _ in 0..40 {
            let f = rng.vector(-60.0, 60.0);
            let dist = signed_distance(&slice, f);
            if dist.abs() < 1e-6 {
                continue;
            }
            let held = forces::tensions(&cols, &lo, &hi, [f[0], f[1], moment]).is_some();
            assert_eq!(held, dist < 0.0, "{f:?} {dist}");
            seen[held as usize] += 1;
        }
    }
    assert!(seen[0] > 50 && seen[1] > 50, "{seen:?}");
}

/// Negative inside a convex counter-clockwise polygon (minus the distance to the nearest edge
/// line), positive outside (at least the largest edge-line distance); +inf for an empty one.
fn signed_distance(p: &[[f64; 2]], f: [f64; 2]) -> f64 {
    if p.len() < 3 {
        return f64::INFINITY;
    }
    (0..p.len())
        .map(|k| {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            let e = [b[0] - a[0], b[1] - a[1]];
            let l = e[0].hypot(e[1]);
            ((f[0] - a[0]) * e[1] - (f[1] - a[1]) * e[0]) / l
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn margins_are_invariant_under_translation_and_relabelling_and_scale_with_the_forces() {
    let d = with_forces(presets::fig3b(), bounds(3.0, 30.0));
    let mut moved = d.clone();
    for c in &mut moved.cables {
        c.base = [c.base[0] + 12.5, c.base[1] - 7.25];
    }
    let mut rng = Rng(11);
    for _ in 0..50 {
        let (x, y) = (rng.range(0.1, 0.9), rng.range(0.1, 0.9));
        let w = rng.vector(-20.0, 20.0);
        let half = rng.vector(0.0, 2.0);
        let (lo, hi) = ([3.0, 1.0, 2.0, 4.0], [30.0, 20.0, 25.0, 35.0]);
        let a = columns2(&d, x, y);
        let b = columns2(&moved, x + 12.5, y - 7.25);
        let s = margin2(&a, &lo, &hi, w, half).unwrap();
        // translated coordinates lose up to ~13 ulp-scale bits in the unit vectors: 1e-12
        assert!((margin2(&b, &lo, &hi, w, half).unwrap() - s).abs() < 1e-12 * 100.0);
        let k = 7.5;
        let scaled = margin2(
            &a,
            &lo.map(|v| k * v),
            &hi.map(|v| k * v),
            w.map(|v| k * v),
            half.map(|v| k * v),
        )
        .unwrap();
        assert!(
            (scaled - k * s).abs() < 1e-12 * 1000.0,
            "{scaled} {}",
            k * s
        );
        let perm = [2, 0, 3, 1];
        let pa: Vec<[f64; 2]> = perm.iter().map(|&i| a[i]).collect();
        let (pl, ph): (Vec<f64>, Vec<f64>) = perm.iter().map(|&i| (lo[i], hi[i])).unzip();
        assert!((margin2(&pa, &pl, &ph, w, half).unwrap() - s).abs() < 1e-12 * 100.0);
        // the tensions follow the labels and the scale
        let t = forces::tensions(&a, &lo, &hi, w);
        let tp = forces::tensions(&pa, &pl, &ph, w);
        let ts = forces::tensions(&a, &lo.map(|v| k * v), &hi.map(|v| k * v), w.map(|v| k * v));
        assert_eq!(t.is_some(), tp.is_some());
        if let (Some(t), Some(tp), Some(ts)) = (t, tp, ts) {
            for (q, &i) in perm.iter().enumerate() {
                assert!((tp[q] - t[i]).abs() < 1e-9);
                assert!((ts[i] - k * t[i]).abs() < 1e-8);
            }
        }
    }
    // n = 3 through the rigid preset, translating the frame
    let r = presets::rigid_parallelogram();
    let mut rm = r.clone();
    for c in &mut rm.cables {
        c.base = [c.base[0] - 3.0, c.base[1] + 4.0];
    }
    for _ in 0..20 {
        let (x, y, phi) = (
            rng.range(0.3, 0.7),
            rng.range(0.3, 0.7),
            rng.range(-0.3, 0.3),
        );
        let a = columns3(&r, x, y, phi);
        let b = columns3(&rm, x - 3.0, y + 4.0, phi);
        let w = [
            rng.range(-10.0, 10.0),
            rng.range(-10.0, 10.0),
            rng.range(-1.0, 1.0),
        ];
        let s = forces::capacity_margin_3d(&a, &[1.0; 4], &[30.0; 4], w, [0.5; 3]).unwrap();
        let t = forces::capacity_margin_3d(&b, &[1.0; 4], &[30.0; 4], w, [0.5; 3]).unwrap();
        assert!((s - t).abs() < 1e-10, "{s} {t}");
    }
}

/// The load of a rigid platform acting off the reference point: its moment is
/// (R(phi) at) x force + moment, over L.
#[test]
fn the_required_box_of_a_rigid_platform() {
    let mut d = presets::rigid_parallelogram();
    let mut f = bounds(1.0, 20.0);
    f.load.force = [0.0, -10.0];
    f.load.at = Some([0.1, 0.0]);
    f.load.moment = Some(0.25);
    f.tolerance = Tolerance {
        force: [1.0, 2.0],
        moment: Some(0.3),
    };
    d.forces = Some(f);
    let l = d.characteristic_length();
    let spec = ForceSpec::new(&d).unwrap().unwrap();
    assert_eq!(spec.dof, 3);
    // phi = 0: R at = (0.1, 0), moment of the force 0.1 * -10 = -1, plus 0.25
    let r = spec.required(0.0);
    assert_eq!(&r.centre[..2], &[0.0, 10.0]);
    assert!((r.centre[2] - 0.75 / l).abs() < 1e-15);
    assert!((r.half[2] - 0.3 / l).abs() < 1e-15);
    assert_eq!(&r.half[..2], &[1.0, 2.0]);
    // phi = pi/2: R at = (0, 0.1), parallel to the force: only the pure moment
    let r = spec.required(std::f64::consts::FRAC_PI_2);
    assert!((r.centre[2] + 0.25 / l).abs() < 1e-15);
    // phi = pi: R at = (-0.1, 0): +1 + 0.25
    let r = spec.required(std::f64::consts::PI);
    assert!((r.centre[2] + 1.25 / l).abs() < 1e-14);
    assert_eq!(ForceSpec::new(&presets::fig3a()).unwrap(), None);
    let mut bad = d.clone();
    bad.forces.as_mut().unwrap().tension.min = PerActuator::Uniform(50.0);
    assert!(ForceSpec::new(&bad).is_err());
}

/// ns per pose of the capacity margin (cargo test --release --test forces -- --ignored
/// --nocapture bench).
#[test]
#[ignore]
fn bench_capacity_margin() {
    use std::hint::black_box;
    use std::time::Instant;
    // the per-pose cost of today's indices for fig3b, for scale under the same machine load
    let d = presets::fig3b();
    let robot = Robot::new(&d).unwrap();
    let poses: Vec<(f64, f64)> = (0..1024)
        .map(|k| {
            (
                0.05 + 0.9 * (k % 32) as f64 / 31.0,
                0.05 + 0.9 * (k / 32) as f64 / 31.0,
            )
        })
        .collect();
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..500 {
        for &(x, y) in &poses {
            acc += robot
                .indices_at(black_box(x), y, 0.0)
                .dexterity
                .unwrap_or(0.0);
        }
    }
    let ns = t0.elapsed().as_nanos() as f64 / (500.0 * 1024.0);
    println!("fig3b indices_at (reference): {ns:.1} ns/pose ({acc:.1})");
    let fig3b_cols: Vec<Vec<[f64; 2]>> = poses.iter().map(|&(x, y)| columns2(&d, x, y)).collect();
    let t0 = Instant::now();
    for _ in 0..500 {
        for c in &fig3b_cols {
            acc += margin2(
                black_box(c),
                &[5.0; 4],
                &[50.0; 4],
                [0.0, 49.05],
                [2.0, 2.0],
            )
            .unwrap_or(0.0);
        }
    }
    let ns = t0.elapsed().as_nanos() as f64 / (500.0 * 1024.0);
    println!("fig3b capacity margin, columns given: {ns:.1} ns/pose ({acc:.1})");
    let mut rng = Rng(1);
    let sets = 1024;
    for m in [3usize, 4, 8] {
        let cols: Vec<Vec<[f64; 2]>> = (0..sets)
            .map(|_| random_columns::<2>(&mut rng, m))
            .collect();
        let (lo, hi) = (vec![5.0; m], vec![50.0; m]);
        let reps = 2000;
        let t0 = Instant::now();
        let mut acc = 0.0;
        for _ in 0..reps {
            for c in &cols {
                acc += margin2(black_box(c), &lo, &hi, [0.0, 9.81], [1.0, 1.0]).unwrap_or(0.0);
            }
        }
        let ns = t0.elapsed().as_nanos() as f64 / (reps * sets) as f64;
        println!("n = 2, m = {m}: {ns:.1} ns/pose ({acc:.1})");
    }
    for m in [4usize, 8] {
        let cols: Vec<Vec<[f64; 3]>> = (0..sets)
            .map(|_| random_columns::<3>(&mut rng, m))
            .collect();
        let (lo, hi) = (vec![5.0; m], vec![50.0; m]);
        let reps = 500;
        let t0 = Instant::now();
        let mut acc = 0.0;
        for _ in 0..reps {
            for c in &cols {
                acc +=
                    forces::capacity_margin_3d(black_box(c), &lo, &hi, [0.0, 9.81, 0.1], [1.0; 3])
                        .unwrap_or(0.0);
            }
        }
        let ns = t0.elapsed().as_nanos() as f64 / (reps * sets) as f64;
        println!("n = 3, m = {m}: {ns:.1} ns/pose ({acc:.1})");
    }
}

/// More columns than the n = 3 margin tabulates (12): two copies of seven columns on 14
/// actuators must give the margin of the seven with doubled bounds (which uses the table).
#[test]
fn many_columns_in_3d_agree_with_merged_ones() {
    let mut rng = Rng(77);
    for _ in 0..50 {
        let c = random_columns::<3>(&mut rng, 7);
        let (lo, hi) = random_bounds(&mut rng, 7);
        let w = rng.vector(-90.0, 90.0);
        let d = rng.vector(0.0, 3.0);
        let twice: Vec<[f64; 3]> = c.iter().chain(&c).copied().collect();
        let (l2, h2): (Vec<f64>, Vec<f64>) = (lo.repeat(2), hi.repeat(2));
        let merged = forces::capacity_margin_3d(
            &c,
            &lo.iter().map(|v| 2.0 * v).collect::<Vec<_>>(),
            &hi.iter().map(|v| 2.0 * v).collect::<Vec<_>>(),
            w,
            d,
        );
        let direct = forces::capacity_margin_3d(&twice, &l2, &h2, w, d);
        match (merged, direct) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-10 * (1.0 + a.abs()), "{a} {b}"),
            (a, b) => assert_eq!(a.is_some(), b.is_some()),
        }
    }
}

/// The force presets are their base designs with a name and a forces section, nothing else.
#[test]
fn the_force_presets_add_only_a_forces_section() {
    for (id, base) in [("payload3b", "fig3b"), ("rigid8p-load", "rigid8p")] {
        let mut d = presets::get(id).unwrap();
        let f = d.forces.take().unwrap();
        d.name = presets::get(base).unwrap().name;
        assert_eq!(d, presets::get(base).unwrap(), "{id}");
        assert_eq!(f.load.force, [0.0, -9.81 * 5.0], "{id}");
        let spec = ForceSpec::new(&presets::get(id).unwrap()).unwrap().unwrap();
        assert_eq!((spec.tmin.len(), spec.tmax.len()), (4, 4), "{id}");
    }
}

// The force maps of a grid

use cdpr::grid::{self, AverageOver, Grid, Maps};
use cdpr::lanes::Kernel;

/// A design with a variant of the force presets' sections on other cables: payload3b's
/// section on Fig. 3a (m = 3) and Fig. 4b (m = 4, one cable per actuator).
fn point_force_designs() -> Vec<(String, Design)> {
    let f = presets::payload_3b().forces;
    let mut out = vec![("payload3b".to_string(), presets::payload_3b())];
    for (id, mut d) in [("fig3a", presets::fig3a()), ("fig4b", presets::fig4b())] {
        d.forces = f.clone();
        out.push((format!("{id}+forces"), d));
    }
    out
}

/// Grids that reach the hard cases: the design's own (rows longer than a lane chunk), a
/// larger square reaching outside the frame, and the row y = 1 through the anchor (0, 1)
/// (x = 0 exactly at column 16: a cable of zero length) where Fig. 3b's actuator 1 pulls in
/// balance (a zero column).
fn force_grids(r: &Robot) -> [Grid; 3] {
    [
        Grid {
            nx: 53,
            ny: 31,
            ..Grid::of(r)
        },
        Grid {
            x: [-0.5, 1.5],
            y: [-0.5, 1.5],
            nx: 45,
            ny: 41,
            phi: r.design().workspace.phi,
            sample_of: None,
        },
        Grid {
            x: [-0.5, 0.5],
            y: [0.5, 1.5],
            nx: 33,
            ny: 1,
            phi: r.design().workspace.phi,
            sample_of: None,
        },
    ]
}

/// Every cell of the force maps against [`grid::pose_margin`] at its pose: the margin's f32
/// bits (NaN exactly where undefined) and feasibility. Returns (feasible, undefined) counts.
fn assert_force_maps_per_pose(id: &str, r: &Robot, g: &Grid, maps: &Maps) -> (usize, usize) {
    assert_eq!(maps.wrench_feasible.len(), g.poses(), "{id}");
    assert_eq!(maps.capacity_margin.len(), g.poses(), "{id}");
    let (mut feasible, mut undefined) = (0, 0);
    for row in 0..g.ny {
        for col in 0..g.nx {
            let q = row * g.nx + col;
            let want = grid::pose_margin(r, g.x_at(col), g.y_at(row), g.phi);
            let got = maps.capacity_margin[q];
            match want {
                Some(s) => assert_eq!(got.to_bits(), (s as f32).to_bits(), "{id} {g:?} {q}"),
                None => assert!(got.is_nan(), "{id} {q}: {got}"),
            }
            let ok = forces::wrench_feasible(want);
            assert_eq!(maps.wrench_feasible[q], ok as u8, "{id} {q}");
            feasible += ok as usize;
            undefined += want.is_none() as usize;
        }
    }
    (feasible, undefined)
}

/// The point-platform lane kernel, in every build this CPU runs and as dispatched, gives at
/// every cell the bits of the per-pose margin, which is `ForceSpec::margin_2d` of the pose's
/// columns; the undefined cells include the zero-length cable and the WFW / capacity are the
/// recount of the per-pose values (capacity to 1e-12 relative: the lanes sum in another
/// order). The other four maps are those of the design without forces, bit for bit.
#[test]
fn point_force_maps_equal_the_per_pose_margin_in_every_kernel_build() {
    let (mut seen_feasible, mut seen_infeasible, mut seen_undefined) = (0, 0, 0);
    for (id, d) in point_force_designs() {
        let r = Robot::new(&d).unwrap();
        let mut bare = d.clone();
        bare.forces = None;
        let rb = Robot::new(&bare).unwrap();
        for g in force_grids(&r) {
            let (plain, pacc) = grid::evaluate(&rb, &g);
            assert!(plain.wrench_feasible.is_empty() && plain.capacity_margin.is_empty());
            let builds = Kernel::ALL
                .iter()
                .filter_map(|&k| grid::evaluate_with_kernel(&r, &g, k));
            for (maps, acc) in builds.chain([grid::evaluate(&r, &g)]) {
                let (feasible, undefined) = assert_force_maps_per_pose(&id, &r, &g, &maps);
                seen_feasible += feasible;
                seen_infeasible += g.poses() - feasible - undefined;
                seen_undefined += undefined;
                assert_eq!(acc.forces.poses, g.poses());
                assert_eq!(acc.forces.feasible, feasible, "{id}");
                let recount = recount(&r, &g);
                let gi = acc.global(AverageOver::Wcw);
                assert_eq!(gi.wfw, Some(feasible as f64 / g.poses() as f64));
                assert_capacity(gi.capacity, recount, &id);
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&maps.dexterity), bits(&plain.dexterity), "{id}");
                assert_eq!(
                    bits(&maps.stiffness_magnitude),
                    bits(&plain.stiffness_magnitude)
                );
                assert_eq!(maps.wrench_closure, plain.wrench_closure);
                assert_eq!((acc.grid, acc.wcw), (pacc.grid, pacc.wcw), "{id}");
            }
        }
    }
    assert!(
        seen_feasible > 1000 && seen_infeasible > 1000,
        "{seen_feasible} {seen_infeasible}"
    );
    assert!(seen_undefined >= 3, "{seen_undefined}");
}

/// (feasible poses, sum of their margins) by the per-pose margin, pose by pose.
fn recount(r: &Robot, g: &Grid) -> (usize, f64) {
    let (mut n, mut sum) = (0, 0.0);
    for row in 0..g.ny {
        for col in 0..g.nx {
            let s = grid::pose_margin(r, g.x_at(col), g.y_at(row), g.phi);
            if forces::wrench_feasible(s) {
                n += 1;
                sum += s.unwrap();
            }
        }
    }
    (n, sum)
}

fn assert_capacity(got: Option<f64>, (n, sum): (usize, f64), id: &str) {
    match got {
        None => assert_eq!(n, 0, "{id}"),
        Some(c) => {
            let want = sum / n as f64;
            assert!((c - want).abs() <= 1e-12 * want.abs(), "{id}: {c} {want}");
        }
    }
}

/// The per-pose margin is the margin of the columns `Robot::analyse` reports (its own
/// products, so to 1e-9 N: the columns agree to rounding, about 1e-16 relative, times the
/// margin's scale of sum_i |a_i| (tau_max - tau_min) < 1e3 N).
#[test]
fn the_per_pose_margin_is_the_margin_of_the_analysed_columns() {
    for id in ["payload3b", "rigid8p-load"] {
        let d = presets::get(id).unwrap();
        let r = Robot::new(&d).unwrap();
        let spec = ForceSpec::new(&d).unwrap().unwrap();
        let mut rng = Rng(5);
        for _ in 0..300 {
            let (x, y) = (rng.range(0.12, 0.88), rng.range(0.12, 0.88));
            let phi = if spec.dof == 3 {
                rng.range(-0.3, 0.3)
            } else {
                0.0
            };
            let got = grid::pose_margin(&r, x, y, phi).unwrap();
            let want = if spec.dof == 2 {
                spec.margin_2d(&columns2(&d, x, y))
            } else {
                spec.margin_3d(&columns3(&d, x, y, phi), phi)
            }
            .unwrap();
            assert!(
                (got - want).abs() <= 1e-9,
                "{id} ({x}, {y}, {phi}): {got} {want}"
            );
        }
    }
}

/// A rigid platform's force maps (the per-pose path) against the per-pose margin at every
/// cell, at phi = 0 and at a tilted phi (the load's moment changes with phi), and the WFW
/// against the recount; the preset's own grid has both feasible and infeasible poses.
#[test]
fn rigid_force_maps_equal_the_per_pose_margin() {
    let d = presets::rigid_parallelogram_load();
    let r = Robot::new(&d).unwrap();
    for phi in [0.0, 0.2] {
        let g = Grid {
            nx: 37,
            ny: 29,
            phi,
            ..Grid::of(&r)
        };
        let (maps, acc) = grid::evaluate(&r, &g);
        let (feasible, _) = assert_force_maps_per_pose("rigid8p-load", &r, &g, &maps);
        assert!(feasible > 100 && feasible < g.poses() - 100, "{feasible}");
        assert_eq!(acc.forces.feasible, feasible);
        assert_capacity(
            acc.global(AverageOver::Grid).capacity,
            recount(&r, &g),
            "rigid",
        );
        let gi = grid::global_indices(&r, &g, AverageOver::Wcw);
        assert_eq!(gi.wfw, Some(feasible as f64 / g.poses() as f64));
    }
    let [_, outside, row] = force_grids(&r);
    for g in [outside, row] {
        let (maps, _) = grid::evaluate(&r, &g);
        assert_force_maps_per_pose("rigid8p-load", &r, &g, &maps);
    }
}

/// Without forces: empty force maps, no WFW or capacity; with a payload nothing can hold:
/// WFW 0 and capacity `None`; both presets' WFW on their own 101 x 101 grids as reported in
/// their docs (a regression check of the numbers chosen: between 0.6 and 0.75 of the frame).
#[test]
fn force_globals_without_forces_and_when_nothing_is_feasible() {
    let r = Robot::new(&presets::fig3b()).unwrap();
    let (maps, acc) = grid::evaluate(&r, &Grid::of(&r));
    assert!(maps.wrench_feasible.is_empty() && maps.capacity_margin.is_empty());
    assert_eq!(acc.forces, forces::ForceSums::default());
    let gi = acc.global(AverageOver::Wcw);
    assert_eq!((gi.wfw, gi.capacity), (None, None));
    let mut d = presets::payload_3b();
    d.forces.as_mut().unwrap().load.force = [0.0, -1000.0];
    let r = Robot::new(&d).unwrap();
    let gi = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw);
    assert_eq!((gi.wfw, gi.capacity), (Some(0.0), None));
    for (id, lo, hi) in [("payload3b", 0.65, 0.66), ("rigid8p-load", 0.69, 0.70)] {
        let r = Robot::new(&presets::get(id).unwrap()).unwrap();
        let wfw = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw)
            .wfw
            .unwrap();
        assert!(wfw > lo && wfw < hi, "{id}: {wfw}");
    }
}

fn cdpr_cli(args: &[&str], stdin: &str) -> (i32, String) {
    let (code, out, err) = common::cdpr(args, stdin);
    assert!(err.is_empty(), "{err}");
    (code, out)
}

/// `cdpr eval` of a design with forces: `wfw` and `capacity` in `global`, the two maps with
/// --maps (null where undefined, the layout of the others), equal to the library's; without
/// forces none of these keys; an unholdable payload gives "capacity": null.
#[test]
fn eval_reports_the_force_globals_and_maps() {
    let d = presets::payload_3b();
    let args = ["eval", "-", "--nx", "33", "--ny", "9", "--maps"];
    let (code, out) = cdpr_cli(&args, &d.to_json());
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mut e = d.clone();
    (e.workspace.nx, e.workspace.ny) = (33, 9);
    let r = Robot::new(&e).unwrap();
    let (maps, acc) = grid::evaluate(&r, &Grid::of(&r));
    let gi = acc.global(AverageOver::Wcw);
    assert_eq!(v["global"]["wfw"].as_f64(), gi.wfw);
    assert_eq!(v["global"]["capacity"].as_f64(), gi.capacity);
    let m = &v["maps"];
    let feasible: Vec<u8> = serde_json::from_value(m["wrench_feasible"].clone()).unwrap();
    assert_eq!(feasible, maps.wrench_feasible);
    let margin: Vec<Option<f32>> = serde_json::from_value(m["capacity_margin"].clone()).unwrap();
    assert_eq!(margin.len(), m["dexterity"].as_array().unwrap().len());
    for (a, b) in margin.iter().zip(&maps.capacity_margin) {
        assert_eq!(a.map(f32::to_bits), (!b.is_nan()).then(|| b.to_bits()));
    }
    assert!(feasible.contains(&0) && feasible.contains(&1));
    // without forces: no new keys
    let (_, out) = cdpr_cli(&args, &presets::fig3b().to_json());
    for key in ["wfw", "capacity", "wrench_feasible"] {
        assert!(!out.contains(key), "{key}");
    }
    // nothing feasible: capacity is null, not missing
    let mut heavy = d;
    heavy.forces.as_mut().unwrap().load.force = [0.0, -1000.0];
    let (_, out) = cdpr_cli(&["eval", "-", "--nx", "5", "--ny", "5"], &heavy.to_json());
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["global"]["wfw"].as_f64(), Some(0.0));
    assert!(v["global"]["capacity"].is_null());
    assert!(v["global"].as_object().unwrap().contains_key("capacity"));
}

/// Issue 9's speed target: Fig. 3b's cables with payload3b's forces section on a 1024 x 1024
/// grid, one thread, against the same design without it (target: at most 2x), both for the
/// global indices alone (`cdpr eval`) and with the maps (`cdpr eval --maps`); best of 5 runs.
/// `cargo test --release --test forces bench_force_grid -- --ignored --nocapture`
#[test]
#[ignore]
fn bench_force_grid() {
    use std::time::Instant;
    let with = presets::payload_3b();
    let mut without = with.clone();
    without.forces = None;
    let best = |d: &Design, maps: bool| {
        let r = Robot::new(d).unwrap();
        let g = Grid {
            nx: 1024,
            ny: 1024,
            ..Grid::of(&r)
        };
        let mut best = f64::INFINITY;
        let mut check = 0.0;
        for _ in 0..5 {
            let t = Instant::now();
            let acc = if maps {
                let (m, acc) = grid::evaluate(&r, &g);
                check += m.dexterity[g.poses() / 2] as f64;
                acc
            } else {
                grid::evaluate_rows(&r, &g, 0..g.ny, None)
            };
            best = best.min(t.elapsed().as_secs_f64());
            check += acc.grid.sum[0] + acc.forces.margin_sum;
        }
        (best, check)
    };
    println!("point kernel: {}", grid::point_kernel());
    for maps in [false, true] {
        let (a, ca) = best(&without, maps);
        let (b, cb) = best(&with, maps);
        println!(
            "fig3b 1024 x 1024{}: without forces {:.1} ms, with forces {:.1} ms, ratio {:.2} \
             [checksums {ca:.3} {cb:.3}]",
            if maps { " with maps" } else { "" },
            a * 1e3,
            b * 1e3,
            b / a
        );
    }
}

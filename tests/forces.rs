#![cfg(not(target_arch = "wasm32"))]
//! The force analysis (issue 9): the `forces` section of the design file and its validation,
//! and the new `layer`, `phi_range` and `nphi` fields (issue 10).

use cdpr::design::{Forces, Load, PerActuator, TensionBounds, Tolerance};
use cdpr::{Design, Error, presets};

/// The field and message of a validation error (panics on success or another kind).
fn field_error(d: &Design) -> (String, String) {
    match d.validate() {
        Err(Error::Field { field, message }) => (field, message),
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
    for p in presets::all() {
        let text = p.design.to_json();
        for word in ["forces", "layer", "phi_range", "nphi"] {
            assert!(!text.contains(word), "{}: {word}", p.id);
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
        Err(Error::Parse(m)) => m,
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

#![cfg(not(target_arch = "wasm32"))]
//! Native tests of `cdpr::render::forces` on a hand-made case: the centre of the unit square
//! with one cable per actuator, bounds [5, 50] N and a weight of 49.05 N (src/statics.rs
//! works it by hand: tensions 5, 5, b, b with b = 5 + 49.05 / sqrt 2 = 39.68 N; W the square
//! of half-diagonal 45 sqrt 2 N about the origin; margin 45 - 53.05 / sqrt 2 = 7.49 N).

mod common;

use cdpr::forces::Required;
use cdpr::render::forces::{ForceView, HELD, NOT_HELD, SET_FILL, draw_cable_tensions, draw_forces};
use cdpr::render::palette::actuator_rgb;
use cdpr::render::robot::RobotView;
use cdpr::statics::PoseForces;
use cdpr::{Design, Robot};
use common::fonts;
use plotters::prelude::*;

fn b() -> f64 {
    5.0 + 49.05 / std::f64::consts::SQRT_2
}

/// The square's centre by hand, held.
fn held() -> ForceView {
    let r = 45.0 * std::f64::consts::SQRT_2;
    ForceView {
        dof: 2,
        tmin: vec![5.0; 4],
        tmax: vec![50.0; 4],
        forces: PoseForces {
            wrench_feasible: true,
            capacity_margin: Some(45.0 - 53.05 / std::f64::consts::SQRT_2),
            tensions: Some(vec![5.0, 5.0, b(), b()]),
            tension_margin: Some(0.0),
        },
        wrench_set: vec![[r, 0.0], [0.0, r], [-r, 0.0], [0.0, -r]],
        required: Required {
            centre: [0.0, 49.05, 0.0],
            half: [2.0, 2.0, 0.0],
        },
        tension_polygon: Some((
            vec![[0.0, 0.0], [10.0, 0.0], [10.0, 8.0], [0.0, 8.0]],
            Some([0.0, 0.0]),
        )),
    }
}

/// The same W asked for 150 N: the box sticks out by 150 + 2 - ... (whatever the core says,
/// here -3.2 N by hand) and no tensions hold the load.
fn not_held() -> ForceView {
    let mut v = held();
    v.forces = PoseForces {
        wrench_feasible: false,
        capacity_margin: Some(-3.2),
        tensions: None,
        tension_margin: None,
    };
    v.required.centre = [0.0, 70.0, 0.0];
    v.tension_polygon = None;
    v
}

fn svg(v: &ForceView) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (900, 260)).into_drawing_area();
        draw_forces(&root, v, 1.0).unwrap();
        root.present().unwrap();
    }
    out
}

fn bitmap(v: &ForceView) -> (Vec<u8>, u32, u32) {
    fonts();
    let (w, h) = (900u32, 260u32);
    let mut buf = vec![0u8; 3 * (w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_forces(&root, v, 1.0).unwrap();
        root.present().unwrap();
    }
    (buf, w, h)
}

/// Pixels of exactly colour `c` in columns x0..x1.
fn count(buf: &[u8], w: u32, x0: u32, x1: u32, c: RGBColor) -> usize {
    buf.chunks(3)
        .enumerate()
        .filter(|(i, p)| {
            let x = (*i as u32) % w;
            x >= x0 && x < x1 && p[0] == c.0 && p[1] == c.1 && p[2] == c.2
        })
        .count()
}

#[test]
fn a_held_pose_shows_its_tensions_w_the_box_and_the_tension_polygon() {
    let s = svg(&held());
    assert!(s.contains("Tensions τ (N) within their bounds"), "{s}");
    assert!(s.contains(&format!("{:.1}", b())), "the bar's value");
    for a in ["A1", "A2", "A3", "A4"] {
        assert!(s.contains(a));
    }
    assert!(s.contains("held: capacity margin 7.49 N"));
    assert!(s.contains("tension margin 0.00 N"));
    assert!(s.contains("Feasible tensions (null space of A)"));
    assert!(!s.contains("infeasible"));
    let (buf, w, _) = bitmap(&held());
    let third = w / 3;
    // the bars are as tall as the tensions: A3's (39.7 N) about 8 times A1's (5 N), same width
    let c = |i: usize| {
        let (r, g, b) = actuator_rgb(i);
        count(&buf, w, 0, third, RGBColor(r, g, b))
    };
    let ratio = c(2) as f64 / c(0) as f64;
    assert!(
        (ratio - b() / 5.0).abs() < 1.5,
        "{ratio}: {} vs {}",
        c(2),
        c(0)
    );
    // W filled in the middle picture, the box in green, nothing in red
    assert!(count(&buf, w, third, 2 * third, SET_FILL) > 2000);
    assert!(count(&buf, w, third, 2 * third, HELD) > 50);
    assert_eq!(count(&buf, w, 0, w, NOT_HELD), 0);
    // the tension polygon in the third
    assert!(count(&buf, w, 2 * third, w, SET_FILL) > 2000);
}

#[test]
fn an_infeasible_pose_says_so_plainly_in_red() {
    let s = svg(&not_held());
    assert!(
        s.contains("infeasible: no tensions within the bounds hold the load"),
        "{s}"
    );
    assert!(s.contains("infeasible: the box sticks out by 3.20 N"));
    assert!(
        !s.contains("Feasible tensions"),
        "no third picture without the polygon"
    );
    let (buf, w, _) = bitmap(&not_held());
    let half = w / 2;
    assert!(count(&buf, w, half, w, NOT_HELD) > 50, "the box in red");
    assert_eq!(count(&buf, w, 0, w, HELD), 0);
    // no bars: only the labels carry the actuators' colours
    let (held_buf, _, _) = bitmap(&held());
    let (r, g, bl) = actuator_rgb(2);
    let with = count(&held_buf, w, 0, w / 3, RGBColor(r, g, bl));
    let without = count(&buf, w, 0, half, RGBColor(r, g, bl));
    assert!(without * 5 < with, "{without} vs {with}");
}

#[test]
fn the_robot_view_writes_each_actuators_tension_by_its_cable() {
    let d = Design::from_json(
        r#"{"platform": "point",
            "cables": [{"base": [0, 0]}, {"base": [1, 0]}, {"base": [1, 1]}, {"base": [0, 1]}],
            "transmission": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
            "workspace": {"x": [0.1, 0.9], "y": [0.1, 0.9], "nx": 3, "ny": 3}}"#,
    )
    .unwrap();
    Robot::new(&d).unwrap();
    let view = RobotView::new(400, 400, &d);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (400, 400)).into_drawing_area();
        draw_cable_tensions(&root, &view, &d, (0.5, 0.5, 0.0), &held()).unwrap();
        root.present().unwrap();
    }
    assert_eq!(out.matches("5.0 N").count(), 2, "{out}");
    assert_eq!(out.matches(&format!("{:.1} N", b())).count(), 2);
    // the upper cables (near their bound) drawn wider than the lower ones
    let widths: Vec<u32> = out
        .match_indices("stroke-width=\"")
        .filter_map(|(i, m)| {
            let rest = &out[i + m.len()..];
            rest[..rest.find('"')?].parse().ok()
        })
        .collect();
    assert_eq!(widths.len(), 4, "{out}");
    assert!(widths[2] > widths[0] && widths[3] > widths[1], "{widths:?}");
}

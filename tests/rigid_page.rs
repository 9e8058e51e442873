#![cfg(not(target_arch = "wasm32"))]
//! The page's rigid-platform controls in the session (`cdpr::session`): the cable layer and the
//! orientation range as typed, the cables in warning at the platform's pose, and the robot
//! view's warning halo.

use cdpr::render::robot::{RobotView, draw_robot, draw_robot_warned, platform_point_at};
use cdpr::session::{Edit, Session};
use cdpr::{Design, presets};
use plotters::prelude::*;
use std::sync::Once;

/// rigid4x with every cable on layer 0.
fn rigid4x_one_layer() -> Session {
    let mut s = Session::new("rigid4x").unwrap();
    for j in 0..4 {
        s.set_field(&format!("cables[{j}].layer"), "0").unwrap();
    }
    s
}

/// rigid4x at (0.5, 0.5), phi 0: cable 1 runs from (0, 1) to (0.55, 0.55) and cable 2 from
/// (1, 1) to (0.45, 0.55); by the mirror symmetry about x = 0.5 they cross there, at
/// y = 1 - 0.45 (0.5 / 0.55) = 0.5909, inside both segments; cables 3 and 4 likewise at
/// y = 0.4091. No cable enters the square [0.45, 0.55]^2 (each reaches it at a corner from
/// outside). A layer of its own for cable 2 removes the pair (1, 2), then one for cable 4 the
/// pair (3, 4).
#[test]
fn a_layer_edit_removes_the_interference_the_robot_view_warns_of() {
    let mut s = rigid4x_one_layer();
    assert_eq!(s.pose(), (0.5, 0.5));
    assert_eq!(s.rigid().cable_warnings(), vec![true; 4]);
    s.set_field("cables[1].layer", "1").unwrap();
    assert_eq!(s.design().cables[1].layer, 1);
    assert_eq!(s.rigid().cable_warnings(), vec![false, false, true, true]);
    s.set_field("cables[3].layer", " 1 ").unwrap();
    assert_eq!(s.rigid().cable_warnings(), vec![false; 4]);
}

#[test]
fn the_layer_is_typed_as_text_and_named_when_it_is_not_a_whole_number() {
    let mut s = rigid4x_one_layer();
    for bad in ["x", "-1", "1.5", ""] {
        let e = s.set_field("cables[2].layer", bad).unwrap_err();
        assert_eq!(e.field_name(), Some("cables[2].layer"), "{bad:?}");
        assert_eq!(s.edit().cables[2].layer, bad, "kept as typed");
    }
    // above the core's cap: the core's message, at the same field
    let e = s.set_field("cables[2].layer", "1000000").unwrap_err();
    assert_eq!(e.field_name(), Some("cables[2].layer"));
    s.set_field("cables[2].layer", "2").unwrap();
    assert_eq!(Edit::of(s.design()).cables[2].layer, "2");
}

#[test]
fn the_orientation_range_is_typed_in_degrees_and_stored_in_radians() {
    let mut s = Session::new("rigid8p").unwrap();
    assert_eq!(s.design().workspace.phi_range, None);
    s.set_field("workspace.phi_range[0]", "-30").unwrap_err(); // the other end and nphi missing
    s.set_field("workspace.phi_range[1]", "45").unwrap_err();
    let e = s.problems();
    assert!(
        e.iter().any(|p| p.field_name() == Some("workspace.nphi")),
        "{e:?}"
    );
    s.set_field("workspace.nphi", "7").unwrap();
    let w = &s.design().workspace;
    let r = w.phi_range.unwrap();
    // degrees to radians: pi/180 exactly as f64::to_radians computes it
    assert_eq!(r, [(-30f64).to_radians(), 45f64.to_radians()]);
    assert!((r[0] + std::f64::consts::PI / 6.0).abs() < 1e-15);
    assert_eq!(w.nphi, Some(7));
    let samples = w.phi_samples().unwrap();
    assert_eq!(samples.len(), 7);
    assert!((samples[6] - r[1]).abs() < 1e-15);
    // the edit shows it back in degrees
    let e = Edit::of(s.design());
    assert_eq!(
        e.workspace.phi_range_deg,
        ["-30".to_string(), "45".to_string()]
    );
    assert_eq!(e.workspace.nphi, "7");
    for (bad, field) in [("one", "workspace.nphi"), ("1", "workspace.nphi")] {
        let err = s.set_field("workspace.nphi", bad).unwrap_err();
        assert!(
            err.problems().iter().any(|p| p.field_name() == Some(field)),
            "{bad}: {err}"
        );
    }
    let err = s.set_field("workspace.phi_range[0]", "a").unwrap_err();
    assert_eq!(err.field_name(), Some("workspace.phi_range[0]"));
    // all three empty: no range
    for f in ["workspace.phi_range[0]", "workspace.phi_range[1]"] {
        let _ = s.set_field(f, "");
    }
    s.set_field("workspace.nphi", "").unwrap();
    assert_eq!(s.design().workspace.phi_range, None);
    assert_eq!(s.design().workspace.nphi, None);
    // a point platform has no orientation: the core says so at the range
    let mut p = Session::new("fig3a").unwrap();
    p.set_field("workspace.phi_range[0]", "-10").unwrap_err();
    p.set_field("workspace.phi_range[1]", "10").unwrap_err();
    let err = p.set_field("workspace.nphi", "3").unwrap_err();
    assert!(
        (err.problems().iter()).any(|q| q.field_name() == Some("workspace.phi_range")),
        "{err}"
    );
}

/// An autosave written before the layer and range fields existed still opens (they default).
#[test]
fn an_edit_without_the_new_fields_reads_with_their_defaults() {
    let s = Session::new("rigid8p").unwrap();
    let mut v: serde_json::Value = serde_json::to_value(s.edit()).unwrap();
    for c in v["cables"].as_array_mut().unwrap() {
        c.as_object_mut().unwrap().remove("layer");
    }
    let w = v["workspace"].as_object_mut().unwrap();
    w.remove("phi_range_deg");
    w.remove("nphi");
    let e: Edit = serde_json::from_value(v).unwrap();
    assert_eq!(&e, s.edit());
    assert_eq!(e.design().unwrap(), s.edit().design().unwrap());
}

fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let dirs = [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular",
        ];
        let regular = (dirs.iter())
            .find_map(|d| std::fs::read(format!("{d}.ttf")).ok())
            .expect("a sans-serif TTF (apt-get install fonts-dejavu-core)");
        let bytes: &'static [u8] = Box::leak(regular.into_boxed_slice());
        let ok = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok();
        assert!(ok);
    });
}

fn draw(design: &Design, pose: (f64, f64, f64), warn: Option<&[bool]>) -> (RobotView, Vec<u8>) {
    let (w, h) = (400u32, 400u32);
    let view = RobotView::new(w, h, design);
    let mut buf = vec![0u8; (3 * w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        match warn {
            Some(m) => draw_robot_warned(&root, &view, design, pose, m).unwrap(),
            None => draw_robot(&root, &view, design, pose).unwrap(),
        }
        root.present().unwrap();
    }
    (view, buf)
}

/// Nothing marked: the picture of `draw_robot`, byte for byte. Cables 3 and 4 marked: a light
/// red halo (244, 150, 150) beside each of them (3 px off the line, inside the 8 px halo and
/// outside the 2 px cable), and none beside cables 1 and 2.
#[test]
fn the_robot_view_draws_cables_in_warning_over_a_red_halo_and_nothing_else_changes() {
    fonts();
    let d = presets::get("rigid4x").unwrap();
    let pose = (0.5, 0.5, 0.0);
    let (_, plain) = draw(&d, pose, None);
    assert_eq!(draw(&d, pose, Some(&[false; 4])).1, plain);
    assert_eq!(draw(&d, pose, Some(&[])).1, plain);
    let (view, warned) = draw(&d, pose, Some(&[false, false, true, true]));
    assert_ne!(warned, plain);
    let px = |buf: &[u8], x: f64, y: f64| {
        let i = 3 * (y.round() as usize * 400 + x.round() as usize);
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    for j in 0..4 {
        let (a, b) = (d.cables[j].base, platform_point_at(&d, j, pose));
        let (p, q) = (view.to_px(a[0], a[1]), view.to_px(b[0], b[1]));
        let len = (q.0 - p.0).hypot(q.1 - p.1);
        let n = (-(q.1 - p.1) / len, (q.0 - p.0) / len);
        // at 30 % along, 3 px to one side
        let m = (
            p.0 + 0.3 * (q.0 - p.0) + 3.0 * n.0,
            p.1 + 0.3 * (q.1 - p.1) + 3.0 * n.1,
        );
        let got = px(&warned, m.0, m.1);
        if j >= 2 {
            assert_eq!(got, [244, 150, 150], "cable {} has no halo", j + 1);
        } else {
            assert_eq!(got, px(&plain, m.0, m.1), "cable {} changed", j + 1);
            assert_eq!(got, [255, 255, 255]);
        }
    }
}

/// rigid8p-load (a forces section) given an orientation range on the page: the
/// wrench-feasible orientation panel's fraction at every pose is the share of the sampled phi
/// whose single-phi map (`grid::evaluate` at that phi, an independent path through the force
/// kernel) says wrench-feasible, exactly (counts of equal bits, divided as the page does); its
/// table cells are `cdpr eval`'s `global.orientation.wrench_feasible` (orientation::of_design)
/// to four decimals; the wrench-closure panel is unchanged by the forces; and rigid8p
/// (no forces) has no such panel.
#[test]
fn the_wrench_feasible_orientation_fraction_counts_the_single_phi_maps() {
    use cdpr::grid::{self, Grid};
    let mut s = Session::new("rigid8p-load").unwrap();
    for (f, v) in [
        ("workspace.nx", "24"),
        ("workspace.ny", "20"),
        ("workspace.phi_range[0]", "-20"),
        ("workspace.phi_range[1]", "20"),
        ("workspace.nphi", "5"),
    ] {
        let _ = s.set_field(f, v);
    }
    assert!(s.problems().is_empty(), "{:?}", s.problems());
    let slot = s.primary();
    let robot = &slot.robot;
    let g = Grid::of(robot);
    let phis = s.design().workspace.phi_samples().unwrap();
    assert_eq!(phis.len(), 5);
    let (mut feasible, mut closure) = (vec![0u32; g.poses()], vec![0u32; g.poses()]);
    for &phi in &phis {
        let (maps, _) = grid::evaluate(robot, &Grid { phi, ..g });
        for p in 0..g.poses() {
            feasible[p] += u32::from(maps.wrench_feasible[p] != 0);
            closure[p] += u32::from(maps.wrench_closure[p] != 0);
        }
    }
    let view = slot
        .rigid
        .orientation_feasible_on(&g)
        .expect("the wrench-feasible view");
    let wc = slot
        .rigid
        .orientation_on(&g)
        .expect("the wrench-closure view");
    for p in 0..g.poses() {
        assert_eq!(
            view.fraction[p],
            (feasible[p] as f64 / 5.0) as f32,
            "pose {p}"
        );
        assert_eq!(wc.fraction[p], (closure[p] as f64 / 5.0) as f32, "pose {p}");
    }
    // a test that can fail: the design is neither everywhere nor nowhere feasible
    assert!(feasible.contains(&5) && feasible.iter().any(|&c| c < 5));
    let total = feasible.iter().filter(|&&c| c == 5).count() as f64 / g.poses() as f64;
    let maximal = feasible.iter().filter(|&&c| c > 0).count() as f64 / g.poses() as f64;
    let (_, counts) = cdpr::orientation::of_design(robot).unwrap();
    let r = counts.global().wrench_feasible.unwrap();
    assert_eq!((r.total, r.maximal), (total, maximal));
    let v = s.summary(0.0, 0.0).global;
    assert_eq!(v.orientation_wfw_total, format!("{total:.4}"));
    assert_eq!(v.orientation_wfw_maximal, format!("{maximal:.4}"));
    assert!(
        s.csv()
            .lines()
            .next()
            .unwrap()
            .ends_with(",orientation_fraction,orientation_fraction_wrench_feasible")
    );
    let mut plain = Session::new("rigid8p").unwrap();
    for (f, v) in [
        ("workspace.phi_range[0]", "-20"),
        ("workspace.phi_range[1]", "20"),
        ("workspace.nphi", "5"),
    ] {
        let _ = plain.set_field(f, v);
    }
    assert!(plain.primary().rigid.orientation.is_some());
    assert!(plain.primary().rigid.orientation_feasible.is_none());
    assert_eq!(plain.summary(0.0, 0.0).global.orientation_wfw_total, "—");
}

#![cfg(not(target_arch = "wasm32"))]
//! The page's Motion panel through the session (src/session/motion): waypoint edits change the
//! path and undo restores it; the scrubbed sample is the core's sample of a design built
//! apart (and its pose is the session's, what the inspector and forces panel show); a bad
//! value is a problem at its field and the last valid path stays; the overlay's red runs are
//! exactly the infeasible intervals (checked against the core's own feasibility test at
//! each run's middle and at every sample); CASPR files open as a design.

mod common;

use cdpr::motion::{Motion, Scratchpad};
use cdpr::presets;
use cdpr::session::Session;
use cdpr::session::motion::draw::runs;

/// |a - b| <= 1e-12 componentwise: the path's end is its last segment's polynomial evaluated
/// at t_end, the waypoint up to rounding (a few ulps of its coefficients' sums, ~1e-15 m).
fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12)
}

fn session() -> Session {
    Session::new("payload3b-move").expect("preset")
}

#[test]
fn editing_a_waypoint_changes_the_path_and_undo_restores_it() {
    let mut s = session();
    let before = s.motion().csv().expect("a path");
    let c0 = s.motion().path().unwrap();
    assert!(close(&c0.path.pose.last().unwrap()[..2], &[0.85, 0.8]));
    s.motion_edit()
        .set_field("trajectory.points[2].pose[0]", "0.7")
        .unwrap();
    s.checkpoint();
    let c1 = s.motion().path().unwrap();
    // the path now ends at the waypoint typed (the interpolation passes through it exactly:
    // the last sample is t_end itself)
    assert!(close(&c1.path.pose.last().unwrap()[..2], &[0.7, 0.8]));
    assert_ne!(s.motion().csv().unwrap(), before);
    assert_eq!(
        s.design().trajectory.as_ref().unwrap().points[2].pose,
        [0.7, 0.8]
    );
    assert!(s.undo().unwrap());
    assert_eq!(s.motion().csv().unwrap(), before);
    assert!(s.redo().unwrap());
    let end = s.motion().path().unwrap().path.pose.last().unwrap()[0];
    assert!((end - 0.7).abs() <= 1e-12);
}

#[test]
fn the_interpolation_and_time_step_are_edits_too() {
    let mut s = session();
    let n0 = s.motion().path().unwrap().path.len();
    assert_eq!(n0, 201); // 2 s at 10 ms, both ends
    s.motion_edit()
        .set_field("trajectory.time_step", "0.02")
        .unwrap();
    assert_eq!(s.motion().path().unwrap().path.len(), 101);
    s.motion_edit()
        .set_field("trajectory.interpolation", "linear")
        .unwrap();
    let c = s.motion().path().unwrap();
    // linear: constant velocity on the first segment, (0.7 m / 1.6 s, 0)
    let v = c.path.velocity[10];
    assert!(
        (v[0] - 0.7 / 1.6).abs() < 1e-12 && v[1].abs() < 1e-12,
        "{v:?}"
    );
}

#[test]
fn the_scrubbed_sample_is_the_cores_sample_of_the_same_design() {
    let mut s = session();
    // a time that is not a number is the page's fault, never the user's
    assert!(s.motion_edit().scrub(f64::NAN).unwrap_err().is_internal());
    let t = 1.234;
    s.motion_edit().scrub(t).unwrap();
    let at = s.motion().at().expect("a sample");
    assert_eq!(at.t, t);
    // independent: a Motion built from the preset itself, not from the session
    let m = Motion::new(&presets::get("payload3b-move").unwrap(), None).unwrap();
    let mut w = Scratchpad::new();
    m.sample(t, &mut w);
    let smp = &w.sample;
    assert_eq!(at.pose, smp.state.pose);
    let tau = smp.tensions.map(|t| t[..4].to_vec());
    assert_eq!(at.tensions, tau);
    assert_eq!(at.actuator_lengths, smp.actuator_lengths[..4].to_vec());
    assert_eq!(at.infeasible, smp.infeasible());
    // the pose of the robot view, the inspector and the forces panel is the sample's
    assert_eq!(s.pose(), (smp.state.pose[0], smp.state.pose[1]));
    // the pose set elsewhere (a click on a map): no sample shown any more
    s.set_pose(0.5, 0.5).unwrap();
    assert!(s.motion().at().is_none());
    // a time past the end is the end
    s.motion_edit().scrub(99.0).unwrap();
    assert_eq!(s.motion().time(), Some(2.0));
    assert!(close(&[s.pose().0, s.pose().1], &[0.85, 0.8]));
}

#[test]
fn bad_input_is_a_problem_at_its_field_and_keeps_the_last_valid_path() {
    let mut s = session();
    let good = s.motion().csv().unwrap();
    let e = s.motion_edit().set_field("trajectory.points[1].t", "soon");
    assert!(e.is_err());
    let p = s.problems();
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].field_name(), Some("trajectory.points[1].t"));
    // shown as typed
    let text = s.motion().text().unwrap();
    assert_eq!(text.points[1].t, "soon");
    assert_eq!(s.motion().csv().unwrap(), good);
    // a number the core refuses (not after the previous point): its own message, its field
    let e = s.motion_edit().set_field("trajectory.points[1].t", "-1");
    assert!(e.is_err());
    let p = s.problems();
    assert_eq!(p[0].field_name(), Some("trajectory.points[1].t"));
    assert!(p[0].to_string().contains("strictly increasing"), "{}", p[0]);
    assert_eq!(s.motion().csv().unwrap(), good);
    assert_eq!(s.design().trajectory.as_ref().unwrap().points[1].t, 1.6);
    // velocities on a linear path: refused by the core at the velocity
    s.motion_edit()
        .set_field("trajectory.points[1].t", "1.6")
        .unwrap();
    s.motion_edit()
        .set_field("trajectory.interpolation", "linear")
        .unwrap();
    assert!(
        s.motion_edit()
            .set_field("trajectory.points[1].velocity[0]", "0.1")
            .is_err()
    );
    assert!(
        s.problems()[0]
            .field_name()
            .unwrap()
            .starts_with("trajectory.points[1].velocity"),
        "{:?}",
        s.problems()
    );
    // fixed: valid again
    s.motion_edit()
        .set_field("trajectory.points[1].velocity[0]", "")
        .unwrap();
    assert!(s.problems().is_empty());
}

#[test]
fn the_overlays_red_runs_are_exactly_the_infeasible_intervals() {
    let s = session();
    let c = s.motion().path().unwrap();
    let p = &c.path;
    assert!(
        !p.infeasible.is_empty(),
        "the preset shows an infeasible part"
    );
    let r = runs(&c);
    let red: Vec<[f64; 2]> = r.iter().filter(|r| r.infeasible).map(|r| r.t).collect();
    assert_eq!(red, p.infeasible);
    // the runs tile the path in time
    assert_eq!(r[0].t[0], p.t[0]);
    assert_eq!(r.last().unwrap().t[1], *p.t.last().unwrap());
    for w in r.windows(2) {
        assert_eq!(w[0].t[1], w[1].t[0]);
    }
    // independent of the intervals: the core's feasibility test at each run's middle, and
    // every infeasible sample inside a red run, every feasible one outside (the boundaries
    // are bisected to 1e-9 of the 2 s duration, closer than any sample to them)
    let mut w = Scratchpad::new();
    for run in &r {
        let mid = 0.5 * (run.t[0] + run.t[1]);
        if run.t[1] - run.t[0] > 1e-6 {
            assert_eq!(
                c.motion.infeasible_at(mid, &mut w),
                run.infeasible,
                "{run:?}"
            );
        }
    }
    for (i, &t) in p.t.iter().enumerate() {
        let inside = red.iter().any(|iv| t >= iv[0] && t <= iv[1]);
        assert_eq!(inside, p.infeasible_samples[i], "sample {i} at {t}");
    }
    // each run's first and last points are the path's poses at its ends
    let at = |t: f64| {
        let q = c.motion.interpolation().state(t).pose;
        [q[0], q[1]]
    };
    for run in &r {
        assert_eq!(run.points[0], at(run.t[0]));
        assert_eq!(*run.points.last().unwrap(), at(run.t[1]));
    }
}

#[test]
fn a_design_without_a_path_gets_one_and_waypoints_come_and_go() {
    let mut s = Session::new("fig3b").unwrap();
    assert!(!s.motion().on());
    assert!(s.motion().path().is_none());
    s.motion_edit().add_path().unwrap();
    let tr = s.design().trajectory.clone().expect("a path");
    assert_eq!(tr.points.len(), 2);
    assert_eq!(tr.points[0].pose, [s.pose().0, s.pose().1]);
    assert!(s.motion().path().is_some());
    s.set_pose(0.4, 0.6).unwrap();
    s.motion_edit().add_waypoint(None).unwrap();
    let tr = s.design().trajectory.clone().unwrap();
    assert_eq!(tr.points.len(), 3);
    assert_eq!(tr.points[2].pose, [0.4, 0.6]);
    assert_eq!(tr.points[2].t, tr.points[1].t + 1.0);
    s.motion_edit().remove_waypoint(0).unwrap();
    assert_eq!(s.design().trajectory.as_ref().unwrap().points.len(), 2);
    let e = s.motion_edit().remove_waypoint(0).unwrap_err();
    assert_eq!(e.field_name(), Some("trajectory.points"));
    // undo goes back through each step to no path at all
    for _ in 0..3 {
        assert!(s.undo().unwrap());
    }
    assert!(s.design().trajectory.is_none());
}

#[test]
fn dragging_a_waypoint_recomputes_and_is_one_undo_step() {
    let mut s = session();
    assert!(s.motion_edit().grab_waypoint(1));
    for k in 0..5 {
        s.motion_edit()
            .drag_waypoint(0.8 - 0.01 * f64::from(k), 0.2)
            .unwrap();
    }
    assert!(s.motion_edit().release_waypoint());
    assert_eq!(
        s.design().trajectory.as_ref().unwrap().points[1].pose,
        [0.76, 0.2]
    );
    let c = s.motion().path().unwrap();
    let i = c.path.t.iter().position(|&t| t == 1.6).unwrap();
    assert!(close(&c.path.pose[i][..2], &[0.76, 0.2]));
    assert!(s.undo().unwrap());
    assert_eq!(
        s.design().trajectory.as_ref().unwrap().points[1].pose,
        [0.85, 0.1]
    );
}

#[test]
fn the_path_travels_in_the_autosave_and_the_share_link() {
    let mut s = session();
    s.motion_edit()
        .set_field("trajectory.points[1].pose[1]", "0.15")
        .unwrap();
    s.checkpoint();
    let saved = s.save_state();
    let mut r = Session::new("fig3a").unwrap();
    r.restore_state(&saved).unwrap();
    assert_eq!(r.design().trajectory, s.design().trajectory);
    assert_eq!(r.motion().csv(), s.motion().csv());
    let link = s.share_link(Default::default());
    let mut o = Session::new("fig3a").unwrap();
    o.open_link(&link).unwrap();
    assert_eq!(o.design().trajectory, s.design().trajectory);
}

const BODIES: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE bodies_system SYSTEM "bodies.dtd">
<bodies_system>
  <links>
    <link_rigid num="1" name="Point">
      <joint type="P_XY" q_initial="0 0" q_min="-0.5 -0.5" q_max="0.5 0.5"/>
      <physical><mass>1</mass><com_location>0 0 0</com_location><end_location>0 0 0</end_location>
        <inertia ref="com"><Ixx>0</Ixx><Iyy>0</Iyy><Izz>0</Izz><Ixy>0</Ixy><Ixz>0</Ixz><Iyz>0</Iyz></inertia>
      </physical>
      <parent><num>0</num><location>0 0 0</location></parent>
    </link_rigid>
  </links>
</bodies_system>"#;

fn caspr_cables() -> String {
    let one = |n: usize, a: &str| {
        format!(
            r#"<cable_ideal name="c{n}" attachment_reference="com">
      <properties><force_min>1</force_min><force_max>50</force_max></properties>
      <attachments><attachment><link>0</link><location>{a}</location></attachment>
        <attachment><link>1</link><location>0 0 0</location></attachment></attachments>
    </cable_ideal>"#
        )
    };
    format!(
        "<cables default_cable_set=\"s\"><cable_set id=\"s\">{}{}{}</cable_set></cables>",
        one(1, "-1 -1 0"),
        one(2, "1 -1 0"),
        one(3, "0 1 0")
    )
}

const TRAJ: &str = r#"<trajectories><trajectory id="go" time_step="0.1"><points>
  <point><q>0 0</q></point><point time="1"><q>0.2 0.1</q></point>
</points></trajectory></trajectories>"#;

#[test]
fn caspr_files_open_in_any_order_and_bad_sets_change_nothing() {
    let mut s = session();
    let files = [TRAJ.to_string(), caspr_cables(), BODIES.to_string()];
    let warnings = s.motion_edit().import_caspr(&files).unwrap();
    // the same design the importer gives for the files named in order
    let direct = cdpr::caspr::import(BODIES, &caspr_cables(), Some(TRAJ), None, None).unwrap();
    assert_eq!(*s.design(), direct.design);
    assert_eq!(warnings, direct.warnings);
    assert_eq!(s.design().cables.len(), 3);
    assert_eq!(s.motion().path().unwrap().path.len(), 11);
    let before = s.design().clone();
    let e = s
        .motion_edit()
        .import_caspr(&[BODIES.to_string()])
        .unwrap_err();
    assert!(e.to_string().contains("cables file"), "{e}");
    let e = s
        .motion_edit()
        .import_caspr(&[BODIES.to_string(), "<robot/>".to_string()])
        .unwrap_err();
    assert!(e.to_string().contains("<robot>"), "{e}");
    assert_eq!(*s.design(), before);
    // a <joint_trajectories> root (PoCaBot_planar's layout) is a trajectories file too
    let joint = r#"<joint_trajectories><cubic_spline_trajectory id="c" time_definition="relative"
      time_step="0.1"><points><point><q>0 0</q><q_dot>0 0</q_dot></point>
      <point time="2"><q>0.2 0.1</q><q_dot>0 0</q_dot></point></points>
      </cubic_spline_trajectory></joint_trajectories>"#;
    let files = [BODIES.to_string(), caspr_cables(), joint.to_string()];
    s.motion_edit().import_caspr(&files).unwrap();
    let tr = s.design().trajectory.clone().unwrap();
    assert_eq!(tr.interpolation, cdpr::motion::Interpolation::Cubic);
    assert_eq!(s.motion().path().unwrap().path.len(), 21);
}

#[test]
fn random_edits_never_panic_and_the_design_stays_valid() {
    // a fixed-seed LCG over fields (real ones, out-of-range ones, nonsense) and texts (numbers,
    // huge, tiny, NaN, inf, empty, words); after every call the last valid design validates
    // and its path (if any) runs
    let fields = [
        "trajectory.time_step",
        "trajectory.interpolation",
        "trajectory.points[0].t",
        "trajectory.points[1].t",
        "trajectory.points[2].t",
        "trajectory.points[9].t",
        "trajectory.points[1].pose[0]",
        "trajectory.points[2].pose[1]",
        "trajectory.points[1].pose[2]",
        "trajectory.points[0].velocity[0]",
        "trajectory.points[2].acceleration[1]",
        "trajectory.points[1].velocity[7]",
        "trajectory.points[x].t",
        "trajectory.points[1]",
        "trajectory",
        "",
    ];
    let texts = [
        "0",
        "1",
        "-1",
        "0.5",
        "1e-9",
        "1e-7",
        "2.0",
        "3",
        "1e300",
        "-1e300",
        "NaN",
        "inf",
        "-inf",
        "",
        " ",
        "abc",
        "quintic",
        "linear",
        "cubic",
        "40",
        "0.0000001",
        "-0",
    ];
    let mut s = session();
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = |n: usize| {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((x >> 33) as usize) % n
    };
    for k in 0..3000 {
        let f = fields[next(fields.len())];
        let t = texts[next(texts.len())];
        let _ = s.motion_edit().set_field(f, t);
        match next(12) {
            0 => drop(
                s.motion_edit()
                    .add_waypoint(Some((0.1 * next(10) as f64, 0.1 * next(10) as f64))),
            ),
            1 => drop(s.motion_edit().remove_waypoint(next(4))),
            2 => drop(s.undo()),
            3 => drop(s.motion_edit().scrub(next(300) as f64 / 100.0)),
            4 if k % 97 == 0 => drop(
                s.motion_edit()
                    .remove_path()
                    .and_then(|_| s.motion_edit().add_path()),
            ),
            _ => {}
        }
        s.checkpoint();
        s.design().validate().expect("the last valid design");
        if let Some(out) = s.motion().computed() {
            // a valid design's path always runs
            let c = out.expect("a path");
            assert!(c.path.len() >= 2);
            let _ = s.motion().view();
        }
    }
}

// a path longer than the page computes (PAGE_SAMPLES)

#[test]
fn a_path_of_more_samples_than_the_page_computes_is_refused_at_the_time_step_and_kept() {
    use cdpr::session::motion::PAGE_SAMPLES;
    assert_eq!(PAGE_SAMPLES, 20_000);
    let mut s = session();
    // payload3b-move runs 2 s: at 0.1 ms, t_i = i 0.1 ms for i = 0 .. 19,999 (below 2 s),
    // then 2 s itself, 20,001 samples: one over the cap
    s.motion_edit()
        .set_field("trajectory.time_step", "0.0001")
        .unwrap();
    assert!(
        s.problems().is_empty(),
        "the design is valid: {:?}",
        s.problems()
    );
    assert!(s.motion().path().is_none(), "not computed");
    let v = s.motion().view();
    assert!(v.on);
    assert_eq!(v.problem_field, "trajectory.time_step");
    let msg = v.problem.expect("a message");
    // how many, the cap, what to change: 2 s / 19,999 = 100.005 µs rounded up to three
    // figures is 101 µs
    for part in [
        "20,001 samples",
        "20,000",
        "at least 0.000101 s",
        "cdpr motion",
    ] {
        assert!(msg.contains(part), "{part:?} in {msg}");
    }
    assert!(v.summary.is_none() && v.at.is_none() && s.motion().csv().is_none());
    // scrubbing a path not computed changes nothing
    let pose = s.pose();
    s.motion_edit().scrub(1.0).unwrap();
    assert_eq!(s.pose(), pose);
    // the design keeps the time step: in the design, the autosave and the link
    let dt = |d: &cdpr::Design| d.trajectory.as_ref().unwrap().time_step;
    assert_eq!(dt(s.design()), 0.0001);
    s.checkpoint();
    let mut r = Session::new("fig3a").unwrap();
    r.restore_state(&s.save_state()).unwrap();
    assert_eq!(dt(r.design()), 0.0001);
    let mut o = Session::new("fig3a").unwrap();
    o.open_link(&s.share_link(Default::default())).unwrap();
    assert_eq!(dt(o.design()), 0.0001);
    // the time step the message names is computed: below 2 s, i = 0 .. 19,801
    // (19,801 x 0.000101 = 1.9999 s), then 2 s, 19,803 samples
    s.motion_edit()
        .set_field("trajectory.time_step", "0.000101")
        .unwrap();
    assert_eq!(s.motion().path().expect("computed").path.len(), 19_803);
    assert!(s.motion().view().problem.is_none());
    // and undo gives back the refused one, still refused
    assert!(s.undo().unwrap());
    assert_eq!(dt(s.design()), 0.0001);
    assert!(s.motion().path().is_none());
}

// the forces panel and the inspector follow the scrubbed sample with its dynamics

/// The tensions and margins `cdpr motion` writes for a design at sample `i`: (t, tensions,
/// tension margin, capacity margin).
fn cli_sample(d: &cdpr::Design, i: usize) -> (f64, Vec<f64>, f64, f64, Vec<f64>) {
    let (code, out, err) = common::cdpr(&["motion", "-"], d.to_json());
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let s = &v["samples"][i];
    let f = |k: &str| s[k].as_f64().unwrap();
    let list = |k: &str| -> Vec<f64> {
        (s[k].as_array().unwrap().iter())
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    (
        f("t"),
        list("tensions"),
        f("tension_margin"),
        f("capacity_margin"),
        list("lengths"),
    )
}

/// The QP's tensions and the margins of the same pose and required box, from the page's
/// analysis (`Robot::analyse`) and from the command's kernel columns: the same numbers to
/// rounding of the columns (~1e-15 relative); tensions of tens of newtons through a
/// well-conditioned QP stay within 1e-9 N.
const FORCE_TOL: f64 = 1e-9;

#[test]
fn the_forces_panel_shows_the_scrubbed_samples_dynamics() {
    let mut s = session();
    let d = presets::get("payload3b-move").unwrap();
    // sample 37 (t = 0.37 s): accelerating out of the first waypoint, feasible
    let (t, tau, tm, cm, _) = cli_sample(&d, 37);
    s.motion_edit().scrub(t).unwrap();
    let f = s.forces();
    assert_eq!(f.path().map(|w| w.t), Some(t));
    let v = f.at_pose().expect("forces");
    let got = v.forces.tensions.clone().expect("tensions");
    assert_eq!(got.len(), tau.len());
    for (a, b) in got.iter().zip(&tau) {
        assert!((a - b).abs() <= FORCE_TOL, "{got:?} vs cdpr motion {tau:?}");
    }
    assert!((v.forces.tension_margin.unwrap() - tm).abs() <= FORCE_TOL);
    assert!((v.forces.capacity_margin.unwrap() - cm).abs() <= FORCE_TOL);
    assert!(
        f.text()
            .starts_with(&format!("at t = {t:.3} s on the path"))
    );
    // the static tensions of that pose differ (the test can fail): the 5 kg accelerating
    // needs newtons more than its weight alone
    let spec = cdpr::forces::ForceSpec::new(&d).unwrap().unwrap();
    let (x, y) = s.pose();
    let robot = cdpr::Robot::new(&d).unwrap();
    let at_rest = cdpr::render::forces::ForceView::at(&robot, &spec, x, y, 0.0).unwrap();
    let rest = at_rest.forces.tensions.unwrap();
    let most = (rest.iter().zip(&tau)).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(most > 0.1, "static {rest:?} vs moving {tau:?}");
    // the pose set elsewhere: the static forces again, without the path's heading
    s.set_pose(x + 0.01, y).unwrap();
    assert!(s.forces().path().is_none());
    let here = cdpr::render::forces::ForceView::at(&robot, &spec, x + 0.01, y, 0.0).unwrap();
    assert_eq!(s.forces().at_pose().unwrap().forces, here.forces);
    assert!(!s.forces().text().contains("on the path"));
}

#[test]
fn a_rigid_paths_sample_is_shown_at_its_phi() {
    let d = common::moving_rigid();
    let mut s = Session::new("fig3a").unwrap();
    s.import_json(&d.to_json()).unwrap();
    assert_eq!(s.design().workspace.phi, 0.0);
    // sample 20 is t = 1 s, the waypoint at phi = 0.2 rad (the cubic passes through it to
    // rounding, ~1e-16 rad)
    let (t, tau, _, cm, lengths) = cli_sample(&d, 20);
    assert_eq!(t, 1.0);
    s.motion_edit().scrub(t).unwrap();
    assert!(
        (s.motion().phi() - 0.2).abs() <= 1e-12,
        "{}",
        s.motion().phi()
    );
    // the inspector: at phi 0.2 rad = 11.46°, with the command's cable lengths at the sample
    let text = s.inspect();
    assert!(text.starts_with("at t = 1.000 s on the path"), "{text}");
    assert!(text.contains("φ = 11.46°"), "{text}");
    let row = lengths
        .iter()
        .map(|l| format!("{l:.4}"))
        .collect::<Vec<_>>();
    assert!(text.contains(&row.join("  ")), "{row:?} in {text}");
    // the forces panel: the command's tensions and margin at the sample (its phi, its
    // velocity and acceleration through the waypoint)
    let v = s.forces().at_pose().expect("forces");
    assert_eq!(s.forces().path().map(|w| w.phi), Some(s.motion().phi()));
    let got = v.forces.tensions.clone().expect("tensions");
    for (a, b) in got.iter().zip(&tau) {
        assert!((a - b).abs() <= FORCE_TOL, "{got:?} vs cdpr motion {tau:?}");
    }
    assert!((v.forces.capacity_margin.unwrap() - cm).abs() <= FORCE_TOL);
    // unscrubbed: the workspace's phi again
    s.motion_edit().unscrub();
    assert_eq!(s.motion().phi(), 0.0);
    assert!(s.inspect().contains("φ = 0.00°"));
}

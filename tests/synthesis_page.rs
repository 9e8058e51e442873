#![cfg(not(target_arch = "wasm32"))]
//! The page's Synthesis panel in the session (`cdpr::session::synthesis`): the section as an
//! edit (undo, field problems), the default requirement, loading a top design as one undoable
//! edit, and the certificate's overlay on the maps.

use cdpr::forces::ForceSpec;
use cdpr::presets;
use cdpr::render::forces::ForceView;
use cdpr::robot::Robot;
use cdpr::session::Session;
use cdpr::session::synthesis::draw::map_overlay;
use cdpr::session::synthesis::{default_requirement, run};

fn clock() -> f64 {
    0.0
}

/// "Set up a synthesis" on Fig. 3b with its payload gives, anchor by anchor, the boxes the
/// synth3b preset writes out by hand (each corner anchor along the edge its cable leaves it
/// by: the first cable at a corner along the top or bottom edge, the second along the side),
/// and the middle 40 % of the workspace as the region; undo removes the section again.
#[test]
fn setting_up_gives_the_frame_edges_of_synth3b_and_undo_removes_it() {
    let mut s = Session::new("payload3b").unwrap();
    assert!(s.design().synthesis.is_none());
    s.synthesis_edit().setup().unwrap();
    let got = s.design().synthesis.clone().unwrap();
    let want = presets::synth_3b().synthesis.unwrap();
    assert_eq!(got.anchors, want.anchors);
    assert_eq!(got.region, want.region);
    assert_eq!(
        default_requirement(&presets::payload_3b()).anchors,
        want.anchors
    );
    assert!(s.undo().unwrap());
    assert!(s.design().synthesis.is_none());
    assert!(s.synthesis().section().is_none());
}

#[test]
fn a_field_edit_changes_the_section_and_undo_restores_it() {
    let mut s = Session::new("synth3b").unwrap();
    s.synthesis_edit()
        .set_field("synthesis.region.x[0]", "0.25")
        .unwrap();
    s.synthesis_edit()
        .set_field("synthesis.anchors[2].x[1]", "0.8")
        .unwrap();
    s.synthesis_edit()
        .set_field("synthesis.objective", "wcw")
        .unwrap();
    s.synthesis_edit()
        .set_field("synthesis.budget.evaluations", "5000")
        .unwrap();
    let sec = s.design().synthesis.clone().unwrap();
    assert_eq!(sec.region.x, [0.25, 0.7]);
    assert_eq!(sec.anchors[2].x, [0.0, 0.8]);
    assert_eq!(sec.evaluations(), 5000);
    for _ in 0..4 {
        assert!(s.undo().unwrap());
    }
    assert_eq!(s.design().synthesis, presets::synth_3b().synthesis);
    // a dragged region, corners in any order, to the millimetre
    s.synthesis_edit()
        .set_region([0.6004, 0.4], [0.55, 0.35])
        .unwrap();
    let r = s.design().synthesis.clone().unwrap().region;
    assert_eq!((r.x, r.y), ([0.4, 0.6], [0.35, 0.55]));
    assert!(s.undo().unwrap());
    assert_eq!(s.design().synthesis, presets::synth_3b().synthesis);
}

#[test]
fn bad_values_are_problems_at_their_field() {
    let mut s = Session::new("synth3b").unwrap();
    // not a number: nothing changes, the field is named
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.region.x[0]", "abc")
            .is_err()
    );
    assert_eq!(s.problems().len(), 1);
    let p = cdpr::session::Problem::from(&s.problems()[0]);
    assert_eq!(p.field, "synthesis.region.x[0]");
    assert!(p.message.contains("not a number"), "{}", p.message);
    assert_eq!(s.design().synthesis, presets::synth_3b().synthesis);
    // min > max: the core's message at synthesis.region.x; the maps keep the last valid design
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.region.x[0]", "0.9")
            .is_err()
    );
    let p = cdpr::session::Problem::from(&s.problems()[0]);
    assert_eq!(p.field, "synthesis.region.x");
    assert_eq!(s.design().synthesis, presets::synth_3b().synthesis);
    assert!(s.synthesis().job().is_err());
    // more actuators than cables
    s.synthesis_edit()
        .set_field("synthesis.region.x[0]", "0.3")
        .unwrap();
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.actuators", "9")
            .is_err()
    );
    let p = cdpr::session::Problem::from(&s.problems()[0]);
    assert_eq!(p.field, "synthesis.actuators");
    s.synthesis_edit()
        .set_field("synthesis.actuators", "4")
        .unwrap();
    assert!(s.problems().is_empty());
    assert!(s.synthesis().job().is_ok());
}

/// The design's anchors are `want`'s to 1e-9 m: the editor keeps what it shows, 12
/// significant digits (`cdpr::session::num`), as for any design file it opens.
fn close(d: &cdpr::Design, want: &[[f64; 2]]) {
    assert_eq!(d.cables.len(), want.len());
    for (c, w) in d.cables.iter().zip(want) {
        for a in 0..2 {
            assert!((c.base[a] - w[a]).abs() < 1e-9, "{:?} vs {w:?}", c.base);
        }
    }
}

/// A top design loaded is one edit: its anchors and C are the design's, undo gives back the
/// design before, redo the top design again.
#[test]
fn loading_a_top_design_is_one_undoable_edit() {
    let mut s = Session::new("synth3b").unwrap();
    // the edit state (the design as the editor holds it: a design rebuilt from it has the
    // load's -49.05 N as typed where the preset computes 5 x 9.81)
    let before = s.edit().clone();
    let d = cdpr::Design::from_json(&s.synthesis().job().unwrap()).unwrap();
    let r = run(&d, Some(3000), Some(2), clock, None).unwrap();
    assert!(r.evaluations <= 3000);
    assert!(r.top.len() >= 2);
    s.synthesis_edit().started();
    assert!(s.synthesis_edit().done(r.clone()));
    s.synthesis_edit().load_top(1).unwrap();
    let t = &r.top[1];
    close(s.design(), &t.anchors);
    assert_eq!(s.design().transmission, t.transmission);
    assert!(s.undo().unwrap());
    assert_eq!(*s.edit(), before);
    assert_eq!(s.design().cables, presets::synth_3b().cables);
    assert!(s.redo().unwrap());
    assert_eq!(s.design().transmission, t.transmission);
    // the best one is the run's design
    s.synthesis_edit().load_top(0).unwrap();
    close(s.design(), &r.top[0].anchors);
    let a: Vec<[f64; 2]> = r.design.cables.iter().map(|c| c.base).collect();
    close(s.design(), &a);
    assert_eq!(s.design().transmission, r.design.transmission);
    assert!(s.synthesis_edit().load_top(99).is_err());
    // another design loaded: the result is gone, and a late one from the run is dropped
    s.load_preset("fig3b").unwrap();
    assert!(s.synthesis().state().result.is_none());
    assert!(!s.synthesis_edit().done(r));
    assert!(s.synthesis_edit().load_top(0).is_err());
}

/// On a region as large as the frame allows the certificate fails somewhere: the red boxes
/// of the overlay are the first `boxes_failed` of `certificate.failed`, and, checked through
/// the force analysis of the pose (crate::render::forces, not the synthesis' kernel), the
/// capacity margin at each red box's centre is below zero (to 1e-9 N: the two compute the
/// same margin by different code), while the orange ones are the rest of the list.
#[test]
fn the_overlay_red_boxes_are_the_certificates_failed_boxes() {
    let mut s = Session::new("synth3b").unwrap();
    s.synthesis_edit()
        .set_region([0.02, 0.98], [0.02, 0.98])
        .unwrap();
    let d = cdpr::Design::from_json(&s.synthesis().job().unwrap()).unwrap();
    let r = run(&d, Some(2000), Some(1), clock, None).unwrap();
    let c = r.certificate.clone();
    assert!(!c.certified && c.boxes_failed > 0, "{c:?}");
    s.synthesis_edit().started();
    assert!(s.synthesis_edit().done(r.clone()));
    // on the maps of the design edited (synth3b's, not the found one) only the region
    let o = map_overlay(&s).unwrap();
    assert!(o.failed.is_empty() && o.undecided.is_empty() && o.certified.is_none());
    assert_eq!(o.region, [0.02, 0.98, 0.02, 0.98]);
    // the found design loaded: its certificate on its maps
    s.synthesis_edit().load_top(0).unwrap();
    let o = map_overlay(&s).unwrap();
    let nf = c.boxes_failed.min(c.failed.len());
    assert_eq!(o.failed.len(), nf);
    assert_eq!(o.failed.len() + o.undecided.len(), c.failed.len());
    for (b, f) in o.failed.iter().zip(&c.failed) {
        assert_eq!(&b[..], &f[..4]);
    }
    assert_eq!(o.certified, Some(false));
    assert_eq!(o.region, [0.02, 0.98, 0.02, 0.98]);
    let robot = Robot::new(&r.design).unwrap();
    let spec = ForceSpec::new(&r.design).unwrap().unwrap();
    for b in &o.failed {
        let (x, y) = (0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]));
        let v = ForceView::at(&robot, &spec, x, y, 0.0);
        let m = v.and_then(|v| v.forces.capacity_margin).unwrap_or(-1.0);
        assert!(m < 1e-9, "box {b:?}: margin {m} at its centre");
    }
    // without a result only the region
    s.synthesis_edit().cancel();
    let o = map_overlay(&s).unwrap();
    assert!(o.failed.is_empty() && o.certified.is_none());
}

/// Every field of the panel, given texts a user might type (and some they should not), never
/// panics: each either applies (the design then holds a section that validates) or is a
/// problem at a `synthesis…` field, and the last valid design always has a valid section.
#[test]
fn any_text_in_any_field_is_applied_or_a_problem_at_its_field() {
    let fields = [
        "synthesis.region.x[0]",
        "synthesis.region.y[1]",
        "synthesis.anchors[0].x[0]",
        "synthesis.anchors[7].y[1]",
        "synthesis.actuators",
        "synthesis.budget.evaluations",
        "synthesis.seed",
        "synthesis.require.min_anchor_spacing",
    ];
    let texts = [
        "",
        " ",
        "abc",
        "NaN",
        "inf",
        "-inf",
        "1e400",
        "-1",
        "0",
        "0.5",
        "1",
        "9",
        "1e9",
        "18446744073709551616",
        "0x10",
        "½",
        "0.3 0.4",
        "-0",
        "1e-300",
    ];
    let mut s = Session::new("synth3b").unwrap();
    for f in fields {
        for t in texts {
            match s.synthesis_edit().set_field(f, t) {
                Ok(()) => assert!(s.problems().is_empty(), "{f} = {t:?}"),
                Err(_) => {
                    let p = cdpr::session::Problem::from(&s.problems()[0]);
                    assert!(p.field.starts_with("synthesis"), "{f} = {t:?}: {p:?}");
                }
            }
            let d = s.design();
            assert!(d.validate().is_ok(), "{f} = {t:?}");
            assert!(d.synthesis.is_some());
        }
        // back to the preset's section for the next field
        s.load_preset("synth3b").unwrap();
    }
    // the interference requirement, a checkbox's "true" and "false"
    s.synthesis_edit()
        .set_field("synthesis.require.interference_free", "true")
        .unwrap();
    assert!(s.synthesis().section().unwrap().require.interference_free);
    s.synthesis_edit()
        .set_field("synthesis.require.interference_free", "false")
        .unwrap();
    assert!(!s.synthesis().section().unwrap().require.interference_free);
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.require.interference_free", "yes")
            .is_err()
    );
    // unknown fields are the page's fault, not the user's
    assert!(s.synthesis_edit().set_field("synthesis.nope", "1").is_err());
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.anchors[8].x[0]", "1")
            .is_err()
    );
    assert!(s.synthesis_edit().set_field("region.x[0]", "1").is_err());
}

/// The edited section travels with the design: a share link opened in a fresh session and
/// the autosave restored in another give the same section back (and undo there has nothing
/// of this session's history).
#[test]
fn the_edited_section_travels_in_the_share_link_and_the_autosave() {
    let mut s = Session::new("synth3b").unwrap();
    s.synthesis_edit()
        .set_field("synthesis.region.y[1]", "0.66")
        .unwrap();
    s.synthesis_edit().set_field("synthesis.seed", "7").unwrap();
    s.synthesis_edit()
        .set_field("synthesis.anchors[4].x[0]", "0.125")
        .unwrap();
    let want = s.design().synthesis.clone().unwrap();
    assert_eq!(want.region.y, [0.3, 0.66]);
    let embed = cdpr::link::Embed {
        enabled: false,
        editors: false,
        editable: false,
    };
    let link = s.share_link(embed);
    let mut other = Session::new("fig3a").unwrap();
    other.open_link(&link).unwrap();
    assert_eq!(other.design().synthesis.as_ref(), Some(&want));
    let saved = s.save_state();
    let mut third = Session::new("fig3a").unwrap();
    third.restore_state(&saved).unwrap();
    assert_eq!(third.synthesis().section(), Some(&want));
}

/// A range of actuators typed as `3-4` (or `[3, 4]`) is the section's range, and the run's
/// result then carries the Pareto front (each point beating every smaller count, checked
/// here against the top designs: the front's best equals the best top design's objective).
#[test]
fn a_range_of_actuators_gives_the_pareto_front() {
    use cdpr::synthesis::spec::Actuators;
    let mut s = Session::new("synth3b").unwrap();
    s.synthesis_edit()
        .set_field("synthesis.actuators", "3-4")
        .unwrap();
    let sec = s.design().synthesis.clone().unwrap();
    assert_eq!(sec.actuators, Some(Actuators::Range([3, 4])));
    s.synthesis_edit()
        .set_field("synthesis.actuators", "[3, 4]")
        .unwrap();
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.actuators", "-3")
            .is_err()
    );
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.actuators", "0.5")
            .is_err()
    );
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.actuators", "4-3")
            .is_err()
    );
    s.synthesis_edit()
        .set_field("synthesis.actuators", "3..4")
        .unwrap();
    let d = cdpr::Design::from_json(&s.synthesis().job().unwrap()).unwrap();
    let r = run(&d, Some(4000), Some(1), clock, None).unwrap();
    let front = r.pareto.clone().unwrap();
    assert!(!front.is_empty());
    assert!(front.windows(2).all(|w| w[1].objective > w[0].objective));
    let best = front.last().unwrap().objective;
    assert_eq!(best, r.top[0].objective);
}

/// A box dragged in the robot view moves by the drag from where it was grabbed (its size
/// kept, to the millimetre), is found under its own drawn segment, and is one undoable edit.
#[test]
fn an_anchor_box_dragged_moves_and_undo_puts_it_back() {
    let mut s = Session::new("synth3b").unwrap();
    // cable 2's box: the left edge x = 0, y in [0, 1]; (0.001, 0.4) is on it, (0.3, 0.4) on none
    assert_eq!(s.synthesis().box_at(0.001, 0.4, 0.01), Some(1));
    assert_eq!(s.synthesis().box_at(0.3, 0.4, 0.01), None);
    s.synthesis_edit().grab_box(1).unwrap();
    s.synthesis_edit().move_box(0.05, 0.0).unwrap();
    s.synthesis_edit().move_box(0.1004, -0.2).unwrap(); // from the grab, not from the last move
    assert!(s.synthesis_edit().release_box());
    assert!(!s.synthesis_edit().release_box());
    let b = s.design().synthesis.clone().unwrap().anchors[1];
    assert_eq!((b.x, b.y), ([0.1, 0.1], [-0.2, 0.8]));
    assert!(s.undo().unwrap());
    assert_eq!(s.design().synthesis, presets::synth_3b().synthesis);
    assert!(s.synthesis_edit().grab_box(8).is_err());
}

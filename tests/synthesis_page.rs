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
    // before a run has finished there is no top design: the page's fault, not the user's
    assert!(s.synthesis_edit().load_top(0).unwrap_err().is_internal());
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

/// The Problem of the session's first problem.
fn first_problem(s: &Session) -> cdpr::session::Problem {
    cdpr::session::Problem::from(&s.problems()[0])
}

/// A rigid design's platform points freed: a box around each point (a tenth of the largest
/// point's distance either way, to the millimetre), its fields in the panel's text, edited one
/// field at a time (each an edit undo takes back), bad values at their field; fixed again by
/// removing the boxes. A point design has no platform boxes to free.
#[test]
fn a_rigid_designs_platform_points_are_freed_edited_and_fixed_again() {
    let mut s = Session::new("rigid8p").unwrap();
    s.synthesis_edit().setup().unwrap();
    assert!(s.synthesis().section().unwrap().platform.is_none());
    assert!(
        !s.synthesis()
            .fields()
            .unwrap()
            .contains_key("synthesis.platform[0].x[0]")
    );
    s.synthesis_edit().free_platform().unwrap();
    let boxes = s.design().synthesis.clone().unwrap().platform.unwrap();
    assert_eq!(boxes.len(), 8);
    // rigid8p's farthest point is (0.15, 0.05): 0.158 m, a tenth of it 0.016 m
    assert_eq!((boxes[0].x, boxes[0].y), ([0.034, 0.066], [0.034, 0.066]));
    assert_eq!((boxes[3].x, boxes[3].y), ([-0.166, -0.134], [0.034, 0.066]));
    for (b, c) in boxes.iter().zip(&s.design().cables) {
        let p = c.platform_point();
        assert!(b.x[0] < p[0] && p[0] < b.x[1] && b.y[0] < p[1] && p[1] < b.y[1]);
    }
    let f = s.synthesis().fields().unwrap();
    assert_eq!(f["synthesis.platform[3].x[0]"], "-0.166");
    assert_eq!(f["synthesis.platform[7].y[1]"], boxes[7].y[1].to_string());
    // freeing again changes nothing (and is no edit)
    s.synthesis_edit().free_platform().unwrap();
    assert_eq!(
        s.design().synthesis.clone().unwrap().platform.unwrap(),
        boxes
    );
    // one field at a time
    s.synthesis_edit()
        .set_field("synthesis.platform[2].x[1]", "0.01")
        .unwrap();
    s.synthesis_edit()
        .set_field("synthesis.platform[2].y[0]", "-0.02")
        .unwrap();
    let b = s.design().synthesis.clone().unwrap().platform.unwrap()[2];
    assert_eq!((b.x, b.y), ([-0.066, 0.01], [-0.02, 0.066]));
    // bad values at their field, the last valid section kept
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.platform[2].x[0]", "left")
            .is_err()
    );
    assert_eq!(first_problem(&s).field, "synthesis.platform[2].x[0]");
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.platform[2].x[0]", "0.5")
            .is_err()
    );
    let p = first_problem(&s);
    assert_eq!(p.field, "synthesis.platform[2].x");
    assert!(p.message.contains("min > max"), "{}", p.message);
    assert_eq!(
        s.design().synthesis.clone().unwrap().platform.unwrap()[2],
        b
    );
    assert!(s.undo().unwrap()); // the refused 0.5
    assert!(s.problems().is_empty());
    assert!(s.undo().unwrap()); // y[0]
    assert!(s.undo().unwrap()); // x[1]
    assert_eq!(
        s.design().synthesis.clone().unwrap().platform.unwrap(),
        boxes
    );
    // a run on the freed boxes puts each platform point of its designs in its box (the
    // design's own points among them: the search races the design's own C and points)
    let d = cdpr::Design::from_json(&s.synthesis().job().unwrap()).unwrap();
    let r = run(&d, Some(300), Some(1), clock, None).unwrap();
    let own: Vec<[f64; 2]> = s
        .design()
        .cables
        .iter()
        .map(|c| c.platform_point())
        .collect();
    let mut moved = 0;
    for t in &r.top {
        let got = t.platform.clone().unwrap();
        for (p, b) in got.iter().zip(&boxes) {
            assert!(b.x[0] <= p[0] && p[0] <= b.x[1] && b.y[0] <= p[1] && p[1] <= b.y[1]);
        }
        moved += (got != own) as usize;
    }
    assert!(moved > 0, "no top design moved a platform point");
    // fixed again, and undo frees them again
    s.synthesis_edit().fix_platform().unwrap();
    assert!(s.design().synthesis.clone().unwrap().platform.is_none());
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.platform[0].x[0]", "0")
            .is_err()
    );
    assert!(
        s.problems().is_empty(),
        "no box to edit is the page's fault"
    );
    assert!(s.undo().unwrap());
    assert_eq!(
        s.design().synthesis.clone().unwrap().platform.unwrap(),
        boxes
    );
    assert!(s.undo().unwrap());
    assert!(s.design().synthesis.clone().unwrap().platform.is_none());
    // a point design: nothing to free
    let mut s = Session::new("synth3b").unwrap();
    assert!(s.synthesis_edit().free_platform().is_err());
    assert!(s.design().synthesis.clone().unwrap().platform.is_none());
}

/// The transmission as a list of matrices: "list" starts from the design's own C; the text
/// (one matrix per paragraph, rows on lines or apart by ; or /, entries by spaces or commas
/// or as a run of digits) is read into the list, and the list's text reads back to it; what
/// is not 0/1 or an empty row is a problem at the field naming the matrix and row, the
/// core's checks of each matrix (entries per cable, a 1 in every column, the rows against
/// the actuators) at `synthesis.transmission[q]...`.
#[test]
fn the_transmission_as_a_list_of_matrices_is_read_from_its_text() {
    use cdpr::session::synthesis::matrices;
    use cdpr::synthesis::spec::TransmissionChoice;
    let list = |s: &Session| match &s.synthesis().section().unwrap().transmission {
        TransmissionChoice::List(l) => l.clone(),
        other => panic!("{other:?}"),
    };
    let f = "synthesis.transmission";
    let mut s = Session::new("synth3b").unwrap();
    let own = s.design().transmission.clone();
    assert_eq!(s.synthesis().fields().unwrap()[f], "any");
    s.synthesis_edit().set_field(f, "list").unwrap();
    assert_eq!(list(&s), vec![own.clone()]);
    assert_eq!(
        s.design().synthesis.clone().unwrap().transmission,
        TransmissionChoice::List(vec![own.clone()])
    );
    let shown = s.synthesis().fields().unwrap()[f].clone();
    assert_eq!(shown.lines().count(), own.len());
    assert_eq!(matrices::parse(f, &shown).unwrap(), vec![own.clone()]);
    // "list" again keeps the list
    s.synthesis_edit()
        .set_field(f, "1 1 0 0 0 0 0 0\n0 0 1 1 0 0 0 0\n0 0 0 0 1 1 0 0\n0 0 0 0 0 0 1 1\n\n11000000; 00110000; 00001100 / 0,0,0,0,0,0,1,1")
        .unwrap();
    let pairs: Vec<Vec<u8>> = (0..4)
        .map(|i| (0..8).map(|j| (j / 2 == i) as u8).collect())
        .collect();
    assert_eq!(list(&s), vec![pairs.clone(), pairs.clone()]);
    assert!(s.problems().is_empty());
    s.synthesis_edit().set_field(f, "list").unwrap();
    assert_eq!(list(&s), vec![pairs.clone(), pairs.clone()]);
    // the text shown reads back to the same list
    let shown = s.synthesis().fields().unwrap()[f].clone();
    assert_eq!(shown.split("\n\n").count(), 2);
    assert_eq!(matrices::parse(f, &shown).unwrap(), list(&s));
    // a small run searches the list's matrices only
    let d = cdpr::Design::from_json(&s.synthesis().job().unwrap()).unwrap();
    let r = run(&d, Some(400), Some(1), clock, None).unwrap();
    assert!(r.top.iter().all(|t| t.transmission == pairs));
    // text the list cannot be: nothing changes, the problem names the matrix and the row
    let before = list(&s);
    for (text, want) in [
        (
            "1 1 0 0 0 0 0 0\n\n1 0 2 0 0 0 0 0",
            "matrix 2, row 1: \"2\" is not 0 or 1",
        ),
        ("1 1 x 0", "matrix 1, row 1: \"x\" is not 0 or 1"),
        ("11000000;;00110000", "matrix 1, row 2 is empty"),
        ("11000000;", "matrix 1, row 2 is empty"),
        ("  \n\n ", "has no matrix"),
    ] {
        assert!(s.synthesis_edit().set_field(f, text).is_err(), "{text:?}");
        let p = first_problem(&s);
        assert_eq!(p.field, f, "{text:?}");
        assert!(p.message.starts_with(want), "{text:?}: {}", p.message);
        assert_eq!(list(&s), before);
        // kept as typed, to be corrected
        assert_eq!(s.synthesis().fields().unwrap()[f], text);
    }
    // back to any C
    s.synthesis_edit().set_field(f, "any").unwrap();
    assert_eq!(s.synthesis().fields().unwrap()[f], "any");
    // round trip of any list
    let l = vec![vec![vec![1, 0, 1], vec![0, 1, 0]], vec![vec![1, 1, 1]]];
    assert_eq!(matrices::parse(f, &matrices::text(&l)).unwrap(), l);
    assert_eq!(matrices::text(&l), "1 0 1\n0 1 0\n\n1 1 1");
}

/// A list whose text reads but whose matrices the core refuses (an entry too few, a row or a
/// column without a 1, rows other than the actuators asked for) is kept in the edit, the core's
/// problem at the matrix (`synthesis.transmission[q]`, its row `[q][i]`), the last valid
/// design's list unchanged.
#[test]
fn the_cores_checks_of_each_matrix_are_at_the_matrix() {
    use cdpr::synthesis::spec::TransmissionChoice;
    let list = |s: &Session| match &s.synthesis().section().unwrap().transmission {
        TransmissionChoice::List(l) => l.clone(),
        other => panic!("{other:?}"),
    };
    let f = "synthesis.transmission";
    let mut s = Session::new("synth3b").unwrap();
    s.synthesis_edit().set_field(f, "list").unwrap();
    let before = list(&s);
    // the core's checks of each matrix, at its field: kept in the edit, the last valid
    // design's list unchanged
    for (text, field, want) in [
        (
            "11110000\n00001111\n\n11000000\n00110000\n00001100\n00000000",
            "synthesis.transmission[0]",
            "has 2 rows but synthesis.actuators asks for 4",
        ),
        (
            "11000000\n00110000\n00001100\n00000011\n\n11000000\n00110000\n00001100\n00000010",
            "synthesis.transmission[1]",
            "cable 8 is driven by no actuator",
        ),
        (
            "11000000\n0011000\n00001100\n00000011",
            "synthesis.transmission[0][1]",
            "has 7 entries but there are 8 cables",
        ),
        (
            "11000000\n00110000\n00001100\n00000000",
            "synthesis.transmission[0][3]",
            "actuator 4 drives no cable",
        ),
    ] {
        assert!(s.synthesis_edit().set_field(f, text).is_err(), "{text:?}");
        let p = first_problem(&s);
        assert_eq!(
            (p.field.as_str(), &p.message[..want.len()]),
            (field, want),
            "{text:?}"
        );
        assert_eq!(
            s.design().synthesis.clone().unwrap().transmission,
            TransmissionChoice::List(before.clone())
        );
        // the text shown is the list kept, entries apart by a space
        let spaced = (text.lines())
            .map(|l| l.chars().map(String::from).collect::<Vec<_>>().join(" "))
            .collect::<Vec<_>>()
            .join("\n");
        assert_eq!(s.synthesis().fields().unwrap()[f], spaced);
    }
    // with actuators 2, the two-row matrix is the list
    // (refused while the list kept has four-row matrices)
    s.synthesis_edit()
        .set_field("synthesis.actuators", "2")
        .unwrap_err();
    s.synthesis_edit()
        .set_field(f, "11110000\n00001111")
        .unwrap();
    assert!(s.problems().is_empty(), "{:?}", s.problems());
    assert_eq!(
        list(&s),
        vec![vec![
            vec![1, 1, 1, 1, 0, 0, 0, 0],
            vec![0, 0, 0, 0, 1, 1, 1, 1]
        ]]
    );
}

/// Text a synthesis field cannot take is kept as typed (the panel's fields show it) while its
/// problem is pending; a valid edit of it or of another field, undo and redo forget it.
#[test]
fn text_a_field_cannot_take_is_kept_as_typed_until_a_valid_edit_or_undo() {
    let f = "synthesis.region.x[0]";
    let mut s = Session::new("synth3b").unwrap();
    let shown = |s: &Session, f: &str| s.synthesis().fields().unwrap()[f].clone();
    assert_eq!(shown(&s, f), "0.3");
    assert!(s.synthesis_edit().set_field(f, "0.3x").is_err());
    assert_eq!(shown(&s, f), "0.3x");
    assert_eq!(first_problem(&s).field, f);
    assert_eq!(s.design().synthesis, presets::synth_3b().synthesis);
    // a run's start and end keep it (a run cannot start while it is pending)
    assert!(s.synthesis().job().is_err());
    s.synthesis_edit().cancel();
    assert_eq!(shown(&s, f), "0.3x");
    // a valid edit replaces it
    s.synthesis_edit().set_field(f, "0.35").unwrap();
    assert_eq!(shown(&s, f), "0.35");
    // another field's valid edit forgets it (its problem is gone)
    assert!(s.synthesis_edit().set_field(f, "abc").is_err());
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.seed", "-2")
            .is_err()
    );
    assert_eq!(shown(&s, "synthesis.seed"), "-2");
    assert_eq!(shown(&s, f), "0.35", "one field's text at a time");
    s.synthesis_edit().set_field("synthesis.seed", "3").unwrap();
    assert_eq!(shown(&s, "synthesis.seed"), "3");
    // undo forgets it
    assert!(s.synthesis_edit().set_field(f, "abc").is_err());
    assert_eq!(shown(&s, f), "abc");
    assert!(s.undo().unwrap()); // the seed
    assert!(s.problems().is_empty());
    assert_eq!(shown(&s, f), "0.35");
    assert_eq!(shown(&s, "synthesis.seed"), "1");
    // redo too
    assert!(
        s.synthesis_edit()
            .set_field("synthesis.budget.evaluations", "lots")
            .is_err()
    );
    assert_eq!(shown(&s, "synthesis.budget.evaluations"), "lots");
    assert!(s.redo().unwrap());
    assert_eq!(shown(&s, "synthesis.budget.evaluations"), "200000");
    assert_eq!(shown(&s, "synthesis.seed"), "3");
    // an edit in the design panel forgets it with its problem
    assert!(s.synthesis_edit().set_field(f, "abc").is_err());
    s.set_field("cables[0].base[0]", "0.01").unwrap();
    assert!(s.problems().is_empty());
    assert_eq!(shown(&s, f), "0.35");
}

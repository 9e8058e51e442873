#![cfg(not(target_arch = "wasm32"))]
//! The designer's session (`cdpr::session`) and its texts (`cdpr::report`), natively: undo and
//! redo, the autosave with text typed but not valid yet, compare and swap, share links of the
//! whole session, and the hover, inspector and CSV texts against `Robot::analyse` and
//! `grid::evaluate`.

mod common;
use cdpr::error::Error;
use cdpr::grid::{self, AverageOver, Grid, MapKind};
use cdpr::link::Embed;
use cdpr::session::{ExploreRun, Problem, Redraw, Sample, Session, panel};
use cdpr::{Design, Robot, presets};
use common::Rng;

fn fig3a() -> Session {
    Session::new("fig3a").expect("the preset opens")
}

/// Preset `id` in a session whose clock stands still: nothing it computes is timed, so with
/// workers every design goes to them until `band_time` says this thread is quick.
fn untimed(id: &str) -> Session {
    Session::with_clock(id, || 0.0).expect("the preset opens")
}

/// The numbers in a text, in order (e.g. "x = 0.500 m, 1/κ(J) = 0.707" -> [0.5, 1.0, 0.707]).
fn numbers(text: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for c in text.chars().chain(std::iter::once(' ')) {
        if c.is_ascii_digit() || c == '.' || (c == '-' && cur.is_empty()) {
            cur.push(c);
        } else {
            if let Ok(v) = cur.parse::<f64>() {
                out.push(v);
            }
            cur.clear();
        }
    }
    out
}

/// The number after `key` in `text`.
fn after(text: &str, key: &str) -> f64 {
    let i = text
        .find(key)
        .unwrap_or_else(|| panic!("no {key:?} in {text}"))
        + key.len();
    numbers(&text[i..])[0]
}

#[test]
fn undo_and_redo_walk_the_recorded_edits() {
    let mut s = fig3a();
    assert_eq!(s.history_state(), [false, false]);
    s.set_field("cables[4].base[0]", "0.9").unwrap();
    // typed but not recorded yet: undo has something to do
    assert_eq!(s.history_state(), [true, false]);
    s.checkpoint();
    s.set_field("cables[4].base[0]", "0.8").unwrap();
    s.checkpoint();
    assert_eq!(s.design().cables[4].base[0], 0.8);
    assert!(s.undo().unwrap());
    assert_eq!(s.edit().cables[4].base[0], "0.9");
    assert_eq!(s.design().cables[4].base[0], 0.9);
    assert!(s.undo().unwrap());
    assert_eq!(s.design(), &presets::fig3a());
    assert!(!s.undo().unwrap(), "an undo past the first state");
    assert_eq!(s.history_state(), [false, true]);
    assert!(s.redo().unwrap());
    assert_eq!(s.design().cables[4].base[0], 0.9);
    // a new edit after an undo drops the states undone
    s.set_field("cables[4].base[1]", "0.1").unwrap();
    s.checkpoint();
    assert_eq!(s.history_state(), [true, false]);
    assert!(!s.redo().unwrap());
    assert!(s.undo().unwrap());
    assert_eq!(s.design().cables[4].base, [0.9, 0.0]);
}

#[test]
fn an_undone_state_that_is_not_valid_is_kept_as_typed() {
    let mut s = fig3a();
    s.set_field("workspace.nx", "abc").unwrap_err();
    s.checkpoint();
    s.set_field("workspace.nx", "51").unwrap();
    s.checkpoint();
    assert_eq!(s.primary().maps.grid.nx, 51);
    assert!(s.undo().unwrap(), "undo of an edit to an invalid one");
    assert_eq!(s.edit().workspace.nx, "abc");
    assert_eq!(s.problems().len(), 1);
    assert_eq!(s.problems()[0].field_name(), Some("workspace.nx"));
    // the maps keep the last valid design
    assert_eq!(s.primary().maps.grid.nx, 51);
    assert!(!s.summary(0.0, 0.0).valid);
}

#[test]
fn typed_text_that_is_not_a_number_names_its_field_and_keeps_the_maps() {
    let mut s = fig3a();
    let before = s.primary().global;
    let e = s.set_field("cables[2].base[1]", "1,5").unwrap_err();
    assert!(matches!(e, Error::Invalid(_)), "{e:?}");
    assert_eq!(e.field_name(), Some("cables[2].base[1]"));
    assert_eq!(
        e.to_string(),
        "cables[2].base[1]: \"1,5\" is not a number: type a coordinate in metres"
    );
    assert_eq!(s.edit().cables[2].base[1], "1,5");
    assert_eq!(s.primary().global, before);
    let sum = s.summary(1.0, 2.0);
    assert!(
        sum.status
            .ends_with(" — the maps show the last valid design")
    );
    // two problems: the message counts the others
    let e = s.set_field("axial_stiffness[0]", "").unwrap_err();
    assert_eq!(e.problems().len(), 2);
    assert!(e.to_string().ends_with(" (and 1 more)"), "{e}");
}

#[test]
fn a_column_of_c_without_a_one_names_the_cable_as_data() {
    let mut s = fig3a();
    // cable 8 (index 7) is driven by actuator 3 only
    let e = s.toggle(2, 7).unwrap_err();
    assert_eq!(e.field_name(), Some("transmission"));
    assert_eq!(e.cable(), Some(7));
    let p = Problem::from(&s.problems()[0]);
    assert_eq!(p.field, "transmission");
    assert_eq!(p.cable, Some(7));
    assert!(
        p.message.starts_with("cable 8 is driven by no actuator"),
        "{}",
        p.message
    );
    let json = serde_json::to_value(&p).unwrap();
    assert_eq!(json["cable"], 7);
    assert!(json.get("actuator").is_none());
    // an actuator driving nothing: its row, and the actuator as data
    let mut s = fig3a();
    s.add_actuator().unwrap_err();
    let p = Problem::from(&s.problems()[0]);
    assert_eq!((p.field.as_str(), p.actuator), ("transmission[3]", Some(3)));
}

#[test]
fn a_parse_error_carries_its_path() {
    let mut d: serde_json::Value = serde_json::to_value(presets::fig4a()).unwrap();
    d["cables"][1]["base"][0] = "one".into();
    let e = Design::from_json(&d.to_string()).unwrap_err();
    assert_eq!(e.field_name(), Some("cables[1].base[0]"));
    assert!(
        e.to_string().starts_with("cables[1].base[0]: invalid type"),
        "{e}"
    );
    let e = Design::from_json("not a design").unwrap_err();
    assert_eq!(e.field_name(), None);
}

#[test]
fn the_autosave_restores_text_typed_but_not_valid_yet() {
    let mut s = fig3a();
    s.set_field("cables[0].base[0]", "0.15").unwrap();
    s.checkpoint();
    s.set_field("cables[0].base[0]", "0.2e").unwrap_err();
    s.set_partner("fig4b").unwrap();
    s.set_pose(0.25, 0.75).unwrap();
    let saved = s.save_state();

    let mut r = Session::new("fig4a").unwrap();
    let e = r.restore_state(&saved).unwrap_err();
    assert_eq!(e.field_name(), Some("cables[0].base[0]"));
    assert_eq!(r.edit().cables[0].base[0], "0.2e", "the text typed is kept");
    // the maps show the last valid design: fig3a with the anchor at 0.15
    let mut want = presets::fig3a();
    want.cables[0].base[0] = 0.15;
    assert_eq!(r.design(), &want);
    let robot = Robot::new(&want).unwrap();
    let g = grid::global_indices(&robot, &Grid::of(&robot), AverageOver::Wcw);
    assert_eq!(r.primary().global, g);
    assert_eq!(r.pose(), (0.25, 0.75));
    assert!(r.comparing());
    assert_eq!(r.partner().unwrap().design, presets::fig4b());
    assert_eq!(r.partner_source(), "fig4b");
    assert_eq!(r.preset(), "fig3a");
    // the restored session starts its own history, and saves the same state again
    assert_eq!(r.history_state(), [false, false]);
    assert_eq!(r.save_state(), saved);
    // fixing the text gives the design typed
    r.set_field("cables[0].base[0]", "0.2").unwrap();
    assert_eq!(r.design().cables[0].base[0], 0.2);
}

#[test]
fn a_damaged_autosave_changes_nothing() {
    let mut s = fig3a();
    let before = s.save_state();
    let e = s.restore_state("{\"edit\": 3}").unwrap_err();
    assert!(e.to_string().starts_with("saved state: "), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&before).unwrap();
    v["edit"]["transmission"][0].as_array_mut().unwrap().pop();
    let e = s.restore_state(&v.to_string()).unwrap_err();
    assert!(e.to_string().contains("C matrix does not match"), "{e}");
    assert_eq!(s.save_state(), before);
}

#[test]
fn compare_and_swap_exchange_the_designs_and_their_sources() {
    let mut s = fig3a();
    assert!(s.slot(1).is_none());
    s.set_partner("fig4a").unwrap();
    assert!(s.comparing());
    let (a, b) = (s.primary().global, s.partner().unwrap().global);
    // Table 1: GDI 0.759 (Fig. 3a) and 0.684 (Fig. 4a)
    assert!((a.gdi.unwrap() - 0.759).abs() < 5e-4 && (b.gdi.unwrap() - 0.684).abs() < 5e-4);
    let sum = s.summary(0.0, 0.0);
    let ratio = sum.ratio.unwrap();
    assert_eq!(ratio.gdi, format!("{:.4}", a.gdi.unwrap() / b.gdi.unwrap()));
    assert_eq!(
        sum.partner_name.as_deref(),
        Some(presets::fig4a().name.as_str())
    );
    assert!(
        sum.status.contains("; compared with 10,201 poses"),
        "{}",
        sum.status
    );
    // M is normalised over both rows
    let m = s.primary().m_max.max(s.partner().unwrap().m_max);
    assert_eq!(s.norm(), m);
    assert_eq!(sum.m_max, format!("{m:.3}"));
    s.swap().unwrap();
    assert_eq!(s.design(), &presets::fig4a());
    assert_eq!(s.partner().unwrap().design, presets::fig3a());
    assert_eq!((s.preset(), s.partner_source()), ("fig4a", "fig3a"));
    assert_eq!(s.primary().global, b);
    // compare off: one row, M over its own map
    s.set_compare(false).unwrap();
    assert!(s.slot(1).is_none());
    assert_eq!(s.norm(), s.primary().m_max);
    assert!(s.summary(0.0, 0.0).ratio.is_none());
    // compare on again: the same partner
    s.set_compare(true).unwrap();
    assert_eq!(s.slot(1).unwrap().design, presets::fig3a());
}

#[test]
fn a_share_link_round_trips_the_whole_session() {
    let mut s = fig3a();
    s.set_field("cables[6].base[1]", "0.05").unwrap();
    s.set_partner("fig4b").unwrap();
    s.set_pose(0.3125, 0.625).unwrap();
    let link = s.share_link(Embed::default());
    let mut t = Session::new("fig4a").unwrap();
    let opened = t.open_link(&link).unwrap();
    assert_eq!(opened.maps, MapKind::ALL.to_vec());
    assert_eq!(opened.embed, Embed::default());
    assert_eq!(t.design(), s.design());
    assert_eq!(t.preset(), "", "an edited design is no preset");
    assert!(t.comparing());
    assert_eq!(
        t.partner_source(),
        "fig4b",
        "a preset partner travels by id"
    );
    assert_eq!(t.pose(), (0.3125, 0.625));
    assert_eq!(t.primary().global, s.primary().global);
    assert_eq!(t.share_link(Embed::default()), link);
    // a partner of its own travels whole; an unchanged preset is found again by its design
    let mut d = presets::fig4a();
    d.name = "mine".into();
    let mut u = Session::new("fig3b").unwrap();
    u.set_partner_json(&d.to_json()).unwrap();
    let embed = Embed {
        enabled: true,
        editors: false,
        editable: true,
    };
    let link = u.share_link(embed);
    let opened = t.open_link(&link).unwrap();
    assert_eq!(opened.embed, embed);
    assert_eq!(t.preset(), "fig3b");
    assert_eq!(t.partner().unwrap().design, d);
    assert_eq!(t.partner_source(), "");
    // without compare the link holds no partner
    u.set_compare(false).unwrap();
    t.open_link(&u.share_link(Embed::default())).unwrap();
    assert!(!t.comparing());
    // a bad link changes nothing
    let before = t.save_state();
    assert!(t.open_link("v1.AAAA").is_err());
    assert_eq!(t.save_state(), before);
}

#[test]
fn the_hover_readout_shows_the_cell_values_of_the_grid() {
    let mut s = fig3a();
    let robot = Robot::new(&presets::fig3a()).unwrap();
    let g = Grid::of(&robot);
    let (maps, _) = grid::evaluate(&robot, &g);
    let norm = maps.max(MapKind::StiffnessMagnitude);
    for (i, r) in [(50, 50), (10, 80), (95, 3)] {
        let (x, y) = (g.x_at(i), g.y_at(r));
        let text = s.hover(0, x, y);
        // the cell's centre, to the millimetre shown
        assert!(
            (after(&text, "x = ") - x).abs() <= 5e-4 && (after(&text, "y = ") - y).abs() <= 5e-4
        );
        // the values at the cell's centre from the per-pose path, three decimals shown; the
        // maps store f32 (relative error 6e-8), so the text is within half a unit of 1e-3
        let li = robot.indices_at(x, y, 0.0);
        let p = r * g.nx + i;
        for (key, want) in [
            ("1/κ(J) = ", li.dexterity),
            ("1/κ(K) = ", li.stiffness_index),
        ] {
            match want {
                Some(v) => assert!(
                    (after(&text, key) - v).abs() <= 5e-4 + 1e-6,
                    "{key} in {text}"
                ),
                None => assert!(text.contains(&format!("{key}undefined")), "{text}"),
            }
        }
        if let Some(m) = li.stiffness_magnitude {
            assert!(
                (after(&text, "M = ") - m).abs() <= 5e-4 + 1e-6 * m,
                "{text}"
            );
            let share = after(&text, "N/m (");
            assert!((share - m / norm).abs() <= 5e-4 + 1e-6, "{text}");
        }
        let wc = maps.wrench_closure[p] == 1;
        assert_eq!(li.wrench_closure, wc);
        assert_eq!(text.ends_with("· not wrench closure"), !wc, "{text}");
    }
    assert_eq!(s.hover(0, 5.0, 0.5), "", "outside the grid");
    assert_eq!(s.hover(1, 0.5, 0.5), "", "no second row without compare");
    s.set_partner("fig4a").unwrap();
    assert!(s.hover(0, 0.5, 0.5).starts_with("top: x = 0.500 m"));
    assert!(s.hover(1, 0.5, 0.5).starts_with("bottom: x = 0.500 m"));
}

#[test]
fn the_inspector_shows_the_lengths_matrices_and_indices_at_the_pose() {
    let mut s = fig3a();
    s.set_pose(0.25, 0.5).unwrap();
    let text = s.inspect();
    let d = presets::fig3a();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "pose x = 0.2500 m, y = 0.5000 m");
    // l_j = |a_j - p| by hand (eq. 1-2, point platform)
    let l: Vec<f64> = (d.cables.iter())
        .map(|c| (c.base[0] - 0.25).hypot(c.base[1] - 0.5))
        .collect();
    let shown = numbers(lines[1].split(':').nth(1).unwrap());
    assert_eq!(shown.len(), 8);
    for (a, b) in shown.iter().zip(&l) {
        assert!((a - b).abs() <= 5e-5, "{}", lines[1]);
    }
    // l_T = C l: actuator 1 drives cables 1-3, 2 drives 4-6, 3 drives 7-8
    let lt = numbers(lines[2].split(':').nth(1).unwrap());
    let want = [l[0] + l[1] + l[2], l[3] + l[4] + l[5], l[6] + l[7]];
    for (a, b) in lt.iter().zip(want) {
        assert!((a - b).abs() <= 5e-5, "{}", lines[2]);
    }
    assert_eq!(lines[3], "A = U Cᵀ, eq. 8 (2 x 3):");
    let a = Robot::new(&d).unwrap().analyse(0.25, 0.5, 0.0).unwrap();
    let row = numbers(lines[4]);
    assert_eq!(row.len(), 3);
    for (c, v) in row.iter().enumerate() {
        assert!((v - a.wrench_matrix[(0, c)]).abs() <= 5e-5, "{}", lines[4]);
    }
    let last = lines.last().unwrap();
    let k = a.indices.dexterity.unwrap();
    assert!((after(last, "1/κ(J) = ") - k).abs() <= 5e-5, "{last}");
    assert!(last.ends_with("wrench closure: yes"), "{last}");
}

#[test]
fn the_csv_holds_every_pose_and_averages_to_the_global_indices() {
    let mut s = Session::new("fig4a").unwrap();
    s.set_field("workspace.nx", "21").unwrap();
    s.set_field("workspace.ny", "11").unwrap();
    let csv = s.csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("x,y,dexterity,stiffness_index,stiffness_magnitude,wrench_closure")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 21 * 11);
    let g = s.primary().global;
    let wc: Vec<&Vec<&str>> = rows.iter().filter(|r| r[5] == "1").collect();
    assert_eq!(wc.len(), g.wrench_closure_poses);
    // GDI: the mean of 1/kappa(J) over the wrench-closure poses (eq. 12); the CSV holds the
    // f32 maps (relative error 6e-8 each), the global index sums the f64 values
    let mean: f64 = wc.iter().map(|r| r[2].parse::<f64>().unwrap()).sum::<f64>() / wc.len() as f64;
    assert!(
        (mean - g.gdi.unwrap()).abs() <= 1e-6,
        "{mean} vs {:?}",
        g.gdi
    );
    // the first line is the pose (x_min + dx / 2, y_min + dy / 2) of the grid
    let grid = s.primary().maps.grid;
    assert_eq!(rows[0][0].parse::<f64>().unwrap(), grid.x_at(0));
    assert_eq!(rows[21][1].parse::<f64>().unwrap(), grid.y_at(1));
}

#[test]
fn the_averaging_set_switches_both_rows_without_recomputing() {
    let mut s = fig3a();
    s.set_partner("fig4a").unwrap();
    s.set_average_over("grid".parse().unwrap());
    assert_eq!(s.average_over(), AverageOver::Grid);
    for (slot, d) in [
        (s.primary(), presets::fig3a()),
        (s.partner().unwrap(), presets::fig4a()),
    ] {
        let r = Robot::new(&d).unwrap();
        assert_eq!(
            slot.global,
            grid::global_indices(&r, &Grid::of(&r), AverageOver::Grid)
        );
    }
    assert!("all".parse::<AverageOver>().is_err());
}

#[test]
fn dragging_an_anchor_moves_the_cables_that_share_it_and_records_one_step() {
    let mut s = fig3a();
    // cables 1 and 2 share the anchor (0, d)
    assert_eq!(s.group_of(0), vec![0, 1]);
    s.take_redraw();
    s.grab(0);
    assert_eq!(s.take_redraw(), Redraw::Robot);
    assert_eq!(s.drag_to(0.10049, 0.9).unwrap(), vec![0, 1]);
    assert_eq!(s.take_redraw(), Redraw::All);
    s.drag_to(0.2004, 0.9).unwrap();
    assert!(s.release());
    assert!(!s.release());
    assert_eq!(s.design().cables[0].base, [0.2, 0.9], "to the millimetre");
    assert_eq!(s.design().cables[1].base, [0.2, 0.9]);
    assert!(s.undo().unwrap());
    assert_eq!(s.design(), &presets::fig3a(), "one drag, one undo");
    // the keyboard steps over the cables sharing an anchor, and nudges them together
    assert_eq!(s.select_anchor(1), Some(0));
    assert_eq!(s.select_anchor(1), Some(2));
    assert_eq!(s.nudge(0.0, -0.01).unwrap(), vec![2, 3]);
    assert_eq!(s.design().cables[3].base, [1.0, 0.99]);
}

#[test]
fn the_session_says_what_to_redraw() {
    let mut s = fig3a();
    assert_eq!(
        s.take_redraw(),
        Redraw::All,
        "a new session draws everything"
    );
    assert_eq!(s.take_redraw(), Redraw::None);
    s.set_field("cables[0].base[0]", "0.0").unwrap();
    assert_eq!(
        s.take_redraw(),
        Redraw::Robot,
        "the same design: only the robot view"
    );
    s.set_field("cables[0].base[0]", "0.05").unwrap();
    assert_eq!(s.take_redraw(), Redraw::All);
    s.set_field("cables[0].base[0]", "x").unwrap_err();
    assert_eq!(
        s.take_redraw(),
        Redraw::None,
        "an invalid edit keeps the maps"
    );
    s.set_average_over(AverageOver::Grid);
    assert_eq!(s.take_redraw(), Redraw::None);
    let g1 = s.primary().generation;
    s.load_preset("fig4b").unwrap();
    assert!(s.primary().generation > g1, "new maps, a new generation");
}

#[test]
fn the_page_titles_come_from_the_map_kinds() {
    assert_eq!(
        panel::title(MapKind::StiffnessMagnitude),
        "Stiffness magnitude M / max M"
    );
    assert_eq!(panel::title(MapKind::Dexterity), MapKind::Dexterity.title());
    // 1 m x 1 m workspace in a 400 px box: the plot is square, the canvas 400 px wide
    let g = Grid::of(&Robot::new(&presets::fig3a()).unwrap());
    let (w, h) = panel::size(400.0, &g, None).unwrap();
    assert_eq!(w, 400.0);
    assert_eq!(h, 400.0 - 54.0 - 62.0 + 30.0 + 40.0);
    // at most 200 px tall: as wide as a square plot 130 px high needs
    assert_eq!(
        panel::size(400.0, &g, Some(200.0)).unwrap(),
        (130.0 + 54.0 + 62.0, 200.0)
    );
    assert!(panel::size(10.0, &g, None).is_none());
}

#[test]
fn an_explore_run_is_counted_and_timed_before_it_starts() {
    let d = presets::fig4a();
    let run = ExploreRun::new(&d, 2, 16, false).unwrap();
    // S(3, 2) = 3 ways to put three cables on two actuators
    assert_eq!(run.count(), 3);
    let ex = run.explorer().unwrap();
    let s = Sample::measure(&ex, cdpr::session::system_clock, 0.0);
    // one untimed, then at least one timed
    assert!(s.candidates >= 1 && s.candidates <= 2, "{s:?}");
    let all = Sample::measure(&ex, cdpr::session::system_clock, 1e9);
    assert_eq!(
        all.candidates, 2,
        "a large budget times the whole enumeration but the untimed first"
    );
    // 50 ms for 10 candidates: 1000 candidates on 2 workers take 2.5 s
    let s = Sample {
        candidates: 10,
        ms: 50.0,
    };
    assert!((s.estimate_seconds(1000, 2) - 2.5).abs() < 1e-12);
    assert_eq!(
        Sample {
            candidates: 0,
            ms: 0.0
        }
        .estimate_seconds(10, 1),
        0.0
    );
}

#[test]
fn an_explore_run_takes_a_workers_json_and_gives_a_candidates_design_file() {
    let d = presets::fig4a();
    let mut run = ExploreRun::new(&d, 2, 16, false).unwrap();
    let ex = run.explorer().unwrap();
    // what a worker sends: the candidates of the range, clipped to the enumeration's 3
    let text = cdpr::session::evaluate_json(&ex, 1.0, 10.0).unwrap();
    let list = ex.evaluate_range(1..3);
    assert_eq!(text, serde_json::to_string(&list).unwrap());
    assert_eq!(run.push_json(&text).unwrap(), 2);
    assert_eq!(run.push_json("[]").unwrap(), 2);
    let e = run.push_json("[{\"index\": ").unwrap_err().to_string();
    assert!(e.contains("a chunk from the worker is damaged"), "{e}");
    for bad in [-1.0, 0.5, f64::NAN] {
        let e = cdpr::session::evaluate_json(&ex, bad, 3.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("start") && e.contains("is not a candidate number"),
            "{e}"
        );
    }
    // candidate 2's design file: run.design's, on the design's own grid
    let json = run.design_json(2.0).unwrap();
    assert_eq!(json, run.design(2).unwrap().to_json());
    assert_eq!(Design::from_json(&json).unwrap().workspace, d.workspace);
    assert!(
        run.design_json(3.0).is_err(),
        "there are 3 candidates, from 0"
    );
    assert!(run.design_json(1.5).is_err());
}

/// The unit square with a point platform at its centre, one cable per actuator, bounds
/// [5, 50] N, a weight of 49.05 N and a tolerance of 2 N each way (src/statics.rs works its
/// centre by hand).
const SQUARE_FORCES: &str = r#"{"name": "square with a load", "platform": "point",
    "cables": [{"base": [0, 0]}, {"base": [1, 0]}, {"base": [1, 1]}, {"base": [0, 1]}],
    "transmission": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
    "workspace": {"x": [0.1, 0.9], "y": [0.1, 0.9], "nx": 9, "ny": 9},
    "forces": {"tension": {"min": 5, "max": 50}, "load": {"force": [0, -49.05]},
               "tolerance": {"force": [2, 2]}}}"#;

/// A rigid platform with every optional field: layers, an orientation range, L, per-actuator
/// bounds, a load acting off the reference point with a moment, and a moment tolerance.
const RIGID_ALL_FIELDS: &str = r#"{"name": "every field", "platform": "rigid",
    "cables": [{"base": [0, 0], "platform": [-0.1, -0.1]},
               {"base": [1, 0], "platform": [0.1, -0.1], "layer": 1},
               {"base": [1, 1], "platform": [0.1, 0.1]},
               {"base": [0, 1], "platform": [-0.1, 0.1], "layer": 2}],
    "transmission": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
    "axial_stiffness": [1000, 2000, 3000, 4000],
    "workspace": {"x": [0.3, 0.7], "y": [0.3, 0.7], "nx": 5, "ny": 5, "phi": 0.1,
                  "phi_range": [-0.2, 0.2], "nphi": 3},
    "characteristic_length": 0.15,
    "forces": {"tension": {"min": [1, 2, 3, 4], "max": 60},
               "load": {"force": [1, -20], "at": [0.02, -0.01], "moment": 0.3},
               "tolerance": {"force": [0.5, 1], "moment": 0.05}}}"#;

#[test]
fn every_design_field_survives_an_import_and_an_edit() {
    let mut s = fig3a();
    s.import_json(RIGID_ALL_FIELDS).unwrap();
    let original = Design::from_json(RIGID_ALL_FIELDS).unwrap();
    assert_eq!(s.design(), &original);
    s.set_field("cables[0].base[0]", "0.01").unwrap();
    s.checkpoint();
    let mut want = original.clone();
    want.cables[0].base[0] = 0.01;
    // layers, phi_range, nphi, L and the whole forces section are kept, not only carried
    assert_eq!(s.design(), &want);
    // the autosave and the share link keep them too
    let mut t = fig3a();
    t.restore_state(&s.save_state()).unwrap();
    assert_eq!(t.design(), &want);
    let mut u = fig3a();
    u.open_link(&s.share_link(Embed::default())).unwrap();
    assert_eq!(u.design(), &want);
    assert!(s.share_link(Embed::default()).starts_with("v2."));
    // and an edit of the edit state gives the same design back
    assert_eq!(cdpr::session::Edit::of(&want).design().unwrap(), want);
}

#[test]
fn the_forces_fields_are_edited_as_text_and_marked_with_the_cores_message() {
    let mut s = fig3a();
    s.import_json(SQUARE_FORCES).unwrap();
    let problem = |s: &mut Session, field: &str, text: &str| {
        let e = s.set_field(field, text).unwrap_err();
        let p: Vec<Problem> = e.problems().iter().map(Problem::from).collect();
        assert_eq!(p.len(), 1, "{p:?}");
        (p[0].field.clone(), p[0].message.clone())
    };
    let (f, m) = problem(&mut s, "forces.tension.max", "lots");
    assert_eq!(f, "forces.tension.max");
    assert!(
        m.contains("\"lots\" is not a number") && m.contains("newtons"),
        "{m}"
    );
    assert_eq!(s.edit().forces.max, vec!["lots"; 4], "kept as typed");
    assert_eq!(
        s.design().forces.as_ref().unwrap().tension.max,
        cdpr::design::PerActuator::Uniform(50.0)
    );
    // the core's check: max not above min
    let (f, m) = problem(&mut s, "forces.tension.max", "4");
    assert_eq!(f, "forces.tension.max");
    assert!(m.contains("max 4 N is not above min 5 N"), "{m}");
    s.set_field("forces.tension.max", "60").unwrap();
    // per actuator: a negative bound names its entry
    s.set_field("forces.tension.per_actuator", "true").unwrap();
    let (f, m) = problem(&mut s, "forces.tension.min[2]", "-1");
    assert_eq!(f, "forces.tension.min[2]");
    assert!(m.contains("-1"), "{m}");
    s.set_field("forces.tension.min[2]", "7").unwrap();
    let t = &s.design().forces.as_ref().unwrap().tension;
    assert_eq!(
        t.min,
        cdpr::design::PerActuator::List(vec![5.0, 5.0, 7.0, 5.0])
    );
    // equal entries are one number, as the design file allows
    assert_eq!(t.max, cdpr::design::PerActuator::Uniform(60.0));
    // a negative tolerance, a huge force
    let (f, _) = problem(&mut s, "forces.tolerance.force[1]", "-2");
    assert_eq!(f, "forces.tolerance.force[1]");
    s.set_field("forces.tolerance.force[1]", "2").unwrap();
    let (f, _) = problem(&mut s, "forces.load.force[0]", "1e300");
    assert_eq!(f, "forces.load.force[0]");
    s.set_field("forces.load.force[0]", "0").unwrap();
    // the payload shortcut fills the weight; a bad mass is marked at the shortcut
    s.set_field("forces.payload", "2").unwrap();
    assert_eq!(
        s.design().forces.as_ref().unwrap().load.force,
        [0.0, -19.62]
    );
    let (f, m) = problem(&mut s, "forces.payload", "two");
    assert_eq!(f, "forces.payload");
    assert!(m.contains("kilograms"), "{m}");
    s.set_field("forces.payload", "5").unwrap();
    assert_eq!(s.edit().forces.force, ["0", "-49.05"]);
    // at and moment are a rigid platform's: on a point platform they are kept, not sent
    s.set_field("forces.load.at[0]", "0.1").unwrap();
    s.set_field("forces.load.moment", "1").unwrap();
    assert_eq!(s.design().forces.as_ref().unwrap().load.at, None);
    assert_eq!(s.design().forces.as_ref().unwrap().load.moment, None);
    assert!(
        s.set_field("forces.load.shear", "1")
            .is_err_and(|e| e.is_internal()),
        "an unknown field: the page's fault"
    );
    assert!(
        s.set_field("forces.tension.min[9]", "1").is_err(),
        "no actuator 10"
    );
}

#[test]
fn forces_off_is_the_design_without_its_section_and_undo_brings_it_back() {
    let mut s = fig3a();
    s.import_json(SQUARE_FORCES).unwrap();
    let with = s.design().clone();
    assert!(s.forces().on());
    s.set_forces(false).unwrap();
    assert!(!s.forces().on());
    let mut without = with.clone();
    without.forces = None;
    assert_eq!(s.design(), &without);
    assert!(s.forces().at_pose().is_none());
    assert_eq!(s.forces().text(), "");
    assert!(s.undo().unwrap());
    assert_eq!(s.design(), &with);
    assert!(s.redo().unwrap());
    assert_eq!(s.design(), &without);
    // switching on again brings the values typed before
    s.set_forces(true).unwrap();
    assert_eq!(s.design(), &with);
    // a preset without forces switched on gets default bounds, one per actuator
    let mut p = fig3a();
    p.set_forces(true).unwrap();
    let f = p.design().forces.clone().unwrap();
    assert_eq!(f.tension.min.values(4), vec![5.0; 4]);
    assert_eq!(p.edit().forces.min.len(), presets::fig3a().actuator_count());
    // adding and removing an actuator keeps one bound per actuator
    p.set_field("forces.tension.per_actuator", "true").unwrap();
    p.add_actuator().unwrap_err(); // it drives no cable yet: kept as typed
    assert_eq!(p.edit().forces.min.len(), p.edit().transmission.len());
    let last = p.edit().transmission.len() - 1;
    p.remove_actuator(last).unwrap();
    assert_eq!(p.edit().forces.max.len(), p.edit().transmission.len());
}

#[test]
fn the_forces_at_the_pose_of_the_square_are_the_hand_values() {
    let mut s = fig3a();
    s.import_json(SQUARE_FORCES).unwrap();
    s.set_pose(0.5, 0.5).unwrap();
    let v = s.forces().at_pose().unwrap();
    let r2 = std::f64::consts::SQRT_2;
    // W is the square of half-diagonal 45 N about A mid = 0 (see src/statics.rs)
    let margin = 45.0 - 53.05 / r2;
    assert!((v.forces.capacity_margin.unwrap() - margin).abs() < 1e-12);
    let b = 5.0 + 49.05 / r2;
    let t = v.forces.tensions.clone().unwrap();
    for (got, want) in t.iter().zip([5.0, 5.0, b, b]) {
        assert!((got - want).abs() < 1e-12, "{t:?}");
    }
    // W's vertices: A mid +- 45 sqrt(2) along the axes (the diagonals' sums), 4 of them
    assert_eq!(v.wrench_set.len(), 4);
    for p in &v.wrench_set {
        let r = p[0].hypot(p[1]);
        assert!((r - 45.0 * r2).abs() < 1e-9, "{p:?}");
    }
    // m = n + 2: the tension polygon, the chosen point inside it
    let (poly, z) = v.tension_polygon.clone().unwrap();
    assert!(poly.len() >= 3 && z.is_some());
    let text = s.forces().text();
    assert!(
        text.starts_with("wrench-feasible: capacity margin"),
        "{text}"
    );
    assert!(
        text.contains(&format!("τ3 = {b:.3} N in [5, 50]")),
        "{text}"
    );
    // 100 kg cannot be held: said plainly
    s.set_field("forces.payload", "100").unwrap();
    let text = s.forces().text();
    assert!(
        text.contains("NOT wrench-feasible") && text.contains("infeasible"),
        "{text}"
    );
}

#[test]
fn the_force_maps_reach_the_table_the_hover_the_csv_and_the_figure() {
    let mut s = Session::new("payload3b").unwrap();
    let robot = Robot::new(s.design()).unwrap();
    let (maps, acc) = grid::evaluate(&robot, &Grid::of(&robot));
    let g = acc.global(AverageOver::Wcw);
    let wfw = g.wfw.unwrap();
    assert!(
        wfw > 0.1 && wfw < 0.95,
        "payload3b holds its load on part of the grid: {wfw}"
    );
    let sum = s.summary(0.0, 0.0);
    assert_eq!(sum.global.wfw, format!("{wfw:.4}"));
    assert_eq!(sum.global.capacity, format!("{:.4}", g.capacity.unwrap()));
    // the CSV: two more columns; the share of 1s is the WFW ratio, the mean margin over them
    // the capacity
    let csv = s.csv();
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .ends_with(",wrench_closure,wrench_feasible,capacity_margin")
    );
    let (mut n, mut feasible, mut sum_margin) = (0usize, 0usize, 0.0f64);
    for l in lines {
        let cells: Vec<&str> = l.split(',').collect();
        assert_eq!(cells.len(), 8, "{l}");
        n += 1;
        if cells[6] == "1" {
            feasible += 1;
            sum_margin += cells[7].parse::<f64>().unwrap();
            assert!(cells[7].parse::<f64>().unwrap() >= 0.0, "{l}");
        }
    }
    assert_eq!(n, maps.grid.poses());
    assert_eq!(feasible as f64 / n as f64, wfw);
    // the CSV prints the f32 margins: their mean agrees to f32 precision (relative 1e-6)
    let mean = sum_margin / feasible as f64;
    assert!(
        (mean - g.capacity.unwrap()).abs() < 1e-5 * mean.abs().max(1.0),
        "{mean}"
    );
    // the hover says whether the cell is wrench-feasible and its margin
    let (x, y) = (maps.grid.x_at(0), maps.grid.y_at(0));
    let h = s.hover(0, x, y);
    let want = if maps.wrench_feasible[0] == 1 {
        " · wrench-feasible"
    } else {
        " · NOT wrench-feasible"
    };
    assert!(h.contains(want), "{h}");
    assert!(
        h.contains(&format!("capacity margin {:.3} N", maps.capacity_margin[0])),
        "{h}"
    );
    // the figure has a row of the two force maps under the four
    let svg = s.figure_svg();
    assert!(svg.contains("Wrench-feasible workspace") && svg.contains("Capacity margin s"));
    assert!(svg.contains("Dexterity"));
    assert_eq!(svg.matches("<image").count(), 6);
    let height: u32 = svg
        .split("height=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        height > 2 * 380,
        "the four maps' figure and the force row under it: {height}"
    );
    // exactly the figure's own height and the force row's 380 px (the sizes the drawings
    // return, not read back out of the SVG)
    let p = s.primary();
    let four = cdpr::render::figure::figure(&p.design, &p.maps, &p.global);
    assert_eq!(height, four.height + 380);
    // without forces: the page's texts as before
    s.set_forces(false).unwrap();
    assert!(s.csv().lines().next().unwrap().ends_with(",wrench_closure"));
    assert_eq!(s.summary(0.0, 0.0).global.wfw, "—");
    assert_eq!(s.figure_svg().matches("<image").count(), 4);
    // compare mode: both rows, and the ratios
    let mut c = Session::new("payload3b").unwrap();
    c.set_partner("rigid8p-load").unwrap();
    let sum = c.summary(0.0, 0.0);
    let (a, b) = (
        c.primary().global.wfw.unwrap(),
        c.partner().unwrap().global.wfw.unwrap(),
    );
    assert_eq!(sum.ratio.unwrap().wfw, format!("{:.4}", a / b));
    assert_eq!(c.figure_svg().matches("<image").count(), 12);
}

// ------------------------------------------------------------ the page's workers

use cdpr::session::workers::{self, Band};

#[test]
fn the_bands_tile_the_rows_in_order_with_sizes_one_apart() {
    for (ny, n) in [
        (101, 2),
        (512, 2),
        (7, 3),
        (3, 8),
        (1, 4),
        (256, 16),
        (10, 0),
    ] {
        let b = workers::split(ny, n);
        assert_eq!(b.len(), n.clamp(1, 16).min(ny), "ny {ny}, n {n}");
        assert_eq!(b[0].start, 0);
        assert_eq!(b.last().unwrap().end, ny);
        for w in b.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
        let sizes: Vec<usize> = b.iter().map(|r| r.len()).collect();
        let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
        assert!(hi - lo <= 1 && *lo > 0, "{sizes:?}");
    }
    assert!(workers::split(0, 2).is_empty());
}

fn bands_of(robot: &Robot, n: usize) -> Vec<Band> {
    let ny = Grid::of(robot).ny;
    let mut b: Vec<Band> = (workers::split(ny, n).into_iter())
        .map(|rows| workers::evaluate_band(robot, rows))
        .collect();
    b.reverse(); // they come back in any order
    b
}

/// Maps from bands are one pass's, bit for bit; the counts are exact; the sums, merged band by
/// band in row order, are one pass's to a relative 1e-12 (each of the n <= 10^6 additions
/// rounds by at most 2^-53 relative to a partial sum of positive terms, so any two orders
/// differ by at most n 2^-53 ~ 1e-10 relative, and in practice by a few ulps), and the page
/// prints the same four decimals.
#[test]
fn maps_from_bands_equal_one_pass_bit_for_bit_and_the_printed_globals_too() {
    for p in presets::all() {
        let mut d = p.design.clone();
        // smaller for the force presets (a tension QP per pose)
        let n = if d.forces.is_some() { 40 } else { 160 };
        (d.workspace.nx, d.workspace.ny) = (n, n - 30);
        let robot = Robot::new(&d).unwrap();
        let g = Grid::of(&robot);
        let (want, acc1) = grid::evaluate(&robot, &g);
        for n in [1, 2, 3, 4, 7] {
            let (maps, acc) = workers::assemble(g, bands_of(&robot, n)).unwrap();
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for (a, b) in [
                (&maps.dexterity, &want.dexterity),
                (&maps.stiffness_index, &want.stiffness_index),
                (&maps.stiffness_magnitude, &want.stiffness_magnitude),
            ] {
                assert_eq!(bits(a), bits(b), "{} in {n} bands", p.id);
            }
            assert_eq!(maps.wrench_closure, want.wrench_closure);
            assert_eq!(bits(&maps.capacity_margin), bits(&want.capacity_margin));
            assert_eq!(maps.wrench_feasible, want.wrench_feasible);
            let (f, f1) = (acc.forces, acc1.forces);
            assert_eq!((f.poses, f.feasible), (f1.poses, f1.feasible), "{}", p.id);
            let rel = (f.margin_sum - f1.margin_sum).abs() / f1.margin_sum.abs().max(1e-300);
            assert!(rel <= 1e-12, "{} margins in {n} bands: {rel:e}", p.id);
            if n == 1 {
                assert_eq!(acc, acc1, "one band is one pass");
            }
            // the rows' sums merged in row order: one pass's bits in any number of bands
            assert_eq!(
                acc, acc1,
                "{} in {n} bands: the sums are not one pass's",
                p.id
            );
            for (s, t) in [(acc.grid, acc1.grid), (acc.wcw, acc1.wcw)] {
                assert_eq!((s.poses, s.defined), (t.poses, t.defined));
                for q in 0..3 {
                    let rel = (s.sum[q] - t.sum[q]).abs() / t.sum[q].abs().max(1e-300);
                    assert!(rel <= 1e-12, "{} sum {q} in {n} bands: {rel:e}", p.id);
                }
            }
            for over in [AverageOver::Wcw, AverageOver::Grid] {
                let (a, b) = (acc.global(over), acc1.global(over));
                assert_eq!(
                    cdpr::report::GlobalView::of(&a),
                    cdpr::report::GlobalView::of(&b)
                );
            }
        }
    }
}

#[test]
fn a_band_s_sums_travel_as_numbers_and_back() {
    let robot = Robot::new(&presets::get("rigid8p").unwrap()).unwrap();
    let b = workers::evaluate_band(&robot, 10..30);
    assert_eq!(Band::sums_from(&b.sums()).unwrap(), b.acc);
    assert!(Band::sums_from(&b.sums()[..13]).is_err());
    let mut v = b.sums();
    v[0] = 1.5;
    assert!(Band::sums_from(&v).is_err());
    // the three arrays a worker posts, with forces (4 f32 and 2 u8 maps) and without (3, 1)
    for id in ["rigid8p", "payload3b"] {
        let robot = Robot::new(&presets::get(id).unwrap()).unwrap();
        let b = workers::evaluate_band(&robot, 5..9);
        let (f, u, sums) = b.pack();
        let maps = if robot.forces().is_some() { 2 } else { 1 };
        assert_eq!(u.len(), maps * 4 * Grid::of(&robot).nx, "{id}");
        assert_eq!(f.len(), (maps + 2) * 4 * Grid::of(&robot).nx, "{id}");
        let back = Band::unpack(&Grid::of(&robot), 5..9, &f, &u, &sums).unwrap();
        // every map back in its field, as bits (NaN != NaN: undefined cells and margins)
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let f32s = |b: &Band| {
            let m = &b.maps;
            let m3 = [&m.dexterity, &m.stiffness_index, &m.stiffness_magnitude];
            (m3.map(|v| bits(v)), bits(&m.capacity_margin))
        };
        assert_eq!(f32s(&back), f32s(&b), "{id}");
        assert_eq!(back.maps.wrench_closure, b.maps.wrench_closure, "{id}");
        assert_eq!(back.maps.wrench_feasible, b.maps.wrench_feasible, "{id}");
        assert_eq!(
            back.maps.grid, b.maps.grid,
            "{id}: the band's own rows of the grid"
        );
        // rows that are not the grid's
        let g = Grid::of(&robot);
        assert!(
            Band::unpack(&g, g.ny..g.ny + 4, &f, &u, &sums).is_err(),
            "{id}"
        );
        assert_eq!((back.rows, back.acc), (b.rows, b.acc), "{id}");
        assert!(
            Band::unpack(&Grid::of(&robot), 5..9, &f[1..], &u, &sums).is_err(),
            "{id}"
        );
        assert!(
            Band::unpack(&Grid::of(&robot), 5..9, &f, &u[1..], &sums).is_err(),
            "{id}"
        );
    }
}

/// The page's flow with workers: an edit leaves the maps pending, one job goes out at a time
/// (a band for this thread, one per worker), newer edits wait (the latest only), and the maps
/// that come back are the one-thread maps.
#[test]
fn with_workers_edits_wait_for_the_job_out_and_the_latest_wins() {
    let mut s = untimed("fig3a");
    s.workers().set_count(1).unwrap();
    assert_eq!(s.workers().count(), 1);
    assert!(s.workers().take_job().is_none(), "nothing pending");
    let before = s.primary().maps.clone();
    s.set_field("cables[0].base[0]", "0.1").unwrap();
    assert_eq!(s.primary().maps, before, "the maps wait for the workers");
    let job = s.workers().take_job().expect("a job");
    assert_eq!(job.bands, vec![[0, 51], [51, 101]]);
    assert!(s.workers().take_job().is_none(), "one job out at a time");
    s.set_field("cables[0].base[0]", "0.12").unwrap();
    s.set_field("cables[0].base[0]", "0.14").unwrap();
    assert!(s.workers().take_job().is_none());
    let run = |job: &workers::Job| {
        let r = Robot::new(&Design::from_json(&job.design).unwrap()).unwrap();
        let b = job
            .bands
            .iter()
            .map(|&[a, e]| workers::evaluate_band(&r, a..e));
        b.collect::<Vec<_>>()
    };
    assert!(
        s.workers()
            .finish_job(job.generation + 1, run(&job), 1.0)
            .is_err()
    );
    // the wrong job is dropped; the latest pending design goes out next
    let job = s.workers().take_job().expect("the latest edit");
    assert!(job.design.contains("0.14"));
    s.take_redraw();
    s.workers()
        .finish_job(job.generation, run(&job), 3.0)
        .unwrap();
    assert_eq!(s.take_redraw(), Redraw::All);
    assert!(s.workers().take_job().is_none());
    let mut t = fig3a();
    t.set_field("cables[0].base[0]", "0.14").unwrap();
    assert_eq!(s.primary().maps, t.primary().maps);
    assert_eq!(s.summary(1.0, 2.0).global, t.summary(1.0, 2.0).global);
    assert!(
        s.summary(1.0, 2.0)
            .status
            .contains("(maps by this thread and 1 worker)")
    );
    assert!(
        t.summary(1.0, 2.0)
            .status
            .contains("drawn in 1.0 ms (maps on one thread)")
    );
    // bands that do not tile the grid are refused
    s.set_field("cables[0].base[0]", "0.2").unwrap();
    let job = s.workers().take_job().unwrap();
    let mut b = run(&job);
    b.pop();
    // a fault of the program (the page's workers), never the user's: its own kind, whose
    // message asks for a report and names no field to change
    let e = s.workers().finish_job(job.generation, b, 1.0).unwrap_err();
    assert!(e.is_internal() && e.field_name().is_none(), "{e:?}");
    assert!(
        e.to_string().starts_with("internal fault of cdpr")
            && e.to_string().contains("please report it")
            && e.to_string().contains("do not cover the grid"),
        "{e}"
    );
    // back to one thread: the pending design is computed at once
    s.set_field("cables[0].base[0]", "0.22").unwrap();
    s.workers().set_count(0).unwrap();
    t.set_field("cables[0].base[0]", "0.22").unwrap();
    assert_eq!(s.primary().maps, t.primary().maps);
    assert_eq!(s.primary().global, t.primary().global);
}

/// This thread's band (`run_band`) and two workers' bands (`put_band`) make the one-thread
/// maps; a band run for a job that is not out, or after the design changed, is dropped.
#[test]
fn this_thread_computes_the_first_band_while_the_workers_compute_theirs() {
    let mut s = untimed("rigid8p");
    s.workers().set_count(2).unwrap();
    s.workers().run_band(1, 0, 10); // no job out: nothing kept
    s.set_field("cables[0].base[0]", "0.05").unwrap();
    let job = s.workers().take_job().unwrap();
    assert_eq!(job.bands, vec![[0, 34], [34, 67], [67, 101]]);
    // the maps shown are still this thread's
    assert!(s.summary(0.0, 0.0).status.contains("(maps on one thread)"));
    let r = Robot::new(&Design::from_json(&job.design).unwrap()).unwrap();
    s.workers().run_band(job.generation, 0, 34);
    for &[a, e] in &job.bands[1..] {
        s.workers()
            .put_band(job.generation, workers::evaluate_band(&r, a..e));
    }
    s.workers().finish_bands(job.generation, 1.0).unwrap();
    assert!(
        s.summary(0.0, 0.0)
            .status
            .contains("(maps by this thread and 2 workers)")
    );
    let mut t = Session::new("rigid8p").unwrap();
    t.set_field("cables[0].base[0]", "0.05").unwrap();
    assert_eq!(s.primary().maps, t.primary().maps);
    assert_eq!(s.summary(0.0, 0.0).global, t.summary(0.0, 0.0).global);
    // an edit between the job and this thread's band: the band is not computed for it
    s.set_field("cables[0].base[0]", "0.07").unwrap();
    let job = s.workers().take_job().unwrap();
    s.set_field("cables[0].base[0]", "0.09").unwrap();
    s.workers().run_band(job.generation, 0, 34);
    for &[a, e] in &job.bands[1..] {
        s.workers()
            .put_band(job.generation, workers::evaluate_band(&r, a..e));
    }
    assert!(
        s.workers().finish_bands(job.generation, 1.0).is_err(),
        "two bands do not cover the grid"
    );
}

// ------------------------------------------------------------ issue 10: the page's rigid maps

/// rigid4x on a small grid (the preset's phi_range [-0.5, 0.5], nphi 21).
fn rigid4x_small() -> Session {
    let mut s = Session::new("rigid4x").unwrap();
    s.set_field("workspace.nx", "31").unwrap();
    s.set_field("workspace.ny", "23").unwrap();
    s
}

#[test]
fn the_slots_orientation_fraction_is_orientation_evaluate_and_its_ratios_are_in_the_table() {
    use cdpr::orientation;
    let s = rigid4x_small();
    let p = s.primary();
    let phis = p
        .design
        .workspace
        .phi_samples()
        .expect("rigid4x has a phi range");
    assert_eq!(phis.len(), 21);
    let (om, counts) = orientation::evaluate(&p.robot, &Grid::of(&p.robot), &phis);
    let o = p
        .rigid
        .orientation
        .as_ref()
        .expect("the slot has the orientation maps");
    // the same kernel on the same poses: the same bits
    assert_eq!(o.fraction, om.fraction());
    let g = counts.global();
    assert_eq!((o.total, o.maximal), (g.total, g.maximal));
    // an independent count: the single-phi wrench-closure map at each sample
    let (mut every, mut some) = (0usize, 0usize);
    let maps: Vec<_> = (phis.iter())
        .map(|&phi| {
            grid::evaluate(&p.robot, &Grid { phi, ..p.maps.grid })
                .0
                .wrench_closure
        })
        .collect();
    for k in 0..p.maps.grid.poses() {
        let n = maps.iter().filter(|m| m[k] == 1).count();
        every += (n == phis.len()) as usize;
        some += (n > 0) as usize;
        assert_eq!(o.fraction[k], (n as f64 / 21.0) as f32, "pose {k}");
    }
    let poses = p.maps.grid.poses() as f64;
    assert_eq!(o.total, every as f64 / poses);
    assert_eq!(o.maximal, some as f64 / poses);
    // a test that can fail: the range gives a strict band between total and maximal
    assert!(o.total < o.maximal, "{} {}", o.total, o.maximal);
    let sum = s.summary(0.0, 0.0);
    assert_eq!(sum.global.orientation_total, format!("{:.4}", g.total));
    assert_eq!(sum.global.orientation_maximal, format!("{:.4}", g.maximal));
    // the boundaries: the total workspace's and the maximal one's, different
    assert!(!o.maximal_segments.is_empty());
    assert_ne!(o.total_segments, o.maximal_segments);
}

#[test]
fn the_slots_interference_map_is_interference_map_and_usable_is_within_both() {
    use cdpr::interference::{Interference, interference_map};
    use cdpr::render::contour::usable_boundary;
    let s = rigid4x_small();
    let p = s.primary();
    let f = Interference::new(&p.design).unwrap();
    let (free, count) = interference_map(&f, &p.maps.grid);
    assert_eq!(p.rigid.interference_free, free);
    assert_eq!(p.rigid.free, count);
    // an independent count, pose by pose through the per-pose test
    let g = p.maps.grid;
    let n = (0..g.ny)
        .flat_map(|r| (0..g.nx).map(move |i| (i, r)))
        .filter(|&(i, r)| f.free_at(g.x_at(i), g.y_at(r), g.phi))
        .count();
    assert_eq!(count.free, n);
    let sum = s.summary(0.0, 0.0);
    assert_eq!(
        sum.global.interference_free,
        format!("{:.4}", count.ratio())
    );
    assert_eq!(
        p.rigid.usable_segments,
        usable_boundary(&p.maps.wrench_closure, &free, &g)
    );
    // a point design has neither map (see RigidMaps: rigid designs only), and "—"
    let q = fig3a();
    assert!(q.primary().rigid.interference_free.is_empty());
    assert!(q.primary().rigid.orientation.is_none());
    assert_eq!(q.summary(0.0, 0.0).global.interference_free, "—");
    assert_eq!(q.summary(0.0, 0.0).global.orientation_total, "—");
}

#[test]
fn the_csv_has_the_interference_and_orientation_columns_and_the_hover_reads_them() {
    let mut s = rigid4x_small();
    let csv = s.csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "x,y,dexterity,stiffness_index,stiffness_magnitude,wrench_closure,interference_free,orientation_fraction"
        )
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let p = s.primary();
    let o = p.rigid.orientation.as_ref().unwrap();
    assert_eq!(rows.len(), p.maps.grid.poses());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 8);
        assert_eq!(r[6], p.rigid.interference_free[k].to_string(), "pose {k}");
        assert_eq!(r[7].parse::<f32>().unwrap(), o.fraction[k], "pose {k}");
    }
    // the hover at the centre of cell (3, 5) reads both
    let g = p.maps.grid;
    let k = 5 * g.nx + 3;
    let h = s.hover(0, g.x_at(3), g.y_at(5));
    assert!(
        (after(&h, "orientation fraction ") - f64::from(o.fraction[k])).abs() <= 5e-4,
        "{h}"
    );
    let word = match p.rigid.interference_free[k] {
        1 => "interference-free",
        _ => "cables interfere",
    };
    assert!(h.contains(word), "{h}");
    // without a phi range: no orientation column; a point design: neither
    // (the two first edits leave a half-given range: not valid yet, the maps wait)
    let _ = s.set_field("workspace.nphi", "");
    let _ = s.set_field("workspace.phi_range[0]", "");
    s.set_field("workspace.phi_range[1]", "").unwrap();
    assert!(
        s.primary().design.workspace.phi_range.is_none(),
        "{:?}",
        s.problems()
    );
    let head = s.csv().lines().next().unwrap().to_string();
    assert!(
        head.ends_with(",wrench_closure,interference_free"),
        "{head}"
    );
    assert!(
        fig3a()
            .csv()
            .lines()
            .next()
            .unwrap()
            .ends_with(",wrench_closure")
    );
}

#[test]
fn compare_mode_gives_the_ratio_of_the_orientation_and_interference_ratios() {
    let mut s = rigid4x_small();
    s.set_compare(true).unwrap();
    s.set_partner("rigid4x").unwrap();
    let sum = s.summary(0.0, 0.0);
    let q = s.partner().unwrap();
    let (a, b) = (s.primary(), q);
    let (oa, ob) = (
        a.rigid.orientation.as_ref().unwrap(),
        b.rigid.orientation.as_ref().unwrap(),
    );
    let r = sum.ratio.as_ref().unwrap();
    assert_eq!(r.orientation_total, format!("{:.4}", oa.total / ob.total));
    assert_eq!(
        r.orientation_maximal,
        format!("{:.4}", oa.maximal / ob.maximal)
    );
    let fr = a.rigid.free.ratio() / b.rigid.free.ratio();
    assert_eq!(r.interference_free, format!("{fr:.4}"));
    // the partner is the preset's own 101 x 101 grid: a different ratio than 1 is possible,
    // and the partner row shows its own values
    assert_eq!(
        sum.partner.as_ref().unwrap().orientation_total,
        format!("{:.4}", ob.total)
    );
}

/// A band's sums are its rows' sums, each from zero: row r of `row_sums` over a band is the
/// band of row r alone, to the bit, for each kind of kernel (point, rigid, with forces in
/// lanes and per pose); `evaluate_rows` merges them in order.
#[test]
fn a_bands_sums_are_each_rows_alone_merged_in_order() {
    for id in ["fig3a", "rigid8p", "payload3b", "rigid8p-load"] {
        let mut d = presets::get(id).unwrap();
        (d.workspace.nx, d.workspace.ny) = (21, 13);
        let r = Robot::new(&d).unwrap();
        let g = Grid::of(&r);
        let rows = grid::row_sums(&r, &g, 2..11, None);
        assert_eq!(rows.len(), 9, "{id}");
        for (k, acc) in rows.iter().enumerate() {
            let alone = grid::evaluate_rows(&r, &g, 2 + k..3 + k, None);
            assert_eq!(*acc, alone, "{id}: row {}", 2 + k);
            assert_eq!(acc.grid.poses, 21, "{id}");
        }
        assert_eq!(
            grid::evaluate_rows(&r, &g, 2..11, None),
            grid::merged(&rows)
        );
        if d.forces.is_some() {
            assert!(rows.iter().all(|a| a.forces.poses == 21), "{id}");
        }
    }
}

/// The page's globals, printed and unprinted, are the same bits with 0, 1, 2 and 3 workers
/// besides this thread (and with 16 on a grid of 3 rows, fewer rows than bands): an edit of each kind of design
/// (point, rigid, with forces), its maps computed by the page's flow, compared with `==` on
/// [`cdpr::grid::GlobalIndices`] for both averaging sets and on the printed texts.
#[test]
fn the_globals_are_the_same_bits_with_any_number_of_workers() {
    let page = |d: &Design, workers: usize| {
        let mut s = Session::with_clock("fig3a", || 0.0).unwrap();
        s.import_json(&d.to_json()).unwrap();
        s.workers().set_count(workers).unwrap();
        let x = d.cables[0].base[0] + 0.01;
        s.set_field("cables[0].base[0]", &format!("{x}")).unwrap();
        if let Some(job) = s.workers().take_job() {
            assert_eq!(
                job.bands.len(),
                (workers.min(workers::MAX_WORKERS - 1) + 1).min(d.workspace.ny),
                "this thread's band, then one per worker"
            );
            // the page's flow: the first band here, the others from the workers' robot
            let r = Robot::new(&Design::from_json(&job.design).unwrap()).unwrap();
            let [a, e] = job.bands[0];
            s.workers().run_band(job.generation, a, e);
            for &[a, e] in &job.bands[1..] {
                s.workers()
                    .put_band(job.generation, workers::evaluate_band(&r, a..e));
            }
            s.workers().finish_bands(job.generation, 1.0).unwrap();
        }
        assert!(!s.workers().job_pending());
        let wcw = s.primary().global;
        s.set_average_over(AverageOver::Grid);
        (wcw, s.primary().global, s.summary(0.0, 0.0).global)
    };
    for id in ["fig3a", "rigid8p", "payload3b", "rigid8p-load"] {
        let mut d = presets::get(id).unwrap();
        // small grids for the force presets (a tension QP per pose)
        let n = if d.forces.is_some() { 24 } else { 90 };
        (d.workspace.nx, d.workspace.ny) = (n, n + 7);
        let one = page(&d, 0);
        assert!(
            one.0.gdi.is_some() && one.0.wcw > 0.0,
            "{id}: nothing to compare"
        );
        for w in [1, 2, 3] {
            assert_eq!(page(&d, w), one, "{id}: {w} workers");
        }
        d.workspace.ny = 3;
        assert_eq!(page(&d, 16), page(&d, 0), "{id}: 16 workers on 3 rows");
    }
}

/// The rows follow the threads' speeds: bands in proportion to the weights, contiguous,
/// ordered and covering the grid (checked against the shares computed by hand), one row at
/// least each, equal bands for missing or bad weights; and a session that has timed a slow
/// worker gives it fewer rows next time, with the maps still those of one thread.
#[test]
fn bands_follow_the_threads_speeds() {
    use workers::split_weighted;
    assert_eq!(split_weighted(101, &[1.0, 1.0]), vec![0..51, 51..101]);
    assert_eq!(split_weighted(100, &[3.0, 1.0]), vec![0..75, 75..100]);
    assert_eq!(
        split_weighted(10, &[1.0, 2.0, 2.0]),
        vec![0..2, 2..6, 6..10]
    );
    assert_eq!(
        split_weighted(512, &[2.0, f64::NAN]),
        split_weighted(512, &[2.0, 2.0])
    );
    assert_eq!(
        split_weighted(9, &[0.0, -1.0, f64::INFINITY]),
        vec![0..3, 3..6, 6..9]
    );
    assert_eq!(
        split_weighted(3, &[1000.0, 1.0, 1.0]),
        vec![0..1, 1..2, 2..3]
    );
    assert_eq!(split_weighted(2, &[1.0, 1.0, 1.0]), vec![0..1, 1..2]);
    let mut rng = Rng(7);
    for _ in 0..500 {
        let ny = 1 + rng.below(700);
        let n = 1 + rng.below(16);
        let w: Vec<f64> = (0..n).map(|_| rng.range(0.1, 10.0)).collect();
        let b = split_weighted(ny, &w);
        assert_eq!(b.first().unwrap().start, 0);
        assert_eq!(b.last().unwrap().end, ny);
        assert!(
            b.windows(2)
                .all(|p| p[0].end == p[1].start && !p[0].is_empty())
        );
        assert_eq!(b.len(), n.min(ny));
        if ny >= 20 * n {
            let total: f64 = w.iter().sum();
            for (k, band) in b.iter().enumerate() {
                let want = ny as f64 * w[k] / total;
                assert!(
                    (band.len() as f64 - want).abs() <= 1.0 + 1e-9,
                    "{ny} {w:?} {b:?}"
                );
            }
        }
    }
    // a worker twice as slow gets a third of the rows
    let mut s = untimed("fig3a");
    s.workers().set_count(1).unwrap();
    s.workers().band_time(0, 50, 10.0);
    s.workers().band_time(1, 50, 20.0);
    s.workers().band_time(5, 50, 1.0); // no such thread: ignored
    s.set_field("cables[0].base[0]", "0.1").unwrap();
    let job = s.workers().take_job().unwrap();
    assert_eq!(job.bands, vec![[0, 67], [67, 101]]);
    let r = Robot::new(&Design::from_json(&job.design).unwrap()).unwrap();
    s.workers().run_band(job.generation, 0, 67);
    s.workers()
        .put_band(job.generation, workers::evaluate_band(&r, 67..101));
    s.workers().finish_bands(job.generation, 1.0).unwrap();
    let mut t = fig3a();
    t.set_field("cables[0].base[0]", "0.1").unwrap();
    assert_eq!(s.primary().maps, t.primary().maps);
    assert_eq!(s.primary().global, t.primary().global);
}

/// This thread renders a frame after its band before it can take the workers' bands back
/// (`band_lag`): the split gives it that much less, so that every band is in at once.
#[test]
fn this_threads_lag_after_its_band_moves_rows_to_the_workers() {
    // by hand: two threads of 10 poses/ms, 1000 poses, this one busy 10 ms after its band:
    // all done at T = (1000 + 10 * 10) / 20 = 55 ms, 450 poses here (45 ms + 10), 550 there
    assert_eq!(
        workers::lagged_shares(&[10.0, 10.0], 10.0, 1000.0),
        vec![450.0, 550.0]
    );
    // every thread finishes at once, and the shares are the poses, whatever the rates
    for (rates, lag) in [(vec![5.0, 20.0, 7.5], 3.0), (vec![1.0, 3.0], 0.5)] {
        let shares = workers::lagged_shares(&rates, lag, 600.0);
        let done: Vec<f64> = (0..rates.len())
            .map(|k| shares[k] / rates[k] + if k == 0 { lag } else { 0.0 })
            .collect();
        assert!(done.iter().all(|t| (t - done[0]).abs() < 1e-9), "{done:?}");
        assert!((shares.iter().sum::<f64>() - 600.0).abs() < 1e-9);
    }
    // a lag longer than the whole job leaves this thread a sliver (then one row)
    let s = workers::lagged_shares(&[10.0, 10.0], 1000.0, 1000.0);
    assert!(s[0] > 0.0 && s[0] < 0.01 && s[1] > 1000.0, "{s:?}");
    // no lag, or a speed not known yet: the speeds as they are
    assert_eq!(
        workers::lagged_shares(&[3.0, 4.0], 0.0, 10.0),
        vec![3.0, 4.0]
    );
    assert!(workers::lagged_shares(&[3.0, f64::NAN], 2.0, 10.0)[1].is_nan());
    // through a session: fig3a's 101 rows, both threads 505 poses/ms, this one busy 5 ms
    // after its band: T = (10,201 + 2,525) / 1,010 = 12.6 ms, 505 * 7.6 = 3,838 poses here,
    // 38 rows of 101 (51 without the lag)
    let mut s = untimed("fig3a");
    s.workers().set_count(1).unwrap();
    s.workers().band_time(0, 50, 10.0);
    s.workers().band_time(1, 50, 10.0);
    s.set_field("cables[0].base[0]", "0.1").unwrap();
    assert_eq!(
        s.workers().take_job().unwrap().bands,
        vec![[0, 51], [51, 101]]
    );
    let mut s = untimed("fig3a");
    s.workers().set_count(1).unwrap();
    s.workers().band_time(0, 50, 10.0);
    s.workers().band_time(1, 50, 10.0);
    s.workers().band_lag(f64::NAN); // ignored
    s.workers().band_lag(5.0);
    s.set_field("cables[0].base[0]", "0.1").unwrap();
    assert_eq!(
        s.workers().take_job().unwrap().bands,
        vec![[0, 38], [38, 101]]
    );
}

/// By default a design goes to the workers only when this thread would take 20 ms or more
/// (WORKERS_FROM_MS, from the last timings): a quick one is computed at once and the status
/// says so; a slow one goes out; `set_always_workers` sends every design; a job overtaken by
/// a design computed here is dropped without touching the newer maps.
#[test]
fn quick_designs_stay_on_this_thread_unless_the_workers_are_asked_for_always() {
    let mut s = untimed("fig3a"); // 101 x 101 = 10,201 poses
    s.workers().set_count(1).unwrap();
    // not timed yet: to the workers
    s.set_field("cables[0].base[0]", "0.1").unwrap();
    let job = s.workers().take_job().expect("unknown speed: the workers");
    // this thread did 10,100 poses in 1 ms: the whole grid takes about 1 ms
    s.workers().band_time(0, 100, 1.0);
    s.set_field("cables[0].base[0]", "0.12").unwrap();
    assert!(
        s.primary().pending.is_none(),
        "a 1 ms design waits for no worker"
    );
    let mut t = fig3a();
    t.set_field("cables[0].base[0]", "0.12").unwrap();
    assert_eq!(s.primary().maps, t.primary().maps);
    assert!(s.summary(0.0, 0.0).status.contains("(maps on one thread)"));
    // the job sent before comes back late: dropped, the newer maps stay
    let r = Robot::new(&Design::from_json(&job.design).unwrap()).unwrap();
    let bands: Vec<_> = job
        .bands
        .iter()
        .map(|&[a, e]| workers::evaluate_band(&r, a..e))
        .collect();
    s.workers().finish_job(job.generation, bands, 1.0).unwrap();
    assert_eq!(s.primary().maps, t.primary().maps);
    assert!(!s.workers().job_pending());
    // this thread turns slow (the running mean halves towards ~0 poses/ms at each timing):
    // the grid's estimate passes 20 ms, so the next design goes to the workers
    for _ in 0..12 {
        s.workers().band_time(0, 1, 1.0e6);
    }
    s.set_field("cables[0].base[0]", "0.14").unwrap();
    assert!(
        s.primary().pending.is_some(),
        "a slow design goes to the workers"
    );
    assert!(s.workers().take_job().is_some());
    // always: even a quick one
    let mut q = untimed("fig3a");
    q.workers().set_count(1).unwrap();
    q.workers().set_always_workers(true);
    q.workers().band_time(0, 100, 0.001);
    q.set_field("cables[0].base[0]", "0.1").unwrap();
    assert!(q.workers().take_job().is_some(), "always: the workers");
}

/// The sections the page has no editor for yet (issue 16's mass, gravity and path) are kept
/// through an edit, an autosave and a share link (v3), so that opening payload3b-move on the
/// page shows its weight's maps, the CLI's.
#[test]
fn the_mass_gravity_and_path_of_a_design_survive_the_page() {
    let preset = presets::get("payload3b-move").expect("the moving preset");
    assert!(preset.trajectory.is_some() && preset.forces.as_ref().unwrap().mass.is_some());
    let mut s = untimed("payload3b-move");
    assert_eq!(s.design(), &preset);
    let (maps, _) = grid::evaluate(
        &Robot::new(&preset).unwrap(),
        &Grid::of(&Robot::new(&preset).unwrap()),
    );
    assert_eq!(
        s.primary().maps.capacity_margin.len(),
        maps.capacity_margin.len()
    );
    assert!(
        s.primary()
            .maps
            .capacity_margin
            .iter()
            .zip(&maps.capacity_margin)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    s.set_field("cables[0].base[0]", "0.01").unwrap();
    let d = s.design().clone();
    assert_eq!(d.trajectory, preset.trajectory);
    assert_eq!(
        d.forces.as_ref().unwrap().mass,
        preset.forces.as_ref().unwrap().mass
    );
    assert_eq!(
        d.forces.as_ref().unwrap().gravity,
        preset.forces.as_ref().unwrap().gravity
    );
    let link = s.share_link(Embed::default());
    assert!(link.starts_with("v3."), "{link}");
    let mut t = untimed("fig3a");
    t.open_link(&link).unwrap();
    assert_eq!(t.design(), &d);
    let mut u = untimed("fig3a");
    u.restore_state(&s.save_state()).unwrap();
    assert_eq!(u.design(), &d);
}

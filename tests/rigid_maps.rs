#![cfg(not(target_arch = "wasm32"))]
//! The interference-free map and the usable workspace over a grid (issue 10, §3), and what
//! `cdpr eval` prints of them and of the orientation workspaces.
//!
//! The map takes the fast path (`Interference::free_at`, which stops at the first contact); it
//! is checked against the full report (`pairs` and `platform_crossing`, which run every test)
//! at every pose. Both are exact 0/1 decisions, so the comparisons are exact.

mod common;

use cdpr::design::Design;
use cdpr::grid::{self, Grid};
use cdpr::interference::{self, FreeCount, Interference};
use cdpr::orientation;
use cdpr::render::contour;
use cdpr::{Robot, presets};
use serde_json::Value;

fn compile(d: &Design) -> Interference {
    Interference::new(d).expect("compiles")
}

/// The map by the full report: 1 where no pair and no crossing.
fn by_report(f: &Interference, g: &Grid) -> Vec<u8> {
    let mut out = Vec::with_capacity(g.poses());
    for row in 0..g.ny {
        for col in 0..g.nx {
            let (x, y) = (g.x_at(col), g.y_at(row));
            let free =
                f.pairs(x, y, g.phi).is_empty() && f.platform_crossing(x, y, g.phi).is_empty();
            out.push(free as u8);
        }
    }
    out
}

/// rigid4x without its layers, and rigid8p with its pairs uncrossed (each cable to the mirror
/// image of its pair partner's platform point), for maps with both answers.
fn variants() -> Vec<(&'static str, Design)> {
    let mut flat = presets::rigid_traditional();
    for c in &mut flat.cables {
        c.layer = 0;
    }
    let mut uncrossed = presets::rigid_parallelogram();
    let bs: Vec<[f64; 2]> = uncrossed
        .cables
        .iter()
        .map(|c| c.platform_point())
        .collect();
    for (j, c) in uncrossed.cables.iter_mut().enumerate() {
        let b = bs[j ^ 1];
        c.platform = Some([-b[0], b[1]]);
    }
    let mut out: Vec<_> = presets::all()
        .into_iter()
        .map(|p| (p.id, p.design))
        .collect();
    out.push(("rigid4x one layer", flat));
    out.push(("rigid8p uncrossed", uncrossed));
    out
}

#[test]
fn interference_map_is_the_report_at_every_pose() {
    let mut mixed = 0;
    for (id, d) in variants() {
        let f = compile(&d);
        let r = Robot::new(&d).unwrap();
        for phi in [0.0, 0.4, -1.1, 2.5] {
            for g in [
                Grid {
                    nx: 37,
                    ny: 29,
                    phi,
                    ..Grid::of(&r)
                },
                Grid {
                    x: [-0.3, 1.3],
                    y: [-0.2, 1.2],
                    nx: 33,
                    ny: 31,
                    phi,
                    sample_of: None,
                },
            ] {
                let (map, count) = interference::interference_map(&f, &g);
                assert_eq!(map, by_report(&f, &g), "{id} {g:?}");
                let free = map.iter().filter(|&&v| v == 1).count();
                assert_eq!(
                    count,
                    FreeCount {
                        poses: g.poses(),
                        free
                    }
                );
                assert_eq!(count.ratio(), free as f64 / g.poses() as f64);
                mixed += (free > 0 && free < g.poses()) as usize;
                // bands computed alone make the same map
                let mut bands = vec![7u8; g.poses()];
                let mut merged = FreeCount::default();
                for band in [0..3, 3..4, 4..g.ny] {
                    let out = &mut bands[band.start * g.nx..band.end * g.nx];
                    merged.merge(&interference::interference_rows(&f, &g, band, out));
                }
                assert_eq!((bands, merged), (map, count));
            }
        }
    }
    // maps with free and interfering poses both: the comparison can tell them apart
    assert!(mixed >= 5, "{mixed}");
}

/// The presets' own grids at their phi: the point presets' cables only meet at shared anchors
/// or in collapsed pairs (free everywhere); rigid4x on its two layers is free everywhere,
/// on one layer nowhere (cables 1 and 2 cross above the platform at every pose); rigid8p's
/// crossed pairs cross each other at every pose.
#[test]
fn presets_interference_free_ratios() {
    let want = [
        ("fig3a", 1.0),
        ("fig3b", 1.0),
        ("fig4a", 1.0),
        ("fig4b", 1.0),
        ("rigid8p", 0.0),
        ("rigid4x", 1.0),
        ("rigid4x one layer", 0.0),
    ];
    let all = variants();
    for (id, ratio) in want {
        let d = &all.iter().find(|(i, _)| *i == id).unwrap().1;
        let r = Robot::new(d).unwrap();
        let (_, count) = interference::interference_map(&compile(d), &Grid::of(&r));
        assert_eq!(count.ratio(), ratio, "{id}");
    }
}

/// The usable workspace is closure and free, and its boundary is the contour code's on that
/// map: empty for rigid4x on one layer, the WCW boundary on two layers, and for a map with
/// holes the boundary of the intersection (checked by rebuilding it cell by cell).
#[test]
fn usable_workspace_and_its_boundary() {
    for (id, d) in variants() {
        let r = Robot::new(&d).unwrap();
        let g = Grid {
            nx: 41,
            ny: 41,
            ..Grid::of(&r)
        };
        let (maps, _) = grid::evaluate(&r, &g);
        let (free, _) = interference::interference_map(&compile(&d), &g);
        let usable = interference::usable_map(&maps.wrench_closure, &free);
        for p in 0..g.poses() {
            assert_eq!(usable[p], maps.wrench_closure[p] & free[p], "{id}");
        }
        let b = cdpr::render::contour::usable_boundary(&maps.wrench_closure, &free, &g);
        assert_eq!(b, contour::wcw_boundary(&usable, &g), "{id}");
        match id {
            "rigid4x one layer" | "rigid8p" => assert!(b.is_empty(), "{id}"),
            "rigid4x" => assert_eq!(b, contour::wcw_boundary(&maps.wrench_closure, &g)),
            _ => {}
        }
        if id == "rigid8p uncrossed" {
            let n = usable.iter().filter(|&&u| u == 1).count();
            assert!(n > 0 && n < g.poses() && !b.is_empty(), "{n}");
        }
    }
}

fn eval(design: &Design, extra: &[&str]) -> Value {
    let args: Vec<&str> = ["eval", "-"].iter().chain(extra).copied().collect();
    let (code, out, err) = common::cdpr(&args, design.to_json());
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// A JSON array of f32 values as written (the shortest decimal that reads back as the f32).
fn floats(v: &Value) -> Vec<f32> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap() as f32)
        .collect()
}

/// `cdpr eval`: `global.interference_free` for every design; `global.orientation` only with a
/// phi range; with `--maps`, `interference_free` and (with a range) `orientation_fraction`,
/// all equal to the library's.
#[test]
fn eval_prints_interference_and_orientation() {
    let mut d = presets::rigid_traditional();
    (d.workspace.nx, d.workspace.ny) = (17, 13);
    d.workspace.nphi = Some(9);
    let r = Robot::new(&d).unwrap();
    let g = Grid::of(&r);
    let (om, oc) = orientation::of_design(&r).unwrap();
    let v = eval(&d, &["--maps"]);
    let gl = &v["global"];
    assert_eq!(gl["orientation"]["total"].as_f64(), Some(oc.global().total));
    assert_eq!(
        gl["orientation"]["maximal"].as_f64(),
        Some(oc.global().maximal)
    );
    assert!(gl["orientation"].get("wrench_feasible").is_none());
    assert!(oc.global().total < 1.0 && oc.global().maximal == 1.0);
    assert_eq!(gl["interference_free"].as_f64(), Some(1.0));
    assert_eq!(floats(&v["maps"]["orientation_fraction"]), om.fraction());
    let (free, _) = interference::interference_map(&compile(&d), &g);
    let want: Vec<f32> = free.iter().map(|&x| x as f32).collect();
    assert_eq!(floats(&v["maps"]["interference_free"]), want);
    // no range, no orientation; interference_free for a point design too
    let mut p = presets::fig3a();
    (p.workspace.nx, p.workspace.ny) = (9, 7);
    let v = eval(&p, &["--maps"]);
    assert!(v["global"].get("orientation").is_none());
    assert_eq!(v["global"]["interference_free"].as_f64(), Some(1.0));
    assert!(v["maps"].get("orientation_fraction").is_none());
    assert_eq!(v["maps"]["interference_free"].as_array().unwrap().len(), 63);
    let v = eval(&presets::rigid_parallelogram(), &["--nx", "5", "--ny", "5"]);
    assert_eq!(v["global"]["interference_free"].as_f64(), Some(0.0));
    assert!(v.get("maps").is_none());
    // with forces: the wrench-feasible ratios and map
    let mut f = d.clone();
    let forces = serde_json::json!({
        "tension": { "min": 1.0, "max": 40.0 },
        "load": { "force": [0.0, -9.81] },
    });
    f.forces = Some(serde_json::from_value(forces).unwrap());
    let (fm, fc) = orientation::of_design(&Robot::new(&f).unwrap()).unwrap();
    let v = eval(&f, &["--maps"]);
    let wf = &v["global"]["orientation"]["wrench_feasible"];
    let want = fc.global().wrench_feasible.unwrap();
    assert_eq!(wf["total"].as_f64(), Some(want.total));
    assert_eq!(wf["maximal"].as_f64(), Some(want.maximal));
    assert!(want.total < want.maximal, "{want:?}");
    assert_eq!(
        floats(&v["maps"]["orientation_fraction_wrench_feasible"]),
        fm.feasible_fraction()
    );
}

/// Speed (release, one thread): the orientation map of rigid8p at 128 x 128 x 21 phi and the
/// interference map at 512 x 512. `cargo test --release --test rigid_maps -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn bench_orientation_and_interference_maps() {
    use std::time::Instant;
    for id in ["rigid8p", "rigid4x"] {
        let d = presets::get(id).unwrap();
        let r = Robot::new(&d).unwrap();
        let g = Grid {
            nx: 128,
            ny: 128,
            ..Grid::of(&r)
        };
        let phis: Vec<f64> = (0..21).map(|s| -0.5 + s as f64 / 20.0).collect();
        let best = |f: &mut dyn FnMut()| {
            (0..3)
                .map(|_| {
                    let t = Instant::now();
                    f();
                    t.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let mut c = None;
        let t = best(&mut || c = Some(orientation::evaluate(&r, &g, &phis).1));
        let c = c.unwrap();
        println!(
            "{id}: orientation 128 x 128 x 21: {:.1} ms ({:.2} M poses/s), total {:.3}, maximal {:.3}",
            t * 1e3,
            (128 * 128 * 21) as f64 / t / 1e6,
            c.global().total,
            c.global().maximal
        );
        let f = compile(&d);
        let g = Grid {
            nx: 512,
            ny: 512,
            ..Grid::of(&r)
        };
        let mut count = None;
        let t = best(&mut || count = Some(interference::interference_map(&f, &g).1));
        let count = count.unwrap();
        println!(
            "{id}: interference 512 x 512: {:.1} ms ({:.1} ns/pose), free {:.3}",
            t * 1e3,
            t * 1e9 / (512.0 * 512.0),
            count.ratio()
        );
    }
}

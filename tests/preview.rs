#![cfg(not(target_arch = "wasm32"))]
//! The page's preview while an anchor moves (issue 15 §1), natively: a grid sampled to the
//! plot's pixels computes the full grid's own cells, bit for bit; a preview's pixels are the
//! full grid's sampled pixels; a drag or key-move previews, and settling gives the full grid's
//! maps and global indices exactly as a fresh evaluation does; a preview that takes too long
//! turns coarser; and the router stops choosing a path measured slower.

mod common;
use cdpr::grid::{self, Grid, Maps, sample_index};
use cdpr::session::workers::{self, Outcomes, RETRY_EVERY};
use cdpr::session::{Preview, RigidMaps, Session, canvas, panel::Panel};
use cdpr::{Robot, presets};
use std::sync::atomic::{AtomicU64, Ordering};

/// Every map of `maps` as bits (f32 maps as their bit patterns: NaN equals NaN).
fn bits(maps: &Maps) -> Vec<Vec<u32>> {
    let f = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let u = |v: &[u8]| v.iter().map(|&x| x as u32).collect::<Vec<_>>();
    vec![
        f(&maps.dexterity),
        f(&maps.stiffness_index),
        f(&maps.stiffness_magnitude),
        u(&maps.wrench_closure),
        u(&maps.wrench_feasible),
        f(&maps.capacity_margin),
    ]
}

#[test]
fn a_sampled_grid_has_the_full_grids_cell_centres_to_the_bit() {
    let full = Grid {
        x: [0.1, 0.93],
        y: [-0.2, 1.7],
        nx: 1024,
        ny: 777,
        phi: 0.3,
        sample_of: None,
    };
    let s = full.sampled(190, 143);
    assert_eq!((s.nx, s.ny, s.sample_of), (190, 143, Some((1024, 777))));
    for i in 0..s.nx {
        assert_eq!(
            s.x_at(i).to_bits(),
            full.x_at(sample_index(i, 190, 1024)).to_bits()
        );
    }
    for r in 0..s.ny {
        assert_eq!(
            s.y_at(r).to_bits(),
            full.y_at(sample_index(r, 143, 777)).to_bits()
        );
    }
    // the index under a coarse cell's centre, by the geometry: cell centre (i + 0.5) w of
    // the coarse row lies in fine cell floor((i + 0.5) fine / coarse)
    for (coarse, fine) in [(190, 1024), (7, 9), (1, 5), (5, 5)] {
        for i in 0..coarse {
            let c = (i as f64 + 0.5) * fine as f64 / coarse as f64;
            assert_eq!(sample_index(i, coarse, fine), c.floor() as usize);
        }
    }
    // no finer than the plot: itself; a sample of a sample samples the original
    assert_eq!(full.sampled(2000, 2000), full);
    assert_eq!(full.sampled(0, 5), full);
    assert_eq!(s.sampled(50, 40), full.sampled(50, 40));
    assert_eq!(s.full(), full);
}

/// Every preset (point, rigid, forces, orientation range, layers): the maps, the interference
/// map and the orientation fractions of a sampled grid are the full grid's at the sampled
/// cells, bit for bit (the lane kernels, the force lanes and the per-pose interference test
/// see the same coordinates).
#[test]
fn the_maps_of_a_sampled_grid_are_the_full_grids_at_its_cells() {
    for p in presets::all() {
        let mut d = p.design.clone();
        d.workspace.nx = 91;
        d.workspace.ny = 67;
        let robot = Robot::new(&d).unwrap();
        let full = Grid::of(&robot);
        let small = full.sampled(37, 23);
        let (fm, _) = grid::evaluate(&robot, &full);
        let (sm, _) = grid::evaluate(&robot, &small);
        let (fr, sr) = (RigidMaps::of(&robot, &fm), RigidMaps::of(&robot, &sm));
        let (fb, sb) = (bits(&fm), bits(&sm));
        let orient = |v: &RigidMaps| {
            let o = v.orientation.as_ref().map(|o| o.fraction.clone());
            (o.unwrap_or_default(), v.interference_free.clone())
        };
        let (fo, so) = (orient(&fr), orient(&sr));
        for r in 0..small.ny {
            for i in 0..small.nx {
                let q = r * small.nx + i;
                let f = sample_index(r, small.ny, full.ny) * full.nx
                    + sample_index(i, small.nx, full.nx);
                for (k, (a, b)) in fb.iter().zip(&sb).enumerate() {
                    if !a.is_empty() {
                        assert_eq!(b[q], a[f], "{} map {k} at cell ({i}, {r})", p.id);
                    }
                }
                if !fo.0.is_empty() {
                    assert_eq!(so.0[q].to_bits(), fo.0[f].to_bits(), "{} orientation", p.id);
                }
                if !fo.1.is_empty() {
                    assert_eq!(so.1[q], fo.1[f], "{} interference at ({i}, {r})", p.id);
                }
            }
        }
    }
}

/// A session on preset `id` with an `n` x `n` grid, its clock still.
fn session(id: &str, n: usize) -> Session {
    let mut s = Session::with_clock(id, || 0.0).unwrap();
    s.set_field("workspace.nx", &n.to_string()).unwrap();
    s.set_field("workspace.ny", &n.to_string()).unwrap();
    s
}

/// The pixels of every panel shown for a slot's source, as the page colours them: from the
/// maps sampled to the plot (`cells`), or the maps themselves when no finer.
fn pixels(s: &Session, cells: (usize, usize), norm: f64) -> Vec<Vec<u8>> {
    let src = s.primary().source();
    let sampled = canvas::sampled(src, cells);
    let cells_src = sampled
        .as_ref()
        .map_or(src, |(m, r)| cdpr::session::panel::Source {
            maps: m,
            rigid: Some(r),
            ..src
        });
    let shown = Panel::ALL.into_iter().filter(|p| p.shown(src));
    shown
        .map(|p| {
            let mut out = Vec::new();
            p.rgba(cells_src, norm, &mut out);
            out
        })
        .collect()
}

/// For the rigid preset with an orientation range and layers, and payload3b's force maps: a
/// drag's preview colours every panel with the pixels the full grid's maps give the same plot
/// (at the same normalisation of M), and settling gives the full grid's maps and global
/// indices bit for bit, as a session that never previewed.
#[test]
fn a_drag_previews_the_plots_pixels_and_settles_to_the_full_grids_bits() {
    for id in ["rigid4x", "payload3b", "fig3a"] {
        let plot = (47, 31);
        let mut s = session(id, 150);
        let before = s.summary(0.0, 0.0).global;
        let b0 = s.design().cables[0].base;
        s.preview().begin(plot);
        s.grab(0);
        s.drag_to(b0[0] + 0.031, b0[1] - 0.017).unwrap();
        let p = s.primary();
        assert!(p.preview, "{id}: a drag previews");
        assert_eq!((p.maps.grid.nx, p.maps.grid.ny), plot);
        let sum = s.summary(0.0, 0.0);
        assert!(
            sum.updating
                && sum
                    .status
                    .starts_with("preview: 1,457 poses (47 × 31 of the 150 × 150 grid"),
            "{}",
            sum.status
        );
        assert_eq!(
            sum.global, before,
            "{id}: the globals wait for the full grid"
        );
        // the same design, never previewed
        let mut t = Session::with_clock(id, || 0.0).unwrap();
        t.import_json(&s.design().to_json()).unwrap();
        assert_eq!(t.design(), s.design());
        let norm = t.norm();
        assert_eq!(
            pixels(&s, plot, norm),
            pixels(&t, plot, norm),
            "{id}: preview pixels"
        );
        s.release();
        assert!(s.settle().unwrap(), "{id}: a preview to replace");
        assert!(!s.preview().active() && !s.primary().preview);
        assert_eq!(
            bits(&s.primary().maps),
            bits(&t.primary().maps),
            "{id}: settled maps"
        );
        assert_eq!(
            s.primary().global,
            t.primary().global,
            "{id}: settled globals"
        );
        assert!(!s.summary(0.0, 0.0).updating);
        assert!(!s.settle().unwrap(), "nothing left to settle");
    }
}

/// A grid no finer than the plots is computed whole during a drag: nothing to settle, the
/// globals follow each move.
#[test]
fn a_coarse_grid_is_computed_whole_during_a_drag() {
    let mut s = session("fig3a", 101);
    s.preview().begin((190, 190));
    s.grab(0);
    s.drag_to(0.05, 0.97).unwrap();
    assert!(!s.primary().preview);
    assert_eq!(s.primary().maps.grid.sample_of, None);
    assert!(!s.summary(0.0, 0.0).updating);
    assert!(!s.settle().unwrap());
}

static TICKS: AtomicU64 = AtomicU64::new(0);

/// A clock that moves four preview budgets at each reading.
fn slow_clock() -> f64 {
    TICKS.fetch_add(4 * cdpr::session::PREVIEW_MS as u64, Ordering::Relaxed) as f64
}

/// A preview that takes 4 times its budget is made twice as coarse along each axis, and the
/// status line says so; a quick one comes back to a cell a pixel.
#[test]
fn a_slow_preview_turns_coarser_and_says_so() {
    let mut p = Preview {
        plot: Some((200, 100)),
        ..Preview::default()
    };
    assert_eq!(p.cells(), Some((200, 100)));
    p.tune(4.0 * cdpr::session::PREVIEW_MS);
    assert_eq!(p.coarse, 2.0);
    assert_eq!(p.cells(), Some((100, 50)));
    p.tune(cdpr::session::PREVIEW_MS); // within budget: kept
    assert_eq!(p.coarse, 2.0);
    p.tune(0.0625 * cdpr::session::PREVIEW_MS); // a sixteenth: back to 1 (not below)
    assert_eq!(p.coarse, 1.0);
    p.tune(f64::NAN);
    assert_eq!(p.coarse, 1.0);
    // the frame's drawing counts: computed within budget, drawn in three budgets
    p.drawn(3.0 * cdpr::session::PREVIEW_MS);
    p.tune(cdpr::session::PREVIEW_MS);
    assert_eq!(p.coarse, 2.0);
    p.drawn(f64::NAN); // ignored
    assert_eq!(p.draw_ms, 3.0 * cdpr::session::PREVIEW_MS);
    // however slow, never coarser than a cell per 16 pixels
    (0..10).for_each(|_| p.tune(1e6));
    assert_eq!(p.coarse, 16.0);
    p.drawn(0.0);
    p.tune(0.0625 * cdpr::session::PREVIEW_MS);
    assert_eq!(p.coarse, 4.0, "a sixteenth of the budget: four times finer");
    // through a session whose every computation takes four budgets on its clock
    let mut s = Session::with_clock("fig3a", slow_clock).unwrap();
    s.set_field("workspace.nx", "300").unwrap();
    s.set_field("workspace.ny", "300").unwrap();
    s.preview().begin((200, 200));
    s.grab(0);
    s.drag_to(0.02, 0.98).unwrap();
    assert_eq!(s.primary().maps.grid.nx, 200);
    assert_eq!(s.preview().coarseness(), 2.0);
    s.drag_to(0.03, 0.98).unwrap();
    assert_eq!(
        s.primary().maps.grid.nx,
        100,
        "the second move at half the cells"
    );
    let status = s.summary(0.0, 0.0).status;
    assert!(
        status.contains("coarser, a cell per 2.0 × 2.0 pixels"),
        "{status}"
    );
}

/// The router's choice for one size: before any frame is timed, the prior; the faster path
/// once both are timed, the slower retried every RETRY_EVERY-th choice; a path measured
/// slower than the other stops being chosen, and the other takes over when it turns slower.
#[test]
fn a_path_measured_slower_stops_being_chosen() {
    let mut o = Outcomes::default();
    assert!(o.choose(true) && !o.choose(false));
    o.here = 10.0;
    assert!(
        !o.choose(false),
        "here in a frame, workers unknown: the prior"
    );
    o.here = 30.0;
    assert!(o.choose(false), "here slower than a frame: try the workers");
    o.workers = 40.0;
    o.choices = 0;
    let picks: Vec<bool> = (0..2 * RETRY_EVERY).map(|_| o.choose(true)).collect();
    let to_workers = picks.iter().filter(|&&w| w).count();
    assert_eq!(to_workers, 2, "the slower path only as a retry: {picks:?}");
    o.here = 10.0;
    assert!(
        (0..2 * RETRY_EVERY).all(|_| !o.choose(true)),
        "within a frame: no retry"
    );
    o.here = 30.0;
    o.here = 50.0;
    assert!(
        (0..RETRY_EVERY - 1).all(|_| o.choose(false)),
        "now the workers are faster"
    );

    // through a session: the workers' frames measured at 40 ms, this thread's at 20 ms
    let mut s = session("fig3a", 160);
    s.workers().set_count(1).unwrap();
    let mut edit = 0;
    // one edit, its maps computed where the router says, that path's frame timed: whether
    // the workers computed it
    let mut step = |s: &mut Session, here_ms: f64, workers_ms: f64| {
        edit += 1;
        let x = 0.001 * edit as f64;
        s.set_field("cables[0].base[0]", &x.to_string()).unwrap();
        let Some(job) = s.workers().take_job() else {
            s.workers().frame_time(here_ms);
            s.workers().frame_time(1.0); // the same maps again: not a new outcome
            return false;
        };
        let r = Robot::new(&cdpr::Design::from_json(&job.design).unwrap()).unwrap();
        let bands = job
            .bands
            .iter()
            .map(|&[a, e]| workers::evaluate_band(&r, a..e));
        s.workers()
            .finish_job(job.generation, bands.collect(), 30.0)
            .unwrap();
        s.workers().frame_time(workers_ms);
        s.workers().frame_time(1.0);
        true
    };
    assert!(
        step(&mut s, 20.0, 40.0),
        "unknown speeds: the prior, the workers"
    );
    assert_eq!(s.workers().outcomes(160 * 160).workers, 40.0);
    assert!(
        !step(&mut s, 20.0, 40.0),
        "workers slower than a frame, here untimed: here"
    );
    let o = s.workers().outcomes(160 * 160);
    assert_eq!((o.here, o.workers), (20.0, 40.0));
    let sent = (0..RETRY_EVERY)
        .filter(|_| step(&mut s, 20.0, 40.0))
        .count();
    assert_eq!(sent, 1, "the slower path is only retried");
    // this thread turns slow (another tab, a busy machine): the workers take over
    let sent = (0..RETRY_EVERY)
        .filter(|_| step(&mut s, 200.0, 40.0))
        .count();
    assert!(
        sent >= RETRY_EVERY as usize - 2,
        "{sent} of {RETRY_EVERY} to the workers"
    );
    assert!(s.workers().outcomes(160 * 160).here > 40.0);
}

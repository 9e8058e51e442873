//! Native tests of `cdpr::session::page` and `cdpr::session::canvas`: the page's session drawn
//! on canvases that record what is done to them (the browser's are `crate::web`'s). Sizes
//! against `panel::size` and `panel::device_size`, which layers are drawn when, the pixels
//! shown against `Panel::rgba`, and pointer input against the layouts' own transforms.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use cdpr::error::Result;
use cdpr::render::chart::{MapLayout, Rect};
use cdpr::render::robot::RobotView;
use cdpr::session::canvas::{self, Surface, scale_of};
use cdpr::session::page::{Canvases, Page};
use cdpr::session::panel::{self, Panel};
use cdpr::session::{Session, system_clock};
use cdpr::{Grid, MapKind, Robot, grid, presets};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::atomic::{AtomicU64, Ordering};

/// The panels after the paper's four (force, orientation, interference): none for fig3a.
const OTHERS: usize = Panel::ALL.len() - 4;

/// What was done to a canvas.
#[derive(Debug, Default)]
struct State {
    client: f64,
    parent: Option<f64>,
    ratio: f64,
    device: (u32, u32),
    css: (Option<f64>, f64),
    /// Drawing areas taken (one a layer drawn).
    areas: usize,
    /// Pixels drawn through them.
    pixels: usize,
    /// Images of cells put, and the last one.
    puts: usize,
    cells: Option<(Vec<u8>, (u32, u32))>,
    /// Where the cells were last shown, smoothed or not.
    shown: Option<(Rect, bool)>,
}

type Log = Rc<RefCell<State>>;

struct Fake(Log);

/// A backend that counts the pixels drawn.
struct Tally(Log, (u32, u32));

impl DrawingBackend for Tally {
    type ErrorType = std::io::Error;
    fn get_size(&self) -> (u32, u32) {
        self.1
    }
    fn ensure_prepared(&mut self) -> std::result::Result<(), DrawingErrorKind<std::io::Error>> {
        Ok(())
    }
    fn present(&mut self) -> std::result::Result<(), DrawingErrorKind<std::io::Error>> {
        Ok(())
    }
    fn draw_pixel(
        &mut self,
        _: BackendCoord,
        _: BackendColor,
    ) -> std::result::Result<(), DrawingErrorKind<std::io::Error>> {
        self.0.borrow_mut().pixels += 1;
        Ok(())
    }
}

impl Surface for Fake {
    type Backend = Tally;
    fn client_width(&self) -> f64 {
        self.0.borrow().client
    }
    fn parent_width(&self) -> Option<f64> {
        self.0.borrow().parent
    }
    fn device_ratio(&self) -> f64 {
        self.0.borrow().ratio
    }
    fn pixels(&self) -> (u32, u32) {
        self.0.borrow().device
    }
    fn resize(&mut self, css_w: Option<f64>, css_h: f64, device: (u32, u32)) -> bool {
        let mut s = self.0.borrow_mut();
        let changed = s.device != device;
        (s.device, s.css) = (device, (css_w, css_h));
        changed
    }
    fn area(&self) -> Result<DrawingArea<Tally, Shift>> {
        let mut s = self.0.borrow_mut();
        s.areas += 1;
        Ok(Tally(self.0.clone(), s.device).into_drawing_area())
    }
    fn put_cells(&mut self, rgba: &[u8], cells: (u32, u32)) -> Result<()> {
        let mut s = self.0.borrow_mut();
        s.puts += 1;
        s.cells = Some((rgba.to_vec(), cells));
        Ok(())
    }
    fn show_cells(&mut self, plot: Rect, smooth: bool) -> Result<()> {
        self.0.borrow_mut().shown = Some((plot, smooth));
        Ok(())
    }
}

/// A canvas `client` CSS px wide in a box `parent` px wide, at device ratio `ratio`, 300 x 150
/// device pixels as a fresh canvas is.
fn log(client: f64, parent: Option<f64>, ratio: f64) -> Log {
    let s = State {
        client,
        parent,
        ratio,
        device: (300, 150),
        ..State::default()
    };
    Rc::new(RefCell::new(s))
}

/// The logs of a page's canvases: robot, rows, forces.
struct Logs {
    robot: Log,
    rows: [Vec<Log>; 2],
    forces: Log,
}

/// Preset `id` on a page: the robot view 300 CSS px wide, maps in boxes 400 px wide, the forces
/// 500 px, all at device ratio 2; the page's clock stands still.
fn page(id: &str) -> (Page<Fake>, Logs) {
    common::fonts();
    let row = || {
        (0..Panel::ALL.len())
            .map(|_| log(10.0, Some(400.0), 2.0))
            .collect::<Vec<_>>()
    };
    let logs = Logs {
        robot: log(300.0, None, 2.0),
        rows: [row(), row()],
        forces: log(500.0, None, 2.0),
    };
    let fakes = |r: &[Log]| r.iter().map(|l| Fake(l.clone())).collect();
    let canvases = Canvases {
        robot: Fake(logs.robot.clone()),
        rows: [fakes(&logs.rows[0]), fakes(&logs.rows[1])],
        forces: Some(Fake(logs.forces.clone())),
    };
    let s = Session::with_clock(id, || 0.0).unwrap();
    (Page::new(s, canvases, || 0.0, |_| {}), logs)
}

/// (areas, puts) of every panel of a row.
fn counts(row: &[Log]) -> Vec<(usize, usize)> {
    row.iter()
        .map(|l| (l.borrow().areas, l.borrow().puts))
        .collect()
}

/// `counts` after minus before.
fn delta(after: &[(usize, usize)], before: &[(usize, usize)]) -> Vec<(usize, usize)> {
    let d = after.iter().zip(before);
    d.map(|(a, b)| (a.0 - b.0, a.1 - b.1)).collect()
}

#[test]
fn layout_sizes_every_canvas_to_its_box_at_the_clamped_device_ratio() {
    assert_eq!(
        (
            scale_of(2.0),
            scale_of(5.0),
            scale_of(f64::NAN),
            scale_of(0.0)
        ),
        (2.0, 3.0, 1.0, 1.0)
    );
    let (mut p, logs) = page("fig3a");
    p.layout(None).unwrap();
    let g = p.session.primary().maps.grid;
    let (w, h) = panel::size(400.0, &g, None).unwrap();
    for l in &logs.rows[0] {
        let s = l.borrow();
        assert_eq!(s.device, panel::device_size(w, h, 2.0));
        assert_eq!(s.css, (Some(w), h.round()));
    }
    // the partner's row waits for a partner; the robot view is square, its width kept
    assert_eq!(logs.rows[1][0].borrow().device, (300, 150));
    assert_eq!(logs.robot.borrow().device, (600, 600));
    assert_eq!(logs.robot.borrow().css, (None, 300.0));
    // fig3a has no forces: the forces canvas is left alone
    assert_eq!(logs.forces.borrow().areas, 0);
    // a cap on the height; a box not laid out (under 20 px) falls back to the canvas's width
    p.layout(Some(150.0)).unwrap();
    let (w2, h2) = panel::size(400.0, &g, Some(150.0)).unwrap();
    assert!(h2 < h, "{h2} {h}");
    assert_eq!(logs.rows[0][3].borrow().css, (Some(w2), h2.round()));
    logs.rows[0][0].borrow_mut().parent = Some(10.0);
    logs.rows[0][0].borrow_mut().client = 250.0;
    logs.rows[0][0].borrow_mut().ratio = 5.0;
    p.layout(None).unwrap();
    let (w3, h3) = panel::size(250.0, &g, None).unwrap();
    assert_eq!(
        logs.rows[0][0].borrow().device,
        panel::device_size(w3, h3, 3.0)
    );
    // compare mode sizes the partner's row once, for its grid
    p.session.set_partner("fig4a").unwrap();
    let r = p.session.set_compare(true);
    p.done(r).unwrap();
    let g4 = p.session.partner().unwrap().maps.grid;
    let (w4, h4) = panel::size(400.0, &g4, None).unwrap();
    assert_eq!(
        logs.rows[1][0].borrow().device,
        panel::device_size(w4, h4, 2.0)
    );
    // a design with forces: its canvas 250 CSS px tall, drawn
    let (mut p, logs) = page("payload3b");
    p.layout(None).unwrap();
    let f = logs.forces.borrow();
    assert_eq!((f.device, f.css), ((1000, 500), (None, 250.0)));
    assert!(f.areas == 1 && f.pixels > 0, "{f:?}");
}

#[test]
fn a_panel_draws_its_frame_and_refills_its_cells_only_when_due() {
    let (mut p, logs) = page("fig3a");
    p.layout(None).unwrap();
    let row = &logs.rows[0];
    // the paper's four panels: frame and overlays, cells once; fig3a has no other panel
    assert_eq!(row.len(), Panel::ALL.len());
    let drawn = [(2, 1); 4]
        .into_iter()
        .chain([(0, 0); OTHERS])
        .collect::<Vec<_>>();
    assert_eq!(counts(row), drawn);
    // the cells shown are the panel's pixels, into the plot of its layout
    let s = p.session.primary();
    let g = s.maps.grid;
    for (k, l) in row.iter().take(4).enumerate() {
        let mut want = Vec::new();
        Panel::ALL[k].rgba(s.source(), p.session.norm(), &mut want);
        let l = l.borrow();
        assert_eq!(
            l.cells,
            Some((want, (g.nx as u32, g.ny as u32))),
            "panel {k}"
        );
        let layout = MapLayout::with_scale(l.device.0, l.device.1, 2.0).fit_to(&g);
        let smooth = g.nx as i32 > layout.plot.w || g.ny as i32 > layout.plot.h;
        assert_eq!(l.shown, Some((layout.plot, smooth)), "panel {k}");
    }
    // a new pose: the overlays only
    let before = counts(row);
    let r = p.session.set_pose(g.x_at(3), g.y_at(4));
    p.done(r).unwrap();
    let once = [(1, 0); 4].into_iter().chain([(0, 0); OTHERS]);
    assert_eq!(delta(&counts(row), &before), once.collect::<Vec<_>>());
    // new maps on the same bounds: the cells refilled, the frames kept
    let before = counts(row);
    let x = p.session.design().cables[0].base[0] + 0.05;
    let r = p.session.set_field("cables[0].base[0]", &format!("{x}"));
    p.done(r).unwrap();
    let refill = [(1, 1); 4].into_iter().chain([(0, 0); OTHERS]);
    assert_eq!(delta(&counts(row), &before), refill.collect::<Vec<_>>());
    // other bounds: the frames too
    let before = counts(row);
    let x1 = g.x[1] + 0.1;
    let r = p.session.set_field("workspace.x[1]", &format!("{x1}"));
    p.done(r).unwrap();
    let all = [(2, 1); 4].into_iter().chain([(0, 0); OTHERS]);
    assert_eq!(delta(&counts(row), &before), all.collect::<Vec<_>>());
    // a partner twice as stiff: M's normalisation changes, so M's cells alone are refilled
    let mut d = p.session.design().clone();
    let m = d.transmission.len();
    let stiffer = d
        .axial_stiffness
        .values(m)
        .iter()
        .map(|v| 2.0 * v)
        .collect();
    d.axial_stiffness = cdpr::design::AxialStiffness::PerActuator(stiffer);
    p.session.set_partner_json(&d.to_json()).unwrap();
    let before = counts(row);
    let r = p.session.set_compare(true);
    p.done(r).unwrap();
    let m = (1, 1);
    let norm = [(1, 0), (1, 0), m, (1, 0)]
        .into_iter()
        .chain([(0, 0); OTHERS]);
    assert_eq!(delta(&counts(row), &before), norm.collect::<Vec<_>>());
    assert_eq!(
        counts(&logs.rows[1]),
        drawn,
        "the partner's row, drawn whole"
    );
}

#[test]
fn pixels_of_the_maps_and_the_robot_view_are_poses_and_anchors() {
    let (mut p, logs) = page("fig3a");
    p.layout(None).unwrap();
    let g = p.session.primary().maps.grid;
    let (w, h) = logs.rows[0][0].borrow().device;
    let layout = MapLayout::with_scale(w, h, 2.0).fit_to(&g);
    let (x, y) = (g.x_at(5), g.y_at(7));
    let (px, py) = layout.to_px(x, y, &g);
    let (qx, qy) = p.pose_at(0, px, py).unwrap();
    // the layout's own inverse, to rounding
    assert!(
        (qx - x).abs() < 1e-12 && (qy - y).abs() < 1e-12,
        "{qx} {qy}"
    );
    assert_eq!(p.hover(0, px, py), p.session.hover(0, qx, qy));
    assert_eq!(
        (p.pose_at(0, 1.0, 1.0), p.hover(0, 1.0, 1.0)),
        (None, String::new())
    );
    assert_eq!(p.pose_at(1, px, py), None, "no partner row");
    assert!(!p.click_map(0, 1.0, 1.0).unwrap());
    assert!(p.click_map(0, px, py).unwrap());
    assert_eq!(p.session.pose(), (qx, qy));
    // the robot view: 600 x 600 device px at 2
    let d = p.session.design().clone();
    let view = RobotView::with_scale(600, 600, 2.0, &d);
    let (ax, ay) = view.to_px(d.cables[0].base[0], d.cables[0].base[1]);
    assert_eq!(p.anchor_px(0), Some((ax / 2.0, ay / 2.0)));
    assert!(p.robot_hit(ax, ay) && !p.robot_hit(1.0, 1.0));
    assert_eq!(p.robot_down(1.0, 1.0).unwrap(), None);
    let j = p.robot_down(ax, ay).unwrap().unwrap();
    assert_eq!(Some(j), view.hit_anchor(ax, ay));
    // a drag 30 px up and left, out of the frame's box: the anchors move to the pixel (to the
    // mm), the view stays still
    let moved = p.robot_move(ax - 30.0, ay - 30.0).unwrap();
    assert_eq!(moved, p.session.group_of(j));
    let (mx, my) = view.to_m(ax - 30.0, ay - 30.0);
    let b = p.session.design().cables[j].base;
    assert_eq!(b, [(mx * 1e3).round() / 1e3, (my * 1e3).round() / 1e3]);
    let (bx, by) = view.to_px(b[0], b[1]);
    assert_eq!(p.anchor_px(j), Some((bx / 2.0, by / 2.0)));
    p.robot_up().unwrap();
    assert_eq!(p.session.history_state(), [true, false]);
    // released: the next drawing refits the view to the moved anchors
    let r = p.session.set_pose(qx, qy);
    p.done(r).unwrap();
    let refit = RobotView::with_scale(600, 600, 2.0, p.session.design());
    let (rx, ry) = refit.to_px(b[0], b[1]);
    assert_eq!(p.anchor_px(j), Some((rx / 2.0, ry / 2.0)));
    assert!(
        (rx - bx).abs() > 1.0,
        "the refit view is another: {rx} {bx}"
    );
    let k = p.select_anchor(1).unwrap();
    assert_eq!(k, p.session.selected());
    assert!(k.is_some());
}

static TICKS: AtomicU64 = AtomicU64::new(0);
static FRAME: AtomicU64 = AtomicU64::new(0);

#[test]
fn each_redraw_is_timed_and_reported() {
    common::fonts();
    let tick = || TICKS.fetch_add(1, Ordering::SeqCst) as f64;
    let told = |ms: f64| FRAME.store(ms.to_bits(), Ordering::SeqCst);
    let f = || Fake(log(400.0, None, 1.0));
    let canvases = Canvases {
        robot: f(),
        rows: [
            (0..Panel::ALL.len()).map(|_| f()).collect(),
            (0..Panel::ALL.len()).map(|_| f()).collect(),
        ],
        forces: None,
    };
    let s = Session::with_clock("fig3a", system_clock).unwrap();
    let mut p = Page::new(s, canvases, tick, told);
    p.layout(None).unwrap();
    // the clock ticks once at the start and once at the end of a redraw
    let sum = p.summary();
    assert_eq!(sum.draw_ms, 1.0);
    let total = 1.0 + p.session.primary().compute_ms;
    assert_eq!(sum.total_ms, total);
    assert_eq!(f64::from_bits(FRAME.load(Ordering::SeqCst)), total);
}

#[test]
fn a_designs_map_is_drawn_whole_on_its_canvas() {
    common::fonts();
    let robot = Robot::new(&presets::get("fig3a").unwrap()).unwrap();
    let l = log(10.0, Some(400.0), 1.0);
    canvas::draw_design_map(Fake(l.clone()), &robot, MapKind::StiffnessMagnitude).unwrap();
    let (maps, _) = grid::evaluate(&robot, &Grid::of(&robot));
    let mut want = Vec::new();
    let norm = maps.max(MapKind::StiffnessMagnitude);
    panel::rgba(MapKind::StiffnessMagnitude, &maps, norm, &mut want);
    let l = l.borrow();
    assert_eq!((l.areas, l.puts), (2, 1));
    let (nx, ny) = (maps.grid.nx as u32, maps.grid.ny as u32);
    assert_eq!(l.cells, Some((want, (nx, ny))));
    let (w, h) = panel::size(400.0, &maps.grid, None).unwrap();
    assert_eq!(l.device, panel::device_size(w, h, 1.0));
    assert!(l.pixels > 0);
}

/// A grid finer than the plot is coloured on sampled cells, one a device pixel: each sampled
/// cell holds the grid cell under its centre (found here geometrically, from the centre's
/// coordinates, not from the code's integer formula), so every panel's pixels are those of
/// the full maps coloured and then picked at those cells (colouring is per cell); a grid no
/// finer than the plot is not sampled.
#[test]
fn a_grid_finer_than_the_plot_is_coloured_on_the_cells_under_the_pixels() {
    let mut s = Session::new("rigid4x").unwrap(); // rigid: interference and orientation maps
    s.set_field("workspace.nx", "300").unwrap();
    s.set_field("workspace.ny", "211").unwrap();
    let slot = s.primary();
    let src = slot.source();
    let g = slot.maps.grid;
    assert!(canvas::sampled(src, (300, 211)).is_none());
    assert!(canvas::sampled(src, (400, 300)).is_none());
    let (w, h) = (97, 64);
    let (maps, rigid) = canvas::sampled(src, (w, h)).unwrap();
    assert_eq!(
        (maps.grid.nx, maps.grid.ny, maps.grid.x, maps.grid.y),
        (w, h, g.x, g.y)
    );
    let under = |i: usize, n: usize, m: usize, lo: f64, hi: f64| {
        let c = lo + (i as f64 + 0.5) * (hi - lo) / m as f64;
        (((c - lo) / ((hi - lo) / n as f64)).floor() as usize).min(n - 1)
    };
    let small = cdpr::session::panel::Source {
        maps: &maps,
        rigid: Some(&rigid),
        ..src
    };
    let norm = slot.m_max;
    let mut shown = 0;
    for p in Panel::ALL {
        if !p.shown(src) {
            continue;
        }
        assert!(p.shown(small), "{p:?} lost by the sampling");
        shown += 1;
        let (mut full, mut few) = (Vec::new(), Vec::new());
        p.rgba(src, norm, &mut full);
        p.rgba(small, norm, &mut few);
        for j in 0..h {
            // image rows run from the top: image row r is map row ny - 1 - r
            let fj = g.ny - 1 - under(h - 1 - j, g.ny, h, g.y[0], g.y[1]);
            for i in 0..w {
                let fi = under(i, g.nx, w, g.x[0], g.x[1]);
                let (a, b) = (4 * (fj * g.nx + fi), 4 * (j * w + i));
                assert_eq!(few[b..b + 4], full[a..a + 4], "{p:?} at ({i}, {j})");
            }
        }
    }
    assert!(
        shown >= 6,
        "rigid4x shows the four maps, the orientation and the interference"
    );
}

/// On the page, a grid finer than the plot puts the sampled cells (one a device pixel of the
/// plot, coloured as `canvas::sampled` gives them); a new pose puts nothing, a new design
/// puts newly sampled cells.
#[test]
fn a_fine_grid_is_put_as_the_plots_cells_and_kept_while_only_the_pose_moves() {
    let (mut p, logs) = page("fig3a");
    for f in ["workspace.nx", "workspace.ny"] {
        let r = p.session.set_field(f, "700");
        p.done(r).unwrap();
    }
    p.layout(None).unwrap();
    let row = &logs.rows[0];
    let check = |p: &Page<Fake>| {
        let s = p.session.primary();
        let l = row[0].borrow();
        let layout = MapLayout::with_scale(l.device.0, l.device.1, 2.0).fit_to(&s.maps.grid);
        let plot = (layout.plot.w as usize, layout.plot.h as usize);
        assert!(
            plot.0 < 700 && plot.1 < 700,
            "the plot {plot:?} is finer than the grid"
        );
        let (maps, rigid) = canvas::sampled(s.source(), plot).unwrap();
        let small = panel::Source {
            maps: &maps,
            rigid: Some(&rigid),
            ..s.source()
        };
        let mut want = Vec::new();
        Panel::ALL[0].rgba(small, p.session.norm(), &mut want);
        assert_eq!(l.cells, Some((want, (plot.0 as u32, plot.1 as u32))));
        // shown crisp: a cell a pixel
        assert_eq!(l.shown, Some((layout.plot, false)));
    };
    check(&p);
    let before = counts(row);
    let g = p.session.primary().maps.grid;
    let r = p.session.set_pose(g.x_at(10), g.y_at(20));
    p.done(r).unwrap();
    assert_eq!(
        delta(&counts(row), &before)[0],
        (1, 0),
        "a pose: overlays only"
    );
    let x = p.session.design().cables[0].base[0] + 0.05;
    let r = p.session.set_field("cables[0].base[0]", &format!("{x}"));
    p.done(r).unwrap();
    check(&p);
}

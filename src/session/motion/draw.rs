//! The Motion panel's drawings: the path as [`runs`] (feasible parts solid, the infeasible
//! intervals red), drawn over a map ([`on_map`]) and over the robot view ([`on_robot`]: the
//! path, the waypoints numbered, and at the time scrubbed the cables at that sample coloured
//! and sized by its tensions); the plots against time ([`draw_plot`]: q, q̇ and tau per
//! actuator in the actuators' colours, the tension bounds, the capacity margin, the infeasible
//! intervals shaded, the time scrubbed as a line).

use super::{Computed, MotionPart};
use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::motion::Scratchpad;
use crate::render::palette::actuator_rgb;
use crate::render::robot::{RobotView, actuator_of, platform_point_at};
use crate::render::{
    Axis, DrawResult, GREY, INK, Shift, Tick, format_tick, nice_ticks, stroke, text_style, tick,
};
use crate::session::canvas::{MapPane, RobotPane, Surface, draw_on, scale_of};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// The colour of the feasible parts of the path.
pub const FEASIBLE: RGBColor = RGBColor(20, 20, 20);
/// The colour of its infeasible parts.
pub const INFEASIBLE: RGBColor = RGBColor(214, 39, 40);

/// One part of the path drawn in one style: the time span it covers, whether it is an
/// infeasible interval, and its points (x, y), m: the pose at its start, every sample inside,
/// the pose at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// [t_start, t_end], s.
    pub t: [f64; 2],
    /// Whether it is one of the path's infeasible intervals.
    pub infeasible: bool,
    /// Its points.
    pub points: Vec<[f64; 2]>,
}

/// The path cut at the ends of its infeasible intervals: the runs alternate, the red ones
/// exactly the intervals (a one-instant interval is a run of one point).
pub fn runs(c: &Computed) -> Vec<Run> {
    let p = &c.path;
    let Some(&end) = p.t.last() else {
        return Vec::new();
    };
    let mut cuts = vec![(p.t[0], false)];
    for iv in &p.infeasible {
        cuts.push((iv[0], true));
        cuts.push((iv[1], false));
    }
    cuts.push((end, false));
    let at = |t: f64| {
        let q = c.motion.interpolation().state(t).pose;
        [q[0], q[1]]
    };
    let mut out = Vec::new();
    for w in cuts.windows(2) {
        let ((a, bad), (b, _)) = (w[0], w[1]);
        if b < a || (b == a && !bad) {
            continue;
        }
        let mut points = vec![at(a)];
        let inside = (p.t.iter().enumerate()).filter(|&(_, &t)| t > a && t < b);
        points.extend(inside.map(|(i, _)| [p.pose[i][0], p.pose[i][1]]));
        if b > a {
            points.push(at(b));
        }
        out.push(Run {
            t: [a, b],
            infeasible: bad,
            points,
        });
    }
    out
}

fn drawing<E: std::fmt::Debug>(e: E) -> Error {
    Error::internal(format!("drawing failed: {e:?}"))
}

fn ip(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

/// Draws `runs` through `to_px` (metres to pixels), `w` px wide.
fn draw_runs<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[Run],
    to_px: &dyn Fn(f64, f64) -> (f64, f64),
    w: f64,
) -> DrawResult<DB> {
    for r in runs {
        let colour = if r.infeasible { INFEASIBLE } else { FEASIBLE };
        let px: Vec<(i32, i32)> = r.points.iter().map(|p| ip(to_px(p[0], p[1]))).collect();
        let style = stroke(colour, if r.infeasible { 1.5 * w } else { w }, 1.0);
        if px.len() == 1 {
            let d = (1.5 * w).round() as i32;
            root.draw(&Circle::new(px[0], d.max(2), colour.filled()))?;
        } else {
            root.draw(&PathElement::new(px, style))?;
        }
    }
    Ok(())
}

/// Draws the edited design's path over a map pane of `grid` of row `row` (row 0 alone, the
/// edited design's; nothing without a path).
pub fn on_map<S: Surface>(
    pane: &MapPane<S>,
    row: usize,
    grid: &Grid,
    m: MotionPart<'_>,
) -> Result<()> {
    let Some(c) = m.path().filter(|_| row == 0) else {
        return Ok(());
    };
    let layout = pane.layout(grid);
    let runs = runs(&c);
    let to_px = |x: f64, y: f64| layout.to_px(x, y, grid);
    let at = m.time().map(|t| c.motion.interpolation().state(t).pose);
    draw_on(&pane.surface, |root| {
        draw_runs(root, &runs, &to_px, 2.0 * layout.scale)?;
        if let Some(p) = at {
            let (x, y) = ip(to_px(p[0], p[1]));
            let r = (4.0 * layout.scale).round() as i32;
            root.draw(&Circle::new((x, y), r, WHITE.filled()))?;
            root.draw(&Circle::new((x, y), r, stroke(INK, 1.5, layout.scale)))?;
        }
        Ok(())
    })
}

/// The waypoint under device pixel (px, py) of the robot view, if any (within 9 CSS px of
/// its marker).
pub fn hit_waypoint<S: Surface>(
    pane: &RobotPane<S>,
    m: MotionPart<'_>,
    px: f64,
    py: f64,
) -> Option<usize> {
    let view = pane.view()?;
    let tr = m.session.primary.design.trajectory.as_ref()?;
    let r = 9.0 * view.scale;
    let d = |w: &crate::motion::Waypoint| {
        let (x, y) = view.to_px(w.pose[0], w.pose[1]);
        (x - px).hypot(y - py)
    };
    let best = (tr.points.iter().enumerate()).min_by(|a, b| d(a.1).total_cmp(&d(b.1)))?;
    (d(best.1) <= r).then_some(best.0)
}

/// Where waypoint `i` is drawn on the robot view, CSS px from its corner.
pub fn waypoint_px<S: Surface>(
    pane: &RobotPane<S>,
    m: MotionPart<'_>,
    i: usize,
) -> Option<(f64, f64)> {
    let tr = m.session.primary.design.trajectory.as_ref()?;
    let p = &tr.points.get(i)?.pose;
    pane.css_px(p[0], p[1])
}

/// Draws the path over the robot view, its waypoints numbered (the one dragged filled), and
/// at the time scrubbed the cables at that sample: each in its actuator's colour, as wide as
/// its tension's share of the bound; red and dashed where no tensions hold the sample.
pub fn on_robot<S: Surface>(pane: &RobotPane<S>, m: MotionPart<'_>) -> Result<()> {
    let (Some(view), Some(c)) = (pane.view(), m.path()) else {
        return Ok(());
    };
    let d = &m.session.primary.design;
    let runs = runs(&c);
    let s = view.scale;
    let to_px = |x: f64, y: f64| view.to_px(x, y);
    let root = pane.surface.area()?;
    draw_runs(&root, &runs, &to_px, 2.0 * s).map_err(drawing)?;
    if let Some(t) = m.time() {
        sample_cables(&root, view, &c, d, t).map_err(drawing)?;
    }
    if let Some(tr) = &d.trajectory {
        for (i, w) in tr.points.iter().enumerate() {
            let (x, y) = ip(view.to_px(w.pose[0], w.pose[1]));
            let r = (6.0 * s).round() as i32;
            let fill = if m.grabbed() == Some(i) { INK } else { WHITE };
            root.draw(&Circle::new((x, y), r, fill.filled()))
                .map_err(drawing)?;
            root.draw(&Circle::new((x, y), r, stroke(INK, 1.5, s)))
                .map_err(drawing)?;
            let at = (x + r + (2.0 * s) as i32, y - r);
            let font = text_style(11.0 * s, INK, HPos::Left, VPos::Bottom);
            root.draw(&Text::new(format!("{}", i + 1), at, font))
                .map_err(drawing)?;
        }
    }
    root.present().map_err(drawing)
}

fn sample_cables<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    c: &Computed,
    d: &crate::Design,
    t: f64,
) -> DrawResult<DB> {
    let mut w = Scratchpad::new();
    c.motion.sample(t, &mut w);
    let smp = &w.sample;
    let pose = (smp.state.pose[0], smp.state.pose[1], smp.state.pose[2]);
    let s = view.scale;
    let tmax = c.motion.forces().map(|f| f.tmax.clone());
    for j in 0..d.cables.len() {
        let Some(i) = actuator_of(d, j) else { continue };
        let a = d.cables[j].base;
        let b = platform_point_at(d, j, pose);
        let (pa, pb) = (ip(view.to_px(a[0], a[1])), ip(view.to_px(b[0], b[1])));
        match (&smp.tensions, &tmax) {
            (Some(tau), Some(tmax)) => {
                let share = (tau[i] / tmax[i].max(1e-12)).clamp(0.0, 1.0);
                let (r, g, bl) = actuator_rgb(i);
                let style = stroke(RGBColor(r, g, bl), 1.0 + 5.0 * share, s);
                root.draw(&PathElement::new(vec![pa, pb], style))?;
            }
            (None, Some(_)) => {
                let style = stroke(INFEASIBLE, 2.0, s);
                root.draw(&PathElement::new(vec![pa, pb], style))?;
            }
            _ => {}
        }
    }
    let label = format!(
        "t = {t:.2} s{}",
        if smp.infeasible() { ": infeasible" } else { "" }
    );
    let colour = if smp.infeasible() { INFEASIBLE } else { INK };
    let at = ((8.0 * s) as i32, (view.height as f64 - 8.0 * s) as i32);
    root.draw(&Text::new(
        label,
        at,
        text_style(12.0 * s, colour, HPos::Left, VPos::Bottom),
    ))
}

/// One of the Motion panel's plots against time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plot {
    /// q_i = (C l)_i, m.
    Lengths,
    /// q̇_i, m/s.
    Speeds,
    /// tau_i, N, with the tension bounds.
    Tensions,
    /// The capacity margin, N.
    Margin,
}

impl Plot {
    /// Every plot, in the panel's order.
    pub const ALL: [Plot; 4] = [Plot::Lengths, Plot::Speeds, Plot::Tensions, Plot::Margin];

    /// Its name: the canvas is `#motion-<name>`.
    pub fn name(self) -> &'static str {
        match self {
            Plot::Lengths => "q",
            Plot::Speeds => "qdot",
            Plot::Tensions => "tau",
            Plot::Margin => "margin",
        }
    }

    fn title(self) -> &'static str {
        match self {
            Plot::Lengths => "actuator lengths q = C l (m)",
            Plot::Speeds => "actuator speeds dq/dt = C dl/dt (m/s)",
            Plot::Tensions => "tensions τ (N), bounds dashed",
            Plot::Margin => "capacity margin (N)",
        }
    }

    /// Its lines: (actuator or None for a single black line, value per sample (NaN where
    /// undefined)).
    fn series(self, c: &Computed) -> Vec<(Option<usize>, Vec<f64>)> {
        let p = &c.path;
        let per = |f: &dyn Fn(usize, usize) -> f64| -> Vec<(Option<usize>, Vec<f64>)> {
            (0..p.m)
                .map(|a| (Some(a), (0..p.len()).map(|i| f(i, a)).collect()))
                .collect()
        };
        match self {
            Plot::Lengths => per(&|i, a| p.actuator_lengths(i)[a]),
            Plot::Speeds => per(&|i, a| p.actuator_speeds(i)[a]),
            Plot::Tensions => per(&|i, a| p.tensions(i).map_or(f64::NAN, |t| t[a])),
            Plot::Margin => {
                let v = (p.capacity_margin.iter()).map(|m| m.unwrap_or(f64::NAN));
                vec![(None, v.collect())]
            }
        }
    }
}

/// The value range of `lines` and `extra`, padded by 5 % (a flat range by ±1).
fn range(lines: &[(Option<usize>, Vec<f64>)], extra: &[f64]) -> (f64, f64) {
    let all = lines.iter().flat_map(|l| l.1.iter()).chain(extra);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in all.filter(|v| v.is_finite()) {
        (lo, hi) = (lo.min(v), hi.max(v));
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
    (lo - pad, hi + pad)
}

/// Draws `plot` of the path on `s`, as wide as it is and 170 CSS px tall: the infeasible
/// intervals shaded, one line per actuator in its colour (broken where undefined), the
/// tension bounds dashed on the tau plot, zero on the margin plot, the time `at` as a line.
pub fn draw_plot<S: Surface>(s: &mut S, c: &Computed, plot: Plot, at: Option<f64>) -> Result<()> {
    let w = s.client_width();
    if w < 20.0 {
        return Ok(());
    }
    let scale = scale_of(s.device_ratio());
    let device = crate::session::panel::device_size(w, 170.0, scale);
    s.resize(None, 170.0, device);
    draw_on(s, |root| plot_on(root, c, plot, at, scale))
}

/// The plot's frame: pixel rectangle (x0, y0, x1, y1) and the transforms.
struct Frame {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    t: (f64, f64),
    v: (f64, f64),
}

impl Frame {
    fn px(&self, t: f64, v: f64) -> (i32, i32) {
        let x = self.x0 + (t - self.t.0) / (self.t.1 - self.t.0) * (self.x1 - self.x0);
        let y = self.y1 - (v - self.v.0) / (self.v.1 - self.v.0) * (self.y1 - self.y0);
        ip((x, y.clamp(self.y0 - 2.0, self.y1 + 2.0)))
    }
}

fn plot_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &Computed,
    plot: Plot,
    at: Option<f64>,
    s: f64,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let p = &c.path;
    let lines = plot.series(c);
    let spec = c.motion.forces();
    let mut extra = Vec::new();
    if let (Plot::Tensions, Some(f)) = (plot, spec) {
        extra.extend(f.tmin.iter().chain(&f.tmax));
    }
    if plot == Plot::Margin {
        extra.push(0.0);
    }
    let (t0, t1) = (p.t[0], p.t[p.len() - 1].max(p.t[0] + 1e-9));
    let f = Frame {
        x0: 58.0 * s,
        y0: 24.0 * s,
        x1: f64::from(w) - 12.0 * s,
        y1: f64::from(h) - 34.0 * s,
        t: (t0, t1),
        v: range(&lines, &extra),
    };
    // the infeasible intervals, shaded
    for iv in &p.infeasible {
        let (a, b) = (f.px(iv[0], f.v.1), f.px(iv[1], f.v.0));
        let b = (b.0.max(a.0 + 1), b.1);
        root.draw(&Rectangle::new([a, b], RGBColor(250, 214, 214).filled()))?;
    }
    axes(root, &f, plot, s)?;
    if let (Plot::Tensions, Some(spec)) = (plot, spec) {
        // each bound once: grey when every actuator has it, else in its actuator's colour
        let mut drawn: Vec<f64> = Vec::new();
        for (a, bounds) in spec.tmin.iter().zip(&spec.tmax).enumerate() {
            for (&&v, all) in [bounds.0, bounds.1].iter().zip([&spec.tmin, &spec.tmax]) {
                let shared = all.iter().all(|&o| o == v);
                if shared && drawn.contains(&v) {
                    continue;
                }
                drawn.push(v);
                let (r, g, b) = actuator_rgb(a);
                let colour = if shared { GREY } else { RGBColor(r, g, b) };
                let (pa, pb) = (f.px(t0, v), f.px(t1, v));
                let line = [pa, pb].map(|p| (f64::from(p.0), f64::from(p.1)));
                let style = stroke(colour, 1.0, s);
                crate::render::dashed_polyline(root, &line, 6.0 * s, 4.0 * s, style)?;
            }
        }
    }
    if plot == Plot::Margin {
        let (pa, pb) = (f.px(t0, 0.0), f.px(t1, 0.0));
        root.draw(&PathElement::new(vec![pa, pb], stroke(GREY, 1.0, s)))?;
    }
    for (a, v) in &lines {
        let colour = a.map_or(INK, |a| {
            let (r, g, b) = actuator_rgb(a);
            RGBColor(r, g, b)
        });
        let mut run: Vec<(i32, i32)> = Vec::new();
        for (i, &y) in v.iter().enumerate() {
            if y.is_finite() {
                run.push(f.px(p.t[i], y));
                continue;
            }
            flush(root, &mut run, colour, s)?;
        }
        flush(root, &mut run, colour, s)?;
    }
    if let Some(t) = at {
        let (a, b) = (f.px(t, f.v.1), f.px(t, f.v.0));
        root.draw(&PathElement::new(vec![a, b], stroke(INK, 1.0, s)))?;
    }
    Ok(())
}

fn flush<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    run: &mut Vec<(i32, i32)>,
    colour: RGBColor,
    s: f64,
) -> DrawResult<DB> {
    match run.len() {
        0 => {}
        1 => root.draw(&Circle::new(run[0], (1.5 * s) as i32, colour.filled()))?,
        _ => root.draw(&PathElement::new(
            std::mem::take(run),
            stroke(colour, 1.5, s),
        ))?,
    }
    run.clear();
    Ok(())
}

fn axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &Frame,
    plot: Plot,
    s: f64,
) -> DrawResult<DB> {
    let thin = stroke(INK, 1.0, s);
    let (x0, y0, x1, y1) = (f.x0 as i32, f.y0 as i32, f.x1 as i32, f.y1 as i32);
    root.draw(&Rectangle::new([(x0 - 1, y0 - 1), (x1, y1)], thin))?;
    root.draw(&Text::new(
        plot.title().to_string(),
        ((x0 + x1) / 2, (5.0 * s) as i32),
        text_style(13.0 * s, INK, HPos::Center, VPos::Top),
    ))?;
    let marks = Tick {
        len: (4.0 * s).round() as i32,
        gap: (3.0 * s).round() as i32,
        font: 11.0 * s,
        style: thin,
    };
    let nx = (((f.x1 - f.x0) / (70.0 * s)).round() as usize).clamp(2, 10);
    let (xt, xd) = nice_ticks(f.t.0, f.t.1, nx);
    for v in xt.into_iter().filter(|v| *v >= f.t.0 && *v <= f.t.1) {
        tick(
            root,
            &marks,
            Axis::X,
            f.px(v, f.v.0).0,
            y1,
            format_tick(v, xd),
        )?;
    }
    root.draw(&Text::new(
        "t (s)".to_string(),
        (x1, y1 + (30.0 * s) as i32),
        text_style(11.0 * s, INK, HPos::Right, VPos::Bottom),
    ))?;
    let (yt, yd) = nice_ticks(f.v.0, f.v.1, 4);
    for v in yt.into_iter().filter(|v| *v >= f.v.0 && *v <= f.v.1) {
        tick(
            root,
            &marks,
            Axis::Y,
            f.px(f.t.0, v).1,
            x0,
            format_tick(v, yd),
        )?;
    }
    Ok(())
}

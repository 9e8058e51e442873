//! The forces at one pose, drawn: the tensions against their bounds ([`draw_tension_bars`]),
//! the available wrench set W with the required box inside it ([`draw_wrench_set`]; n = 2 the
//! polygon in force space, n = 3 its slice at the required moment), the feasible tension
//! polygon for m = n + 2 ([`draw_tension_polygon`]), all three side by side
//! ([`draw_forces`]), and the cables' tensions over the robot view ([`draw_cable_tensions`]).
//!
//! Beside the paper's four maps, the two force maps ([`ForceMap`]: the wrench-feasible
//! workspace and the capacity margin on a diverging scale centred on 0), their dashed
//! boundary ([`wfw_boundary`]) and their SVG row for the exported figure ([`force_maps_svg`]).
//!
//! [`ForceView`] holds what they draw, computed by [`ForceView::at`] from the core
//! ([`crate::statics::pose_forces`], [`crate::forces`]); tests build one by hand.

use super::chart::{MapFrame, MapLayout, draw_map_frame, draw_overlay};
use super::colormap::Colormap;
use super::contour::wcw_boundary;
use super::figure::image_tag;
use super::heatmap::{ColourScale, fill_pixels};
use super::palette::actuator_rgb;
use super::robot::{RobotView, actuator_of, platform_point_at};
use super::{
    DrawResult, GREY, INK, Shift, bold_style, format_tick, nice_ticks, stroke, text_style,
};
use crate::design::Design;
use crate::forces::{self, ForceSpec, Required};
use crate::grid::Maps;
use crate::robot::Robot;
use crate::statics::{PoseForces, pose_forces_for};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Inside W, the required box held.
pub const HELD: RGBColor = RGBColor(0, 128, 72);
/// The required box not held, "infeasible".
pub const NOT_HELD: RGBColor = RGBColor(200, 30, 30);
/// The fill of W and of the tension polygon.
pub const SET_FILL: RGBColor = RGBColor(198, 219, 239);
/// The outline of W and of the tension polygon.
pub const SET_LINE: RGBColor = RGBColor(33, 102, 172);

/// The feasible tension polygon in null-space coordinates (N) and the chosen tensions' point.
pub type TensionPicture = (Vec<[f64; 2]>, Option<[f64; 2]>);

/// The force analysis at one pose, as the pictures need it.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceView {
    /// n: 2 (point) or 3 (rigid).
    pub dof: usize,
    /// tau_min_i, N.
    pub tmin: Vec<f64>,
    /// tau_max_i, N.
    pub tmax: Vec<f64>,
    /// Feasibility, margin, tensions and their margin.
    pub forces: PoseForces,
    /// W (n = 2) or its slice at the required moment (n = 3) in force space, N,
    /// counter-clockwise; empty when the slice is empty.
    pub wrench_set: Vec<[f64; 2]>,
    /// The required box: centre -load and half-widths (moment over L for n = 3).
    pub required: Required,
    /// For m = n + 2: the feasible tension polygon in null-space coordinates (N) and the
    /// chosen tensions' point in it (when there are tensions).
    pub tension_polygon: Option<TensionPicture>,
}

impl ForceView {
    /// The analysis of `robot` at (x, y, phi) with the bounds and load of `spec`; `None` where
    /// the pose has none (a cable of zero length).
    pub fn at(robot: &Robot, spec: &ForceSpec, x: f64, y: f64, phi: f64) -> Option<ForceView> {
        ForceView::at_for(robot, spec, (x, y, phi), spec.required(phi))
    }

    /// [`ForceView::at`] at the pose (x, y, phi) with another required box than the platform's
    /// at rest: `required`, e.g. a path's sample with its inertia
    /// ([`ForceSpec::required_moving`]).
    pub fn at_for(
        robot: &Robot,
        spec: &ForceSpec,
        (x, y, phi): (f64, f64, f64),
        required: Required,
    ) -> Option<ForceView> {
        let a = robot.analyse(x, y, phi).ok()?;
        let pf = pose_forces_for(robot, spec, &a, &required);
        let w = &a.wrench_matrix;
        let m = w.ncols();
        let (t0, t1) = (&spec.tmin, &spec.tmax);
        let point = |poly: forces::TensionPolygon, tau: &Option<Vec<f64>>| {
            let z = tau.as_deref().map(|t| poly.coordinates(t));
            (poly.vertices, z)
        };
        let (wrench_set, tension_polygon) = if w.nrows() == 2 {
            let cols: Vec<[f64; 2]> = (0..m).map(|i| [w[(0, i)], w[(1, i)]]).collect();
            let tp = forces::tension_polygon(&cols, t0, t1, required.centre2());
            (
                forces::wrench_polygon_2d(&cols, t0, t1),
                tp.map(|p| point(p, &pf.tensions)),
            )
        } else {
            let inv_l = 1.0 / robot.characteristic_length();
            let cols: Vec<[f64; 3]> = (0..m)
                .map(|i| [w[(0, i)], w[(1, i)], w[(2, i)] * inv_l])
                .collect();
            let tp = forces::tension_polygon(&cols, t0, t1, required.centre);
            (
                forces::wrench_slice_3d(&cols, t0, t1, required.centre[2]),
                tp.map(|p| point(p, &pf.tensions)),
            )
        };
        Some(ForceView {
            dof: spec.dof,
            tmin: t0.clone(),
            tmax: t1.clone(),
            forces: pf,
            wrench_set,
            required,
            tension_polygon,
        })
    }
}

/// The pixel box of one picture.
#[derive(Debug, Clone, Copy)]
struct Area {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

/// A frame of equal aspect mapping the box `lo`..`hi` (data units) into `a`.
struct Fit {
    a: Area,
    lo: [f64; 2],
    k: f64,
    off: [f64; 2],
}

impl Fit {
    fn new(a: Area, lo: [f64; 2], hi: [f64; 2]) -> Fit {
        let span = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
        let k = (a.w / span[0]).min(a.h / span[1]);
        let off = [0.5 * (a.w - k * span[0]), 0.5 * (a.h - k * span[1])];
        Fit { a, lo, k, off }
    }

    fn px(&self, p: [f64; 2]) -> (i32, i32) {
        let x = self.a.x + self.off[0] + (p[0] - self.lo[0]) * self.k;
        let y = self.a.y + self.a.h - self.off[1] - (p[1] - self.lo[1]) * self.k;
        (x.round() as i32, y.round() as i32)
    }
}

/// The box holding `points`, padded by 8 % (at least a unit wide).
fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points
        .iter()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
    {
        for a in 0..2 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    if lo[0] > hi[0] {
        return ([-1.0; 2], [1.0; 2]);
    }
    let pad = 0.08 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
    ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad])
}

/// Axes through the origin (when in view) and a title.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fit: &Fit,
    hi: [f64; 2],
    labels: [&str; 2],
    s: f64,
) -> DrawResult<DB> {
    let (lo, a) = (fit.lo, fit.a);
    let axis = stroke(GREY, 1.0, s);
    if lo[1] <= 0.0 && hi[1] >= 0.0 {
        root.draw(&PathElement::new(
            vec![fit.px([lo[0], 0.0]), fit.px([hi[0], 0.0])],
            axis,
        ))?;
    }
    if lo[0] <= 0.0 && hi[0] >= 0.0 {
        root.draw(&PathElement::new(
            vec![fit.px([0.0, lo[1]]), fit.px([0.0, hi[1]])],
            axis,
        ))?;
    }
    let font = 11.0 * s;
    let (x1, y1) = fit.px(hi);
    let x0 = (a.x + a.w).min(f64::from(x1)) as i32;
    root.draw(&Text::new(
        labels[0].to_string(),
        (x0, (a.y + a.h) as i32 + (3.0 * s) as i32),
        text_style(font, GREY, HPos::Right, VPos::Top),
    ))?;
    root.draw(&Text::new(
        labels[1].to_string(),
        ((a.x - 2.0 * s) as i32, y1.max(a.y as i32)),
        text_style(font, GREY, HPos::Right, VPos::Top),
    ))
}

fn title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: Area,
    text: &str,
    s: f64,
) -> DrawResult<DB> {
    root.draw(&Text::new(
        text.to_string(),
        ((a.x + 0.5 * a.w) as i32, (a.y - 20.0 * s) as i32),
        bold_style(12.0 * s, INK, HPos::Center, VPos::Top),
    ))
}

/// The plotting box of a picture in the pixel rectangle `area` (see [`inner`]), its title
/// `heading` drawn above it.
fn panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: (i32, i32, i32, i32),
    heading: &str,
    s: f64,
) -> Result<Area, DrawingAreaErrorKind<DB::ErrorType>> {
    let a = inner(area, s);
    title(root, a, heading, s)?;
    Ok(a)
}

fn note<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: Area,
    text: &str,
    colour: RGBColor,
    s: f64,
) -> DrawResult<DB> {
    root.draw(&Text::new(
        text.to_string(),
        ((a.x + 0.5 * a.w) as i32, (a.y + a.h + 16.0 * s) as i32),
        bold_style(11.0 * s, colour, HPos::Center, VPos::Top),
    ))
}

fn polygon<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fit: &Fit,
    poly: &[[f64; 2]],
    s: f64,
) -> DrawResult<DB> {
    let px: Vec<(i32, i32)> = poly.iter().map(|&p| fit.px(p)).collect();
    if px.len() >= 3 {
        root.draw(&Polygon::new(px.clone(), SET_FILL.filled()))?;
    }
    if px.len() >= 2 {
        let mut closed = px;
        closed.push(closed[0]);
        root.draw(&PathElement::new(closed, stroke(SET_LINE, 1.5, s)))?;
    }
    Ok(())
}

/// The tensions as bars against their bounds (a grey band from tau_min to tau_max per
/// actuator, the bar in the actuator's colour, its value above), or "infeasible" said plainly.
pub fn draw_tension_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: (i32, i32, i32, i32),
    v: &ForceView,
    s: f64,
) -> DrawResult<DB> {
    let a = panel(root, area, "Tensions τ (N) within their bounds", s)?;
    let m = v.tmax.len().max(1);
    let top = v.tmax.iter().copied().fold(0.0, f64::max).max(1e-9) * 1.08;
    let (ticks, d) = nice_ticks(0.0, top, 4);
    let y = |t: f64| (a.y + a.h - t / top * a.h).round() as i32;
    let font = 10.0 * s;
    for t in ticks {
        let yy = y(t);
        let grid = stroke(RGBColor(225, 225, 225), 1.0, s);
        root.draw(&PathElement::new(
            vec![(a.x as i32, yy), ((a.x + a.w) as i32, yy)],
            grid,
        ))?;
        root.draw(&Text::new(
            format_tick(t, d),
            ((a.x - 4.0 * s) as i32, yy),
            text_style(font, INK, HPos::Right, VPos::Center),
        ))?;
    }
    let slot = a.w / m as f64;
    for i in 0..v.tmax.len() {
        let x0 = a.x + slot * (i as f64 + 0.18);
        let x1 = a.x + slot * (i as f64 + 0.82);
        let band = [(x0 as i32, y(v.tmax[i])), (x1 as i32, y(v.tmin[i]))];
        root.draw(&Rectangle::new(band, RGBColor(232, 232, 232).filled()))?;
        root.draw(&Rectangle::new(band, stroke(GREY, 1.0, s)))?;
        let (r, g, b) = actuator_rgb(i);
        if let Some(t) = v.forces.tensions.as_ref().and_then(|t| t.get(i)) {
            let bx = [
                ((x0 + 0.2 * (x1 - x0)) as i32, y(*t)),
                ((x1 - 0.2 * (x1 - x0)) as i32, y(0.0)),
            ];
            root.draw(&Rectangle::new(bx, RGBColor(r, g, b).filled()))?;
            root.draw(&Text::new(
                format!("{t:.1}"),
                (((x0 + x1) * 0.5) as i32, y(*t) - (2.0 * s) as i32),
                text_style(font, INK, HPos::Center, VPos::Bottom),
            ))?;
        }
        root.draw(&Text::new(
            format!("A{}", i + 1),
            (((x0 + x1) * 0.5) as i32, y(0.0) + (3.0 * s) as i32),
            text_style(font, RGBColor(r, g, b), HPos::Center, VPos::Top),
        ))?;
    }
    match (&v.forces.tensions, v.forces.tension_margin) {
        (Some(_), Some(tm)) => note(root, a, &format!("tension margin {tm:.2} N"), HELD, s),
        _ => note(
            root,
            a,
            "infeasible: no tensions within the bounds hold the load",
            NOT_HELD,
            s,
        ),
    }
}

/// W (n = 2) or its slice at the required moment (n = 3) in force space, the required box
/// inside it (green when held, red when not) and the capacity margin.
pub fn draw_wrench_set<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: (i32, i32, i32, i32),
    v: &ForceView,
    s: f64,
) -> DrawResult<DB> {
    let name = if v.dof == 2 {
        "Available wrench set W (N)"
    } else {
        "W at the required moment (N)"
    };
    let a = panel(root, area, name, s)?;
    let (c, h) = (v.required.centre2(), v.required.half2());
    let corners = [
        [c[0] - h[0], c[1] - h[1]],
        [c[0] + h[0], c[1] - h[1]],
        [c[0] + h[0], c[1] + h[1]],
        [c[0] - h[0], c[1] + h[1]],
    ];
    let mut pts = v.wrench_set.clone();
    pts.extend_from_slice(&corners);
    pts.push([0.0, 0.0]);
    let (lo, hi) = bounds(&pts);
    let fit = Fit::new(a, lo, hi);
    polygon(root, &fit, &v.wrench_set, s)?;
    frame(root, &fit, hi, ["fx", "fy"], s)?;
    let held = v.forces.wrench_feasible;
    let colour = if held { HELD } else { NOT_HELD };
    let mut bx: Vec<(i32, i32)> = corners.iter().map(|&p| fit.px(p)).collect();
    bx.push(bx[0]);
    root.draw(&PathElement::new(bx, stroke(colour, 2.0, s)))?;
    let (cx, cy) = fit.px(c);
    root.draw(&Circle::new((cx, cy), (3.0 * s) as i32, colour.filled()))?;
    let text = match v.forces.capacity_margin {
        Some(m) if held => format!("held: capacity margin {m:.2} N"),
        Some(m) => format!("infeasible: the box sticks out by {:.2} N", -m),
        None => "infeasible: W is flat (rank A < n)".to_string(),
    };
    note(root, a, &text, colour, s)
}

/// For m = n + 2: the feasible tensions in the null space of A (a polygon in z, N) and the
/// chosen tensions' point.
pub fn draw_tension_polygon<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: (i32, i32, i32, i32),
    v: &ForceView,
    s: f64,
) -> DrawResult<DB> {
    let a = panel(root, area, "Feasible tensions (null space of A)", s)?;
    let Some((poly, z)) = &v.tension_polygon else {
        return Ok(());
    };
    let mut pts = poly.clone();
    pts.extend(z.iter().copied());
    pts.push([0.0, 0.0]);
    let (lo, hi) = bounds(&pts);
    let fit = Fit::new(a, lo, hi);
    polygon(root, &fit, poly, s)?;
    frame(root, &fit, hi, ["z₁", "z₂"], s)?;
    if let Some(z) = z {
        root.draw(&Circle::new(fit.px(*z), (4.0 * s) as i32, INK.filled()))?;
    }
    if poly.is_empty() {
        return note(root, a, "empty: no tensions within the bounds", NOT_HELD, s);
    }
    note(root, a, "• the tensions of least norm", INK, s)
}

/// The plotting box of a picture in the pixel rectangle (x, y, w, h): room for the title, the
/// note and the tick labels.
fn inner(r: (i32, i32, i32, i32), s: f64) -> Area {
    let (l, t, rr, b) = (34.0 * s, 26.0 * s, 10.0 * s, 34.0 * s);
    Area {
        x: f64::from(r.0) + l,
        y: f64::from(r.1) + t,
        w: (f64::from(r.2) - l - rr).max(10.0),
        h: (f64::from(r.3) - t - b).max(10.0),
    }
}

/// The pictures side by side on a cleared area: the bars, W, and for m = n + 2 the tension
/// polygon.
pub fn draw_forces<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    v: &ForceView,
    s: f64,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let n = if v.tension_polygon.is_some() { 3 } else { 2 };
    let cw = w as i32 / n;
    let h = h as i32;
    draw_tension_bars(root, (0, 0, cw, h), v, s)?;
    draw_wrench_set(root, (cw, 0, cw, h), v, s)?;
    if n == 3 {
        draw_tension_polygon(root, (2 * cw, 0, cw, h), v, s)?;
    }
    Ok(())
}

/// Over the robot view: each cable again, as wide as its actuator's tension is a share of its
/// bound (1.5 to 6 CSS px), and each actuator's tension written once by its first cable.
pub fn draw_cable_tensions<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    pose: (f64, f64, f64),
    v: &ForceView,
) -> DrawResult<DB> {
    let Some(tau) = &v.forces.tensions else {
        return Ok(());
    };
    let s = view.scale;
    let mut labelled = vec![false; tau.len()];
    // the label spots taken, as (base, platform point, count): coincident cables of two
    // actuators get their labels at different places along the line
    let mut spots: Vec<([f64; 2], [f64; 2], usize)> = Vec::new();
    for j in 0..design.cables.len() {
        let Some(i) = actuator_of(design, j).filter(|&i| i < tau.len()) else {
            continue;
        };
        let a = design.cables[j].base;
        let b = platform_point_at(design, j, pose);
        let (pa, pb) = (view.to_px(a[0], a[1]), view.to_px(b[0], b[1]));
        let share = (tau[i] / v.tmax[i].max(1e-12)).clamp(0.0, 1.0);
        let (r, g, bl) = actuator_rgb(i);
        let style = ShapeStyle {
            color: RGBColor(r, g, bl).mix(0.45),
            filled: false,
            stroke_width: ((1.5 + 4.5 * share) * s).round().max(1.0) as u32,
        };
        let ip = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
        root.draw(&PathElement::new(vec![ip(pa), ip(pb)], style))?;
        if labelled[i] {
            continue;
        }
        labelled[i] = true;
        let near = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).abs() + (p[1] - q[1]).abs() < 1e-9;
        let taken = match spots
            .iter_mut()
            .find(|(sa, sb, _)| near(*sa, a) && near(*sb, b))
        {
            Some(spot) => {
                spot.2 += 1;
                spot.2 - 1
            }
            None => {
                spots.push((a, b, 1));
                0
            }
        };
        let f = 0.3 + 0.25 * (taken % 3) as f64;
        let m = (pb.0 + f * (pa.0 - pb.0), pb.1 + f * (pa.1 - pb.1));
        root.draw(&Text::new(
            format!("{:.1} N", tau[i]),
            ip(m),
            bold_style(10.0 * s, RGBColor(r, g, bl), HPos::Left, VPos::Bottom),
        ))?;
    }
    Ok(())
}

// ---------------------------------------------------------------- the two force maps

/// The two maps of the force analysis beside the paper's four.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceMap {
    /// 1 where the pose is wrench-feasible (`Maps::wrench_feasible`).
    WrenchFeasible,
    /// The capacity margin, N (`Maps::capacity_margin`), on a diverging scale centred on 0.
    CapacityMargin,
}

impl ForceMap {
    /// Both, in the page's order.
    pub const ALL: [ForceMap; 2] = [ForceMap::WrenchFeasible, ForceMap::CapacityMargin];

    /// The name used in files and on the page (as the grid's JSON names the maps).
    pub fn name(self) -> &'static str {
        match self {
            ForceMap::WrenchFeasible => "wrench_feasible",
            ForceMap::CapacityMargin => "capacity_margin",
        }
    }

    /// The map's title.
    pub fn title(self) -> &'static str {
        match self {
            ForceMap::WrenchFeasible => "Wrench-feasible workspace",
            ForceMap::CapacityMargin => "Capacity margin s",
        }
    }

    /// Title, scale, colour map and unit: the WFW in two colours; the margin from -h to h N
    /// with h the largest |s| over the map, so that 0 is the middle of the diverging map and
    /// an infeasible pose (s < 0) reads red.
    pub fn frame(self, maps: &Maps) -> MapFrame<'_> {
        let (lo, hi, cmap, unit) = match self {
            ForceMap::WrenchFeasible => (0.0, 1.0, Colormap::Wfw, ""),
            ForceMap::CapacityMargin => {
                let h = capacity_half_range(maps);
                (-h, h, Colormap::Diverging, "N")
            }
        };
        MapFrame {
            title: self.title(),
            grid: &maps.grid,
            lo,
            hi,
            cmap,
            unit,
        }
    }

    /// Writes the map's pixels (`C` = 3 or 4 bytes a pixel, top row first, see
    /// [`fill_pixels`]); nothing when the maps have no force analysis.
    pub fn pixels<const C: usize>(self, maps: &Maps, out: &mut [u8]) {
        let (nx, ny) = (maps.grid.nx, maps.grid.ny);
        let f = self.frame(maps);
        let scale = ColourScale {
            lo: f.lo,
            hi: f.hi,
            cmap: f.cmap,
        };
        match self {
            ForceMap::WrenchFeasible => {
                let v: Vec<f32> = maps.wrench_feasible.iter().map(|&w| f32::from(w)).collect();
                fill_pixels::<C>(&v, (nx, ny), scale, out);
            }
            ForceMap::CapacityMargin => {
                fill_pixels::<C>(&maps.capacity_margin, (nx, ny), scale, out)
            }
        }
    }
}

/// The largest |capacity margin| over the map (1 N when there is none), the half-range of
/// its colour scale.
pub fn capacity_half_range(maps: &Maps) -> f64 {
    let m = maps
        .capacity_margin
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |a, &v| a.max(f64::from(v).abs()));
    if m > 0.0 { m } else { 1.0 }
}

/// The dashed boundary of the wrench-feasible workspace (empty without forces).
pub fn wfw_boundary(maps: &Maps) -> Vec<[[f64; 2]; 2]> {
    if maps.wrench_feasible.len() != maps.grid.poses() {
        return Vec::new();
    }
    wcw_boundary(&maps.wrench_feasible, &maps.grid)
}

/// The two force maps side by side as SVG (frames and colour bars vector, the cells as PNG
/// images, the WFW boundary dashed over both), `None` without forces.
pub fn force_maps_svg(maps: &Maps) -> Option<String> {
    force_maps(maps).map(|s| s.text)
}

/// As [`force_maps_svg`], with the document's size.
pub fn force_maps(maps: &Maps) -> Option<super::Svg> {
    if maps.wrench_feasible.len() != maps.grid.poses() {
        return None;
    }
    let (pw, ph) = (420u32, 380u32);
    let layout = MapLayout::new(pw, ph).fit_to(&maps.grid);
    let segments = wfw_boundary(maps);
    let (nx, ny) = (maps.grid.nx, maps.grid.ny);
    let mut rgb = vec![0u8; 3 * nx * ny];
    let mut out = format!(
        "<svg width=\"{}\" height=\"{ph}\" viewBox=\"0 0 {} {ph}\" \
         xmlns=\"http://www.w3.org/2000/svg\">\n",
        2 * pw,
        2 * pw
    );
    for (q, map) in ForceMap::ALL.iter().enumerate() {
        let mut frame = String::new();
        let mut over = String::new();
        {
            let root = SVGBackend::with_string(&mut frame, (pw, ph)).into_drawing_area();
            let _ = draw_map_frame(&root, &layout, &map.frame(maps));
            let _ = root.present();
            let root = SVGBackend::with_string(&mut over, (pw, ph)).into_drawing_area();
            let _ = draw_overlay(&root, &layout, &maps.grid, &segments, None);
            let _ = root.present();
        }
        map.pixels::<3>(maps, &mut rgb);
        let image = image_tag(layout.plot, &rgb, nx, ny);
        out.push_str(&format!(
            "<g transform=\"translate({} 0)\">\n",
            q as u32 * pw
        ));
        out.push_str(svg_body(&frame));
        out.push_str(&image);
        out.push_str(svg_body(&over));
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    Some(super::Svg {
        text: out,
        width: 2 * pw,
        height: ph,
    })
}

/// What lies between an SVG document's opening tag and its `</svg>`.
fn svg_body(doc: &str) -> &str {
    let open = doc
        .find("<svg")
        .and_then(|i| doc[i..].find('>').map(|j| i + j + 1));
    let open = open.unwrap_or(0);
    let close = doc.rfind("</svg>").unwrap_or(doc.len()).max(open);
    &doc[open..close]
}

/// Two SVG documents one above the other (`top` is `top_h` px tall), in one document as wide
/// as the wider (`width`).
pub fn stack_svg(top: &str, top_h: u32, bottom: &str, bottom_h: u32, width: u32) -> String {
    let h = top_h + bottom_h;
    format!(
        "<svg width=\"{width}\" height=\"{h}\" viewBox=\"0 0 {width} {h}\" \
         xmlns=\"http://www.w3.org/2000/svg\">\n<rect width=\"{width}\" height=\"{h}\" \
         fill=\"#ffffff\"/>\n<g>\n{}</g>\n<g transform=\"translate(0 {top_h})\">\n{}</g>\n</svg>\n",
        svg_body(top),
        svg_body(bottom)
    )
}

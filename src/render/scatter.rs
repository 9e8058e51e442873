//! The explorer's scatter plot: [`draw_scatter`] (every candidate as a dot, the Pareto front as
//! a connected line of marked points, named points ringed and labelled, axes with labels) and
//! [`ScatterLayout`] (its transform, and [`ScatterLayout::nearest`] for hovering).

use super::chart::Rect;
use super::{
    Axis, DrawResult, INK, Shift, Tick, format_tick, nice_ticks, plane_map, stroke, text_style,
    tick,
};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Colour of the Pareto front.
pub const PARETO: RGBColor = RGBColor(213, 94, 0);
/// Colour of the other candidates.
pub const CANDIDATE: RGBColor = RGBColor(120, 140, 170);

/// The transform of a scatter plot: data bounds (padded to round ticks) onto the plot rectangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScatterLayout {
    /// Canvas width, px.
    pub width: u32,
    /// Canvas height, px.
    pub height: u32,
    /// Pixels per CSS pixel.
    pub scale: f64,
    /// The plot rectangle.
    pub plot: Rect,
    /// [x_min, x_max] shown.
    pub x: [f64; 2],
    /// [y_min, y_max] shown.
    pub y: [f64; 2],
}

fn bounds(v: impl Iterator<Item = f64>) -> [f64; 2] {
    let (lo, hi) = v
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    [lo - pad, hi + pad]
}

impl ScatterLayout {
    /// Fits `points` into a `width` x `height` canvas at `scale`.
    pub fn new(width: u32, height: u32, scale: f64, points: &[(f64, f64)]) -> ScatterLayout {
        let s = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let m = |v: f64| (v * s).round() as i32;
        let (left, right, top, bottom) = (m(60.0), m(16.0), m(14.0), m(46.0));
        ScatterLayout {
            width,
            height,
            scale: s,
            plot: Rect {
                x: left,
                y: top,
                w: (width as i32 - left - right).max(1),
                h: (height as i32 - top - bottom).max(1),
            },
            x: bounds(points.iter().map(|p| p.0)),
            y: bounds(points.iter().map(|p| p.1)),
        }
    }

    /// Pixel of data point (x, y).
    pub fn to_px(&self, x: f64, y: f64) -> (f64, f64) {
        plane_map((x, y), self.data_spans(), self.pixel_spans())
    }

    /// Data coordinates of pixel (px, py).
    pub fn to_data(&self, px: f64, py: f64) -> (f64, f64) {
        plane_map((px, py), self.pixel_spans(), self.data_spans())
    }

    /// The plot's columns (left to right edge) and rows (top to bottom edge).
    fn pixel_spans(&self) -> [[f64; 2]; 2] {
        self.plot.spans()
    }

    /// The data shown from the left to the right edge and from the top (y_max) to the bottom.
    fn data_spans(&self) -> [[f64; 2]; 2] {
        [self.x, [self.y[1], self.y[0]]]
    }

    fn ipx(&self, q: (f64, f64)) -> (i32, i32) {
        let (a, b) = self.to_px(q.0, q.1);
        (a.round() as i32, b.round() as i32)
    }

    /// The index of the point nearest to pixel (px, py) within `reach` px (times the scale).
    pub fn nearest(&self, points: &[(f64, f64)], px: f64, py: f64, reach: f64) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for (i, p) in points.iter().enumerate() {
            let (x, y) = self.to_px(p.0, p.1);
            let d = (x - px).hypot(y - py);
            if d <= reach * self.scale && best.is_none_or(|(_, bd)| d < bd) {
                best = Some((i, d));
            }
        }
        best.map(|(i, _)| i)
    }
}

/// Draws the scatter plot on the whole of `root` at scale 1; see [`draw_scatter_in`].
pub fn draw_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[(f64, f64)],
    pareto: &[usize],
    highlighted: &[(usize, &str)],
    x_label: &str,
    y_label: &str,
) -> DrawResult<DB> {
    let (w, h) = root.dim_in_pixel();
    let layout = ScatterLayout::new(w, h, 1.0, points);
    draw_scatter_in(root, &layout, points, pareto, highlighted, x_label, y_label)
}

/// Draws the scatter plot with `layout`: clears to white, axes with ticks and labels, every
/// point as a dot, the Pareto front (indices into `points`, any order) sorted by x and joined,
/// and the `highlighted` points ringed with their names.
pub fn draw_scatter_in<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &ScatterLayout,
    points: &[(f64, f64)],
    pareto: &[usize],
    highlighted: &[(usize, &str)],
    x_label: &str,
    y_label: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    draw_axes(root, layout, x_label, y_label)?;
    let s = layout.scale;
    let finite = |q: &(f64, f64)| q.0.is_finite() && q.1.is_finite();
    for q in points.iter().filter(|q| finite(q)) {
        root.draw(&Circle::new(
            layout.ipx(*q),
            (2.5 * s).round() as i32,
            CANDIDATE.mix(0.7).filled(),
        ))?;
    }
    let mut front: Vec<(f64, f64)> = pareto
        .iter()
        .filter_map(|&i| points.get(i).copied())
        .filter(finite)
        .collect();
    front.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    if front.len() > 1 {
        let line: Vec<(i32, i32)> = front.iter().map(|&q| layout.ipx(q)).collect();
        root.draw(&PathElement::new(line, stroke(PARETO, 1.5, s)))?;
    }
    for &q in &front {
        root.draw(&Circle::new(
            layout.ipx(q),
            (3.5 * s).round() as i32,
            PARETO.filled(),
        ))?;
    }
    for &(i, name) in highlighted {
        if let Some(&q) = points.get(i).filter(|q| finite(q)) {
            draw_named(root, layout, layout.ipx(q), name)?;
        }
    }
    Ok(())
}

/// The grid lines, ticks and labels of both axes, and the plot's frame.
fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &ScatterLayout,
    x_label: &str,
    y_label: &str,
) -> DrawResult<DB> {
    let s = layout.scale;
    let p = layout.plot;
    let thin = stroke(INK, 1.0, s);
    let grid_line = ShapeStyle {
        color: RGBColor(228, 228, 228).to_rgba(),
        filled: false,
        stroke_width: 1,
    };
    let marks = Tick {
        len: (4.0 * s).round() as i32,
        gap: (3.0 * s).round() as i32,
        font: 11.0 * s,
        style: thin,
    };
    let target = |len: i32, per: f64| ((len as f64 / (per * s)) as usize).clamp(2, 10);
    let (xt, xd) = nice_ticks(layout.x[0], layout.x[1], target(p.w, 70.0));
    for v in xt {
        let (px, _) = layout.ipx((v, layout.y[0]));
        root.draw(&PathElement::new(
            vec![(px, p.y), (px, p.bottom())],
            grid_line,
        ))?;
        tick(root, &marks, Axis::X, px, p.bottom(), format_tick(v, xd))?;
    }
    let (yt, yd) = nice_ticks(layout.y[0], layout.y[1], target(p.h, 45.0));
    for v in yt {
        let (_, py) = layout.ipx((layout.x[0], v));
        root.draw(&PathElement::new(
            vec![(p.x, py), (p.right(), py)],
            grid_line,
        ))?;
        tick(root, &marks, Axis::Y, py, p.x, format_tick(v, yd))?;
    }
    root.draw(&Rectangle::new(
        [(p.x - 1, p.y - 1), (p.right(), p.bottom())],
        thin,
    ))?;
    root.draw(&Text::new(
        x_label.to_string(),
        (p.x + p.w / 2, p.bottom() + (42.0 * s).round() as i32),
        text_style(12.0 * s, INK, HPos::Center, VPos::Bottom),
    ))?;
    root.draw(&Text::new(
        y_label.to_string(),
        ((12.0 * s).round() as i32, p.y + p.h / 2),
        text_style(12.0 * s, INK, HPos::Center, VPos::Center).transform(FontTransform::Rotate270),
    ))
}

/// A ring round the point at pixel `c` and its name beside it: to the right, or to the left
/// near the plot's right edge.
fn draw_named<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &ScatterLayout,
    c: (i32, i32),
    name: &str,
) -> DrawResult<DB> {
    let s = layout.scale;
    let p = layout.plot;
    root.draw(&Circle::new(
        c,
        (6.5 * s).round() as i32,
        stroke(INK, 1.5, s),
    ))?;
    let right = (c.0 as f64) < p.x as f64 + 0.75 * p.w as f64;
    let dx = (9.0 * s).round() as i32;
    let (x, h) = if right {
        (c.0 + dx, HPos::Left)
    } else {
        (c.0 - dx, HPos::Right)
    };
    root.draw(&Text::new(
        name.to_string(),
        (x, c.1 - (8.0 * s).round() as i32),
        text_style(11.0 * s, INK, h, VPos::Center),
    ))
}

//! One map panel: [`MapLayout`] (where the title, the plot, the axes and the colour bar go, in
//! pixels), [`draw_map_frame`] (everything but the heatmap), [`draw_heatmap`] (the pixels, for
//! backends without a faster path) and [`draw_overlay`] (the dashed WCW boundary and the pose
//! marker).
//!
//! The order of a full redraw is: frame, heatmap image into [`MapLayout::plot`], overlay. The
//! plot rectangle's pixel (px, py) shows the cell whose centre is nearest to
//! [`MapLayout::to_pose`]`(px + 0.5, py + 0.5)`.

use super::colormap::Colormap;
use super::contour::chain_segments;
use super::{
    Axis, DrawResult, GREY, INK, RgbImage, Shift, Tick, bold_style, dashed_polyline, format_tick,
    nice_ticks, plane_map, stroke, text_style, tick,
};
use crate::grid::Grid;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// A rectangle in pixels: left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Rect {
    /// Left edge.
    pub x: i32,
    /// Top edge.
    pub y: i32,
    /// Width.
    pub w: i32,
    /// Height.
    pub h: i32,
}

impl Rect {
    /// One past the right edge.
    pub fn right(&self) -> i32 {
        self.x + self.w
    }
    /// One past the bottom edge.
    pub fn bottom(&self) -> i32 {
        self.y + self.h
    }
    /// Its columns (left to right edge) and rows (top to bottom edge), as [x, y] intervals.
    pub(crate) fn spans(&self) -> [[f64; 2]; 2] {
        [
            [self.x as f64, self.right() as f64],
            [self.y as f64, self.bottom() as f64],
        ]
    }
    /// Whether (px, py) lies inside.
    pub fn contains(&self, px: f64, py: f64) -> bool {
        px >= self.x as f64
            && px < self.right() as f64
            && py >= self.y as f64
            && py < self.bottom() as f64
    }
}

/// Where the parts of a map panel go, in pixels of the panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapLayout {
    /// Panel width.
    pub width: u32,
    /// Panel height.
    pub height: u32,
    /// Pixels per CSS pixel: fonts, ticks and margins scale with it (use the device pixel
    /// ratio for a sharp canvas).
    pub scale: f64,
    /// Where the heatmap image goes.
    pub plot: Rect,
    /// The colour bar.
    pub bar: Rect,
}

/// What a map frame shows.
#[derive(Debug, Clone, Copy)]
pub struct MapFrame<'a> {
    /// Panel title, e.g. "Dexterity 1/κ(J)".
    pub title: &'a str,
    /// The grid of the map (axes in metres).
    pub grid: &'a Grid,
    /// Value at the bottom of the colour bar.
    pub lo: f64,
    /// Value at the top of the colour bar.
    pub hi: f64,
    /// The colour map.
    pub cmap: Colormap,
    /// Unit or symbol shown above the colour bar ("" for none).
    pub unit: &'a str,
}

/// The grid from its left to its right edge and from its top (y_max) to its bottom.
fn grid_spans(grid: &Grid) -> [[f64; 2]; 2] {
    [grid.x, [grid.y[1], grid.y[0]]]
}

/// Margins around the plot at scale 1, CSS px: left (y ticks and label), right (colour bar
/// and its numbers, up to four characters), top (title), bottom (x ticks and label).
pub const MARGINS: [f64; 4] = [54.0, 62.0, 30.0, 40.0];

impl MapLayout {
    /// The panel height (CSS px) that gives a plot of the grid's aspect in a panel `width` CSS
    /// px wide: what a page needs to size a map canvas before drawing.
    pub fn height_for_width(width: f64, grid: &Grid) -> f64 {
        let [l, r, t, b] = MARGINS;
        let aspect = (grid.x[1] - grid.x[0]) / (grid.y[1] - grid.y[0]);
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        (width - l - r).max(1.0) / aspect + t + b
    }

    /// The layout of a `width` x `height` panel at scale 1 (1 px = 1 CSS px); the plot fills
    /// the space left by the title, the axes and the colour bar.
    pub fn new(width: u32, height: u32) -> MapLayout {
        MapLayout::with_scale(width, height, 1.0)
    }

    /// As [`MapLayout::new`], fonts and margins multiplied by `scale`.
    pub fn with_scale(width: u32, height: u32, scale: f64) -> MapLayout {
        let s = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let m = |v: f64| (v * s).round() as i32;
        let (w, h) = (width as i32, height as i32);
        let [left, right, top, bottom] = MARGINS.map(m);
        let plot = Rect {
            x: left,
            y: top,
            w: (w - left - right).max(1),
            h: (h - top - bottom).max(1),
        };
        let mut l = MapLayout {
            width,
            height,
            scale: s,
            plot,
            bar: Rect::default(),
        };
        l.place_bar();
        l
    }

    fn place_bar(&mut self) {
        let s = self.scale;
        self.bar = Rect {
            x: self.plot.right() + (10.0 * s).round() as i32,
            y: self.plot.y,
            w: (12.0 * s).round() as i32,
            h: self.plot.h,
        };
    }

    /// The same panel with the plot shrunk so that one metre is as long along x as along y
    /// (the plot and colour bar stay centred in the space they had).
    pub fn fit_to(mut self, grid: &Grid) -> MapLayout {
        let (mx, my) = (grid.x[1] - grid.x[0], grid.y[1] - grid.y[0]);
        if !(mx > 0.0 && my > 0.0) {
            return self;
        }
        let p = self.plot;
        let aspect = mx / my;
        if p.w as f64 > p.h as f64 * aspect {
            let w = ((p.h as f64 * aspect).round() as i32).max(1);
            self.plot.x += (p.w - w) / 2;
            self.plot.w = w;
        } else {
            let h = ((p.w as f64 / aspect).round() as i32).max(1);
            self.plot.y += (p.h - h) / 2;
            self.plot.h = h;
        }
        self.place_bar();
        self
    }

    /// The pose (x, y) in metres under pixel (px, py) of the panel, `None` outside the plot.
    pub fn to_pose(&self, px: f64, py: f64, grid: &Grid) -> Option<(f64, f64)> {
        if !self.plot.contains(px, py) {
            return None;
        }
        Some(plane_map((px, py), self.plot.spans(), grid_spans(grid)))
    }

    /// The pixel of pose (x, y) in metres (the plot's left edge is x_min, its top edge y_max).
    pub fn to_px(&self, x: f64, y: f64, grid: &Grid) -> (f64, f64) {
        plane_map((x, y), grid_spans(grid), self.plot.spans())
    }

    fn font(&self, base: f64) -> f64 {
        base * self.scale
    }
}

/// Draws a map panel except its heatmap: clears the panel to white, then the title, the plot's
/// frame with ticks and labels in metres, and the colour bar with its scale. The plot area
/// itself is left white for the caller's image.
pub fn draw_map_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &MapLayout,
    frame: &MapFrame<'_>,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let s = layout.scale;
    let p = layout.plot;
    let g = frame.grid;
    let thin = stroke(INK, 1.0, s);
    // Title, centred over the plot.
    root.draw(&Text::new(
        frame.title.to_string(),
        (p.x + p.w / 2, (7.0 * s).round() as i32),
        bold_style(layout.font(14.0), INK, HPos::Center, VPos::Top),
    ))?;
    // Frame just outside the plot, so the image covers none of it.
    root.draw(&Rectangle::new(
        [(p.x - 1, p.y - 1), (p.right(), p.bottom())],
        thin,
    ))?;
    let marks = Tick {
        len: (4.0 * s).round() as i32,
        gap: (3.0 * s).round() as i32,
        font: layout.font(11.0),
        style: thin,
    };
    // x axis (one tick about every 64 px on both axes, so a square plot gets equal steps).
    let target_x = ((p.w as f64 / (64.0 * s)).round() as usize).clamp(2, 10);
    let (xt, xd) = nice_ticks(g.x[0], g.x[1], target_x);
    for v in xt {
        let (px, _) = layout.to_px(v, g.y[0], g);
        let px = px.round().clamp(p.x as f64 - 1.0, p.right() as f64) as i32;
        tick(root, &marks, Axis::X, px, p.bottom(), format_tick(v, xd))?;
    }
    root.draw(&Text::new(
        "x (m)".to_string(),
        (p.x + p.w / 2, p.bottom() + (37.0 * s).round() as i32),
        text_style(layout.font(12.0), INK, HPos::Center, VPos::Bottom),
    ))?;
    // y axis.
    let target_y = ((p.h as f64 / (64.0 * s)).round() as usize).clamp(2, 10);
    let (yt, yd) = nice_ticks(g.y[0], g.y[1], target_y);
    for v in yt {
        let (_, py) = layout.to_px(g.x[0], v, g);
        let py = py.round().clamp(p.y as f64 - 1.0, p.bottom() as f64) as i32;
        tick(root, &marks, Axis::Y, py, p.x, format_tick(v, yd))?;
    }
    root.draw(&Text::new(
        "y (m)".to_string(),
        ((10.0 * s).round() as i32, p.y + p.h / 2),
        text_style(layout.font(12.0), INK, HPos::Center, VPos::Center)
            .transform(FontTransform::Rotate270),
    ))?;
    draw_colour_bar(root, layout, frame)
}

fn draw_colour_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &MapLayout,
    frame: &MapFrame<'_>,
) -> DrawResult<DB> {
    let s = layout.scale;
    let b = layout.bar;
    let thin = stroke(INK, 1.0, s);
    // One row of pixels a colour: the top row is the map's end (t = 1), the bottom its start.
    let rows = b.h.max(1);
    let mut r = 0;
    while r < rows {
        let t = if rows > 1 {
            1.0 - r as f64 / (rows - 1) as f64
        } else {
            1.0
        };
        let c = frame.cmap.rgb(t);
        // Merge rows of the same colour (the binary map has two runs).
        let mut r1 = r + 1;
        while r1 < rows {
            let t1 = 1.0 - r1 as f64 / (rows - 1) as f64;
            if frame.cmap.rgb(t1) != c {
                break;
            }
            r1 += 1;
        }
        // Filled rectangles of some backends leave out their last row and column: draw one
        // pixel further (the next run or the border covers it).
        root.draw(&Rectangle::new(
            [(b.x, b.y + r), (b.right(), b.y + r1)],
            RGBColor(c[0], c[1], c[2]).filled(),
        ))?;
        r = r1;
    }
    root.draw(&Rectangle::new(
        [(b.x - 1, b.y - 1), (b.right(), b.bottom())],
        thin,
    ))?;
    let tick = (4.0 * s).round() as i32;
    let label = |v_px: i32, text: String| {
        root.draw(&PathElement::new(
            vec![(b.right(), v_px), (b.right() + tick, v_px)],
            thin,
        ))?;
        root.draw(&Text::new(
            text,
            (b.right() + tick + (3.0 * s).round() as i32, v_px),
            text_style(layout.font(11.0), INK, HPos::Left, VPos::Center),
        ))
    };
    let at = |t: f64| b.y + ((1.0 - t) * (b.h - 1) as f64).round() as i32;
    let mut unit = frame.unit.to_string();
    match frame.cmap {
        Colormap::Wcw | Colormap::Wfw => {
            label(at(0.75), "in".to_string())?;
            label(at(0.25), "out".to_string())?;
        }
        Colormap::Viridis | Colormap::Diverging => {
            let (lo, hi) = (frame.lo, frame.hi);
            if hi > lo && (hi - lo).is_finite() {
                // Numbers too large or too small for the margin are printed as multiples of a
                // power of ten, which joins the unit above the bar.
                let k = scale_exponent(lo, hi);
                let f = 10f64.powi(k);
                let target = ((b.h as f64 / (40.0 * s)).round() as usize).clamp(2, 8);
                let (ticks, d) = nice_ticks(lo / f, hi / f, target);
                for v in ticks {
                    label(at((v * f - lo) / (hi - lo)), format_tick(v, d))?;
                }
                unit = match (k, frame.unit.is_empty()) {
                    (0, _) => frame.unit.to_string(),
                    (_, true) => format!("×10{}", superscript(k)),
                    (_, false) => format!("×10{} {}", superscript(k), frame.unit),
                };
            } else if lo.is_finite() {
                label(at(0.5), format!("{lo:.3}"))?;
            }
        }
    }
    if !unit.is_empty() {
        root.draw(&Text::new(
            unit,
            (b.x, b.y - (6.0 * s).round() as i32),
            text_style(layout.font(11.0), GREY, HPos::Left, VPos::Bottom),
        ))?;
    }
    Ok(())
}

/// The power of ten the colour bar's numbers are divided by: 0 when the larger end lies in
/// [0.01, 10^4), else its decade.
fn scale_exponent(lo: f64, hi: f64) -> i32 {
    let m = lo.abs().max(hi.abs());
    if m == 0.0 || (1e-2..1e4).contains(&m) {
        0
    } else {
        m.log10().floor() as i32
    }
}

/// `k` in superscript digits, e.g. "⁻³".
fn superscript(k: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if k < 0 {
        s.push('⁻');
    }
    for c in k.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Draws an RGBA heatmap (`nx` x `ny`, as written by [`super::heatmap::fill_rgba`]) into the
/// plot area, scaled by nearest neighbour. The browser blits with `putImageData` instead; this
/// is for the bitmap and other backends.
pub fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &MapLayout,
    rgba: &[u8],
    nx: usize,
    ny: usize,
) -> DrawResult<DB> {
    let p = layout.plot;
    if nx == 0 || ny == 0 || rgba.len() < 4 * nx * ny || p.w <= 0 || p.h <= 0 {
        return Ok(());
    }
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|c| [c[0], c[1], c[2]])
        .collect();
    let scaled = super::heatmap::resample_rgb(&rgb, nx, ny, p.w as usize, p.h as usize);
    root.draw(&RgbImage {
        pos: (p.x, p.y),
        size: (p.w as u32, p.h as u32),
        rgb: &scaled,
    })
}

/// How a boundary is drawn over a map: both on a white line, visible on every colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    /// Black dashes.
    Dashed,
    /// A solid black line.
    Solid,
}

/// One boundary over a map: segments in metres and a line style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlay<'a> {
    /// The segments (chained into polylines before drawing).
    pub segments: &'a [[[f64; 2]; 2]],
    /// How they are drawn.
    pub style: LineStyle,
}

/// Draws the WCW boundary dashed over the plot (black dashes on a white line, visible on
/// every colour of the map) and, when given, a marker at `pose` (metres).
pub fn draw_overlay<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &MapLayout,
    grid: &Grid,
    segments: &[[[f64; 2]; 2]],
    pose: Option<(f64, f64)>,
) -> DrawResult<DB> {
    let o = Overlay {
        segments,
        style: LineStyle::Dashed,
    };
    draw_overlays(root, layout, grid, &[o], pose)
}

/// Draws each boundary of `overlays` in its style, in order, then the marker at `pose`.
pub fn draw_overlays<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &MapLayout,
    grid: &Grid,
    overlays: &[Overlay<'_>],
    pose: Option<(f64, f64)>,
) -> DrawResult<DB> {
    for o in overlays {
        draw_boundary(root, layout, grid, o)?;
    }
    if let Some((x, y)) = pose {
        let s = layout.scale;
        let (px, py) = layout.to_px(x, y, grid);
        let c = (px.round() as i32, py.round() as i32);
        // Rings as nested discs (a stroked circle has gaps on some backends).
        let q = |v: f64| ((v * s).round() as i32).max(1);
        root.draw(&Circle::new(c, q(8.0), WHITE.filled()))?;
        root.draw(&Circle::new(c, q(6.0), BLACK.filled()))?;
        root.draw(&Circle::new(c, q(4.0), WHITE.filled()))?;
        root.draw(&Circle::new(c, q(1.5), BLACK.filled()))?;
    }
    Ok(())
}

fn draw_boundary<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &MapLayout,
    grid: &Grid,
    overlay: &Overlay<'_>,
) -> DrawResult<DB> {
    let s = layout.scale;
    let w = ((1.5 * s).round() as u32).max(1);
    let under = ShapeStyle {
        color: WHITE.mix(0.85),
        filled: false,
        stroke_width: w + 2,
    };
    let line = ShapeStyle {
        color: BLACK.to_rgba(),
        filled: false,
        stroke_width: w,
    };
    // Segments along the workspace's edge lie on the plot's frame: leave them out, so that a
    // boundary covering the whole grid draws no line and one touching the edge is open there.
    let on_edge = |p: [f64; 2]| {
        let ex = 1e-9 * (grid.x[1] - grid.x[0]).abs();
        let ey = 1e-9 * (grid.y[1] - grid.y[0]).abs();
        (p[0] - grid.x[0]).abs() <= ex
            || (p[0] - grid.x[1]).abs() <= ex
            || (p[1] - grid.y[0]).abs() <= ey
            || (p[1] - grid.y[1]).abs() <= ey
    };
    let inner: Vec<[[f64; 2]; 2]> = (overlay.segments.iter())
        .filter(|s| !(on_edge(s[0]) && on_edge(s[1])))
        .copied()
        .collect();
    for chain in chain_segments(&inner) {
        let px: Vec<(f64, f64)> = chain
            .iter()
            .map(|p| layout.to_px(p[0], p[1], grid))
            .collect();
        let ipx: Vec<(i32, i32)> = px
            .iter()
            .map(|p| (p.0.round() as i32, p.1.round() as i32))
            .collect();
        root.draw(&PathElement::new(ipx.clone(), under))?;
        match overlay.style {
            LineStyle::Dashed => dashed_polyline(root, &px, 6.0 * s, 4.0 * s, line)?,
            LineStyle::Solid => root.draw(&PathElement::new(ipx, line))?,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_bar_exponents() {
        assert_eq!(scale_exponent(0.0, 4.5), 0);
        assert_eq!(scale_exponent(0.0, 9999.0), 0);
        assert_eq!(scale_exponent(0.0, 8.2e5), 5);
        assert_eq!(scale_exponent(0.0, 0.004), -3);
        assert_eq!(superscript(5), "⁵");
        assert_eq!(superscript(-12), "⁻¹²");
    }
}

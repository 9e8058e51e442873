//! Drawing: colour maps, heatmap pixels, the wrench-closure contour, map frames with axes and
//! colour bars, the robot view, the explorer's scatter plot and the exported figure.
//!
//! Every drawing function is generic over plotters' [`DrawingBackend`], so the same code draws
//! to `plotters-canvas` in the browser and to the bitmap or SVG backends natively. Layouts are
//! computed here in pixels (not by plotters' chart builder) so that a caller can map a mouse
//! position to a pose with the very numbers the frame was drawn with.
//!
//! Entry points:
//! - [`palette::actuator_rgb`], [`palette::actuator_css`]: one colour per actuator.
//! - [`colormap::Colormap`]: the perceptually uniform map and the binary WCW map.
//! - [`heatmap::fill_rgba`], [`heatmap::fill_rgba_wcw`]: map values to RGBA pixels (no allocation).
//! - [`contour::wcw_boundary`], [`contour::wcw_polylines`]: the boundary of the WCW.
//! - [`chart::MapLayout`], [`chart::draw_map_frame`], [`chart::draw_overlay`]: one map panel.
//! - [`robot::RobotView`], [`robot::draw_robot`]: the robot at a pose.
//! - [`scatter::draw_scatter`]: the explorer's scatter plot with its Pareto front.
//! - [`figure::figure_svg`]: the whole 2 x 2 figure as an SVG document.

pub mod chart;
pub mod colormap;
pub mod contour;
pub mod figure;
pub mod forces;
pub mod heatmap;
pub mod palette;
pub mod png;
pub mod robot;
pub mod scatter;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use plotters::coord::Shift;
pub use plotters::drawing::DrawingAreaErrorKind;

/// An SVG document with the size it was drawn at (px), so that documents are stacked without
/// reading their size back out of the text.
#[derive(Debug, Clone, PartialEq)]
pub struct Svg {
    /// The document.
    pub text: String,
    /// Its width, px.
    pub width: u32,
    /// Its height, px.
    pub height: u32,
}

impl Svg {
    /// `self` with `below` under it, in one document as wide as the wider.
    pub fn above(self, below: Svg) -> Svg {
        let width = self.width.max(below.width);
        let text = forces::stack_svg(&self.text, self.height, &below.text, below.height, width);
        Svg {
            text,
            width,
            height: self.height + below.height,
        }
    }
}

/// The error of a drawing call on backend `DB`.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The font family of every label (the browser picks its sans-serif; natively the font that
/// the caller registered under this name).
pub const FONT: &str = "sans-serif";

/// Dark text and axis colour.
pub(crate) const INK: RGBColor = RGBColor(34, 34, 34);
/// Secondary grey (workspace outline, minor marks).
pub(crate) const GREY: RGBColor = RGBColor(110, 110, 110);

/// A text style of `size` px, anchored at (h, v).
pub(crate) fn text_style(size: f64, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: (FONT, size).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

/// Length of a tick mark and the gap to its label, px, at drawing scale `s`.
pub(crate) struct Tick {
    /// The mark's length.
    pub len: i32,
    /// The gap between the mark and its label.
    pub gap: i32,
    /// The label's font size.
    pub font: f64,
    /// The mark's line style.
    pub style: ShapeStyle,
}

/// Which axis a tick mark is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Axis {
    /// Under the plot's bottom edge, the label below the mark.
    X,
    /// Left of the plot's left edge (the frame is drawn one pixel further out), the label to
    /// the mark's left.
    Y,
}

/// A tick mark at `at` (a column for [`Axis::X`], a row for [`Axis::Y`]) on the plot's edge
/// `edge` (its bottom or its left), and its label.
pub(crate) fn tick<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Tick,
    axis: Axis,
    at: i32,
    edge: i32,
    label: String,
) -> DrawResult<DB> {
    let (mark, anchor, pos) = match axis {
        Axis::X => (
            [(at, edge), (at, edge + t.len)],
            (at, edge + t.len + t.gap),
            (HPos::Center, VPos::Top),
        ),
        Axis::Y => (
            [(edge - 1 - t.len, at), (edge - 1, at)],
            (edge - 1 - t.len - t.gap, at),
            (HPos::Right, VPos::Center),
        ),
    };
    root.draw(&PathElement::new(mark.to_vec(), t.style))?;
    root.draw(&Text::new(
        label,
        anchor,
        text_style(t.font, INK, pos.0, pos.1),
    ))
}

/// A line style of `width` CSS px at drawing scale `s` (at least one pixel).
pub(crate) fn stroke(color: RGBColor, width: f64, s: f64) -> ShapeStyle {
    ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: ((width * s).round() as u32).max(1),
    }
}

/// `v` mapped linearly from the interval `from` onto `to` (either may run backwards).
pub(crate) fn axis_map(v: f64, from: [f64; 2], to: [f64; 2]) -> f64 {
    to[0] + (v - from[0]) / (from[1] - from[0]) * (to[1] - to[0])
}

/// A point mapped by [`axis_map`] axis by axis: `from` and `to` hold the x and y intervals.
pub(crate) fn plane_map(p: (f64, f64), from: [[f64; 2]; 2], to: [[f64; 2]; 2]) -> (f64, f64) {
    (axis_map(p.0, from[0], to[0]), axis_map(p.1, from[1], to[1]))
}

/// Bold variant of [`text_style`].
pub(crate) fn bold_style(size: f64, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: (FONT, size, FontStyle::Bold).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

/// Round-ish tick values covering [lo, hi] with about `target` intervals: steps of 1, 2, 2.5
/// or 5 times a power of ten. Returns (ticks, decimals needed to print them).
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, usize) {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        let v = if lo.is_finite() { lo } else { 0.0 };
        return (vec![v], decimals_for(v.abs().max(1.0) / 10.0));
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let d = decimals_for(step);
    // k * step, rounded to the printed decimals (3 * 0.2 is 0.6000000000000001 in f64).
    let q = 10f64.powi(d as i32);
    let ticks = (first..=last)
        .map(|k| {
            let v = (k as f64 * step * q).round() / q;
            if v == 0.0 { 0.0 } else { v }
        })
        .collect();
    (ticks, d)
}

/// Decimals needed to print multiples of `step` exactly.
fn decimals_for(step: f64) -> usize {
    (0..6)
        .find(|&d| {
            let s = step * 10f64.powi(d as i32);
            (s - s.round()).abs() < 1e-6 * s.max(1.0)
        })
        .unwrap_or(6)
}

/// `v` with `decimals` decimals, "-0" printed as "0".
pub(crate) fn format_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Draws a polyline (pixel coordinates) as dashes of `on` px separated by `off` px with
/// plotters' [`DashedPathElement`], which carries the dash phase across vertices, so that a
/// contour made of many short segments still reads as one evenly dashed line.
pub(crate) fn dashed_polyline<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[(f64, f64)],
    on: f64,
    off: f64,
    style: ShapeStyle,
) -> DrawResult<DB> {
    let px: Vec<(i32, i32)> = points
        .iter()
        .map(|p| (p.0.round() as i32, p.1.round() as i32))
        .collect();
    root.draw(&plotters::element::DashedPathElement::new(
        px,
        on.round().max(1.0),
        off.round().max(1.0),
        style,
    ))
}

/// An RGB image (3 bytes a pixel) drawn with the backend's `blit_bitmap`.
pub struct RgbImage<'a> {
    /// Top-left corner, pixels of the drawing area.
    pub pos: (i32, i32),
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Row-major RGB bytes, `3 * w * h` long.
    pub rgb: &'a [u8],
}

impl<'a, 'b> plotters::element::PointCollection<'a, (i32, i32)> for &'a RgbImage<'b> {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.pos)
    }
}

impl<DB: DrawingBackend> plotters::element::Drawable<DB> for RgbImage<'_> {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
        let n = 3 * self.size.0 as usize * self.size.1 as usize;
        match pos.next() {
            Some(p) if self.rgb.len() >= n => backend.blit_bitmap(p, self.size, &self.rgb[..n]),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_of_the_unit_interval() {
        let (t, d) = nice_ticks(0.0, 1.0, 5);
        assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(d, 1);
        let (t, d) = nice_ticks(0.1, 0.9, 4);
        assert_eq!(t, vec![0.2, 0.4, 0.6, 0.8]);
        assert_eq!(d, 1);
        let (t, d) = nice_ticks(0.0, 4.5, 5);
        assert_eq!(t, vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(d, 0);
        let (t, d) = nice_ticks(0.0, 1.0, 4);
        assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(d, 2);
    }

    #[test]
    fn negative_zero_prints_as_zero() {
        assert_eq!(format_tick(-0.0, 1), "0.0");
        assert_eq!(format_tick(-0.25, 2), "-0.25");
    }
}

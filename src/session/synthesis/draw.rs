//! The Synthesis panel's drawings: on the maps, the required region (dashed blue while it is
//! only required; outlined green once a run has proved it, red when it could not) and the
//! certificate's boxes (failed: red, undecided: orange, hatched); on the robot view,
//! the anchor boxes (shaded), a rigid platform's point boxes at the pose shown (teal,
//! [`platform_box_corners`]) and, during a run, the best design so far with its objective.
//!
//! [`map_overlay`] says what a map shows (tested natively); [`draw_map`] and [`draw_robot`]
//! are the single calls of [`crate::session::page::Page`]'s drawing.

use super::super::Session;
use super::super::canvas::{MapPane, RobotPane, Surface, draw_on};
use crate::design::synthesis::Box2;
use crate::error::Result;
use crate::grid::Grid;
use crate::render::robot::RobotView;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A box of the region, [x0, x1, y0, y1] metres.
pub type Rect4 = [f64; 4];

/// What the maps show of the synthesis.
#[derive(Debug, Clone, PartialEq)]
pub struct MapOverlay {
    /// The required region as edited.
    pub region: Rect4,
    /// Whether the last run certified its region (`None` before a run ends).
    pub certified: Option<bool>,
    /// The region of the last run (outlined green when certified).
    pub proved: Option<Rect4>,
    /// The boxes the certificate found failing (the first `boxes_failed` of
    /// `certificate.failed`), drawn red.
    pub failed: Vec<Rect4>,
    /// The boxes it could not decide (the rest of `certificate.failed`), drawn orange.
    pub undecided: Vec<Rect4>,
}

fn rect(b: &[f64]) -> Option<Rect4> {
    (b.len() >= 4).then(|| [b[0], b[1], b[2], b[3]])
}

/// Whether the design edited is the design a run found (its anchors, platform points and C;
/// the editor keeps 12 significant digits, so the points within 1e-9 m): its certificate is
/// then about the maps shown.
pub fn is_found(s: &Session, found: &crate::design::Design) -> bool {
    let d = s.design();
    let near =
        |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() <= 1e-9 && (a[1] - b[1]).abs() <= 1e-9;
    let same_point = |a: Option<[f64; 2]>, b: Option<[f64; 2]>| match (a, b) {
        (Some(a), Some(b)) => near(a, b),
        (a, b) => a.is_none() && b.is_none(),
    };
    d.transmission == found.transmission
        && d.cables.len() == found.cables.len()
        && (d.cables.iter().zip(&found.cables))
            .all(|(a, b)| near(a.base, b.base) && same_point(a.platform, b.platform))
}

/// What the maps of the edited design show of its synthesis; `None` without a section. The
/// certificate (proved outline, failed and undecided boxes) only on the found design's own
/// maps ([`is_found`]): before it is loaded, the maps are another design's.
pub fn map_overlay(s: &Session) -> Option<MapOverlay> {
    let sec = s.synthesis().section()?;
    let r = sec.region;
    let mut o = MapOverlay {
        region: [r.x[0], r.x[1], r.y[0], r.y[1]],
        certified: None,
        proved: None,
        failed: Vec::new(),
        undecided: Vec::new(),
    };
    if let Some(res) = s
        .synthesis()
        .state()
        .result
        .as_ref()
        .filter(|r| is_found(s, &r.design))
    {
        let c = &res.certificate;
        let nf = c.boxes_failed.min(c.failed.len());
        o.failed = c.failed[..nf].iter().filter_map(|b| rect(b)).collect();
        o.undecided = c.failed[nf..].iter().filter_map(|b| rect(b)).collect();
        o.certified = Some(c.certified);
        o.proved = res.design.synthesis.as_ref().map(|q| {
            let r = q.region;
            [r.x[0], r.x[1], r.y[0], r.y[1]]
        });
    }
    Some(o)
}

/// The 45-degree hatching of the pixel box with corners `a`, `c` (any order), a line every
/// `step` pixels along x, each clipped to the box (a line that only touches a corner is left
/// out).
fn hatch(a: (i32, i32), c: (i32, i32), step: i32) -> Vec<[(i32, i32); 2]> {
    let (x0, x1) = (a.0.min(c.0), a.0.max(c.0));
    let (y0, y1) = (a.1.min(c.1), a.1.max(c.1));
    let h = y1 - y0;
    let mut out = Vec::new();
    let mut t = x0 - h;
    while t < x1 && step > 0 {
        // the line (t + s, y1 - s), s in [0, h], inside x0..=x1
        let (lo, hi) = ((x0 - t).max(0), (x1 - t).min(h));
        if lo < hi {
            out.push([(t + lo, y1 - lo), (t + hi, y1 - hi)]);
        }
        t += step;
    }
    out
}

const BLUE: RGBColor = RGBColor(0x1f, 0x5f, 0xbf);
const GREEN: RGBColor = RGBColor(0x1a, 0x8f, 0x3c);
const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const ORANGE: RGBColor = RGBColor(0xf2, 0x8c, 0x1c);

/// Draws [`map_overlay`] over a map pane of the edited design (row 0) showing `grid`.
pub fn draw_map<S: Surface>(pane: &MapPane<S>, grid: &Grid, s: &Session) -> Result<()> {
    let Some(o) = map_overlay(s) else {
        return Ok(());
    };
    let layout = pane.layout(grid);
    let px = |x: f64, y: f64| {
        let (a, b) = layout.to_px(x, y, grid);
        (a.round() as i32, b.round() as i32)
    };
    let corners = |r: &Rect4| (px(r[0], r[3]), px(r[1], r[2]));
    let w = (2.0 * layout.scale).round().max(1.0) as u32;
    let clip = layout.plot;
    draw_on(&pane.surface, |root| {
        let inside = |(a, b): ((i32, i32), (i32, i32))| {
            let c = |p: (i32, i32)| {
                (
                    p.0.clamp(clip.x, clip.right()),
                    p.1.clamp(clip.y, clip.bottom()),
                )
            };
            (c(a), c(b))
        };
        for b in &o.failed {
            let (a, c) = inside(corners(b));
            root.draw(&Rectangle::new([a, c], RED.mix(0.4).filled()))?;
        }
        let step = (6.0 * layout.scale).round().max(3.0) as i32;
        for b in &o.undecided {
            let (a, c) = inside(corners(b));
            root.draw(&Rectangle::new([a, c], ORANGE.mix(0.3).filled()))?;
            for seg in hatch(a, c, step) {
                root.draw(&PathElement::new(seg.to_vec(), ORANGE.stroke_width(1)))?;
            }
        }
        if let Some(p) = o.proved {
            let colour = if o.certified == Some(true) {
                GREEN
            } else {
                RED
            };
            let (a, c) = inside(corners(&p));
            root.draw(&Rectangle::new([a, c], colour.stroke_width(w + 1)))?;
        }
        // the required region, dashed
        let (a, c) = inside(corners(&o.region));
        let pts = [(a.0, a.1), (c.0, a.1), (c.0, c.1), (a.0, c.1), (a.0, a.1)];
        let dash = (6.0 * layout.scale).max(2.0) as i32;
        for e in pts.windows(2) {
            let (p, q) = (e[0], e[1]);
            let len = ((q.0 - p.0).abs() + (q.1 - p.1).abs()).max(1);
            let mut t = 0;
            while t < len {
                let u = (t + dash).min(len);
                let at = |v: i32| (p.0 + (q.0 - p.0) * v / len, p.1 + (q.1 - p.1) * v / len);
                root.draw(&PathElement::new(vec![at(t), at(u)], BLUE.stroke_width(w)))?;
                t += 2 * dash;
            }
        }
        Ok(())
    })
}

/// The corners, fixed frame, of a platform point's box (platform frame, about the reference
/// point) with the platform at `(x, y)` turned by `phi`: each corner c goes to p + R(phi) c,
/// as the platform's points do.
pub fn platform_box_corners((x, y): (f64, f64), phi: f64, b: &Box2) -> [(f64, f64); 4] {
    let (sn, cs) = phi.sin_cos();
    let at = |u: f64, v: f64| (x + cs * u - sn * v, y + sn * u + cs * v);
    [
        at(b.x[0], b.y[0]),
        at(b.x[1], b.y[0]),
        at(b.x[1], b.y[1]),
        at(b.x[0], b.y[1]),
    ]
}

/// Draws the anchor boxes of the section (shaded), a rigid platform's point boxes at the pose
/// shown (teal) and, during a run, the best design so far (its anchors ringed and cables to
/// the pose, orange) with its objective, over the robot view.
pub fn draw_robot<S: Surface>(pane: &RobotPane<S>, s: &Session) -> Result<()> {
    let (Some(sec), Some(view)) = (s.synthesis().section(), pane.view()) else {
        return Ok(());
    };
    let live = s
        .synthesis()
        .state()
        .live
        .as_ref()
        .and_then(|l| l.design.as_ref());
    let px = |v: &RobotView, x: f64, y: f64| {
        let (a, b) = v.to_px(x, y);
        (a.round() as i32, b.round() as i32)
    };
    let half = (4.0 * view.scale).round() as i32;
    draw_on(&pane.surface, |root| {
        for b in &sec.anchors {
            let (p, q) = (px(view, b.x[0], b.y[1]), px(view, b.x[1], b.y[0]));
            let (a, c) = ((p.0 - half, p.1 - half), (q.0 + half, q.1 + half));
            root.draw(&Rectangle::new([a, c], BLUE.mix(0.18).filled()))?;
            root.draw(&Rectangle::new([a, c], BLUE.mix(0.5)))?;
        }
        let teal = RGBColor(0, 128, 128);
        for b in sec.platform.iter().flatten() {
            let corners = platform_box_corners(s.pose(), s.motion().phi(), b);
            let pts: Vec<(i32, i32)> = corners.iter().map(|&(x, y)| px(view, x, y)).collect();
            root.draw(&Polygon::new(pts.clone(), teal.mix(0.22).filled()))?;
            let mut ring = pts.clone();
            ring.push(pts[0]);
            root.draw(&PathElement::new(ring, teal.mix(0.7)))?;
            if b.x[0] == b.x[1] && b.y[0] == b.y[1] {
                root.draw(&Circle::new(pts[0], half, teal.mix(0.7)))?;
            }
        }
        if let Some(t) = live {
            let (x, y) = s.pose();
            let at = px(view, x, y);
            let w = (2.0 * view.scale).round().max(1.0) as u32;
            for a in &t.anchors {
                let p = px(view, a[0], a[1]);
                root.draw(&PathElement::new(vec![p, at], ORANGE.stroke_width(w)))?;
                root.draw(&Circle::new(p, 2 * half, ORANGE.stroke_width(w)))?;
            }
            let size = (13.0 * view.scale).round() as i32;
            let label = format!("best so far: {:.3}", t.objective);
            let centre = Pos::new(HPos::Center, VPos::Top);
            let style = ("sans-serif", size).into_font().color(&ORANGE.mix(1.0));
            let w = pane.surface.pixels().0 as i32;
            root.draw(&Text::new(label, (w / 2, half / 2), style.pos(centre)))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::{hatch, platform_box_corners};
    use crate::design::synthesis::Box2;

    /// A box [0.1, 0.2] x [0, 0.05] about the reference point, the platform at (0.5, 0.4)
    /// turned a quarter turn: (u, v) goes to (0.5 - v, 0.4 + u), by hand.
    #[test]
    fn a_platform_box_turns_and_moves_with_the_platform() {
        let b = Box2 {
            x: [0.1, 0.2],
            y: [0.0, 0.05],
        };
        let c = platform_box_corners((0.5, 0.4), std::f64::consts::FRAC_PI_2, &b);
        let want = [(0.5, 0.5), (0.5, 0.6), (0.45, 0.6), (0.45, 0.5)];
        for (got, want) in c.iter().zip(want) {
            assert!(
                (got.0 - want.0).abs() < 1e-15 && (got.1 - want.1).abs() < 1e-15,
                "{c:?}"
            );
        }
        let c0 = platform_box_corners((0.5, 0.4), 0.0, &b);
        assert_eq!(c0, [(0.6, 0.4), (0.7, 0.4), (0.7, 0.45), (0.6, 0.45)]);
    }

    /// Every hatch line lies in the box, at 45 degrees, and the lines are a step apart: a
    /// 40 x 20 box with a step of 6 has a line for each t = x0 - 20 + 6 q below x1 = 50 (the
    /// count by hand: t from -10 to 44, ten lines).
    #[test]
    fn hatching_stays_in_its_box() {
        let segs = hatch((50, 30), (10, 10), 6);
        assert_eq!(segs.len(), 9);
        for [p, q] in &segs {
            for (x, y) in [p, q] {
                assert!(
                    (10..=50).contains(x) && (10..=30).contains(y),
                    "{p:?} {q:?}"
                );
            }
            assert_eq!(q.0 - p.0, p.1 - q.1);
            assert!(q.0 > p.0);
        }
        assert!(hatch((5, 5), (5, 5), 6).is_empty());
    }
}

//! The robot view: [`RobotView`] (fits the frame and the workspace into a canvas with equal
//! aspect; pixel <-> metre transforms; [`RobotView::hit_anchor`] for dragging) and
//! [`draw_robot`] (frame, workspace, cables in their actuator's colour, anchors, platform).
//!
//! Cables that coincide (the same base anchor and the same platform point: a parallelogram
//! pair of a point platform, eq. 19) are drawn side by side a few pixels apart, each in its
//! actuator's colour, with a "×2" badge, so that a pair reads as a pair. A cable driven by
//! several actuators is drawn in the first one's colour with the others' as dashes over it.

use super::palette::actuator_rgb;
use super::{DrawResult, GREY, INK, Shift, bold_style, dashed_polyline, stroke, text_style};
use crate::design::{Design, Platform};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// The halo of a cable that interferes or crosses the platform (a light red, so that the
/// cable's own colour shows over it).
const WARNING: RGBColor = RGBColor(244, 150, 150);

/// The transform of the robot view: metres to pixels with y up and equal aspect.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotView {
    /// Canvas width, px.
    pub width: u32,
    /// Canvas height, px.
    pub height: u32,
    /// Pixels per CSS pixel (marks and fonts scale with it).
    pub scale: f64,
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Pixel of the origin (x = 0, y = 0).
    pub origin: (f64, f64),
    /// Base anchors a_j, one per cable, metres (for [`RobotView::hit_anchor`]).
    pub anchors: Vec<[f64; 2]>,
}

/// The platform's reach around its reference point: the largest |b_j|.
fn platform_radius(design: &Design) -> f64 {
    design
        .cables
        .iter()
        .map(|c| {
            let b = c.platform_point();
            b[0].hypot(b[1])
        })
        .fold(0.0, f64::max)
}

impl RobotView {
    /// Fits the frame (the box of the anchors) and the workspace (grown by the platform's
    /// reach) into `width` x `height` px with a margin for labels, at scale 1.
    pub fn new(width: u32, height: u32, design: &Design) -> RobotView {
        RobotView::with_scale(width, height, 1.0, design)
    }

    /// As [`RobotView::new`], marks and margins multiplied by `scale`.
    pub fn with_scale(width: u32, height: u32, scale: f64, design: &Design) -> RobotView {
        let s = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let r = platform_radius(design);
        let ws = &design.workspace;
        let (alo, ahi) = anchor_box(design);
        let lo = [(ws.x[0] - r).min(alo[0]), (ws.y[0] - r).min(alo[1])];
        let hi = [(ws.x[1] + r).max(ahi[0]), (ws.y[1] + r).max(ahi[1])];
        let span = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
        let margin = 30.0 * s;
        let aw = (width as f64 - 2.0 * margin).max(1.0);
        let ah = (height as f64 - 2.0 * margin).max(1.0);
        let k = (aw / span[0]).min(ah / span[1]);
        let cx = 0.5 * (lo[0] + hi[0]);
        let cy = 0.5 * (lo[1] + hi[1]);
        RobotView {
            width,
            height,
            scale: s,
            px_per_m: k,
            origin: (width as f64 / 2.0 - cx * k, height as f64 / 2.0 + cy * k),
            anchors: design.cables.iter().map(|c| c.base).collect(),
        }
    }

    /// Takes the design's anchors for hit testing without refitting (keep the view still
    /// while an anchor is dragged).
    pub fn update_anchors(&mut self, design: &Design) {
        self.anchors = design.cables.iter().map(|c| c.base).collect();
    }

    /// Pixel of (x, y) metres.
    pub fn to_px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.origin.0 + x * self.px_per_m,
            self.origin.1 - y * self.px_per_m,
        )
    }

    /// Metres of pixel (px, py).
    pub fn to_m(&self, px: f64, py: f64) -> (f64, f64) {
        (
            (px - self.origin.0) / self.px_per_m,
            (self.origin.1 - py) / self.px_per_m,
        )
    }

    /// The cable whose base anchor is nearest to (px, py) within 10 px (times the scale);
    /// of cables sharing that anchor, the lowest index.
    pub fn hit_anchor(&self, px: f64, py: f64) -> Option<usize> {
        let reach = 10.0 * self.scale;
        let mut best: Option<(usize, f64)> = None;
        for (j, a) in self.anchors.iter().enumerate() {
            let (ax, ay) = self.to_px(a[0], a[1]);
            let d = (ax - px).hypot(ay - py);
            if d <= reach && best.is_none_or(|(_, bd)| d < bd - 1e-9) {
                best = Some((j, d));
            }
        }
        best.map(|(j, _)| j)
    }

    /// The cables that share cable `j`'s base anchor (j included), for moving them together.
    pub fn cables_at_anchor(&self, j: usize) -> Vec<usize> {
        let Some(a) = self.anchors.get(j) else {
            return Vec::new();
        };
        (0..self.anchors.len())
            .filter(|&i| self.anchors[i] == *a)
            .collect()
    }

    fn ipx(&self, p: [f64; 2]) -> (i32, i32) {
        let (x, y) = self.to_px(p[0], p[1]);
        (x.round() as i32, y.round() as i32)
    }
}

/// The actuator that drives cable `j` (the first, if several).
pub fn actuator_of(design: &Design, j: usize) -> Option<usize> {
    design
        .transmission
        .iter()
        .position(|row| row.get(j).is_some_and(|&c| c != 0))
}

/// Platform point j in the fixed frame at pose (x, y, phi): p + R(phi) b_j (eq. 1).
pub fn platform_point_at(design: &Design, j: usize, pose: (f64, f64, f64)) -> [f64; 2] {
    let b = design.cables[j].platform_point();
    let phi = if design.platform == Platform::Rigid {
        pose.2
    } else {
        0.0
    };
    let (s, c) = phi.sin_cos();
    [pose.0 + c * b[0] - s * b[1], pose.1 + s * b[0] + c * b[1]]
}

fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    pts.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The box of the base anchors: (lower-left, upper-right); infinite with no cables.
fn anchor_box(design: &Design) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for c in &design.cables {
        for a in 0..2 {
            lo[a] = lo[a].min(c.base[a]);
            hi[a] = hi[a].max(c.base[a]);
        }
    }
    (lo, hi)
}

/// Draws the robot at `pose` = (x, y, phi): clears to white, then the workspace rectangle
/// (dashed), the frame (the box of the anchors), the cables in their actuator's colour, the
/// anchors with their cable numbers (1-based, as in the paper) and the platform (a point, or
/// the hull of its points rotated by phi).
pub fn draw_robot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    pose: (f64, f64, f64),
) -> DrawResult<DB> {
    draw_robot_warned(root, view, design, pose, &[])
}

/// [`draw_robot`], with the cables `warn` marks (by cable; e.g. those that interfere or cross
/// the platform at the pose) over a wide red halo. With nothing marked, the same picture.
pub fn draw_robot_warned<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    pose: (f64, f64, f64),
    warn: &[bool],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let s = view.scale;
    // Workspace, dashed.
    let ws = &design.workspace;
    let corners = [
        [ws.x[0], ws.y[0]],
        [ws.x[1], ws.y[0]],
        [ws.x[1], ws.y[1]],
        [ws.x[0], ws.y[1]],
        [ws.x[0], ws.y[0]],
    ];
    let wpx: Vec<(f64, f64)> = corners.iter().map(|p| view.to_px(p[0], p[1])).collect();
    dashed_polyline(root, &wpx, 5.0 * s, 4.0 * s, stroke(GREY, 1.0, s))?;
    // Frame: the box of the anchors.
    let (lo, hi) = anchor_box(design);
    if hi[0] > lo[0] && hi[1] > lo[1] {
        root.draw(&Rectangle::new(
            [view.ipx(lo), view.ipx(hi)],
            stroke(RGBColor(150, 150, 150), 3.0, s),
        ))?;
    }
    let k = design.cables.len();
    let ends: Vec<([f64; 2], [f64; 2])> = (0..k)
        .map(|j| (design.cables[j].base, platform_point_at(design, j, pose)))
        .collect();
    draw_cables(root, view, design, &ends, warn)?;
    draw_anchors(
        root,
        view,
        design,
        [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])],
    )?;
    let points: Vec<[f64; 2]> = ends.iter().map(|e| e.1).collect();
    draw_platform(root, view, design, (pose.0, pose.1), &points)
}

/// The cables from their base anchors to their platform points (`ends`), grouped where they
/// coincide: side by side with a "×n" badge.
fn draw_cables<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    ends: &[([f64; 2], [f64; 2])],
    warn: &[bool],
) -> DrawResult<DB> {
    let s = view.scale;
    let k = ends.len();
    let same = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9;
    let mut grouped = vec![false; k];
    let spacing = 4.5 * s;
    for j in 0..k {
        if grouped[j] {
            continue;
        }
        let group: Vec<usize> = (j..k)
            .filter(|&i| !grouped[i] && same(ends[i].0, ends[j].0) && same(ends[i].1, ends[j].1))
            .collect();
        for &i in &group {
            grouped[i] = true;
        }
        let a = view.to_px(ends[j].0[0], ends[j].0[1]);
        let b = view.to_px(ends[j].1[0], ends[j].1[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        if len < 0.5 {
            continue; // zero length: the platform sits on the anchor
        }
        let n = (-(b.1 - a.1) / len, (b.0 - a.0) / len); // unit normal (pixels)
        for (q, &i) in group.iter().enumerate() {
            let off = (q as f64 - (group.len() - 1) as f64 / 2.0) * spacing;
            let shift = |p: (f64, f64)| (p.0 + n.0 * off, p.1 + n.1 * off);
            if warn.get(i) == Some(&true) {
                let r = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
                let halo = stroke(WARNING, 8.0, s);
                root.draw(&PathElement::new(vec![r(shift(a)), r(shift(b))], halo))?;
            }
            draw_cable(root, view, design, i, shift(a), shift(b))?;
        }
        if group.len() > 1 {
            // Badge at the cable's midpoint, pushed off to one side.
            let d = spacing * group.len() as f64 / 2.0 + 8.0 * s;
            let m = (0.5 * (a.0 + b.0) + n.0 * d, 0.5 * (a.1 + b.1) + n.1 * d);
            root.draw(&Text::new(
                format!("×{}", group.len()),
                (m.0.round() as i32, m.1.round() as i32),
                bold_style(11.0 * s, INK, HPos::Center, VPos::Center),
            ))?;
        }
    }
    Ok(())
}

/// Cable `i` from pixel `a` to `b` in its first actuator's colour, with the colours of the
/// other actuators that drive it as dashes over it.
fn draw_cable<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    i: usize,
    a: (f64, f64),
    b: (f64, f64),
) -> DrawResult<DB> {
    let s = view.scale;
    let colour = |m: usize| {
        let (r, g, bl) = actuator_rgb(m);
        stroke(RGBColor(r, g, bl), 2.0, s)
    };
    let round = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    let first = actuator_of(design, i).map_or(stroke(BLACK, 2.0, s), colour);
    root.draw(&PathElement::new(vec![round(a), round(b)], first))?;
    let others: Vec<usize> = design
        .transmission
        .iter()
        .enumerate()
        .filter(|(_, row)| row.get(i).is_some_and(|&c| c != 0))
        .map(|(m, _)| m)
        .skip(1)
        .collect();
    let len = (b.0 - a.0).hypot(b.1 - a.1);
    let d = 6.0 * s;
    for (o, &m) in others.iter().enumerate() {
        let f = d * (o + 1) as f64 / len;
        let start = round((a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f));
        let end = round(b);
        dashed_polyline(
            root,
            &[
                (start.0 as f64, start.1 as f64),
                (end.0 as f64, end.1 as f64),
            ],
            d,
            d * others.len() as f64,
            colour(m),
        )?;
    }
    Ok(())
}

/// One disc a distinct anchor, labelled with its cables' numbers outward from `centre`.
fn draw_anchors<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    centre: [f64; 2],
) -> DrawResult<DB> {
    let s = view.scale;
    let k = design.cables.len();
    let mut done = vec![false; k];
    for j in 0..k {
        if done[j] {
            continue;
        }
        let a = design.cables[j].base;
        let at: Vec<usize> = (j..k).filter(|&i| design.cables[i].base == a).collect();
        for &i in &at {
            done[i] = true;
        }
        let p = view.ipx(a);
        root.draw(&Circle::new(p, (5.0 * s).round() as i32, INK.filled()))?;
        let label = at
            .iter()
            .map(|i| (i + 1).to_string())
            .collect::<Vec<_>>()
            .join(",");
        // Outward from the frame's centre (straight up for an anchor at the centre).
        let (dx, dy) = (a[0] - centre[0], a[1] - centre[1]);
        let d = dx.hypot(dy);
        let (ux, uy) = if d > 1e-12 {
            (dx / d, dy / d)
        } else {
            (0.0, 1.0)
        };
        let r = 16.0 * s;
        root.draw(&Text::new(
            label,
            (
                (p.0 as f64 + ux * r).round() as i32,
                (p.1 as f64 - uy * r).round() as i32,
            ),
            text_style(11.0 * s, INK, HPos::Center, VPos::Center),
        ))?;
    }
    Ok(())
}

/// The platform at `centre` (metres): a rigid one as the hull of its `points` with a cross at
/// its reference point, a point platform as a ring.
fn draw_platform<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    design: &Design,
    centre: (f64, f64),
    points: &[[f64; 2]],
) -> DrawResult<DB> {
    let s = view.scale;
    let c = view.ipx([centre.0, centre.1]);
    let rigid = design.platform == Platform::Rigid;
    let hull = convex_hull(points.to_vec());
    if rigid && hull.len() >= 3 {
        let poly: Vec<(i32, i32)> = hull.iter().map(|&p| view.ipx(p)).collect();
        root.draw(&Polygon::new(
            poly.clone(),
            RGBColor(205, 212, 222).filled(),
        ))?;
        let mut closed = poly;
        closed.push(closed[0]);
        root.draw(&PathElement::new(closed, stroke(INK, 1.5, s)))?;
        for p in points {
            root.draw(&Circle::new(
                view.ipx(*p),
                (2.5 * s).round() as i32,
                INK.filled(),
            ))?;
        }
        let arm = (4.0 * s).round() as i32;
        for (dx, dy) in [(arm, 0), (0, arm)] {
            root.draw(&PathElement::new(
                vec![(c.0 - dx, c.1 - dy), (c.0 + dx, c.1 + dy)],
                stroke(INK, 1.0, s),
            ))?;
        }
        return Ok(());
    }
    if rigid && hull.len() == 2 {
        root.draw(&PathElement::new(
            vec![view.ipx(hull[0]), view.ipx(hull[1])],
            stroke(INK, 3.0, s),
        ))?;
    }
    // A ring as nested discs (a stroked circle has gaps on some backends).
    root.draw(&Circle::new(c, (7.0 * s).round() as i32, INK.filled()))?;
    root.draw(&Circle::new(c, (5.0 * s).round() as i32, WHITE.filled()))?;
    root.draw(&Circle::new(c, (2.0 * s).round() as i32, INK.filled()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_an_inner_point() {
        let h = convex_hull(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.5],
            [1.0, 1.0],
            [0.0, 1.0],
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&[0.5, 0.5]));
    }

    #[test]
    fn platform_point_rotates_with_phi() {
        let d = crate::presets::rigid_traditional();
        // Cable 1's platform point is (0.05, 0.05); a quarter turn takes it to (-0.05, 0.05).
        let p = platform_point_at(&d, 0, (0.5, 0.5, std::f64::consts::FRAC_PI_2));
        assert!((p[0] - 0.45).abs() < 1e-12 && (p[1] - 0.55).abs() < 1e-12);
    }
}

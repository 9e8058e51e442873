//! The page: a [`Session`] and the canvases it is drawn on (any [`Surface`]: the browser's in
//! `crate::web`, a test's natively). After each call it draws what the session says changed
//! ([`Page::done`], [`Redraw`]); pointer input on the robot view and the maps arrives in the
//! canvases' device pixels.

use super::canvas::{MapPane, RobotPane, Surface, draw_forces_on, sampled};
use super::panel::{Panel, Source};
use super::{Clock, Redraw, RigidMaps, Session};
use crate::error::Result;
use crate::grid::Maps;
use crate::report::Summary;

/// The canvases of a page: the robot view, one row of [`Panel::ALL`] per design (the
/// compare partner's second) and, if the page has it, the forces at the pose.
pub struct Canvases<S> {
    /// The robot view.
    pub robot: S,
    /// The map panels of the edited design and of the partner, each in [`Panel::ALL`] order.
    pub rows: [Vec<S>; 2],
    /// The forces at the pose.
    pub forces: Option<S>,
}

/// A row's sampled maps and the (generation, plot cells) they were sampled for.
type Small = ((u64, (usize, usize)), Option<(Maps, RigidMaps)>);

/// A session drawn on its canvases.
pub struct Page<S> {
    /// The session; a change made to it directly is drawn by the next [`Page::done`].
    pub session: Session,
    robot: RobotPane<S>,
    rows: [Vec<MapPane<S>>; 2],
    /// Each row's maps [`sampled`] to its plot, with the (generation, plot cells) they are
    /// of, so that a redraw without new maps (a pose, a layout) does not sample again.
    small: [Option<Small>; 2],
    forces: Option<S>,
    /// Whether row 1 was sized for the partner.
    partner_fitted: bool,
    /// The tallest a map canvas may be (CSS px), from the last [`Page::layout`].
    map_max_h: Option<f64>,
    draw_ms: f64,
    total_ms: f64,
    clock: Clock,
    /// Told the milliseconds of each full redraw, maps' computation included.
    on_frame: fn(f64),
}

impl<S: Surface> Page<S> {
    /// `session` on `canvases`, timed by `clock` (ms); nothing is drawn before
    /// [`Page::layout`].
    pub fn new(session: Session, canvases: Canvases<S>, clock: Clock, on_frame: fn(f64)) -> Self {
        let Canvases {
            robot,
            rows,
            forces,
        } = canvases;
        Page {
            session,
            robot: RobotPane::new(robot),
            rows: rows.map(|r| r.into_iter().map(MapPane::new).collect()),
            small: [None, None],
            forces,
            partner_fitted: false,
            map_max_h: None,
            draw_ms: 0.0,
            total_ms: 0.0,
            clock,
            on_frame,
        }
    }

    /// Sizes every canvas to its box and redraws everything; with `max_map_h` (CSS px) no map
    /// canvas is taller than that.
    pub fn layout(&mut self, max_map_h: Option<f64>) -> Result<()> {
        self.map_max_h = max_map_h.filter(|h| h.is_finite() && *h > 0.0);
        self.robot.fit();
        let slots = [Some(self.session.primary()), self.session.partner()];
        for (panes, s) in self.rows.iter_mut().zip(slots) {
            let Some(s) = s else { continue };
            (panes.iter_mut()).for_each(|c| c.fit(&s.maps.grid, self.map_max_h));
        }
        self.session.take_redraw();
        self.redraw(true)
    }

    /// Draws what the last change to the session changed, then passes `r` on.
    pub fn done<T>(&mut self, r: Result<T>) -> Result<T> {
        match self.session.take_redraw() {
            Redraw::None => {}
            Redraw::Robot => self.draw_robot()?,
            Redraw::All => self.redraw(false)?,
        }
        r
    }

    fn draw_robot(&mut self) -> Result<()> {
        let s = &self.session;
        let ((x, y), phi) = (s.pose(), s.motion().phi());
        let (f, warn) = (s.forces().at_pose(), s.rigid().cable_warnings());
        (self.robot).draw(s.design(), (x, y, phi), s.selected(), f.as_ref(), &warn)?;
        super::synthesis::draw::draw_robot(&self.robot, s)?;
        super::motion::draw::on_robot(&self.robot, s.motion())?;
        match (f, self.forces.as_mut()) {
            (Some(v), Some(c)) => draw_forces_on(c, &v),
            _ => Ok(()),
        }
    }

    /// Redraws the robot view and the maps (frames only where their key changed, or all when
    /// `frames`), and records the time taken.
    fn redraw(&mut self, frames: bool) -> Result<()> {
        let t0 = (self.clock)();
        if let (Some(p), false) = (self.session.partner(), self.partner_fitted) {
            for c in &mut self.rows[1] {
                c.clear_frame();
                c.fit(&p.maps.grid, self.map_max_h);
            }
            self.partner_fitted = true;
        }
        self.draw_robot()?;
        let (norm, pose) = (self.session.norm(), self.session.pose());
        for (row, panes) in self.rows.iter_mut().enumerate() {
            let Some(s) = self.session.slot(row) else {
                continue;
            };
            let Some(first) = panes.first() else {
                continue;
            };
            let key = (s.generation, first.plot_cells(&s.maps.grid));
            let small = &mut self.small[row];
            if small.as_ref().map(|k| k.0) != Some(key) {
                *small = Some((key, sampled(s.source(), key.1)));
            }
            let sample = small.as_ref().and_then(|k| k.1.as_ref());
            let cells = sample.map_or(s.source(), |(m, r)| Source {
                maps: m,
                rigid: Some(r),
                ..s.source()
            });
            for (p, c) in Panel::ALL.into_iter().zip(panes) {
                if p.shown(s.source()) {
                    let at = (frames, s.generation);
                    c.draw_cells_of(p, s.source(), cells, norm, Some(pose), at)?;
                    if row == 0 {
                        super::synthesis::draw::draw_map(c, &s.maps.grid, &self.session)?;
                    }
                    super::motion::draw::on_map(c, row, &s.maps.grid, self.session.motion())?;
                }
            }
        }
        self.draw_ms = (self.clock)() - t0;
        self.total_ms = self.draw_ms + self.session.primary().compute_ms;
        if self.session.primary().preview {
            self.session.preview().drawn(self.draw_ms);
        }
        // a layout's redraw (every frame drawn anew) says nothing of either path's speed
        if !frames {
            self.session.workers().frame_time(self.total_ms);
        }
        (self.on_frame)(self.total_ms);
        Ok(())
    }

    /// The text beside the maps, with the last redraw's times.
    pub fn summary(&self) -> Summary {
        self.session.summary(self.draw_ms, self.total_ms)
    }

    /// The robot view's pane.
    pub fn robot_pane(&self) -> &RobotPane<S> {
        &self.robot
    }

    /// The pose under device pixel (px, py) of a map of row `row`, if inside its plot.
    pub fn pose_at(&self, row: usize, px: f64, py: f64) -> Option<(f64, f64)> {
        let (slot, c) = (self.session.slot(row)?, self.rows.get(row)?.first()?);
        c.to_pose(px, py, &slot.maps.grid)
    }

    /// The readout for pixel (px, py) of a map of row `row` ("" outside the plot).
    pub fn hover(&self, row: usize, px: f64, py: f64) -> String {
        let p = self.pose_at(row, px, py);
        p.map_or_else(String::new, |(x, y)| self.session.hover(row, x, y))
    }

    /// Sets the pose to the one under the pixel of a map; returns whether it was in the plot.
    pub fn click_map(&mut self, row: usize, px: f64, py: f64) -> Result<bool> {
        let Some((x, y)) = self.pose_at(row, px, py) else {
            return Ok(false);
        };
        let r = self.session.set_pose(x, y);
        self.done(r).map(|_| true)
    }

    /// Where cable j's base anchor is drawn, CSS px from the robot view's corner.
    pub fn anchor_px(&self, j: usize) -> Option<(f64, f64)> {
        let b = self.session.design().cables.get(j)?.base;
        self.robot.css_px(b[0], b[1])
    }

    /// Whether device pixel (px, py) of the robot view is on an anchor.
    pub fn robot_hit(&self, px: f64, py: f64) -> bool {
        self.robot.hit(px, py).is_some()
    }

    /// Grabs the anchor under (px, py), with the cables sharing it; its cable.
    pub fn robot_down(&mut self, px: f64, py: f64) -> Result<Option<usize>> {
        let Some(j) = self.robot.hit(px, py) else {
            return Ok(None);
        };
        self.session.grab(j);
        self.robot.frozen = true;
        self.begin_preview();
        self.done(Ok(Some(j)))
    }

    /// Moves the grabbed anchor to the pixel (to the millimetre); returns the cables moved.
    /// The maps are a preview until the drag pauses or ends ([`Page::settle`]).
    pub fn robot_move(&mut self, px: f64, py: f64) -> Result<Vec<usize>> {
        let to = self.robot.to_m(px, py).filter(|_| self.session.dragging());
        if to.is_some() {
            self.begin_preview();
        }
        let r = to.map_or(Ok(Vec::new()), |(x, y)| self.session.drag_to(x, y));
        self.done(r)
    }

    /// Ends a drag, records it for undo and computes the whole grid ([`Page::settle`]).
    pub fn robot_up(&mut self) -> Result<()> {
        if self.session.release() {
            self.robot.frozen = false;
        }
        let r = self.session.settle().map(|_| ());
        self.done(r)
    }

    /// Moves the picked anchor by (dx, dy) metres ([`Session::nudge`]); the maps are a
    /// preview until the key-moves pause ([`Page::settle`]).
    pub fn nudge(&mut self, dx: f64, dy: f64) -> Result<Vec<usize>> {
        self.begin_preview();
        let r = self.session.nudge(dx, dy);
        self.done(r)
    }

    /// Ends the interaction in progress (a drag paused, the keys let go: the front end times
    /// the pause): the maps of the whole grid and the global indices replace the preview.
    pub fn settle(&mut self) -> Result<bool> {
        let r = self.session.settle();
        self.done(r)
    }

    /// The plot cells (device pixels) of the edited design's maps.
    pub fn plot_cells(&self) -> Option<(usize, usize)> {
        let grid = &self.session.primary().maps.grid;
        self.rows[0].first().map(|c| c.plot_cells(grid))
    }

    /// Starts (or goes on with) a preview on the cells the plots show (none before the
    /// first layout).
    fn begin_preview(&mut self) {
        if let Some(cells) = self.plot_cells() {
            self.session.preview().begin(cells);
        }
    }

    /// Picks the next (1) or previous (-1) anchor; returns its cable.
    pub fn select_anchor(&mut self, delta: i32) -> Result<Option<usize>> {
        let j = self.session.select_anchor(delta);
        self.done(Ok(j))
    }
}

//! The page's canvases apart from the browser: a [`Surface`] is one canvas (the page's, or a
//! test's), and the panes over it know how to size it and what to draw on it, when.
//!
//! - [`MapPane`]: one map panel in three layers: the frame (axes, ticks, title, colour bar;
//!   [`crate::render::chart`]), drawn only when its size, bounds or kind change;
//!   the cells ([`Panel::rgba`]), one pixel a cell, refilled only for new maps or another
//!   normalisation and scaled into the plot; and the overlays (boundaries, pose marker).
//! - [`RobotPane`]: the robot view, its transform kept still while an anchor is dragged.
//! - [`draw_robot_view`]: the robot, the cables' tensions and the picked anchor's ring.
//! - [`draw_forces_on`], [`draw_design_map`]: the forces at the pose; one design's map.
//!
//! The page itself, a [`super::Session`] and its panes: [`super::page::Page`].

use super::panel::{self, Panel, Source};
use super::{OrientationView, RigidMaps};
use crate::design::Design;
use crate::error::{Error, Result};
use crate::grid::{self, Grid, MapKind, Maps};
use crate::render::DrawResult;
use crate::render::chart::{MapLayout, Rect, draw_map_frame, draw_overlays};
use crate::render::contour::wcw_boundary;
use crate::render::forces::{ForceView, draw_cable_tensions, draw_forces};
use crate::render::robot::{RobotView, draw_robot_warned};
use crate::robot::Robot;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One canvas: its size in CSS and device pixels, a plotters area over it, and an image of
/// the map cells it can show scaled.
pub trait Surface {
    /// The backend it draws with.
    type Backend: DrawingBackend;
    /// Its own CSS width.
    fn client_width(&self) -> f64;
    /// The CSS width of the box it sits in, if any.
    fn parent_width(&self) -> Option<f64>;
    /// Device pixels per CSS pixel, as the browser says.
    fn device_ratio(&self) -> f64;
    /// Its size in device pixels.
    fn pixels(&self) -> (u32, u32);
    /// Sets its device pixels (when they differ) and its CSS height, and its CSS width when
    /// given; returns whether the device pixels changed.
    fn resize(&mut self, css_w: Option<f64>, css_h: f64, device: (u32, u32)) -> bool;
    /// A drawing area over it.
    fn area(&self) -> Result<DrawingArea<Self::Backend, Shift>>;
    /// Keeps `rgba` as the cells' image, `cells` (nx, ny) pixels.
    fn put_cells(&mut self, rgba: &[u8], cells: (u32, u32)) -> Result<()>;
    /// Draws the cells' image into `plot`, smoothed or not.
    fn show_cells(&mut self, plot: Rect, smooth: bool) -> Result<()>;
}

/// The device pixel ratio a canvas is drawn at: the browser's, at most 3 (1 if not usable).
pub fn scale_of(ratio: f64) -> f64 {
    if ratio.is_finite() && ratio > 0.0 {
        ratio.min(3.0)
    } else {
        1.0
    }
}

fn drawing<E: std::fmt::Debug>(e: E) -> Error {
    Error::internal(format!("drawing failed: {e:?}"))
}

/// Draws with `f` on `s`, then presents.
pub fn draw_on<S: Surface>(
    s: &S,
    f: impl FnOnce(&DrawingArea<S::Backend, Shift>) -> DrawResult<S::Backend>,
) -> Result<()> {
    let root = s.area()?;
    f(&root).map_err(drawing)?;
    root.present().map_err(drawing)
}

/// Sets `s` to `css_w` x `css_h` CSS pixels at `scale` (the CSS width too with `set_w`);
/// returns whether its device pixels changed.
fn size<S: Surface>(s: &mut S, css_w: f64, css_h: f64, scale: f64, set_w: bool) -> bool {
    let device = panel::device_size(css_w, css_h, scale);
    s.resize(set_w.then_some(css_w), css_h.round(), device)
}

/// (pixel size, bounds, panel, top of the colour bar) of a drawn frame.
type FrameKey = ((u32, u32), [f64; 2], [f64; 2], Panel, u64);

/// What a map panel shows: the key of its frame and of its cells' pixels, and the pixels.
#[derive(Debug, Clone, Default)]
struct PanelCache {
    frame: Option<FrameKey>,
    /// (generation of the maps, normalisation) of `rgba`.
    pixels: Option<(u64, u64)>,
    /// The size of the cells' image, (nx, ny).
    cells: Option<(u32, u32)>,
    /// The cells' RGBA, row-major from the top row.
    rgba: Vec<u8>,
}

/// One map panel on a surface.
pub struct MapPane<S> {
    /// The canvas.
    pub surface: S,
    scale: f64,
    cache: PanelCache,
}

impl<S: Surface> MapPane<S> {
    /// A pane over `surface`, not sized yet.
    pub fn new(surface: S) -> MapPane<S> {
        MapPane {
            surface,
            scale: 1.0,
            cache: PanelCache::default(),
        }
    }

    /// Sizes the canvas to its box (its parent's width once laid out, else its own), see
    /// [`panel::size`]; a resize redraws the frame.
    pub fn fit(&mut self, grid: &Grid, max_h: Option<f64>) {
        let parent = self.surface.parent_width().filter(|w| *w >= 20.0);
        let box_w = parent.unwrap_or_else(|| self.surface.client_width());
        let Some((css_w, css_h)) = panel::size(box_w, grid, max_h) else {
            return;
        };
        self.scale = scale_of(self.surface.device_ratio());
        if size(&mut self.surface, css_w, css_h, self.scale, true) {
            self.cache.frame = None;
        }
    }

    /// Forgets the frame drawn, so the next draw redraws it.
    pub fn clear_frame(&mut self) {
        self.cache.frame = None;
    }

    /// The layout of the panel over `grid` at its present size.
    pub fn layout(&self, grid: &Grid) -> MapLayout {
        let (w, h) = self.surface.pixels();
        MapLayout::with_scale(w, h, self.scale).fit_to(grid)
    }

    /// The pose under device pixel (px, py), if inside the plot.
    pub fn to_pose(&self, px: f64, py: f64, grid: &Grid) -> Option<(f64, f64)> {
        self.layout(grid).to_pose(px, py, grid)
    }

    /// The most cells a row or a column of the plot shows: its device pixels (a finer grid
    /// is coloured on [`sampled`] cells, one a pixel).
    pub fn plot_cells(&self, grid: &Grid) -> (usize, usize) {
        let p = self.layout(grid).plot;
        (p.w.max(1) as usize, p.h.max(1) as usize)
    }

    /// Draws `panel` of `src` with its overlays and the pose marked: the frame when its key
    /// changed or `force_frame`, the cells' pixels refilled when `generation` or `norm`
    /// changed.
    pub fn draw(
        &mut self,
        panel: Panel,
        src: Source<'_>,
        norm: f64,
        pose: Option<(f64, f64)>,
        force_frame: bool,
        generation: u64,
    ) -> Result<()> {
        self.draw_cells_of(panel, src, src, norm, pose, (force_frame, generation))
    }

    /// As [`MapPane::draw`], the cells coloured from `cells` (the same maps, or them
    /// [`sampled`] to the plot's pixels).
    pub fn draw_cells_of(
        &mut self,
        panel: Panel,
        src: Source<'_>,
        cells_src: Source<'_>,
        norm: f64,
        pose: Option<(f64, f64)>,
        (force_frame, generation): (bool, u64),
    ) -> Result<()> {
        let g = &src.maps.grid;
        let layout = self.layout(g);
        let title = panel.title();
        let spec = panel.frame(&title, src);
        let key = (self.surface.pixels(), g.x, g.y, panel, spec.hi.to_bits());
        if force_frame || self.cache.frame != Some(key) {
            draw_on(&self.surface, |root| draw_map_frame(root, &layout, &spec))?;
            self.cache.frame = Some(key);
        }
        let cg = &cells_src.maps.grid;
        let cells = (cg.nx as u32, cg.ny as u32);
        let pixels = (generation, panel.norm_key(norm));
        let c = &mut self.cache;
        if c.pixels != Some(pixels) || c.cells != Some(cells) {
            panel.rgba(cells_src, norm, &mut c.rgba);
            self.surface.put_cells(&c.rgba, cells)?;
            (c.pixels, c.cells) = (Some(pixels), Some(cells));
        }
        let p = layout.plot;
        // Smooth when several cells share a pixel; crisp cells when a cell spans pixels.
        let smooth = cells.0 as i32 > p.w || cells.1 as i32 > p.h;
        self.surface.show_cells(p, smooth)?;
        let lines = panel.overlays(src);
        draw_on(&self.surface, |root| {
            draw_overlays(root, &layout, g, &lines, pose)
        })
    }
}

/// Draws the robot at `pose` (the cables `warn` in warning), the cables' tensions over it,
/// and a ring around the base anchor of cable `picked`.
pub fn draw_robot_view<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &RobotView,
    d: &Design,
    pose: (f64, f64, f64),
    warn: &[bool],
    forces: Option<&ForceView>,
    picked: Option<usize>,
) -> DrawResult<DB> {
    draw_robot_warned(root, view, d, pose, warn)?;
    if let Some(v) = forces {
        draw_cable_tensions(root, view, d, pose, v)?;
    }
    if let Some(c) = picked.and_then(|j| d.cables.get(j)) {
        let (r, w) = ((12.0 * view.scale) as i32, (2.0 * view.scale) as u32);
        let ring = RGBColor(0xd6, 0x27, 0x28).stroke_width(w.max(1));
        let (x, y) = view.to_px(c.base[0], c.base[1]);
        root.draw(&Circle::new((x.round() as i32, y.round() as i32), r, ring))?;
    }
    Ok(())
}

/// The robot view on a surface.
pub struct RobotPane<S> {
    /// The canvas.
    pub surface: S,
    view: Option<RobotView>,
    /// Keeps the current transform while an anchor is dragged.
    pub frozen: bool,
    scale: f64,
}

impl<S: Surface> RobotPane<S> {
    /// A pane over `surface`, not sized yet.
    pub fn new(surface: S) -> RobotPane<S> {
        RobotPane {
            surface,
            view: None,
            frozen: false,
            scale: 1.0,
        }
    }

    /// Sizes the canvas to its own width, square up to 440 CSS px tall; refits the view.
    pub fn fit(&mut self) {
        let css_w = self.surface.client_width();
        if css_w >= 20.0 {
            self.scale = scale_of(self.surface.device_ratio());
            size(
                &mut self.surface,
                css_w,
                css_w.min(440.0),
                self.scale,
                false,
            );
            self.view = None;
        }
    }

    /// The view's transform, once drawn.
    pub fn view(&self) -> Option<&RobotView> {
        self.view.as_ref()
    }

    /// The cable whose base anchor is at device pixel (px, py), see [`RobotView::hit_anchor`].
    pub fn hit(&self, px: f64, py: f64) -> Option<usize> {
        self.view.as_ref()?.hit_anchor(px, py)
    }

    /// CSS pixel of (x, y) metres.
    pub fn css_px(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let (px, py) = self.view.as_ref()?.to_px(x, y);
        Some((px / self.scale, py / self.scale))
    }

    /// Metres of device pixel (px, py).
    pub fn to_m(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        self.view.as_ref().map(|v| v.to_m(px, py))
    }

    /// Draws `d` at `pose`, see [`draw_robot_view`]; the view is refitted to the design unless
    /// [`RobotPane::frozen`].
    pub fn draw(
        &mut self,
        d: &Design,
        pose: (f64, f64, f64),
        picked: Option<usize>,
        forces: Option<&ForceView>,
        warn: &[bool],
    ) -> Result<()> {
        match self.view.as_mut() {
            Some(v) if self.frozen => v.update_anchors(d),
            _ => {
                let (w, h) = self.surface.pixels();
                self.view = Some(RobotView::with_scale(w, h, self.scale, d));
            }
        }
        let Some(view) = self.view.as_ref() else {
            return Ok(());
        };
        draw_on(&self.surface, |r| {
            draw_robot_view(r, view, d, pose, warn, forces, picked)
        })
    }
}

/// Draws the forces at the pose on `s`, as wide as it is and 250 CSS px tall (nothing while
/// it is under 20 CSS px wide).
pub fn draw_forces_on<S: Surface>(s: &mut S, v: &ForceView) -> Result<()> {
    let w = s.client_width();
    if w < 20.0 {
        return Ok(());
    }
    let scale = scale_of(s.device_ratio());
    size(s, w, 250.0, scale, false);
    draw_on(s, |root| draw_forces(root, v, scale))
}

/// Draws map `kind` of `robot` over its grid, with its frame and the WCW's boundary, on `s`
/// sized to its box (the bindings' `DesignHandle::drawMap`).
pub fn draw_design_map<S: Surface>(s: S, robot: &Robot, kind: MapKind) -> Result<()> {
    let (maps, _) = grid::evaluate(robot, &Grid::of(robot));
    let mut pane = MapPane::new(s);
    pane.fit(&maps.grid, None);
    let wcw = wcw_boundary(&maps.wrench_closure, &maps.grid);
    let norm = maps.max(MapKind::StiffnessMagnitude);
    let src = Source::of_maps(&maps, &wcw);
    pane.draw(Panel::Index(kind), src, norm, None, true, 0)
}

/// The maps of `src` on a grid of at most `w` x `h` cells over the same workspace, each cell
/// the value of the grid cell under its centre (nearest), for colouring a grid finer than the
/// screen at the screen's resolution: a 512 x 512 map on a plot of 190 device pixels colours
/// 190^2 cells, not 512^2, and looks as the browser's own downscaling did. `None` when the
/// grid is no finer than that. The interference and orientation maps come along; the
/// boundaries (drawn from the full maps) do not.
pub fn sampled(src: Source<'_>, (w, h): (usize, usize)) -> Option<(Maps, RigidMaps)> {
    let g = src.maps.grid;
    let (w, h) = (w.min(g.nx), h.min(g.ny));
    if (w, h) == (g.nx, g.ny) || w == 0 || h == 0 {
        return None;
    }
    // the cells a grid sampled to w x h evaluates (Grid::sampled): a preview computed on
    // those cells alone gives these pixels
    let xs: Vec<usize> = (0..w).map(|i| grid::sample_index(i, w, g.nx)).collect();
    let ys: Vec<usize> = (0..h).map(|j| grid::sample_index(j, h, g.ny)).collect();
    fn pick<T: Copy>(v: &[T], nx: usize, xs: &[usize], ys: &[usize]) -> Vec<T> {
        if v.len() < nx * ys.last().map_or(0, |y| y + 1) {
            return Vec::new();
        }
        let mut out = Vec::with_capacity(xs.len() * ys.len());
        for &y in ys {
            let row = &v[y * nx..(y + 1) * nx];
            out.extend(xs.iter().map(|&x| row[x]));
        }
        out
    }
    let m = src.maps;
    let f = |v: &[f32]| pick(v, g.nx, &xs, &ys);
    let u = |v: &[u8]| pick(v, g.nx, &xs, &ys);
    let maps = Maps {
        grid: g.sampled(w, h),
        dexterity: f(&m.dexterity),
        stiffness_index: f(&m.stiffness_index),
        stiffness_magnitude: f(&m.stiffness_magnitude),
        wrench_closure: u(&m.wrench_closure),
        wrench_feasible: u(&m.wrench_feasible),
        capacity_margin: f(&m.capacity_margin),
    };
    let mut rigid = RigidMaps::default();
    if let Some(r) = src.rigid {
        let view = |o: Option<&OrientationView>| {
            o.map(|o| OrientationView {
                fraction: f(&o.fraction),
                total: o.total,
                maximal: o.maximal,
                total_segments: Vec::new(),
                maximal_segments: Vec::new(),
            })
        };
        if r.has_interference(&g) {
            rigid.interference_free = u(&r.interference_free);
            rigid.free = r.free;
        }
        rigid.orientation = view(r.orientation_on(&g));
        rigid.orientation_feasible = view(r.orientation_feasible_on(&g));
    }
    Some((maps, rigid))
}

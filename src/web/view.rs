//! The page's canvases. A map panel is drawn in three layers on one canvas: the frame (axes,
//! ticks, title, colour bar; [`crate::render::chart`]), redrawn only when its size, bounds or
//! kind change; the heatmap ([`panel::rgba`]), put into an offscreen canvas of one pixel a cell
//! and scaled into the plot area; and the overlay (dashed WCW boundary, pose marker).

use super::js_error;
use crate::design::Design;
use crate::grid::Grid;
use crate::render::chart::{MapLayout, Overlay, draw_map_frame, draw_overlays};
use crate::render::forces::{ForceView, draw_cable_tensions, draw_forces};
use crate::render::robot::{RobotView, draw_robot_warned};
use crate::session::Slot;
use crate::session::panel::{self, Panel, Source};
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::{Clamped, JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d as Ctx, HtmlCanvasElement as Canvas, ImageData};

fn dpr() -> f64 {
    let r = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    if r.is_finite() && r > 0.0 {
        r.min(3.0)
    } else {
        1.0
    }
}

fn context(c: &Canvas) -> Result<Ctx, JsValue> {
    c.get_context("2d")?
        .ok_or_else(|| js_error("canvas: this browser gives no 2D context"))?
        .dyn_into::<Ctx>()
        .map_err(|_| js_error("canvas: the 2D context has an unexpected type"))
}

fn document() -> Result<web_sys::Document, JsValue> {
    (web_sys::window().and_then(|w| w.document())).ok_or_else(|| js_error("page: no document"))
}

fn canvas_by_id(id: &str) -> Result<Canvas, JsValue> {
    (document()?.get_element_by_id(id))
        .ok_or_else(|| js_error(&format!("page: the canvas #{id} is missing")))?
        .dyn_into::<Canvas>()
        .map_err(|_| js_error(&format!("page: #{id} is not a canvas")))
}

pub(crate) fn draw_error<E: std::fmt::Debug>(e: E) -> JsValue {
    js_error(&format!("drawing failed: {e:?}"))
}

pub(crate) fn backend(c: &Canvas) -> Result<CanvasBackend, JsValue> {
    CanvasBackend::with_canvas_object(c.clone())
        .ok_or_else(|| js_error("canvas: cannot draw on this canvas"))
}

/// Sets a canvas to `css_w` x `css_h` CSS pixels at `scale`; returns whether its pixels changed.
fn size_canvas(c: &Canvas, css_w: f64, css_h: f64, scale: f64) -> bool {
    let (w, h) = panel::device_size(css_w, css_h, scale);
    let changed = c.width() != w || c.height() != h;
    if changed {
        c.set_width(w);
        c.set_height(h);
    }
    let _ = c
        .style()
        .set_property("height", &format!("{}px", css_h.round()));
    changed
}

type FrameKey = (u32, u32, [f64; 2], [f64; 2], Panel, u64);

/// One map panel: its canvas, the offscreen canvas of its cells, and what they show.
pub(crate) struct MapCanvas {
    canvas: Canvas,
    ctx: Ctx,
    image: Canvas,
    image_ctx: Ctx,
    rgba: Vec<u8>,
    scale: f64,
    /// (pixel size, bounds, kind) of the frame drawn.
    frame: Option<FrameKey>,
    /// (generation of the maps, normalisation) of the pixels in `image`.
    pixels: Option<(u64, u64)>,
}

impl MapCanvas {
    pub(crate) fn by_id(id: &str) -> Result<MapCanvas, JsValue> {
        MapCanvas::new(canvas_by_id(id)?)
    }

    pub(crate) fn new(canvas: Canvas) -> Result<MapCanvas, JsValue> {
        let image = (document()?.create_element("canvas")?.dyn_into::<Canvas>())
            .map_err(|_| js_error("page: cannot make a canvas"))?;
        Ok(MapCanvas {
            ctx: context(&canvas)?,
            image_ctx: context(&image)?,
            canvas,
            image,
            rgba: Vec::new(),
            scale: 1.0,
            frame: None,
            pixels: None,
        })
    }

    /// Sizes the canvas to its box, see [`panel::size`].
    pub(crate) fn fit(&mut self, grid: &Grid, max_h: Option<f64>) {
        let parent = self
            .canvas
            .parent_element()
            .map(|p| f64::from(p.client_width()));
        let box_w = (parent.filter(|w| *w >= 20.0))
            .unwrap_or_else(|| f64::from(self.canvas.client_width()));
        let Some((css_w, css_h)) = panel::size(box_w, grid, max_h) else {
            return;
        };
        self.scale = dpr();
        let _ = (self.canvas.style()).set_property("width", &format!("{css_w}px"));
        if size_canvas(&self.canvas, css_w, css_h, self.scale) {
            self.frame = None;
        }
    }

    fn layout(&self, grid: &Grid) -> MapLayout {
        MapLayout::with_scale(self.canvas.width(), self.canvas.height(), self.scale).fit_to(grid)
    }

    /// The pose under canvas pixel (px, py), if inside the plot.
    pub(crate) fn to_pose(&self, px: f64, py: f64, grid: &Grid) -> Option<(f64, f64)> {
        self.layout(grid).to_pose(px, py, grid)
    }

    /// Draws `panel`; the cells' pixels are refilled only when `generation` or `norm`
    /// changed, the frame when its key changed or `force_frame`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn draw(
        &mut self,
        kind: Panel,
        src: Source<'_>,
        overlays: &[Overlay<'_>],
        norm: f64,
        pose: Option<(f64, f64)>,
        force_frame: bool,
        generation: u64,
    ) -> Result<(), JsValue> {
        let g = &src.maps.grid;
        let layout = self.layout(g);
        let title = kind.title();
        let spec = kind.frame(&title, src);
        let (w, h) = (self.canvas.width(), self.canvas.height());
        let key = (w, h, g.x, g.y, kind, spec.hi.to_bits());
        if force_frame || self.frame != Some(key) {
            let root = backend(&self.canvas)?.into_drawing_area();
            draw_map_frame(&root, &layout, &spec).map_err(draw_error)?;
            root.present().map_err(draw_error)?;
            self.frame = Some(key);
        }
        let (nx, ny) = (g.nx as u32, g.ny as u32);
        let norm_key = kind.norm_key(norm);
        let resized = self.image.width() != nx || self.image.height() != ny;
        if self.pixels != Some((generation, norm_key)) || resized {
            kind.rgba(src, norm, &mut self.rgba);
            if resized {
                self.image.set_width(nx);
                self.image.set_height(ny);
            }
            let data = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&self.rgba), nx, ny)?;
            self.image_ctx.put_image_data(&data, 0.0, 0.0)?;
            self.pixels = Some((generation, norm_key));
        }
        let p = layout.plot;
        // Smooth when several cells share a pixel; crisp cells when a cell spans pixels.
        (self.ctx).set_image_smoothing_enabled(nx as i32 > p.w || ny as i32 > p.h);
        let (x, y, w, h) = (p.x, p.y, p.w, p.h);
        let (x, y, w, h) = (f64::from(x), f64::from(y), f64::from(w), f64::from(h));
        (self.ctx).draw_image_with_html_canvas_element_and_dw_and_dh(&self.image, x, y, w, h)?;
        let root = backend(&self.canvas)?.into_drawing_area();
        draw_overlays(&root, &layout, g, overlays, pose).map_err(draw_error)?;
        root.present().map_err(draw_error)
    }
}

/// One row of panels, [`Panel::ALL`].
pub(crate) struct MapRow(pub(crate) Vec<MapCanvas>);

impl MapRow {
    /// The panels `#<prefix><name>` of the page.
    pub(crate) fn by_prefix(prefix: &str) -> Result<MapRow, JsValue> {
        let ids = Panel::ALL.map(|k| format!("{prefix}{}", k.name()));
        ids.iter()
            .map(|id| MapCanvas::by_id(id))
            .collect::<Result<_, _>>()
            .map(MapRow)
    }

    /// Draws a slot's maps (the force maps only when it has them).
    pub(crate) fn draw(
        &mut self,
        s: &Slot,
        norm: f64,
        pose: (f64, f64),
        frames: bool,
    ) -> Result<(), JsValue> {
        for (k, c) in self.0.iter_mut().enumerate() {
            let p = Panel::ALL[k];
            if p.shown(s.source()) {
                let lines = p.overlays(s.source());
                c.draw(
                    p,
                    s.source(),
                    &lines,
                    norm,
                    Some(pose),
                    frames,
                    s.generation,
                )?;
            }
        }
        Ok(())
    }

    /// Sizes the panels to their boxes, at most `max_h` CSS px tall; `fresh` redraws frames.
    pub(crate) fn fit(&mut self, g: &Grid, max_h: Option<f64>, fresh: bool) {
        for c in self.0.iter_mut() {
            if fresh {
                c.frame = None;
            }
            c.fit(g, max_h);
        }
    }
}

/// The robot view canvas.
pub(crate) struct RobotCanvas {
    canvas: Canvas,
    view: Option<RobotView>,
    /// Keeps the current transform while an anchor is dragged.
    pub(crate) frozen: bool,
    scale: f64,
}

impl RobotCanvas {
    pub(crate) fn by_id(id: &str) -> Result<RobotCanvas, JsValue> {
        let canvas = canvas_by_id(id)?;
        let (view, frozen, scale) = (None, false, 1.0);
        Ok(RobotCanvas {
            canvas,
            view,
            frozen,
            scale,
        })
    }

    /// Sizes the canvas to its box (square, at most 440 CSS px).
    pub(crate) fn fit(&mut self) {
        let css_w = f64::from(self.canvas.client_width());
        if css_w < 20.0 {
            return;
        }
        self.scale = dpr();
        size_canvas(&self.canvas, css_w, css_w.min(440.0), self.scale);
        self.view = None;
    }

    pub(crate) fn hit(&self, px: f64, py: f64) -> Option<usize> {
        self.view.as_ref()?.hit_anchor(px, py)
    }

    /// CSS pixel of (x, y) metres.
    pub(crate) fn css_px(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let (px, py) = self.view.as_ref()?.to_px(x, y);
        Some((px / self.scale, py / self.scale))
    }

    pub(crate) fn to_m(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        self.view.as_ref().map(|v| v.to_m(px, py))
    }

    /// Draws the robot at `pose`, ringing the anchor picked, the cables' tensions over it.
    pub(crate) fn draw(
        &mut self,
        d: &Design,
        pose: (f64, f64, f64),
        picked: Option<usize>,
        forces: Option<&ForceView>,
        warn: &[bool],
    ) -> Result<(), JsValue> {
        match self.view.as_mut() {
            Some(v) if self.frozen => v.update_anchors(d),
            _ => {
                let (w, h) = (self.canvas.width(), self.canvas.height());
                self.view = Some(RobotView::with_scale(w, h, self.scale, d));
            }
        }
        let Some(view) = self.view.as_ref() else {
            return Ok(());
        };
        let root = backend(&self.canvas)?.into_drawing_area();
        draw_robot_warned(&root, view, d, pose, warn).map_err(draw_error)?;
        if let Some(v) = forces {
            draw_cable_tensions(&root, view, d, pose, v).map_err(draw_error)?;
        }
        if let Some(c) = picked.and_then(|j| d.cables.get(j)) {
            let (r, w) = ((12.0 * self.scale) as i32, (2.0 * self.scale) as u32);
            let ring = RGBColor(0xd6, 0x27, 0x28).stroke_width(w.max(1));
            let (x, y) = view.to_px(c.base[0], c.base[1]);
            let at = (x.round() as i32, y.round() as i32);
            root.draw(&Circle::new(at, r, ring)).map_err(draw_error)?;
        }
        root.present().map_err(draw_error)
    }
}

/// Draws the forces at the pose on `#forces-canvas` (as wide as its box, 250 CSS px tall).
pub(crate) fn draw_forces_canvas(v: &ForceView) -> Result<(), JsValue> {
    let Ok(c) = canvas_by_id("forces-canvas") else {
        return Ok(());
    };
    let (w, s) = (f64::from(c.client_width()), dpr());
    if w >= 20.0 {
        size_canvas(&c, w, 250.0, s);
        let root = backend(&c)?.into_drawing_area();
        draw_forces(&root, v, s).map_err(draw_error)?;
        root.present().map_err(draw_error)?;
    }
    Ok(())
}

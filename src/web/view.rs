//! A page canvas as a [`Surface`] (what to draw on it, and when: [`crate::session::canvas`]):
//! its sizes, a plotters area over it, and an offscreen canvas of one pixel a map cell that is
//! scaled into the plot.

use super::internal_js_error;
use crate::error::Error;
use crate::render::chart::Rect;
use crate::session::canvas::Surface;
use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, IntoDrawingArea};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::{Clamped, JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d as Ctx, HtmlCanvasElement as Canvas, ImageData};

fn page_error(what: &str) -> impl Fn(JsValue) -> Error + '_ {
    move |e| Error::internal(format!("{what}: {e:?}"))
}

fn context(c: &Canvas) -> Result<Ctx, JsValue> {
    (c.get_context("2d")?.and_then(|c| c.dyn_into::<Ctx>().ok()))
        .ok_or_else(|| internal_js_error("canvas: this browser gives no 2D context"))
}

fn document() -> Result<web_sys::Document, JsValue> {
    (web_sys::window().and_then(|w| w.document()))
        .ok_or_else(|| internal_js_error("page: no document"))
}

/// The page's canvas `#id`.
pub(crate) fn canvas_by_id(id: &str) -> Result<Canvas, JsValue> {
    (document()?.get_element_by_id(id))
        .and_then(|e| e.dyn_into::<Canvas>().ok())
        .ok_or_else(|| internal_js_error(&format!("page: the canvas #{id} is missing")))
}

/// A canvas of the page, with its 2D context and the offscreen canvas of the map cells.
pub(crate) struct WebCanvas {
    canvas: Canvas,
    ctx: Ctx,
    cells: Canvas,
    cells_ctx: Ctx,
}

impl WebCanvas {
    pub(crate) fn new(canvas: Canvas) -> Result<WebCanvas, JsValue> {
        let cells = (document()?.create_element("canvas")?.dyn_into::<Canvas>())
            .map_err(|_| internal_js_error("page: cannot make a canvas"))?;
        let (ctx, cells_ctx) = (context(&canvas)?, context(&cells)?);
        Ok(WebCanvas {
            canvas,
            ctx,
            cells,
            cells_ctx,
        })
    }

    pub(crate) fn by_id(id: &str) -> Result<WebCanvas, JsValue> {
        WebCanvas::new(canvas_by_id(id)?)
    }
}

/// A plotters area over `c`.
pub(crate) fn area(c: &Canvas) -> crate::Result<DrawingArea<CanvasBackend, Shift>> {
    let b = CanvasBackend::with_canvas_object(c.clone());
    let b = b.ok_or_else(|| Error::internal("canvas: cannot draw on this canvas"))?;
    Ok(b.into_drawing_area())
}

/// Sets `c` to `(w, h)` device pixels; returns whether they changed.
pub(crate) fn set_pixels(c: &Canvas, (w, h): (u32, u32)) -> bool {
    let changed = c.width() != w || c.height() != h;
    if changed {
        c.set_width(w);
        c.set_height(h);
    }
    changed
}

impl Surface for WebCanvas {
    type Backend = CanvasBackend;
    fn client_width(&self) -> f64 {
        f64::from(self.canvas.client_width())
    }
    fn parent_width(&self) -> Option<f64> {
        (self.canvas.parent_element()).map(|p| f64::from(p.client_width()))
    }
    fn device_ratio(&self) -> f64 {
        web_sys::window().map_or(1.0, |w| w.device_pixel_ratio())
    }
    fn pixels(&self) -> (u32, u32) {
        (self.canvas.width(), self.canvas.height())
    }
    fn resize(&mut self, css_w: Option<f64>, css_h: f64, device: (u32, u32)) -> bool {
        let style = self.canvas.style();
        if let Some(w) = css_w {
            let _ = style.set_property("width", &format!("{w}px"));
        }
        let changed = set_pixels(&self.canvas, device);
        let _ = style.set_property("height", &format!("{css_h}px"));
        changed
    }
    fn area(&self) -> crate::Result<DrawingArea<CanvasBackend, Shift>> {
        area(&self.canvas)
    }
    fn put_cells(&mut self, rgba: &[u8], (nx, ny): (u32, u32)) -> crate::Result<()> {
        set_pixels(&self.cells, (nx, ny));
        let data = ImageData::new_with_u8_clamped_array_and_sh(Clamped(rgba), nx, ny);
        let e = page_error("canvas: the map's pixels");
        (self.cells_ctx)
            .put_image_data(&data.map_err(&e)?, 0.0, 0.0)
            .map_err(e)
    }
    fn show_cells(&mut self, r: Rect, smooth: bool) -> crate::Result<()> {
        self.ctx.set_image_smoothing_enabled(smooth);
        let [x, y, w, h] = [r.x, r.y, r.w, r.h].map(f64::from);
        let c = &self.cells;
        let drawn = (self.ctx).draw_image_with_html_canvas_element_and_dw_and_dh(c, x, y, w, h);
        drawn.map_err(page_error("canvas: the map's image"))
    }
}

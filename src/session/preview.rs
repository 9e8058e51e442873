//! While an anchor is dragged or moved by the keyboard, the session computes what is seen:
//! the design's grid sampled to the plots' device pixels ([`crate::grid::Grid::sampled`]),
//! not the whole grid. When the interaction pauses ([`Session::settle`]: the pointer released,
//! or no move for a moment, which the front end times) the whole grid is computed again, on
//! this thread or the workers, and the maps and the global indices are replaced.
//!
//! - Every cell of a preview has the full grid's bits at that cell (the sampled grid evaluates
//!   the full grid's own cell centres), and the cells are those [`super::canvas::sampled`]
//!   picks from the full maps to colour the same plot: so the preview's pixels are the full
//!   grid's wherever both colour the same value range (the M map and the capacity margin are
//!   coloured against their map's largest value, which a preview takes over its own cells).
//! - The global indices are not recomputed during the interaction: the summary says
//!   `updating` and keeps the last full grid's.
//! - Where even the plot's cells would not be computed in a frame (a slow kernel, a large
//!   plot), the preview is made coarser ([`PREVIEW_MS`]): the cell size follows the measured
//!   time of the last preview, and the status line says so.

#[cfg(doc)]
use super::Session;

/// What a preview frame may take on this thread, computing and drawing, ms: a 60 Hz frame
/// (16.7 ms) less the browser's own work in it. On a calm machine a preview of a cell a pixel
/// takes 5 to 9 ms of it; on a busy one both parts stretch, and the cells are made fewer.
pub const PREVIEW_MS: f64 = 12.0;

/// The coarsest preview: a cell per this many pixels along each axis.
pub const COARSEST: f64 = 16.0;

/// The state of an interaction in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preview {
    /// The plots' cells (device pixels) of the edited design's row, (w, h); `None` when no
    /// interaction is in progress.
    pub plot: Option<(usize, usize)>,
    /// Plot pixels per preview cell along each axis (1: a cell a pixel), from the measured
    /// time of the last preview.
    pub coarse: f64,
    /// The drawing of the last preview frame, ms (0 until one is drawn).
    pub draw_ms: f64,
}

impl Default for Preview {
    fn default() -> Preview {
        Preview {
            plot: None,
            coarse: 1.0,
            draw_ms: 0.0,
        }
    }
}

impl Preview {
    /// The cells to compute: the plot's, `coarse` times fewer along each axis.
    pub fn cells(&self) -> Option<(usize, usize)> {
        let (w, h) = self.plot?;
        let c = |n: usize| ((n as f64 / self.coarse).ceil() as usize).max(1);
        Some((c(w), c(h)))
    }

    /// Adapts `coarse` to a preview computed in `ms`, drawn in the last preview frame's
    /// [`Preview::draw_ms`]: the cost goes with the cells, so with the square of `coarse`;
    /// coarser when the frame took more than [`PREVIEW_MS`] (by a fifth), finer again (down
    /// to one cell a pixel) when it took under half; never coarser than [`COARSEST`].
    pub fn tune(&mut self, ms: f64) {
        if !(ms.is_finite() && ms > 0.0) {
            return;
        }
        let ms = ms + self.draw_ms;
        let over = ms > 1.2 * PREVIEW_MS;
        let under = ms < 0.5 * PREVIEW_MS && self.coarse > 1.0;
        if over || under {
            self.coarse = (self.coarse * (ms / PREVIEW_MS).sqrt()).clamp(1.0, COARSEST);
        }
    }
}

impl Preview {
    /// Starts (or goes on with) an interaction whose plots show `plot` (w, h) cells: from now
    /// until [`Session::settle`], a new design is computed on its grid sampled to those cells.
    pub fn begin(&mut self, plot: (usize, usize)) {
        self.plot = Some((plot.0.max(1), plot.1.max(1)));
    }

    /// Whether an interaction is in progress ([`Preview::begin`]).
    pub fn active(&self) -> bool {
        self.plot.is_some()
    }

    /// Ends the interaction (the maps are [`Session::settle`]d).
    pub(super) fn end(&mut self) {
        self.plot = None;
    }

    /// Records that the last preview frame took `ms` to draw (nonsense is ignored).
    pub fn drawn(&mut self, ms: f64) {
        if ms.is_finite() && ms >= 0.0 {
            self.draw_ms = ms;
        }
    }

    /// The preview's coarseness: plot pixels per cell along each axis (1: a cell a pixel).
    pub fn coarseness(&self) -> f64 {
        self.coarse
    }
}

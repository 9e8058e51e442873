//! Map values to pixels: [`fill_rgba`] (an index map through a colour map) and
//! [`fill_rgba_wcw`] (the binary wrench-closure map), and [`fill_pixels`] /
//! [`fill_pixels_wcw`] for any number of channels (RGB for encoders).
//!
//! The image is `nx` pixels wide and `ny` high, one pixel a grid cell. Maps are stored row by
//! row from y_min; images run from the top, so image row 0 is the map's last row (y_max) and
//! the picture stands the right way up. Nothing is allocated: a caller that reuses `out`
//! redraws a 512 x 512 map with one table look-up a pixel.

use super::colormap::{Colormap, NAN_GREY};

/// Rows that fit both the map and the output buffer of `channels` bytes a pixel.
fn rows_that_fit(values: usize, nx: usize, ny: usize, out: usize, channels: usize) -> usize {
    if nx == 0 {
        return 0;
    }
    ny.min(values / nx).min(out / (channels * nx))
}

/// The colour map as pixels of C bytes (alpha 255), with the NaN grey as entry 256: built on
/// the stack for each call (1 kB), so that the loop copies one entry a pixel.
fn pixel_table<const C: usize>(cmap: Colormap) -> [[u8; C]; 257] {
    let lut = cmap.lut();
    std::array::from_fn(|i| {
        let c = if i < 256 { lut[i] } else { NAN_GREY };
        std::array::from_fn(|ch| if ch < 3 { c[ch] } else { 255 })
    })
}

/// The colour scale of a map image: `lo` and `hi` the values at its ends, through `cmap`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColourScale {
    /// The value at the scale's start (t = 0).
    pub lo: f64,
    /// The value at the scale's end (t = 1).
    pub hi: f64,
    /// The colour map.
    pub cmap: Colormap,
}

/// As [`fill_rgba`] with `C` bytes a pixel: 4 (RGBA, for canvases) or 3 (RGB, for encoders);
/// a fourth channel is alpha 255.
#[inline]
pub fn fill_pixels<const C: usize>(
    values: &[f32],
    (nx, ny): (usize, usize),
    scale: ColourScale,
    out: &mut [u8],
) {
    let ColourScale { lo, hi, cmap } = scale;
    let table = pixel_table::<C>(cmap);
    let rows = rows_that_fit(values.len(), nx, ny, out.len(), C);
    // entry = round(255 (v - lo) / (hi - lo)) = floor(v k + off); a flat map (hi <= lo) takes
    // the middle entry.
    let (k, off) = if hi > lo && (hi - lo).is_finite() {
        let k = 255.0 / (hi - lo);
        (k as f32, (0.5 - lo * k) as f32)
    } else {
        (0.0, 128.5)
    };
    for r in 0..rows {
        let src = &values[(ny - 1 - r) * nx..(ny - r) * nx];
        let dst = &mut out[r * nx * C..(r + 1) * nx * C];
        for (&v, px) in src.iter().zip(dst.chunks_exact_mut(C)) {
            let t = v * k + off;
            let i = if v.is_nan() {
                256
            } else {
                t.clamp(0.0, 255.0) as usize
            };
            px.copy_from_slice(&table[i]);
        }
    }
}

/// Writes the RGBA pixels of a map: `values` (nx * ny, rows from y_min), `lo` and `hi` the
/// ends of the colour scale (values beyond are clamped), NaN as [`NAN_GREY`]. `out` must hold
/// `4 * nx * ny` bytes; rows that do not fit are left out.
pub fn fill_rgba(
    values: &[f32],
    nx: usize,
    ny: usize,
    lo: f64,
    hi: f64,
    cmap: Colormap,
    out: &mut [u8],
) {
    fill_pixels::<4>(values, (nx, ny), ColourScale { lo, hi, cmap }, out);
}

/// As [`fill_rgba_wcw`] with `C` bytes a pixel (see [`fill_pixels`]).
pub fn fill_pixels_wcw<const C: usize>(
    wrench_closure: &[u8],
    nx: usize,
    ny: usize,
    out: &mut [u8],
) {
    let lut = Colormap::Wcw.lut();
    let (outside, inside) = (lut[0], lut[255]);
    let rows = rows_that_fit(wrench_closure.len(), nx, ny, out.len(), C);
    for r in 0..rows {
        let src = &wrench_closure[(ny - 1 - r) * nx..(ny - r) * nx];
        let dst = &mut out[r * nx * C..(r + 1) * nx * C];
        for (&w, px) in src.iter().zip(dst.chunks_exact_mut(C)) {
            px[..3].copy_from_slice(if w != 0 { &inside } else { &outside });
            if C == 4 {
                px[3] = 255;
            }
        }
    }
}

/// Writes the RGBA pixels of the wrench-closure map (non-zero = inside), same layout as
/// [`fill_rgba`].
pub fn fill_rgba_wcw(wrench_closure: &[u8], nx: usize, ny: usize, out: &mut [u8]) {
    fill_pixels_wcw::<4>(wrench_closure, nx, ny, out);
}

/// Nearest-neighbour resampling of an RGB image (`w` x `h`) to `tw` x `th`, for backends that
/// blit pixel for pixel.
pub fn resample_rgb(src: &[u8], w: usize, h: usize, tw: usize, th: usize) -> Vec<u8> {
    let mut out = vec![0u8; 3 * tw * th];
    if w == 0 || h == 0 || src.len() < 3 * w * h {
        return out;
    }
    for y in 0..th {
        let sy = (y * h / th.max(1)).min(h - 1);
        for x in 0..tw {
            let sx = (x * w / tw.max(1)).min(w - 1);
            let s = 3 * (sy * w + sx);
            out[3 * (y * tw + x)..3 * (y * tw + x) + 3].copy_from_slice(&src[s..s + 3]);
        }
    }
    out
}

//! Colour maps: [`Colormap::Viridis`] for the indices and [`Colormap::Wcw`] for the binary
//! wrench-closure map, each sampled into a 256-entry table ([`Colormap::lut`]).
//!
//! Viridis is the published 256-entry table (van der Walt and Smith's), as the `colorous` crate
//! carries and samples it: entry i is the colour at t = i / 255. (`colorous` evaluates its
//! table through a cubic basis spline, which keeps the ends and moves an inner entry by at
//! most a level or so of a channel.) Undefined values (NaN) are drawn in
//! [`NAN_GREY`], an achromatic grey that no entry of the map takes.

use std::sync::OnceLock;

/// The colour of an undefined value (NaN).
pub const NAN_GREY: [u8; 3] = [165, 165, 165];

/// Outside the wrench-closure workspace.
pub const WCW_OUT: [u8; 3] = [234, 234, 234];
/// Inside the wrench-closure workspace.
pub const WCW_IN: [u8; 3] = [59, 82, 139];

/// A colour map from t in [0, 1] to sRGB.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Perceptually uniform, dark (0) to light (1).
    #[default]
    Viridis,
    /// Two colours: t < 0.5 is outside the WCW, t >= 0.5 inside.
    Wcw,
    /// Diverging, red (0) through white (0.5) to blue (1): the capacity margin with 0 at
    /// t = 0.5, so that negative (infeasible) poses read red ([`colorous::RED_BLUE`]).
    Diverging,
    /// Two colours for the wrench-feasible workspace: t < 0.5 outside, t >= 0.5 inside.
    Wfw,
}

/// Outside the wrench-feasible workspace.
pub const WFW_OUT: [u8; 3] = [240, 228, 228];
/// Inside the wrench-feasible workspace.
pub const WFW_IN: [u8; 3] = [33, 102, 172];

impl Colormap {
    /// The colour at `t` (clamped to [0, 1]); NaN gives [`NAN_GREY`].
    pub fn rgb(self, t: f64) -> [u8; 3] {
        if t.is_nan() {
            return NAN_GREY;
        }
        self.lut()[(t.clamp(0.0, 1.0) * 255.0).round() as usize]
    }

    /// The colour at `t` as CSS `#rrggbb`.
    pub fn css(self, t: f64) -> String {
        let [r, g, b] = self.rgb(t);
        format!("#{r:02x}{g:02x}{b:02x}")
    }

    /// The 256-entry table: entry i is the colour at t = i / 255.
    pub fn lut(self) -> &'static [[u8; 3]; 256] {
        match self {
            Colormap::Viridis => {
                static LUT: OnceLock<[[u8; 3]; 256]> = OnceLock::new();
                LUT.get_or_init(viridis_lut)
            }
            Colormap::Wcw => {
                static LUT: OnceLock<[[u8; 3]; 256]> = OnceLock::new();
                LUT.get_or_init(|| std::array::from_fn(|i| if i < 128 { WCW_OUT } else { WCW_IN }))
            }
            Colormap::Diverging => {
                static LUT: OnceLock<[[u8; 3]; 256]> = OnceLock::new();
                LUT.get_or_init(|| {
                    std::array::from_fn(|i| {
                        let c = colorous::RED_BLUE.eval_rational(i, 256);
                        [c.r, c.g, c.b]
                    })
                })
            }
            Colormap::Wfw => {
                static LUT: OnceLock<[[u8; 3]; 256]> = OnceLock::new();
                LUT.get_or_init(|| std::array::from_fn(|i| if i < 128 { WFW_OUT } else { WFW_IN }))
            }
        }
    }
}

/// The published table, entry by entry.
fn viridis_lut() -> [[u8; 3]; 256] {
    std::array::from_fn(|i| {
        let c = colorous::VIRIDIS.eval_rational(i, 256);
        [c.r, c.g, c.b]
    })
}

fn to_linear(c: u8) -> f64 {
    let c = c as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// CIE L* (D65) of an sRGB colour, 0 (black) to 100 (white).
pub fn lightness(c: [u8; 3]) -> f64 {
    let y = 0.212_6 * to_linear(c[0]) + 0.715_2 * to_linear(c[1]) + 0.072_2 * to_linear(c[2]);
    if y > 216.0 / 24_389.0 {
        116.0 * y.cbrt() - 16.0
    } else {
        y * 24_389.0 / 27.0
    }
}

/// t of the diverging map for value `v` on a scale symmetric about 0 with half-range
/// `half` (> 0): 0.5 + v / (2 half), so 0 is always the middle (white).
pub fn diverging_t(v: f64, half: f64) -> f64 {
    0.5 + v / (2.0 * half)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diverging_map_is_red_below_white_at_and_blue_above_zero() {
        let lut = Colormap::Diverging.lut();
        let [r0, _, b0] = lut[0];
        let [r1, _, b1] = lut[255];
        assert!(r0 > 100 && r0 > 2 * b0, "{:?}", lut[0]);
        assert!(b1 > 50 && b1 > 2 * r1, "{:?}", lut[255]);
        // the middle is a near-white grey: RdBu's centre is #f7f7f7, and entry 128 (t = 0.502,
        // where 0 falls after rounding) lies a step towards the blue end, a few levels off it
        let mid = Colormap::Diverging.rgb(diverging_t(0.0, 3.0));
        let (lo, hi) = (mid.iter().min().unwrap(), mid.iter().max().unwrap());
        assert!(*lo >= 230 && hi - lo <= 8, "{mid:?}");
        assert_eq!(diverging_t(-3.0, 3.0), 0.0);
        assert_eq!(diverging_t(3.0, 3.0), 1.0);
    }

    #[test]
    fn the_table_is_viridis() {
        let lut = Colormap::Viridis.lut();
        // The ends of the published table exactly; inner entries within one level of each
        // channel (the spline's smoothing): entry 64 is #3b528b and 128 #21918c there.
        assert_eq!(lut[0], [0x44, 0x01, 0x54]);
        assert_eq!(lut[255], [0xfd, 0xe7, 0x25]);
        for (i, want) in [(64, [0x3bu8, 0x52, 0x8b]), (128, [0x21, 0x91, 0x8c])] {
            for ch in 0..3 {
                let d = (lut[i][ch] as i32 - want[ch] as i32).abs();
                assert!(d <= 1, "entry {i}: {:?} vs {want:?}", lut[i]);
            }
        }
    }
}

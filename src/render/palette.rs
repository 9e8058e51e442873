//! One colour per actuator: [`actuator_rgb`], [`actuator_css`].
//!
//! The first eight follow the Okabe-Ito colour-blind-safe set (without its black and yellow,
//! which do not read as cable colours on white), darkened where needed to stay visible as a
//! 2 px line; four more hues make twelve distinct colours. Beyond twelve the hues go on
//! round the colour wheel by the golden angle (plotters' `HSLColor` converts them).

use plotters::style::Color;

/// The twelve base colours, in actuator order.
const BASE: [(u8, u8, u8); 12] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (136, 34, 85),   // wine
    (68, 119, 34),   // olive green
    (51, 34, 136),   // indigo
    (153, 153, 51),  // olive
    (120, 60, 0),    // brown
    (220, 50, 120),  // magenta
];

/// The colour of actuator `i` (0-based), as (r, g, b).
pub fn actuator_rgb(i: usize) -> (u8, u8, u8) {
    if let Some(&c) = BASE.get(i) {
        return c;
    }
    // Golden-angle hues at a fixed mid lightness and saturation.
    let h = ((i - BASE.len()) as f64 * 137.507_764 + 20.0) % 360.0;
    let c = plotters::style::HSLColor(h / 360.0, 0.65, 0.42).to_backend_color();
    c.rgb
}

/// The colour of actuator `i` as CSS `#rrggbb`.
pub fn actuator_css(i: usize) -> String {
    let (r, g, b) = actuator_rgb(i);
    format!("#{r:02x}{g:02x}{b:02x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn css_matches_rgb() {
        assert_eq!(actuator_css(0), "#0072b2");
        assert_eq!(actuator_css(1), "#d55e00");
        assert_eq!(actuator_css(20).len(), 7);
    }

    #[test]
    fn beyond_twelve_the_hues_go_round_the_wheel() {
        // Actuator 12 has hue 20 degrees at S = 0.65, L = 0.42: C = (1 - |2L - 1|) S = 0.546,
        // so R = L + C / 2 = 0.693, B = L - C / 2 = 0.147 and G = B + C (20 / 60) = 0.329,
        // i.e. (177, 84, 37) after rounding.
        assert_eq!(actuator_rgb(12), (177, 84, 37));
        // 137.5 degrees further on, actuator 13 is a green-blue with G the largest channel.
        let (r, g, b) = actuator_rgb(13);
        assert!(g > r && g > b, "{:?}", (r, g, b));
    }
}

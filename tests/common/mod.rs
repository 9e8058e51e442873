//! Helpers shared by the native test files (`mod common;` in each): a small deterministic
//! generator, the in-process `cdpr` runner and the fonts of the bitmap tests. Not a test target of its own (it sits in a
//! folder); each file uses only part of it, hence the `dead_code` allowance.
#![allow(dead_code)]

use plotters::style::FontStyle;
use std::sync::Once;

/// A small deterministic generator (xorshift64), uniform in [0, 1).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    /// N coordinates, each uniform in [lo, hi), drawn first to last.
    pub fn vector<const N: usize>(&mut self, lo: f64, hi: f64) -> [f64; N] {
        std::array::from_fn(|_| self.range(lo, hi))
    }

    /// Uniform in 0..n (n >= 1).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next() * n as f64) as usize).min(n - 1)
    }
}

/// rigid8p-load with 5 kg off centre (inertia 0.02 kg m², centre of mass at (0.04, 0)) under
/// gravity, on a cubic path turning to phi = 0.2 rad at t = 1 s with a velocity there.
pub fn moving_rigid() -> cdpr::Design {
    let mut d = cdpr::presets::rigid_parallelogram_load();
    let f = d.forces.as_mut().unwrap();
    f.mass = Some(cdpr::design::Mass {
        mass: 5.0,
        inertia: Some(0.02),
        com: Some([0.04, 0.0]),
    });
    f.gravity = Some([0.0, -9.81]);
    d.trajectory = Some(
        serde_json::from_str(
            r#"{"interpolation": "cubic", "time_step": 0.05, "points": [
                {"t": 0, "pose": [0.3, 0.3, 0]},
                {"t": 1, "pose": [0.5, 0.6, 0.2], "velocity": [0.1, 0, -0.2]},
                {"t": 1.5, "pose": [0.7, 0.4, 0]}]}"#,
        )
        .unwrap(),
    );
    d
}

/// Runs `cdpr ARGS` in-process with `stdin`: (exit status, stdout, stderr).
pub fn cdpr(args: &[&str], stdin: impl AsRef<[u8]>) -> (i32, String, String) {
    let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = cdpr::cli::run(&args, &mut stdin.as_ref(), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).expect("stdout is UTF-8"),
        String::from_utf8(err).expect("stderr is UTF-8"),
    )
}

/// Natively, plotters draws text with a font registered under "sans-serif"; take the
/// system's DejaVu Sans (or Liberation Sans), once per test binary. The regular face serves
/// the bold style too: the very glyphs plotters falls back to when no bold face is registered.
pub fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let dirs = [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular",
        ];
        let regular = dirs
            .iter()
            .find_map(|d| std::fs::read(format!("{d}.ttf")).ok())
            .expect("a sans-serif TTF (apt-get install fonts-dejavu-core)");
        let bytes: &'static [u8] = Box::leak(regular.into_boxed_slice());
        for style in [FontStyle::Normal, FontStyle::Bold] {
            assert!(plotters::style::register_font("sans-serif", style, bytes).is_ok());
        }
    });
}

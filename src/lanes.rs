//! The lane kernel's building blocks: [`Real`], [`LANES`] f64 values (one per pose) with the
//! arithmetic of f64, and [`Mask`], the result of comparing two of them, in the spirit of
//! parry's `SimdReal`: lane code reads like the scalar code it mirrors, and every loop over
//! the lanes is here. The [`Float`] trait covers both `f64` and [`Real`], so that a function
//! written once over `T: Float` (the indices from G and K, the closed-form eigenvalues, the
//! sign tests of the wrench-closure tests) is the per-pose path with `f64` and the lane kernel
//! with [`Real`]: the same IEEE operations in the same order, so the same bits.
//!
//! [`Kernel`] names the builds of the lane code and runs a job in one of them
//! ([`Kernel::run`]): the same Rust compiled for AVX-512 or AVX2 (x86-64, picked at run time),
//! for WebAssembly SIMD, or as it is ("portable"). Rust never contracts a * b + c into a fused
//! multiply-add, so every build gives the same bits; only the number of lanes an instruction
//! works on changes.

use std::ops::{Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, Div, Mul, Neg, Not, Sub};

/// Poses per lane vector: two AVX-512 or four AVX2 registers per [`Real`]. 16 measured best
/// for the point-platform grid natively (8 lets LLVM unroll the lane loops fully before
/// vectorising, 32 and more spill).
#[cfg(not(target_arch = "wasm32"))]
pub const LANES: usize = 16;
/// Poses per lane vector on wasm32: four 128-bit registers per [`Real`]. V8 keeps fewer of a
/// chunk's values in registers than LLVM does natively, and 8 measured best in Chromium: the
/// 512 x 512 grid, the builds' calls interleaved in one page, fastest of 20: fig3a 12.6-13.0 ms
/// with 16 lanes, 11.1-11.3 with 8, 11.7-12.0 with 4, 17.3 with 2; rigid8p 30.9-31.6, 29.8-31.0,
/// 29.3-30.0 and 35.0.
#[cfg(target_arch = "wasm32")]
pub const LANES: usize = 8;

/// [`LANES`] f64 values, one per pose, with the arithmetic of f64 lane by lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real(pub [f64; LANES]);

/// [`LANES`] booleans, one per pose: the result of a comparison of two [`Real`]s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask([Bit; LANES]);

/// One lane of a [`Mask`]. On x86-64 a `bool`: LLVM keeps a comparison's lanes in AVX-512
/// mask registers or packed bytes. On wasm32 an all-ones (true) or all-zeros (false) `u64`,
/// the form a `f64x2` comparison gives: logic and selection are then whole-register bitwise
/// operations, where bytes cost V8 a narrowing after every comparison and a widening before
/// every selection (`cdpr bench` natively, u64 lanes: fig3a 5.5 -> 8.2 ms; the page's
/// kernel in Chromium, bool lanes: about 5 % slower than u64).
#[cfg(not(target_arch = "wasm32"))]
type Bit = bool;
#[cfg(target_arch = "wasm32")]
type Bit = u64;

/// A lane of a [`Mask`] from a truth value.
#[cfg(not(target_arch = "wasm32"))]
#[inline(always)]
fn bit(b: bool) -> Bit {
    b
}
#[cfg(target_arch = "wasm32")]
#[inline(always)]
fn bit(b: bool) -> Bit {
    u64::from(b).wrapping_neg()
}

/// The truth value of a lane of a [`Mask`].
#[inline(always)]
fn truth(b: Bit) -> bool {
    b != bit(false)
}

/// `yes` where lane `m` is true, else `no`.
#[cfg(not(target_arch = "wasm32"))]
#[inline(always)]
fn pick(m: Bit, yes: f64, no: f64) -> f64 {
    if m { yes } else { no }
}
#[cfg(target_arch = "wasm32")]
#[inline(always)]
fn pick(m: Bit, yes: f64, no: f64) -> f64 {
    f64::from_bits((yes.to_bits() & m) | (no.to_bits() & !m))
}

// Plain indexed loops over fixed-size arrays: the shape LLVM's loop vectoriser turns into
// whole-register instructions (`std::array::from_fn` measured slower).
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn map(a: Real, f: impl Fn(f64) -> f64) -> Real {
    let mut r = [0.0; LANES];
    for p in 0..LANES {
        r[p] = f(a.0[p]);
    }
    Real(r)
}

#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn zip(a: Real, b: Real, f: impl Fn(f64, f64) -> f64) -> Real {
    let mut r = [0.0; LANES];
    for p in 0..LANES {
        r[p] = f(a.0[p], b.0[p]);
    }
    Real(r)
}

#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn test(a: Real, b: Real, f: impl Fn(f64, f64) -> bool) -> Mask {
    let mut r = [bit(false); LANES];
    for p in 0..LANES {
        r[p] = bit(f(a.0[p], b.0[p]));
    }
    Mask(r)
}

#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn logic(a: Mask, b: Mask, f: impl Fn(Bit, Bit) -> Bit) -> Mask {
    let mut r = [bit(false); LANES];
    for p in 0..LANES {
        r[p] = f(a.0[p], b.0[p]);
    }
    Mask(r)
}

impl Real {
    /// Every lane 0.
    pub const ZERO: Real = Real([0.0; LANES]);

    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Real {
        Real([v; LANES])
    }

    /// Lane p is `f(p)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Real {
        Real(std::array::from_fn(f))
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        self.0
    }

    /// Lane `p`.
    #[inline(always)]
    pub fn lane(self, p: usize) -> f64 {
        self.0[p]
    }

    /// Sets lane `p` to `v`.
    #[inline(always)]
    pub fn set_lane(&mut self, p: usize, v: f64) {
        self.0[p] = v;
    }

    /// Each lane's value as f32 (the maps' precision).
    #[inline(always)]
    pub fn to_f32(self) -> [f32; LANES] {
        std::array::from_fn(|p| self.0[p] as f32)
    }

    /// `f` applied to each lane, one by one (what the compiler vectorises if it can).
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Real {
        map(self, f)
    }

    /// Adds the lanes to `acc` one by one, from lane 0 up.
    #[inline(always)]
    pub fn add_lanes_to(self, acc: &mut f64) {
        for v in self.0 {
            *acc += v;
        }
    }
}

impl From<f64> for Real {
    #[inline(always)]
    fn from(v: f64) -> Real {
        Real::splat(v)
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $assign:ident, $assign_method:ident, $op:tt) => {
        impl $trait for Real {
            type Output = Real;
            #[inline(always)]
            fn $method(self, o: Real) -> Real {
                zip(self, o, |a, b| a $op b)
            }
        }
        impl $trait<f64> for Real {
            type Output = Real;
            #[inline(always)]
            fn $method(self, o: f64) -> Real {
                map(self, |a| a $op o)
            }
        }
        impl $trait<Real> for f64 {
            type Output = Real;
            #[inline(always)]
            fn $method(self, o: Real) -> Real {
                map(o, |b| self $op b)
            }
        }
        impl $assign for Real {
            #[inline(always)]
            fn $assign_method(&mut self, o: Real) {
                *self = *self $op o;
            }
        }
    };
}

binary!(Add, add, AddAssign, add_assign, +);
binary!(Sub, sub, SubAssign, sub_assign, -);
binary!(Mul, mul, MulAssign, mul_assign, *);
binary!(Div, div, DivAssign, div_assign, /);

use std::ops::{DivAssign, MulAssign, SubAssign};

impl Neg for Real {
    type Output = Real;
    #[inline(always)]
    fn neg(self) -> Real {
        map(self, |a| -a)
    }
}

impl Mask {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: bool) -> Mask {
        Mask([bit(v); LANES])
    }

    /// Lane p is `f(p)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> bool) -> Mask {
        Mask(std::array::from_fn(|p| bit(f(p))))
    }

    /// The first `n` lanes true, the others false.
    #[inline(always)]
    pub fn first(n: usize) -> Mask {
        Mask(std::array::from_fn(|p| bit(p < n)))
    }

    /// Whether some lane is true.
    #[inline(always)]
    pub fn any(self) -> bool {
        truth(self.0.iter().fold(bit(false), |a, &b| a | b))
    }

    /// Whether every lane is true.
    #[inline(always)]
    pub fn all(self) -> bool {
        truth(self.0.iter().fold(bit(true), |a, &b| a & b))
    }

    /// Lane by lane, `yes` where true and `no` where false.
    #[inline(always)]
    pub fn select(self, yes: Real, no: Real) -> Real {
        Real(std::array::from_fn(|p| pick(self.0[p], yes.0[p], no.0[p])))
    }

    /// Lane `p`.
    #[inline(always)]
    pub fn lane(self, p: usize) -> bool {
        truth(self.0[p])
    }

    /// Calls `f(p)` for each lane p that is true, in order (for the rare lanes that need a
    /// scalar path).
    #[inline(always)]
    pub fn for_each_set(self, mut f: impl FnMut(usize)) {
        if self.any() {
            for (p, &b) in self.0.iter().enumerate() {
                if truth(b) {
                    f(p);
                }
            }
        }
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [bool; LANES] {
        std::array::from_fn(|p| truth(self.0[p]))
    }
}

impl BitAnd for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitand(self, o: Mask) -> Mask {
        logic(self, o, |a, b| a & b)
    }
}

impl BitOr for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitor(self, o: Mask) -> Mask {
        logic(self, o, |a, b| a | b)
    }
}

impl Not for Mask {
    type Output = Mask;
    #[inline(always)]
    fn not(self) -> Mask {
        logic(self, self, |a, _| !a)
    }
}

impl BitAndAssign for Mask {
    #[inline(always)]
    fn bitand_assign(&mut self, o: Mask) {
        *self = *self & o;
    }
}

impl BitOrAssign for Mask {
    #[inline(always)]
    fn bitor_assign(&mut self, o: Mask) {
        *self = *self | o;
    }
}

/// What the shared index code needs of a number: `f64` (one pose, `Mask = bool`) or [`Real`]
/// ([`LANES`] poses, `Mask = Mask`). Every method is the f64 operation of the same name, lane
/// by lane (`min` and `max` are [`f64::min`] and [`f64::max`], NaN-ignoring).
pub trait Float:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
{
    /// A comparison's result.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// `v` in every lane.
    fn splat(v: f64) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// [`f64::min`].
    fn min(self, o: Self) -> Self;
    /// [`f64::max`].
    fn max(self, o: Self) -> Self;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o`.
    fn le(self, o: Self) -> Self::Mask;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// [`f64::is_nan`].
    fn is_nan(self) -> Self::Mask;
    /// [`f64::is_finite`].
    fn is_finite(self) -> Self::Mask;
    /// `yes` where `m`, else `no`.
    fn select(m: Self::Mask, yes: Self, no: Self) -> Self;
    /// [`f64::clamp`] to [lo, hi].
    fn clamp(self, lo: f64, hi: f64) -> Self;
}

impl Float for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn min(self, o: f64) -> f64 {
        f64::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: f64) -> f64 {
        f64::max(self, o)
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(m: bool, yes: f64, no: f64) -> f64 {
        if m { yes } else { no }
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> f64 {
        f64::clamp(self, lo, hi)
    }
}

impl Float for Real {
    type Mask = Mask;
    #[inline(always)]
    fn splat(v: f64) -> Real {
        Real::splat(v)
    }
    #[inline(always)]
    fn sqrt(self) -> Real {
        map(self, f64::sqrt)
    }
    #[inline(always)]
    fn min(self, o: Real) -> Real {
        zip(self, o, f64::min)
    }
    #[inline(always)]
    fn max(self, o: Real) -> Real {
        zip(self, o, f64::max)
    }
    #[inline(always)]
    fn lt(self, o: Real) -> Mask {
        test(self, o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Real) -> Mask {
        test(self, o, |a, b| a <= b)
    }
    #[inline(always)]
    fn gt(self, o: Real) -> Mask {
        test(self, o, |a, b| a > b)
    }
    #[inline(always)]
    fn is_nan(self) -> Mask {
        test(self, self, |a, _| a.is_nan())
    }
    #[inline(always)]
    fn is_finite(self) -> Mask {
        test(self, self, |a, _| a.is_finite())
    }
    #[inline(always)]
    fn select(m: Mask, yes: Real, no: Real) -> Real {
        m.select(yes, no)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Real {
        map(self, |a| a.clamp(lo, hi))
    }
}

/// Put first in the body of a loop over legs or actuators whose body is lane code: keeps LLVM
/// from vectorising that loop across its iterations (with gathers and scatters, after it has
/// unrolled the lane loops) instead of across the lanes. Costs no instruction.
#[inline(always)]
pub fn per_lane_loop() {
    std::hint::black_box(());
}

/// A build of the lane code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// As compiled for the target (no extra CPU features; what wasm32 without SIMD and
    /// x86-64 CPUs without AVX2 run).
    Portable,
    /// x86-64 with AVX2.
    Avx2,
    /// x86-64 with AVX-512 (F, VL, BW, DQ).
    Avx512,
    /// WebAssembly with 128-bit SIMD (the page: Chrome 91, Firefox 89, Safari 16.4 on).
    Simd128,
}

impl Kernel {
    /// Every build, the narrowest first.
    pub const ALL: [Kernel; 4] = [
        Kernel::Portable,
        Kernel::Avx2,
        Kernel::Avx512,
        Kernel::Simd128,
    ];

    /// Its name: `portable`, `avx2`, `avx512` or `simd128`.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Portable => "portable",
            Kernel::Avx2 => "avx2",
            Kernel::Avx512 => "avx512",
            Kernel::Simd128 => "simd128",
        }
    }

    /// The widest build this machine runs, detected once.
    pub fn best() -> Kernel {
        static BEST: std::sync::OnceLock<Kernel> = std::sync::OnceLock::new();
        *BEST.get_or_init(|| {
            [Kernel::Avx512, Kernel::Simd128, Kernel::Avx2]
                .into_iter()
                .find(|k| k.available())
                .unwrap_or(Kernel::Portable)
        })
    }

    /// Whether this machine runs this build.
    pub fn available(self) -> bool {
        match self {
            Kernel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => {
                use std::arch::is_x86_feature_detected as has;
                has!("avx2")
                    && has!("avx512f")
                    && has!("avx512vl")
                    && has!("avx512bw")
                    && has!("avx512dq")
            }
            // A WebAssembly engine validates the whole module before running any of it, so
            // if this code runs, the engine has SIMD.
            #[cfg(target_arch = "wasm32")]
            Kernel::Simd128 => true,
            _ => false,
        }
    }

    /// Runs `job` compiled for this build (the portable one if this machine lacks it). The
    /// job must be `#[inline(always)]` all the way down (the closure too: `run(#[inline(always)]
    /// || ...)`), so that it is compiled into the build's function with the build's CPU
    /// features; otherwise it runs as the portable build.
    #[inline(always)]
    pub fn run<R>(self, job: impl FnOnce() -> R) -> R {
        match self {
            // SAFETY: available() checked that the CPU has the build's features.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 if self.available() => unsafe { run_avx512(job) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 if self.available() => unsafe { run_avx2(job) },
            #[cfg(target_arch = "wasm32")]
            Kernel::Simd128 => run_simd128(job),
            _ => job(),
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f,avx512vl,avx512bw,avx512dq")]
fn run_avx512<R>(job: impl FnOnce() -> R) -> R {
    job()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<R>(job: impl FnOnce() -> R) -> R {
    job()
}

#[cfg(target_arch = "wasm32")]
#[target_feature(enable = "simd128")]
fn run_simd128<R>(job: impl FnOnce() -> R) -> R {
    job()
}

impl std::fmt::Display for Kernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Kernel {
    type Err = crate::error::Error;

    /// One of the names of [`Kernel::name`].
    fn from_str(s: &str) -> crate::error::Result<Kernel> {
        Kernel::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                crate::error::Error::Usage(format!(
                    "unknown kernel build '{s}': use portable, avx2, avx512 or simd128 (this \
                     machine's widest: {})",
                    Kernel::best()
                ))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_arithmetic_is_f64_arithmetic_lane_by_lane() {
        let a = Real::from_fn(|p| p as f64 - 7.5);
        let b = Real::from_fn(|p| 0.25 * p as f64 + 1.0);
        let want = |f: fn(f64, f64) -> f64| Real::from_fn(|p| f(a.lane(p), b.lane(p)));
        assert_eq!(a + b, want(|x, y| x + y));
        assert_eq!(a - b, want(|x, y| x - y));
        assert_eq!(a * b, want(|x, y| x * y));
        assert_eq!(a / b, want(|x, y| x / y));
        assert_eq!(Float::min(a, b), want(f64::min));
        assert_eq!(2.0 * a, a + a);
        assert_eq!(Float::sqrt(b * b), b);
        let lt = Float::lt(a, b);
        assert_eq!(
            lt.to_array(),
            std::array::from_fn(|p| a.lane(p) < b.lane(p))
        );
        assert!(lt.any() && !lt.all());
        assert_eq!(lt.select(a, b), want(f64::min));
        // NaN: min/max ignore it as f64's do, comparisons are false
        let n = Real::splat(f64::NAN);
        assert_eq!(Float::max(n, a), a);
        assert!(!Float::le(n, a).any() && Float::is_nan(n).all());
        assert_eq!(Mask::first(3).to_array().iter().filter(|&&b| b).count(), 3);
    }

    #[test]
    fn kernel_names_round_trip_and_best_is_available() {
        for k in Kernel::ALL {
            assert_eq!(k.name().parse::<Kernel>().unwrap(), k);
            assert_eq!(k.to_string(), k.name());
        }
        let e = "sse".parse::<Kernel>().unwrap_err().to_string();
        assert!(
            e.contains("'sse'") && e.contains("portable, avx2, avx512"),
            "{e}"
        );
        assert!(Kernel::best().available() && Kernel::Portable.available());
        for k in Kernel::ALL {
            assert_eq!(k.run(|| 2 + 2), 4);
        }
    }
}

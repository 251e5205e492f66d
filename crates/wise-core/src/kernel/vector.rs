//! The interface the kernel's equations are written against, so that one text of them serves
//! both precisions: [`F4`] (four f64 lanes, the default) and [`F8`] (eight f32 lanes, the
//! single-precision derivative). Each method is `#[inline(always)]` and forwards to the lane
//! type's own operation ([`super::lanes`], [`super::lanes32`]) or function ([`super::math`],
//! [`super::math32`]), so that it compiles inside whichever instantiation calls it.
//!
//! The state and the RK4 sums stay in f64 in both precisions ([`Vector::Wide`]): the
//! single-precision study (`examples/precision_study.rs`, `benchmarks/precision_study.md`)
//! measured a state kept in f32 walking the take-off's x 0.7 mm from f64 over 30 s, and only the
//! derivative evaluated in f32 within 3e-8 m of it.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::lanes::{F4, LANES, M4};
use super::lanes32::{F8, LANES32, M8};
use super::{math, math32};

/// A mask over the lanes of a [`Vector`] `V`: each lane set or clear.
pub trait LaneMask<V>: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// Every lane `b`.
    fn splat(b: bool) -> Self;
    /// `a` where the mask is set, `b` elsewhere (both computed).
    fn select(self, a: V, b: V) -> V;
    /// Lane `l` as a bool.
    fn lane(self, l: usize) -> bool;
    /// Whether every lane is set.
    fn all(self) -> bool;
    /// Whether any lane is set.
    fn any(self) -> bool;
}

/// Lanes of craft in one precision, with the arithmetic, comparisons and functions the
/// equations use. Scalar operands are f64 (the constants of the model), rounded to the lanes'
/// precision where they meet them.
pub trait Vector:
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
{
    /// Its mask.
    type Mask: LaneMask<Self>;
    /// The f64 lanes that hold the same craft's state and RK4 sums.
    type Wide: Copy + Add<Output = Self::Wide> + Mul<f64, Output = Self::Wide>;
    /// Craft per vector.
    const LANES: usize;
    /// Relative size of a Newton step below which the next would be at rounding: 1e-12 in f64
    /// (the scalar path's test, [`crate::propulsion`]), 2⁻²¹ ≈ 4.8e-7 (four f32 ulp) in f32,
    /// where 1e-12 is below the rounding and would never be met.
    const NEWTON_TOLERANCE: f64;

    /// Every lane `x` (rounded to the lanes' precision).
    fn splat(x: f64) -> Self;
    /// Lanes from `f(l)`, l = 0 .. LANES.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `l` as an f64.
    fn lane(self, l: usize) -> f64;
    /// From the f64 lanes (rounded to nearest in f32).
    fn narrow(w: Self::Wide) -> Self;
    /// To f64 lanes (exact).
    fn widen(self) -> Self::Wide;
    /// Whether each lane of the f64 lanes `w` is finite.
    fn wide_is_finite(w: Self::Wide) -> Self::Mask;
    /// f64 lanes from `f(l)`.
    fn wide_from_fn(f: impl FnMut(usize) -> f64) -> Self::Wide;
    /// Lane `l` of the f64 lanes `w`.
    fn wide_lane(w: Self::Wide, l: usize) -> f64;

    /// x < o, lane by lane (false on NaN).
    fn lt(self, o: Self) -> Self::Mask;
    /// x ≤ o.
    fn le(self, o: Self) -> Self::Mask;
    /// x > o.
    fn gt(self, o: Self) -> Self::Mask;
    /// x ≥ o.
    fn ge(self, o: Self) -> Self::Mask;
    /// x = o.
    fn eq(self, o: Self) -> Self::Mask;
    /// |x|.
    fn abs(self) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// max(x, o) (a NaN lane of `self` gives `o`).
    fn max(self, o: Self) -> Self;
    /// min(x, o) (a NaN lane of `self` gives `o`).
    fn min(self, o: Self) -> Self;
    /// max(x, lo) then min(·, hi).
    fn clamp(self, lo: f64, hi: f64) -> Self;
    /// ±1 with the sign of x.
    fn signum(self) -> Self;
    /// Whether each lane is finite.
    fn is_finite(self) -> Self::Mask;
    /// eˣ.
    fn exp(self) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// atan x.
    fn atan(self) -> Self;
    /// atan2(self, x).
    fn atan2(self, x: Self) -> Self;
    /// ∛x for positive normal x.
    fn cbrt(self) -> Self;
    /// ln x for positive normal x.
    fn ln(self) -> Self;
    /// xʸ for positive normal x.
    fn powf(self, y: Self) -> Self;
}

/// The constant `c` minus the lanes `x`.
#[inline(always)]
pub fn minus<V: Vector>(c: f64, x: V) -> V {
    V::splat(c) - x
}

/// The constant `c` over the lanes `x`.
#[inline(always)]
pub fn over<V: Vector>(c: f64, x: V) -> V {
    V::splat(c) / x
}

macro_rules! mask_impl {
    ($m:ty, $v:ty) => {
        impl LaneMask<$v> for $m {
            #[inline(always)]
            fn splat(b: bool) -> Self {
                <$m>::splat(b)
            }
            #[inline(always)]
            fn select(self, a: $v, b: $v) -> $v {
                <$m>::select(self, a, b)
            }
            #[inline(always)]
            fn lane(self, l: usize) -> bool {
                <$m>::lane(self, l)
            }
            #[inline(always)]
            fn all(self) -> bool {
                <$m>::all(self)
            }
            #[inline(always)]
            fn any(self) -> bool {
                <$m>::any(self)
            }
        }
    };
}

mask_impl!(M4, F4);
mask_impl!(M8, F8);

/// The common forwarding methods of a lane type `$v` whose scalar is `$s`, with math module `$m`.
macro_rules! forward {
    ($v:ty, $s:ty, $m:ident) => {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            <$v>::splat(x as $s)
        }
        #[inline(always)]
        fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
            Self(std::array::from_fn(|l| f(l) as $s))
        }
        #[inline(always)]
        fn lane(self, l: usize) -> f64 {
            self.0[l] as f64
        }
        #[inline(always)]
        fn lt(self, o: Self) -> Self::Mask {
            <$v>::lt(self, o)
        }
        #[inline(always)]
        fn le(self, o: Self) -> Self::Mask {
            <$v>::le(self, o)
        }
        #[inline(always)]
        fn gt(self, o: Self) -> Self::Mask {
            <$v>::gt(self, o)
        }
        #[inline(always)]
        fn ge(self, o: Self) -> Self::Mask {
            <$v>::ge(self, o)
        }
        #[inline(always)]
        fn eq(self, o: Self) -> Self::Mask {
            <$v>::eq(self, o)
        }
        #[inline(always)]
        fn abs(self) -> Self {
            <$v>::abs(self)
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            <$v>::sqrt(self)
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            <$v>::max(self, o)
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            <$v>::min(self, o)
        }
        #[inline(always)]
        fn clamp(self, lo: f64, hi: f64) -> Self {
            <$v>::clamp(self, lo as $s, hi as $s)
        }
        #[inline(always)]
        fn signum(self) -> Self {
            <$v>::signum(self)
        }
        #[inline(always)]
        fn is_finite(self) -> Self::Mask {
            <$v>::is_finite(self)
        }
        #[inline(always)]
        fn exp(self) -> Self {
            $m::exp(self)
        }
        #[inline(always)]
        fn sin_cos(self) -> (Self, Self) {
            $m::sin_cos(self)
        }
        #[inline(always)]
        fn atan(self) -> Self {
            $m::atan(self)
        }
        #[inline(always)]
        fn atan2(self, x: Self) -> Self {
            $m::atan2(self, x)
        }
        #[inline(always)]
        fn cbrt(self) -> Self {
            $m::cbrt(self)
        }
        #[inline(always)]
        fn ln(self) -> Self {
            $m::ln(self)
        }
        #[inline(always)]
        fn powf(self, y: Self) -> Self {
            $m::powf(self, y)
        }
    };
}

impl Vector for F4 {
    type Mask = M4;
    type Wide = F4;
    const LANES: usize = LANES;
    const NEWTON_TOLERANCE: f64 = 1e-12;
    forward!(F4, f64, math);

    #[inline(always)]
    fn narrow(w: F4) -> F4 {
        w
    }
    #[inline(always)]
    fn widen(self) -> F4 {
        self
    }
    #[inline(always)]
    fn wide_is_finite(w: F4) -> M4 {
        w.is_finite()
    }
    #[inline(always)]
    fn wide_from_fn(f: impl FnMut(usize) -> f64) -> F4 {
        F4(std::array::from_fn(f))
    }
    #[inline(always)]
    fn wide_lane(w: F4, l: usize) -> f64 {
        w.0[l]
    }
}

/// Eight f64 lanes: the state and RK4 sums of an [`F8`]'s craft, in one array (kept whole, not
/// as two [`F4`]s, so that the compiler keeps the f32 lanes they narrow to in whole 256-bit
/// registers rather than in 128-bit halves).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Wide8(pub [f64; LANES32]);

impl Add for Wide8 {
    type Output = Wide8;
    #[inline(always)]
    fn add(self, o: Wide8) -> Wide8 {
        let mut r = self.0;
        for (r, o) in r.iter_mut().zip(o.0) {
            *r += o;
        }
        Wide8(r)
    }
}

impl Mul<f64> for Wide8 {
    type Output = Wide8;
    #[inline(always)]
    fn mul(self, o: f64) -> Wide8 {
        let mut r = self.0;
        for r in r.iter_mut() {
            *r *= o;
        }
        Wide8(r)
    }
}

impl Vector for F8 {
    type Mask = M8;
    type Wide = Wide8;
    const LANES: usize = LANES32;
    const NEWTON_TOLERANCE: f64 = 4.0 * f32::EPSILON as f64;
    forward!(F8, f32, math32);

    #[inline(always)]
    fn narrow(w: Wide8) -> F8 {
        F8(w.0.map(|x| x as f32))
    }
    /// Exact, through [`std::hint::black_box`], which changes no value: without it LLVM's SLP
    /// vectoriser builds the whole derivative that feeds the widening from the f64 side, four
    /// lanes wide (an AVX2 register holds four f64s), and so evaluates it in 128-bit halves. The
    /// barrier (one store and load of the eight lanes) makes the derivative a tree of its own,
    /// vectorised at eight f32 lanes: the f32 kernel call was 1.36x (water) and 1.25x (flight)
    /// the f64 one per craft without it.
    #[inline(always)]
    fn widen(self) -> Wide8 {
        Wide8(std::hint::black_box(self).0.map(f64::from))
    }
    #[inline(always)]
    fn wide_is_finite(w: Wide8) -> M8 {
        M8(w.0.map(|x| (x.abs() < f64::INFINITY) as u32 * u32::MAX))
    }
    #[inline(always)]
    fn wide_from_fn(f: impl FnMut(usize) -> f64) -> Wide8 {
        Wide8(std::array::from_fn(f))
    }
    #[inline(always)]
    fn wide_lane(w: Wide8, l: usize) -> f64 {
        w.0[l]
    }
}

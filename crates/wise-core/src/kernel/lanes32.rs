//! Lane math in single precision: eight f32 lanes as a plain array with element-wise operators, the
//! f32x8 twin of [`super::lanes`] used by the single-precision derivative.
//!
//! Eight f32 lanes fill the same 256-bit register as [`F4`]'s four f64 lanes, so that a kernel
//! instantiated over [`F8`] steps twice the craft per instruction. The types and their methods are
//! [`F4`], [`U4`](super::lanes::U4) and [`M4`]'s with f32/u32 in place of f64/u64, and the same
//! rules hold: every operation is a loop over the [`LANES32`] entries marked `#[inline(always)]`,
//! compiled inside whichever instantiation calls it (LLVM's SLP vectoriser packs the unrolled
//! loops into one 256-bit instruction under AVX2, two 128-bit SSE2 ones in the baseline); only
//! IEEE-754 basic operations (+ − × ÷ √, comparisons, bit moves) are used, never `mul_add` nor a
//! library call, so both instantiations give the same bits.
//!
//! Scalars: the generic kernel code is written with f64 constants, so [`F8`] combines with `f64`
//! (the constant rounded to the nearest f32 first, `o as f32`) and deliberately not with `f32`: a
//! second scalar type would leave a literal such as `x * 2.0` ambiguous to the compiler's
//! inference. [`F8::from_halves`] and [`F8::to_halves`] (and [`M8`]'s) move lanes between one
//! [`F8`] and two [`F4`]s.

// Index loops over the lanes on purpose: one statement per lane, the form the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::lanes::{F4, LANES, M4};

/// Craft per single-precision kernel call.
pub const LANES32: usize = 8;

/// Eight f32 lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct F8(pub [f32; LANES32]);

/// Eight u32 lanes (the bits of an [`F8`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct U8(pub [u32; LANES32]);

/// A lane mask, each lane all ones (set) or all zeros, as vector compares give them: set lanes take
/// the first operand of [`M8::select`]. Selects are bitwise (a & m | b & !m), so that they stay
/// vector instructions (see [`M4`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M8(pub [u32; LANES32]);

/// A set mask lane.
const SET: u32 = u32::MAX;

/// The mask lane of a condition.
#[inline(always)]
fn lane_mask(b: bool) -> u32 {
    (b as u32).wrapping_neg()
}

macro_rules! lanewise {
    ($t:ident, $trait:ident, $f:ident, $op:tt) => {
        impl $trait for $t {
            type Output = $t;
            #[inline(always)]
            fn $f(self, o: $t) -> $t {
                let mut r = self.0;
                for i in 0..LANES32 {
                    r[i] = self.0[i] $op o.0[i];
                }
                $t(r)
            }
        }
    };
}

lanewise!(F8, Add, add, +);
lanewise!(F8, Sub, sub, -);
lanewise!(F8, Mul, mul, *);
lanewise!(F8, Div, div, /);

impl Neg for F8 {
    type Output = F8;
    #[inline(always)]
    fn neg(self) -> F8 {
        F8(self.0.map(|x| -x))
    }
}

/// `F8 op f64` and `f64 op F8`: the f64 scalar is rounded to the nearest f32 (`o as f32`), then
/// applied to every lane.
macro_rules! scalar_f64 {
    ($trait:ident, $f:ident) => {
        impl $trait<f64> for F8 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: f64) -> F8 {
                $trait::$f(self, F8::splat(o as f32))
            }
        }

        impl $trait<F8> for f64 {
            type Output = F8;
            #[inline(always)]
            fn $f(self, o: F8) -> F8 {
                $trait::$f(F8::splat(self as f32), o)
            }
        }
    };
}

scalar_f64!(Add, add);
scalar_f64!(Sub, sub);
scalar_f64!(Mul, mul);
scalar_f64!(Div, div);

macro_rules! compare {
    ($name:ident, $op:tt) => {
        /// Lane-wise comparison (false where either lane is NaN, as IEEE says).
        #[inline(always)]
        pub fn $name(self, o: F8) -> M8 {
            let mut r = [0; LANES32];
            for i in 0..LANES32 {
                r[i] = lane_mask(self.0[i] $op o.0[i]);
            }
            M8(r)
        }
    };
}

impl F8 {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> F8 {
        F8([x; LANES32])
    }

    compare!(lt, <);
    compare!(le, <=);
    compare!(gt, >);
    compare!(ge, >=);
    compare!(eq, ==);

    /// |x|, by clearing the sign bit.
    #[inline(always)]
    pub fn abs(self) -> F8 {
        F8::from_bits(self.to_bits() & U8::splat(!SIGN))
    }

    /// √x (IEEE, correctly rounded).
    #[inline(always)]
    pub fn sqrt(self) -> F8 {
        F8(self.0.map(f32::sqrt))
    }

    /// max(x, o) as `f32::max` gives it for non-NaN lanes (a NaN lane of `self` gives `o`).
    #[inline(always)]
    pub fn max(self, o: F8) -> F8 {
        self.lt(o).select(o, self)
    }

    /// min(x, o) as `f32::min` gives it for non-NaN lanes (a NaN lane of `self` gives `o`).
    #[inline(always)]
    pub fn min(self, o: F8) -> F8 {
        self.gt(o).select(o, self)
    }

    /// max(x, lo) then min(·, hi): `f32::clamp` for lo ≤ hi and non-NaN lanes.
    #[inline(always)]
    pub fn clamp(self, lo: f32, hi: f32) -> F8 {
        self.max(F8::splat(lo)).min(F8::splat(hi))
    }

    /// The magnitude of `self` with the sign of `sign`.
    #[inline(always)]
    pub fn copysign(self, sign: F8) -> F8 {
        F8::from_bits((self.to_bits() & U8::splat(!SIGN)) | (sign.to_bits() & U8::splat(SIGN)))
    }

    /// `f32::signum` for non-NaN lanes: ±1 with the sign of x (also for ±0).
    #[inline(always)]
    pub fn signum(self) -> F8 {
        F8::splat(1.0).copysign(self)
    }

    /// Whether each lane is finite (neither infinite nor NaN: |x| ≤ the largest float).
    #[inline(always)]
    pub fn is_finite(self) -> M8 {
        self.abs().le(F8::splat(f32::MAX))
    }

    /// The bits of each lane.
    #[inline(always)]
    pub fn to_bits(self) -> U8 {
        U8(self.0.map(f32::to_bits))
    }

    /// Lanes from their bits.
    #[inline(always)]
    pub fn from_bits(b: U8) -> F8 {
        F8(b.0.map(f32::from_bits))
    }

    /// Eight lanes from two [`F4`]s: lanes 0–3 from `lo`, 4–7 from `hi`, each rounded to the
    /// nearest f32 (ties to even; beyond the f32 range ±∞, NaN stays NaN).
    #[inline(always)]
    pub fn from_halves(lo: F4, hi: F4) -> F8 {
        let mut r = [0.0; LANES32];
        for i in 0..LANES {
            r[i] = lo.0[i] as f32;
            r[i + LANES] = hi.0[i] as f32;
        }
        F8(r)
    }

    /// The lanes as two [`F4`]s, lanes 0–3 then 4–7, widened to f64 (exact).
    #[inline(always)]
    pub fn to_halves(self) -> (F4, F4) {
        let mut lo = [0.0; LANES];
        let mut hi = [0.0; LANES];
        for i in 0..LANES {
            lo[i] = self.0[i] as f64;
            hi[i] = self.0[i + LANES] as f64;
        }
        (F4(lo), F4(hi))
    }
}

/// The sign bit of an f32.
const SIGN: u32 = 1 << 31;

lanewise!(U8, BitAnd, bitand, &);
lanewise!(U8, BitOr, bitor, |);

impl U8 {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: u32) -> U8 {
        U8([x; LANES32])
    }

    /// Lane-wise wrapping sum.
    #[inline(always)]
    pub fn wrapping_add(self, o: U8) -> U8 {
        let mut r = self.0;
        for i in 0..LANES32 {
            r[i] = self.0[i].wrapping_add(o.0[i]);
        }
        U8(r)
    }

    /// Lane-wise wrapping difference.
    #[inline(always)]
    pub fn wrapping_sub(self, o: U8) -> U8 {
        let mut r = self.0;
        for i in 0..LANES32 {
            r[i] = self.0[i].wrapping_sub(o.0[i]);
        }
        U8(r)
    }

    /// Logical shift left by `n` < 32.
    #[inline(always)]
    pub fn shift_left(self, n: u32) -> U8 {
        U8(self.0.map(|x| x << n))
    }

    /// Logical shift right by `n` < 32.
    #[inline(always)]
    pub fn shift_right(self, n: u32) -> U8 {
        U8(self.0.map(|x| x >> n))
    }

    /// Lane-wise equality.
    #[inline(always)]
    pub fn eq(self, o: U8) -> M8 {
        let mut r = [0; LANES32];
        for i in 0..LANES32 {
            r[i] = lane_mask(self.0[i] == o.0[i]);
        }
        M8(r)
    }
}

impl M8 {
    /// Every lane `b`.
    #[inline(always)]
    pub fn splat(b: bool) -> M8 {
        M8([lane_mask(b); LANES32])
    }

    /// `a` where the mask is set, `b` elsewhere (both are computed: a branch as a select).
    #[inline(always)]
    pub fn select(self, a: F8, b: F8) -> F8 {
        let m = U8(self.0);
        F8::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
    }

    /// Lane `l` as a bool.
    #[inline(always)]
    pub fn lane(self, l: usize) -> bool {
        self.0[l] != 0
    }

    /// The lanes as bools.
    #[inline(always)]
    pub fn to_bools(self) -> [bool; LANES32] {
        self.0.map(|m| m != 0)
    }

    /// Whether every lane is set.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().fold(SET, |acc, &m| acc & m) != 0
    }

    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |acc, &m| acc | m) != 0
    }

    /// Eight mask lanes from two [`M4`]s: lanes 0–3 from `lo`, 4–7 from `hi` (each all ones or all
    /// zeros, narrowed).
    #[inline(always)]
    pub fn from_halves(lo: M4, hi: M4) -> M8 {
        let mut r = [0; LANES32];
        for i in 0..LANES {
            r[i] = lo.0[i] as u32;
            r[i + LANES] = hi.0[i] as u32;
        }
        M8(r)
    }

    /// The mask as two [`M4`]s, lanes 0–3 then 4–7 (each lane sign-extended, so that a set lane
    /// stays all ones).
    #[inline(always)]
    pub fn to_halves(self) -> (M4, M4) {
        let mut lo = [0; LANES];
        let mut hi = [0; LANES];
        for i in 0..LANES {
            lo[i] = self.0[i] as i32 as i64 as u64;
            hi[i] = self.0[i + LANES] as i32 as i64 as u64;
        }
        (M4(lo), M4(hi))
    }
}

impl BitAnd for M8 {
    type Output = M8;
    #[inline(always)]
    fn bitand(self, o: M8) -> M8 {
        M8((U8(self.0) & U8(o.0)).0)
    }
}

impl BitOr for M8 {
    type Output = M8;
    #[inline(always)]
    fn bitor(self, o: M8) -> M8 {
        M8((U8(self.0) | U8(o.0)).0)
    }
}

impl Not for M8 {
    type Output = M8;
    #[inline(always)]
    fn not(self) -> M8 {
        M8(self.0.map(|m| !m))
    }
}

impl Not for U8 {
    type Output = U8;
    #[inline(always)]
    fn not(self) -> U8 {
        U8(self.0.map(|m| !m))
    }
}

/// 1.5 × 2²³: adding and subtracting it rounds |x| < 2²² to the nearest integer (ties to even) in
/// the current rounding mode, and the low bits of x + it are that integer in two's complement
/// (the f32 form of [`super::lanes::ROUND_MAGIC`]).
pub const ROUND_MAGIC32: f32 = 12_582_912.0;

impl F8 {
    /// Round to the nearest integer, ties to even, for |x| < 2²² (see [`ROUND_MAGIC32`]).
    #[inline(always)]
    pub fn round_int(self) -> F8 {
        (self + F8::splat(ROUND_MAGIC32)) - F8::splat(ROUND_MAGIC32)
    }

    /// For integer-valued lanes |x| < 2²²: the integer's two's-complement bits (see
    /// [`ROUND_MAGIC32`]).
    #[inline(always)]
    pub fn int_bits(self) -> U8 {
        (self + F8::splat(ROUND_MAGIC32))
            .to_bits()
            .wrapping_sub(U8::splat(ROUND_MAGIC32.to_bits()))
    }

    /// 2ⁿ for integer-valued lanes n in [−126, 127], built in the exponent field.
    #[inline(always)]
    pub fn exp2_int(self) -> F8 {
        F8::from_bits(self.int_bits().wrapping_add(U8::splat(127)).shift_left(23))
    }
}

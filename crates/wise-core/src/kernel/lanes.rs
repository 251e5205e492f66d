//! Lane math: four f64 lanes as a plain array with element-wise operators.
//!
//! Every operation is a loop over the [`LANES`] entries marked `#[inline(always)]`, so that it
//! is compiled inside whichever instantiation of the kernel calls it ([`super::dispatch`]): LLVM's
//! SLP vectoriser turns the unrolled loops into 256-bit instructions inside the AVX2 instantiation
//! and into pairs of 128-bit SSE2 instructions in the baseline one. Only IEEE-754 basic operations
//! (+ − × ÷ √, comparisons, bit moves) are used, never `mul_add` nor a library call, and Rust never
//! contracts a·b + c into a fused multiply-add on its own, so the two instantiations round
//! identically: their results are the same bits.

// Index loops over the lanes on purpose: one statement per lane, the form the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Craft per kernel call.
pub const LANES: usize = 4;

/// Four f64 lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct F4(pub [f64; LANES]);

/// Four u64 lanes (the bits of an [`F4`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct U4(pub [u64; LANES]);

/// A lane mask, each lane all ones (set) or all zeros, as vector compares give them: set lanes take
/// the first operand of [`M4::select`]. Selects are bitwise (a & m | b & !m), so that they stay
/// vector instructions: a mask of bools tempts the compiler back into branches around costly
/// operands, one lane at a time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M4(pub [u64; LANES]);

/// A set mask lane.
const SET: u64 = u64::MAX;

/// The mask lane of a condition.
#[inline(always)]
fn lane_mask(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

macro_rules! lanewise {
    ($t:ident, $trait:ident, $f:ident, $op:tt) => {
        impl $trait for $t {
            type Output = $t;
            #[inline(always)]
            fn $f(self, o: $t) -> $t {
                let mut r = self.0;
                for i in 0..LANES {
                    r[i] = self.0[i] $op o.0[i];
                }
                $t(r)
            }
        }
    };
}

lanewise!(F4, Add, add, +);
lanewise!(F4, Sub, sub, -);
lanewise!(F4, Mul, mul, *);
lanewise!(F4, Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(self.0.map(|x| -x))
    }
}

impl Add<f64> for F4 {
    type Output = F4;
    #[inline(always)]
    fn add(self, o: f64) -> F4 {
        self + F4::splat(o)
    }
}

impl Sub<f64> for F4 {
    type Output = F4;
    #[inline(always)]
    fn sub(self, o: f64) -> F4 {
        self - F4::splat(o)
    }
}

impl Mul<f64> for F4 {
    type Output = F4;
    #[inline(always)]
    fn mul(self, o: f64) -> F4 {
        self * F4::splat(o)
    }
}

impl Div<f64> for F4 {
    type Output = F4;
    #[inline(always)]
    fn div(self, o: f64) -> F4 {
        self / F4::splat(o)
    }
}

impl Add<F4> for f64 {
    type Output = F4;
    #[inline(always)]
    fn add(self, o: F4) -> F4 {
        F4::splat(self) + o
    }
}

impl Sub<F4> for f64 {
    type Output = F4;
    #[inline(always)]
    fn sub(self, o: F4) -> F4 {
        F4::splat(self) - o
    }
}

impl Mul<F4> for f64 {
    type Output = F4;
    #[inline(always)]
    fn mul(self, o: F4) -> F4 {
        F4::splat(self) * o
    }
}

impl Div<F4> for f64 {
    type Output = F4;
    #[inline(always)]
    fn div(self, o: F4) -> F4 {
        F4::splat(self) / o
    }
}

macro_rules! compare {
    ($name:ident, $op:tt) => {
        /// Lane-wise comparison (false where either lane is NaN, as IEEE says).
        #[inline(always)]
        pub fn $name(self, o: F4) -> M4 {
            let mut r = [0; LANES];
            for i in 0..LANES {
                r[i] = lane_mask(self.0[i] $op o.0[i]);
            }
            M4(r)
        }
    };
}

impl F4 {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> F4 {
        F4([x; LANES])
    }

    compare!(lt, <);
    compare!(le, <=);
    compare!(gt, >);
    compare!(ge, >=);
    compare!(eq, ==);

    /// |x|, by clearing the sign bit.
    #[inline(always)]
    pub fn abs(self) -> F4 {
        F4::from_bits(self.to_bits() & U4::splat(!SIGN))
    }

    /// √x (IEEE, correctly rounded).
    #[inline(always)]
    pub fn sqrt(self) -> F4 {
        F4(self.0.map(f64::sqrt))
    }

    /// max(x, o) as `f64::max` gives it for non-NaN lanes (a NaN lane of `self` gives `o`).
    #[inline(always)]
    pub fn max(self, o: F4) -> F4 {
        self.lt(o).select(o, self)
    }

    /// min(x, o) as `f64::min` gives it for non-NaN lanes (a NaN lane of `self` gives `o`).
    #[inline(always)]
    pub fn min(self, o: F4) -> F4 {
        self.gt(o).select(o, self)
    }

    /// max(x, lo) then min(·, hi): `f64::clamp` for lo ≤ hi and non-NaN lanes.
    #[inline(always)]
    pub fn clamp(self, lo: f64, hi: f64) -> F4 {
        self.max(F4::splat(lo)).min(F4::splat(hi))
    }

    /// The magnitude of `self` with the sign of `sign`.
    #[inline(always)]
    pub fn copysign(self, sign: F4) -> F4 {
        F4::from_bits((self.to_bits() & U4::splat(!SIGN)) | (sign.to_bits() & U4::splat(SIGN)))
    }

    /// `f64::signum` for non-NaN lanes: ±1 with the sign of x (also for ±0).
    #[inline(always)]
    pub fn signum(self) -> F4 {
        F4::splat(1.0).copysign(self)
    }

    /// Whether each lane is finite (neither infinite nor NaN: |x| ≤ the largest double).
    #[inline(always)]
    pub fn is_finite(self) -> M4 {
        self.abs().le(F4::splat(f64::MAX))
    }

    /// The bits of each lane.
    #[inline(always)]
    pub fn to_bits(self) -> U4 {
        U4(self.0.map(f64::to_bits))
    }

    /// Lanes from their bits.
    #[inline(always)]
    pub fn from_bits(b: U4) -> F4 {
        F4(b.0.map(f64::from_bits))
    }
}

/// The sign bit of an f64.
const SIGN: u64 = 1 << 63;

lanewise!(U4, BitAnd, bitand, &);
lanewise!(U4, BitOr, bitor, |);

impl U4 {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: u64) -> U4 {
        U4([x; LANES])
    }

    /// Lane-wise wrapping sum.
    #[inline(always)]
    pub fn wrapping_add(self, o: U4) -> U4 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = self.0[i].wrapping_add(o.0[i]);
        }
        U4(r)
    }

    /// Lane-wise wrapping difference.
    #[inline(always)]
    pub fn wrapping_sub(self, o: U4) -> U4 {
        let mut r = self.0;
        for i in 0..LANES {
            r[i] = self.0[i].wrapping_sub(o.0[i]);
        }
        U4(r)
    }

    /// Logical shift left by `n` < 64.
    #[inline(always)]
    pub fn shift_left(self, n: u32) -> U4 {
        U4(self.0.map(|x| x << n))
    }

    /// Logical shift right by `n` < 64.
    #[inline(always)]
    pub fn shift_right(self, n: u32) -> U4 {
        U4(self.0.map(|x| x >> n))
    }

    /// Lane-wise equality.
    #[inline(always)]
    pub fn eq(self, o: U4) -> M4 {
        let mut r = [0; LANES];
        for i in 0..LANES {
            r[i] = lane_mask(self.0[i] == o.0[i]);
        }
        M4(r)
    }
}

impl M4 {
    /// Every lane `b`.
    #[inline(always)]
    pub fn splat(b: bool) -> M4 {
        M4([lane_mask(b); LANES])
    }

    /// `a` where the mask is set, `b` elsewhere (both are computed: a branch as a select).
    #[inline(always)]
    pub fn select(self, a: F4, b: F4) -> F4 {
        let m = U4(self.0);
        F4::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
    }

    /// Lane `l` as a bool.
    #[inline(always)]
    pub fn lane(self, l: usize) -> bool {
        self.0[l] != 0
    }

    /// The lanes as bools.
    #[inline(always)]
    pub fn to_bools(self) -> [bool; LANES] {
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
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        M4((U4(self.0) & U4(o.0)).0)
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        M4((U4(self.0) | U4(o.0)).0)
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(self.0.map(|m| !m))
    }
}

impl Not for U4 {
    type Output = U4;
    #[inline(always)]
    fn not(self) -> U4 {
        U4(self.0.map(|m| !m))
    }
}

/// 1.5 × 2⁵²: adding and subtracting it rounds |x| < 2⁵¹ to the nearest integer (ties to even) in
/// the current rounding mode, and the low bits of x + it are that integer in two's complement
/// (the "magic number" conversion; Agner Fog's vector class library builds 2ⁿ the same way in
/// `pow2n`, vectormath_exp.h, and the SIMD ports of Cephes round with it).
pub const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

impl F4 {
    /// Round to the nearest integer, ties to even, for |x| < 2⁵¹ (see [`ROUND_MAGIC`]).
    #[inline(always)]
    pub fn round_int(self) -> F4 {
        (self + ROUND_MAGIC) - ROUND_MAGIC
    }

    /// For integer-valued lanes |x| < 2⁵¹: the integer's two's-complement bits (see
    /// [`ROUND_MAGIC`]).
    #[inline(always)]
    pub fn int_bits(self) -> U4 {
        (self + ROUND_MAGIC)
            .to_bits()
            .wrapping_sub(U4::splat(ROUND_MAGIC.to_bits()))
    }

    /// 2ⁿ for integer-valued lanes n in [−1022, 1023], built in the exponent field.
    #[inline(always)]
    pub fn exp2_int(self) -> F4 {
        F4::from_bits(self.int_bits().wrapping_add(U4::splat(1023)).shift_left(52))
    }
}

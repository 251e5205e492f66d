//! Vectorisable transcendental functions over [`F4`] lanes: exp, sin and cos, atan and atan2, cbrt,
//! and ln with the power built on it.
//!
//! Each but `ln` is a branch-free port of the Cephes Math Library's double-precision routine (S. L. Moshier,
//! *Methods and Programs for Mathematical Functions*, 1989; netlib.org/cephes, files `exp.c`,
//! `sin.c`, `atan.c`, `cbrt.c`): the same range reduction and the same minimax coefficients, with
//! the branches on the argument turned into selects over lanes and `floor`/`ldexp`/`frexp` done
//! with the bit operations of [`super::lanes`]. Cephes gives their peak relative errors in IEEE
//! double as 2.2e-16 (exp over ±708), 2.2e-16 (sin and cos over ±1.07e9), 2.2e-16 (atan over ±10
//! and beyond through the reduction) and 1.1e-16 (cbrt over 1e-308 to 1e308);
//! `ln` is the series of the inverse hyperbolic tangent (Abramowitz & Stegun 4.1.27), whose
//! coefficients are exact reciprocals. `tests/kernel_math.rs` measures them all against the
//! standard library in ulp. Outside the stated
//! domains a lane gives NaN (never a wrong finite number), which the kernel's finiteness check
//! sends to the scalar path.

// The coefficients are written digit for digit as Cephes prints them, so that they can be checked
// against its sources; the compiler rounds each to the nearest double, as Cephes's C compiler does.
#![allow(clippy::excessive_precision)]

use super::lanes::{F4, U4};

/// Horner evaluation of c[0] xⁿ + … + c[n] (Cephes `polevl`).
#[inline(always)]
fn polevl<const N: usize>(x: F4, c: [f64; N]) -> F4 {
    let mut y = F4::splat(c[0]);
    for &ci in &c[1..] {
        y = y * x + ci;
    }
    y
}

/// Horner evaluation of xⁿ + c[0] xⁿ⁻¹ + … + c[n−1] (Cephes `p1evl`, leading coefficient 1).
#[inline(always)]
fn p1evl<const N: usize>(x: F4, c: [f64; N]) -> F4 {
    let mut y = x + c[0];
    for &ci in &c[1..] {
        y = y * x + ci;
    }
    y
}

/// Largest argument of [`exp`] with a finite result (Cephes `MAXLOG`, ln of the largest double).
pub const EXP_MAX: f64 = 7.097_827_128_933_84e2;
/// Below this [`exp`] gives 0 (ln of the smallest subnormal, −745.13); between it and −708.4 the
/// result is subnormal and loses relative precision, as every exp's does.
pub const EXP_MIN: f64 = -7.451_332_191_019_412e2;

/// eˣ (Cephes `exp.c`): x = n ln2 + r with |r| ≤ ½ ln2 by a two-part ln2 (C1 + C2, Cody & Waite),
/// then eʳ = 1 + 2r P(r²)/(Q(r²) − r P(r²)), a Padé form whose coefficients Cephes gives with
/// peak error 2.2e-16, scaled by 2ⁿ in two factors so that every n of the range is exact. +∞ above
/// [`EXP_MAX`], 0 below [`EXP_MIN`], NaN for NaN.
#[inline(always)]
pub fn exp(x: F4) -> F4 {
    const LOG2E: f64 = std::f64::consts::LOG2_E;
    const C1: f64 = 6.931_457_519_531_25e-1;
    const C2: f64 = 1.428_606_820_309_417_232_12e-6;
    const P: [f64; 3] = [
        1.261_771_930_748_105_908_78e-4,
        3.029_944_077_074_419_613_00e-2,
        9.999_999_999_999_999_999_10e-1,
    ];
    const Q: [f64; 4] = [
        3.001_985_051_386_644_550_42e-6,
        2.524_483_403_496_841_041_92e-3,
        2.272_655_482_081_550_287_66e-1,
        2.000_000_000_000_000_000_09e0,
    ];
    // Clamp first so that n stays in range on every lane (the ends are selected below).
    let xc = x.clamp(EXP_MIN, EXP_MAX);
    let n = (xc * LOG2E).round_int();
    let r = (xc - n * C1) - n * C2;
    let rr = r * r;
    let px = r * polevl(rr, P);
    let e = 1.0 + 2.0 * (px / (polevl(rr, Q) - px));
    // 2ⁿ = 2^⌊n/2⌉ · 2^(n − ⌊n/2⌉): both factors are normal for n in [−1075, 1024].
    let n1 = (n * 0.5).round_int();
    let scaled = e * n1.exp2_int() * (n - n1).exp2_int();
    let big = x.gt(F4::splat(EXP_MAX));
    let small = x.lt(F4::splat(EXP_MIN));
    big.select(F4::splat(f64::INFINITY), small.select(F4::splat(0.0), scaled))
}

/// Largest |x| of [`sin_cos`] (Cephes `lossth` for sin.c's three-part π/4): beyond it the lanes
/// give NaN.
pub const SIN_COS_MAX: f64 = 1.073_741_824e9;

/// (sin x, cos x) (Cephes `sin.c` and its `cos`): x = k π/2 + r with |r| ≤ π/4 by the three-part
/// π/4 of Cephes doubled (DP1 + DP2 + DP3, exact products for |k| < 2²⁶), then Cephes's minimax
/// polynomials of sin and cos on [−π/4, π/4] for r, swapped and negated by the quadrant k mod 4.
/// NaN where |x| > [`SIN_COS_MAX`] or x is not finite.
#[inline(always)]
pub fn sin_cos(x: F4) -> (F4, F4) {
    const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
    // Cephes DP1..DP3 (π/4 in three parts), times 2 (exact) for π/2.
    const DP1: f64 = 2.0 * 7.853_981_256_484_985_351_56e-1;
    const DP2: f64 = 2.0 * 3.774_894_707_930_798_176_68e-8;
    const DP3: f64 = 2.0 * 2.695_151_429_079_059_526_45e-15;
    const SINCOF: [f64; 6] = [
        1.589_623_015_765_465_680_60e-10,
        -2.505_074_776_285_780_728_66e-8,
        2.755_731_362_138_572_452_13e-6,
        -1.984_126_982_958_953_859_96e-4,
        8.333_333_333_322_118_588_78e-3,
        -1.666_666_666_666_663_072_95e-1,
    ];
    const COSCOF: [f64; 6] = [
        -1.135_853_652_138_768_173_00e-11,
        2.087_570_084_197_473_167_78e-9,
        -2.755_731_417_929_673_881_12e-7,
        2.480_158_728_885_170_453_48e-5,
        -1.388_888_888_887_305_641_16e-3,
        4.166_666_666_666_659_292_18e-2,
    ];
    let inside = x.abs().le(F4::splat(SIN_COS_MAX));
    let xc = inside.select(x, F4::splat(0.0));
    let k = (xc * TWO_OVER_PI).round_int();
    let r = ((xc - k * DP1) - k * DP2) - k * DP3;
    let zz = r * r;
    let s = r + r * zz * polevl(zz, SINCOF);
    let c = (1.0 - zz * 0.5) + zz * zz * polevl(zz, COSCOF);
    // Quadrant k mod 4 from the low bits of k (two's complement, so negative k too).
    let quadrant = k.int_bits() & U4::splat(3);
    let odd = (quadrant & U4::splat(1)).eq(U4::splat(1));
    let sin_neg = (quadrant & U4::splat(2)).eq(U4::splat(2));
    let cos_neg = quadrant.eq(U4::splat(1)) | quadrant.eq(U4::splat(2));
    let sin = odd.select(c, s);
    let cos = odd.select(s, c);
    let nan = F4::splat(f64::NAN);
    (
        inside.select(sin_neg.select(-sin, sin), nan),
        inside.select(cos_neg.select(-cos, cos), nan),
    )
}

/// atan x (Cephes `atan.c`): reduced to |t| ≤ tan(π/8) by atan x = π/2 + atan(−1/x) above
/// tan(3π/8) and π/4 + atan((x − 1)/(x + 1)) above 0.66, then t + t z P(z)/Q(z), z = t², with
/// Cephes's rational minimax coefficients and the low bits of π/2 (`MOREBITS`) added back; odd.
#[inline(always)]
pub fn atan(x: F4) -> F4 {
    const T3P8: f64 = 2.414_213_562_373_095_048_80;
    const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17;
    const P: [f64; 5] = [
        -8.750_608_600_031_904_122_785e-1,
        -1.615_753_718_733_365_076_637e1,
        -7.500_855_792_314_704_667_340e1,
        -1.228_866_684_490_136_173_410e2,
        -6.485_021_904_942_025_371_773e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306_297_962e1,
        1.650_270_098_316_988_542_046e2,
        4.328_810_604_912_902_668_951e2,
        4.853_903_996_359_136_964_868e2,
        1.945_506_571_482_613_964_425e2,
    ];
    let a = x.abs();
    let big = a.gt(F4::splat(T3P8));
    let mid = a.gt(F4::splat(0.66)) & !big;
    // One division serves the three cases: −1/a, (a − 1)/(a + 1) and a/1 = a, each rounded once
    // as Cephes's own.
    let one = F4::splat(1.0);
    let t = big.select(-one, mid.select(a - 1.0, a)) / big.select(a, mid.select(a + 1.0, one));
    let base = big.select(
        F4::splat(std::f64::consts::FRAC_PI_2),
        mid.select(F4::splat(std::f64::consts::FRAC_PI_4), F4::splat(0.0)),
    );
    let more = big.select(
        F4::splat(MOREBITS),
        mid.select(F4::splat(0.5 * MOREBITS), F4::splat(0.0)),
    );
    let z = t * t;
    let p = z * polevl(z, P) / p1evl(z, Q);
    let y = base + ((t * p + t) + more);
    y.copysign(x)
}

/// atan2(y, x), rad in [−π, π] (Cephes `atan2.c`): atan(y/x) shifted by ±π for x < 0 by the
/// sign of y; ±π/2 at x = 0 (0 at the origin), 0 or π at y = 0.
#[inline(always)]
pub fn atan2(y: F4, x: F4) -> F4 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let zero = F4::splat(0.0);
    let x_neg = x.lt(zero);
    let y_neg = y.lt(zero);
    let w = x_neg.select(y_neg.select(F4::splat(-PI), F4::splat(PI)), zero);
    let z = w + atan(y / x);
    let at_x0 = y_neg.select(F4::splat(-FRAC_PI_2), y.eq(zero).select(zero, F4::splat(FRAC_PI_2)));
    let at_y0 = x_neg.select(F4::splat(PI), zero);
    x.eq(zero).select(at_x0, y.eq(zero).select(at_y0, z))
}

/// ∛x for positive normal x (Cephes `cbrt.c`): x = m 2ᵉ with m in [½, 1), Cephes's quartic for
/// ∛m (peak error 9.2e-6), times 2^(e mod 3 / 3) and 2^⌊e/3⌋ (floor division, so that one table
/// serves both signs of e), then two Newton steps y −= (y − x/y²)/3. NaN for x ≤ 0, subnormal or
/// not finite.
#[inline(always)]
pub fn cbrt(x: F4) -> F4 {
    const CBRT2: f64 = 1.259_921_049_894_873_164_767_210_6;
    const CBRT4: f64 = 1.587_401_051_968_199_474_751_705_6;
    const P: [f64; 5] = [
        -1.346_611_047_335_952_065_505_3e-1,
        5.466_460_136_639_552_450_344_0e-1,
        -9.543_822_477_150_944_652_504_3e-1,
        1.139_998_335_471_729_327_373_8e0,
        4.023_897_956_454_475_212_692_4e-1,
    ];
    let bits = x.to_bits();
    let biased = bits.shift_right(52); // sign bit 0 for the domain
                                       // frexp: m = x with its exponent set to that of ½.
    let m = F4::from_bits((bits & U4::splat(0x000F_FFFF_FFFF_FFFF)) | U4::splat(0x3FE0_0000_0000_0000));
    // The biased exponent as a float: the magic number's bits plus it, less the magic number.
    let magic = super::lanes::ROUND_MAGIC;
    let e = (F4::from_bits(U4::splat(magic.to_bits()).wrapping_add(biased)) - magic) - 1022.0;
    let q = (e / 3.0 - 1.0 / 3.0).round_int();
    let rem = e - q * 3.0;
    let factor = rem.eq(F4::splat(1.0)).select(
        F4::splat(CBRT2),
        rem.eq(F4::splat(2.0)).select(F4::splat(CBRT4), F4::splat(1.0)),
    );
    let mut y = polevl(m, P) * factor * q.exp2_int();
    const THIRD: f64 = 0.333_333_333_333_333_333_33;
    y = y - (y - x / (y * y)) * THIRD;
    y = y - (y - x / (y * y)) * THIRD;
    let normal = x.ge(F4::splat(f64::MIN_POSITIVE)) & x.le(F4::splat(f64::MAX));
    normal.select(y, F4::splat(f64::NAN))
}

/// Terms of [`ln`]'s series: 1/(2k + 1) for k = 0 ..= 11, highest first.
const LN_SERIES: [f64; 12] = [
    1.0 / 23.0,
    1.0 / 21.0,
    1.0 / 19.0,
    1.0 / 17.0,
    1.0 / 15.0,
    1.0 / 13.0,
    1.0 / 11.0,
    1.0 / 9.0,
    1.0 / 7.0,
    1.0 / 5.0,
    1.0 / 3.0,
    1.0,
];

/// ln x for positive normal x (within 4 ulp, `tests/kernel_math.rs`): x = m 2ᵉ with m in [√½, √2) from the bits (frexp), then
/// ln m = 2 artanh s = 2 s Σ s²ᵏ/(2k + 1), s = (m − 1)/(m + 1) (Abramowitz & Stegun 4.1.27;
/// |s| ≤ 0.1716, so twelve terms reach 1e-17 of the first), and ln x = e ln2 + ln m with ln2
/// in two parts (the high one with 20 trailing zero bits, so that e ln2_hi is exact). NaN for
/// x ≤ 0, subnormal or not finite.
#[inline(always)]
pub fn ln(x: F4) -> F4 {
    const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1; // 0x3FE62E42FEE00000
    const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
    let bits = x.to_bits();
    let biased = bits.shift_right(52);
    // m in [1, 2): x with its exponent set to that of 1.
    let m = F4::from_bits((bits & U4::splat(0x000F_FFFF_FFFF_FFFF)) | U4::splat(0x3FF0_0000_0000_0000));
    let magic = super::lanes::ROUND_MAGIC;
    let e = (F4::from_bits(U4::splat(magic.to_bits()).wrapping_add(biased)) - magic) - 1023.0;
    // Halve m above √2 (exact) and count it in the exponent.
    let high = m.gt(F4::splat(std::f64::consts::SQRT_2));
    let m = high.select(m * 0.5, m);
    let e = high.select(e + 1.0, e);
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    let ln_m = (s * 2.0) * polevl(z, LN_SERIES);
    let y = e * LN2_HI + (ln_m + e * LN2_LO);
    let normal = x.ge(F4::splat(f64::MIN_POSITIVE)) & x.le(F4::splat(f64::MAX));
    normal.select(y, F4::splat(f64::NAN))
}

/// xʸ = e^(y ln x) for positive normal x ([`ln`], [`exp`]); NaN for x ≤ 0. The relative error
/// grows with |y ln x| (about |y ln x| × 2e-16 beyond the few ulp of the two functions): within
/// 8 ulp at the powers of the planing equations (x below 20, y up to 2; `tests/kernel_math.rs`).
#[inline(always)]
pub fn powf(x: F4, y: F4) -> F4 {
    exp(y * ln(x))
}

//! Vectorisable transcendental functions over [`F8`] lanes in single precision: exp, sin and cos,
//! atan and atan2, cbrt, ln, and the power — the f32x8 twins of [`super::math`].
//!
//! Each is a branch-free port of the Cephes Math Library's single-precision routine (S. L. Moshier,
//! *Methods and Programs for Mathematical Functions*, 1989; Cephes 2.2, `single/`, files `expf.c`,
//! `sinf.c` with `cosf`, `atanf.c` with `atan2f`, `cbrtf.c`, `logf.c`): the same range reduction
//! and the same minimax coefficients, with the branches on the argument turned into selects over
//! lanes and `floorf`/`ldexpf`/`frexpf` done with the bit operations of [`super::lanes32`]. Every
//! intermediate is an f32 — eight lanes per 256-bit register is the point — where Cephes's C
//! evaluates its double-typed literals (and so its polynomials) in double; the errors
//! `tests/kernel_math32.rs` measures against the standard library (in f64, rounded to f32) are
//! stated beside each function, next to Cephes's own peak relative errors. Departures from Cephes,
//! each said where it is made: `exp` scales by 2ⁿ in two factors (so that the whole range, down to
//! the subnormals, is exact); `sin_cos` reduces by quadrants, where Cephes counts octants (the
//! same arithmetic), and keeps its DP1..DP3 reduction up to 2¹³ quadrants instead of Cephes's 8192;
//! `atan` adds back the low bits of π/2 and π/4 as Cephes's double `atan.c` does; and `powf` is
//! e^(y ln x) in double-f32 arithmetic rather than Cephes's `powf.c` (whose table lookups would
//! not vectorise). Outside the stated domains a lane gives NaN
//! (never a wrong finite number).

// The coefficients are written digit for digit as Cephes prints them, so that they can be checked
// against its sources; the compiler rounds each to the nearest f32.
#![allow(clippy::excessive_precision)]

use super::lanes32::{F8, U8};

/// Horner evaluation of c[0] xⁿ + … + c[n] (Cephes `polevl`), in f32.
#[inline(always)]
fn polevl<const N: usize>(x: F8, c: [f32; N]) -> F8 {
    let mut y = F8::splat(c[0]);
    for &ci in &c[1..] {
        y = y * x + F8::splat(ci);
    }
    y
}

/// Largest argument of [`exp`] with a finite result: the largest f32 below ln(`f32::MAX`)
/// (Cephes `MAXLOGF`, 88.7228390…, rounds up to an f32 whose exponential overflows).
pub const EXP_MAX32: f32 = 88.722_831_726_074_218_75;
/// Below this [`exp`] gives 0: the f32 just above ln 2⁻¹⁵⁰ (−103.972077…), where the exponential
/// rounds to zero. Between it and ln 2⁻¹²⁶ (−87.34) the result is subnormal and loses relative
/// precision, as every exp's does. (Cephes's `MINLOGF` is ln 2⁻¹⁴⁹; the half-way point is taken
/// here, as [`super::math::EXP_MIN`] does.)
pub const EXP_MIN32: f32 = -103.972_076_416_015_625;

/// Cody–Waite ln 2 in two parts for [`exp`] and [`ln`] (Cephes `C1`, `C2`): C1 has 9 significant
/// bits, so that n C1 is exact for |n| < 2¹⁵.
const LN2_C1: f32 = 0.693359375;
/// ln 2 − C1.
const LN2_C2: f32 = -2.12194440e-4;

/// eˣ for a finite f32 (Cephes `expf.c`; peak relative error 1.7e-7 over ±MAXLOGF as Cephes
/// gives it): x = n ln2 + r with |r| ≤ ½ ln2 by the two-part ln2 (C1 + C2), eʳ = 1 + r + r² P(r)
/// with Cephes's degree-5 polynomial (theoretical error 4.2e-9 on [−½, ½]), scaled by 2ⁿ in two
/// factors so that every n of the range is exact (Cephes's `ldexpf`). +∞ above [`EXP_MAX32`], 0
/// below [`EXP_MIN32`], NaN for NaN. Measured: within 0.96 ulp for normal results, and 0.75 of
/// the smallest subnormal for subnormal ones (`tests/kernel_math32.rs`).
#[inline(always)]
pub fn exp(x: F8) -> F8 {
    // Clamp first so that n stays in range on every lane (the ends are selected below).
    let xc = x.clamp(EXP_MIN32, EXP_MAX32);
    let n = (xc * F8::splat(std::f32::consts::LOG2_E)).round_int();
    let r = (xc - n * F8::splat(LN2_C1)) - n * F8::splat(LN2_C2);
    exp_reduced(x, n, r)
}

/// The tail of [`exp`] from the reduced argument: e^r 2ⁿ, with the ends of the range selected on
/// `x` (the argument before the clamp).
#[inline(always)]
fn exp_reduced(x: F8, n: F8, r: F8) -> F8 {
    const P: [f32; 6] = [
        1.9875691500e-4,
        1.3981999507e-3,
        8.3334519073e-3,
        4.1665795894e-2,
        1.6666665459e-1,
        5.0000001201e-1,
    ];
    let e = (polevl(r, P) * (r * r) + r) + 1.0;
    // 2ⁿ = 2^⌊n/2⌉ · 2^(n − ⌊n/2⌉): both factors are normal for n in [−150, 128].
    let n1 = (n * 0.5).round_int();
    let scaled = e * n1.exp2_int() * (n - n1).exp2_int();
    let big = x.gt(F8::splat(EXP_MAX32));
    let small = x.lt(F8::splat(EXP_MIN32));
    big.select(F8::splat(f32::INFINITY), small.select(F8::splat(0.0), scaled))
}

/// Largest |x| of [`sin_cos`]: 8191.5 π/2 less a little, so that the quadrant k stays below 2¹³
/// and k·DP1, k·DP2 are exact (2·DP1 has 8 significant bits, 2·DP2 11). Cephes's `lossth` is
/// 8192 (it counts octants, and its error there is 3.0e-7); beyond this the lanes give NaN.
pub const SIN_COS_MAX32: f32 = 12_867.0;

/// (sin x, cos x) (Cephes `sinf.c` and its `cosf`, peak relative errors 1.2e-7 over ±4096 and
/// 3.0e-7 over ±8192 as Cephes gives them): x = k π/2 + r with |r| ≤ π/4 by the three-part π/4
/// of Cephes (DP1 + DP2 + DP3) doubled, then Cephes's minimax polynomials on [−π/4, π/4],
/// sin r = r + r³ P(r²) and cos r = 1 − r²/2 + r⁴ Q(r²), swapped and negated by the quadrant
/// k mod 4. (Cephes counts octants j and rounds odd j up: the same k = j/2.) NaN where
/// |x| > [`SIN_COS_MAX32`] or x is not finite. Measured: within 1.54 ulp; where the result is
/// below 2⁻¹⁰, near a zero of sin or cos, the error is the reduction's, absolute, within 0.7 × 2⁻³³
/// (8e-11) up to |x| = 1e4 (`tests/kernel_math32.rs`).
#[inline(always)]
pub fn sin_cos(x: F8) -> (F8, F8) {
    // Cephes DP1..DP3 (π/4 in three parts), times 2 (exact) for π/2.
    const DP1: f32 = 2.0 * 0.78515625;
    const DP2: f32 = 2.0 * 2.4187564849853515625e-4;
    const DP3: f32 = 2.0 * 3.77489497744594108e-8;
    const SINCOF: [f32; 3] = [-1.9515295891E-4, 8.3321608736E-3, -1.6666654611E-1];
    const COSCOF: [f32; 3] = [2.443315711809948E-005, -1.388731625493765E-003, 4.166664568298827E-002];
    let inside = x.abs().le(F8::splat(SIN_COS_MAX32));
    let xc = inside.select(x, F8::splat(0.0));
    let k = (xc * F8::splat(std::f32::consts::FRAC_2_PI)).round_int();
    let r = ((xc - k * F8::splat(DP1)) - k * F8::splat(DP2)) - k * F8::splat(DP3);
    let z = r * r;
    let s = r + polevl(z, SINCOF) * (z * r);
    let c = (polevl(z, COSCOF) * (z * z) - z * 0.5) + 1.0;
    // Quadrant k mod 4 from the low bits of k (two's complement, so negative k too).
    let quadrant = k.int_bits() & U8::splat(3);
    let odd = (quadrant & U8::splat(1)).eq(U8::splat(1));
    let sin_neg = (quadrant & U8::splat(2)).eq(U8::splat(2));
    let cos_neg = quadrant.eq(U8::splat(1)) | quadrant.eq(U8::splat(2));
    let sin = odd.select(c, s);
    let cos = odd.select(s, c);
    let nan = F8::splat(f32::NAN);
    (
        inside.select(sin_neg.select(-sin, sin), nan),
        inside.select(cos_neg.select(-cos, cos), nan),
    )
}

/// atan x (Cephes `atanf.c`, peak relative error 1.9e-7 over ±10 as Cephes gives it): reduced to
/// |t| ≤ tan(π/8) by atan x = π/2 + atan(−1/x) above tan(3π/8) and π/4 + atan((x − 1)/(x + 1))
/// above tan(π/8), then t + t z P(z), z = t², with Cephes's minimax coefficients; odd, ±π/2 at
/// ±∞. Departure: the f32 π/2 and π/4 are 1.4 and 0.7 ulp of the smallest results of their
/// ranges away from the true ones, so their low parts are added back (as Cephes's double
/// `atan.c` does with `MOREBITS`). Measured: within 1.98 ulp, the worst just above tan(π/8), where
/// (x − 1)/(x + 1) takes three roundings (`tests/kernel_math32.rs`).
#[inline(always)]
pub fn atan(x: F8) -> F8 {
    const T3P8: f32 = 2.414213562373095;
    const TP8: f32 = 0.4142135623730950;
    // π/2 − f32(π/2).
    const PIO2_LO: f32 = -4.371139006309477e-8;
    const P: [f32; 4] = [8.05374449538e-2, -1.38776856032E-1, 1.99777106478E-1, -3.33329491539E-1];
    let a = x.abs();
    let big = a.gt(F8::splat(T3P8));
    let mid = a.gt(F8::splat(TP8)) & !big;
    // One division serves the three cases: −1/a, (a − 1)/(a + 1) and a/1 = a, each rounded once
    // as Cephes's own.
    let one = F8::splat(1.0);
    let t = big.select(-one, mid.select(a - 1.0, a)) / big.select(a, mid.select(a + 1.0, one));
    let zero = F8::splat(0.0);
    let base = big.select(
        F8::splat(std::f32::consts::FRAC_PI_2),
        mid.select(F8::splat(std::f32::consts::FRAC_PI_4), zero),
    );
    let more = big.select(F8::splat(PIO2_LO), mid.select(F8::splat(0.5 * PIO2_LO), zero));
    let z = t * t;
    let y = base + ((polevl(z, P) * z * t + t) + more);
    y.copysign(x)
}

/// atan2(y, x), rad in [−π, π] (Cephes `atan2f` in `atanf.c`): atan(y/x) shifted by ±π for x < 0
/// by the sign of y; ±π/2 at x = 0 (0 at the origin), 0 or π at y = 0 (either zero: the
/// conventions of [`super::math::atan2`]). Measured: within 2.47 ulp, [`atan`]'s error plus the
/// rounding of y/x (`tests/kernel_math32.rs`).
#[inline(always)]
pub fn atan2(y: F8, x: F8) -> F8 {
    use std::f32::consts::{FRAC_PI_2, PI};
    let zero = F8::splat(0.0);
    let x_neg = x.lt(zero);
    let y_neg = y.lt(zero);
    let w = x_neg.select(y_neg.select(F8::splat(-PI), F8::splat(PI)), zero);
    let z = w + atan(y / x);
    let at_x0 = y_neg.select(F8::splat(-FRAC_PI_2), y.eq(zero).select(zero, F8::splat(FRAC_PI_2)));
    let at_y0 = x_neg.select(F8::splat(PI), zero);
    x.eq(zero).select(at_x0, y.eq(zero).select(at_y0, z))
}

/// The biased exponent field of positive lanes as a float (exact): the magic number's bits plus
/// it, less the magic number.
#[inline(always)]
fn biased_exponent(bits: U8) -> F8 {
    let magic = super::lanes32::ROUND_MAGIC32;
    F8::from_bits(U8::splat(magic.to_bits()).wrapping_add(bits.shift_right(23))) - F8::splat(magic)
}

/// Whether each lane is a positive normal f32 (the domain of [`cbrt`] and [`ln`]).
#[inline(always)]
fn positive_normal(x: F8) -> super::lanes32::M8 {
    x.ge(F8::splat(f32::MIN_POSITIVE)) & x.le(F8::splat(f32::MAX))
}

/// ∛x for positive normal x (Cephes `cbrtf.c`, peak relative error 7.6e-8 over 0 to 1e38 as
/// Cephes gives it): x = m 2ᵉ with m in [½, 1) from the bits (frexp), Cephes's quartic for ∛m
/// (peak error 9.2e-6), times 2^(e mod 3 / 3) and 2^⌊e/3⌋ (floor division, so that one table
/// serves both signs of e), then one Newton step y −= (y − x/y²)/3, as Cephes (whose step is in
/// double: its 1/3 is a double literal). Measured in f32: within 0.73 ulp, and a second step
/// measured no better (`tests/kernel_math32.rs`). NaN for x ≤ 0, subnormal or not finite.
#[inline(always)]
pub fn cbrt(x: F8) -> F8 {
    const CBRT2: f32 = 1.25992104989487316477;
    const CBRT4: f32 = 1.58740105196819947475;
    const P: [f32; 5] = [
        -0.13466110473359520655053,
        0.54664601366395524503440,
        -0.95438224771509446525043,
        1.1399983354717293273738,
        0.40238979564544752126924,
    ];
    const THIRD: f32 = 0.333333333333;
    let bits = x.to_bits();
    // frexp: m = x with its exponent set to that of ½.
    let m = F8::from_bits((bits & U8::splat(0x007F_FFFF)) | U8::splat(0x3F00_0000));
    let e = biased_exponent(bits) - 126.0;
    let q = (e / 3.0 - 1.0 / 3.0).round_int();
    let rem = e - q * 3.0;
    let factor = rem.eq(F8::splat(1.0)).select(
        F8::splat(CBRT2),
        rem.eq(F8::splat(2.0)).select(F8::splat(CBRT4), F8::splat(1.0)),
    );
    let mut y = polevl(m, P) * factor * q.exp2_int();
    // One Newton step, as Cephes: from 9.2e-6 to the rounding of the step itself (a second step
    // measured no better).
    y = y - (y - x / (y * y)) * F8::splat(THIRD);
    positive_normal(x).select(y, F8::splat(f32::NAN))
}

/// ln x for positive normal x as the two parts of Cephes `logf.c`: (e·C1, f, rest) with
/// ln x = e·C1 + f + rest, e·C1 exact, f exact and rest the small remainder.
#[inline(always)]
fn ln_parts(x: F8) -> (F8, F8, F8) {
    const SQRTHF: f32 = std::f32::consts::FRAC_1_SQRT_2;
    const P: [f32; 9] = [
        7.0376836292E-2,
        -1.1514610310E-1,
        1.1676998740E-1,
        -1.2420140846E-1,
        1.4249322787E-1,
        -1.6668057665E-1,
        2.0000714765E-1,
        -2.4999993993E-1,
        3.3333331174E-1,
    ];
    let bits = x.to_bits();
    // frexp: m in [½, 1), x with its exponent set to that of ½.
    let m = F8::from_bits((bits & U8::splat(0x007F_FFFF)) | U8::splat(0x3F00_0000));
    let e = biased_exponent(bits) - 126.0;
    // Below √½ double m (exact) and count it in the exponent: f = m − 1 in [√½ − 1, √2 − 1).
    let low = m.lt(F8::splat(SQRTHF));
    let e = low.select(e - 1.0, e);
    let f = low.select((m + m) - 1.0, m - 1.0);
    let z = f * f;
    let mut rest = polevl(f, P) * f * z;
    rest = rest + e * F8::splat(LN2_C2);
    rest = rest - z * 0.5;
    (e * F8::splat(LN2_C1), f, rest)
}

/// ln x for positive normal x (Cephes `logf.c`, peak relative error 7.6e-8 over 0.5 to 2 as
/// Cephes gives it): x = m 2ᵉ with m in [√½, √2) from the bits (frexp), then
/// ln(1 + f) = f − f²/2 + f³ P(f), f = m − 1, with Cephes's degree-8 polynomial (theoretical
/// error 3.4e-9), and ln x = e ln2 + ln m with ln2 in two parts (C1 + C2, e C1 exact). NaN for
/// x ≤ 0, subnormal or not finite. Measured: within 0.78 ulp (`tests/kernel_math32.rs`).
#[inline(always)]
pub fn ln(x: F8) -> F8 {
    let (ec1, f, rest) = ln_parts(x);
    let y = (f + rest) + ec1;
    positive_normal(x).select(y, F8::splat(f32::NAN))
}

/// The exact sum a + b as (s, err) with s = fl(a + b) (Knuth's TwoSum, no ordering needed).
#[inline(always)]
fn two_sum(a: F8, b: F8) -> (F8, F8) {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s, err)
}

/// The exact product a b as (p, err) with p = fl(a b), without a fused multiply-add (Dekker's
/// product with Veltkamp's split by 2¹² + 1), for |a|, |b| < 2¹⁰⁰ and no underflow.
#[inline(always)]
fn two_prod(a: F8, b: F8) -> (F8, F8) {
    #[inline(always)]
    fn split(a: F8) -> (F8, F8) {
        let c = a * 4097.0;
        let hi = c - (c - a);
        (hi, a - hi)
    }
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let err = (((ah * bh - p) + ah * bl) + al * bh) + al * bl;
    (p, err)
}

/// xʸ for positive normal x and finite y: e^(y ln x), with ln x carried as an f32 pair (the exact
/// e·C1 + f of [`ln`] by TwoSum, plus the rest) and the product y ln x by Dekker's exact product,
/// so that the rounding of y ln x, which e^· would amplify by |y ln x|, is not made; the low part
/// joins [`exp`]'s reduced argument. Departure: Cephes's `powf.c` gets the same extra bits from
/// tables of 2^(−i/16), lookups that do not vectorise. NaN for x ≤ 0, subnormal or not finite,
/// or y NaN; +∞ or 0 where the power leaves the f32 range. Measured: within 1.11 ulp for x in
/// (0, 20] and |y| ≤ 2 (`tests/kernel_math32.rs`), where e^(y ln x) rounded in f32 would lose
/// |y ln x| ulp more.
#[inline(always)]
pub fn powf(x: F8, y: F8) -> F8 {
    let (ec1, f, rest) = ln_parts(x);
    let (h, l) = two_sum(ec1, f);
    let l = l + rest;
    // Renormalise (|l| < |h| unless both are 0): the pair h + l, |l| ≤ ½ ulp(h).
    let hl = h + l;
    let l = l - (hl - h);
    let h = hl;
    // |y| ≥ 1e30 gives |y ln x| far beyond the exp range for every x ≠ 1 (|ln x| ≥ 6e-8), as
    // ±1e30 does: the clamp keeps the split finite and NaN stays NaN.
    let yc = y.clamp(-1e30, 1e30);
    let (p, q) = two_prod(yc, h);
    let q = q + yc * l;
    // exp(p + q): the reduction of `exp` on p, with q joining the reduced argument.
    let pc = p.clamp(EXP_MIN32, EXP_MAX32);
    let n = (pc * F8::splat(std::f32::consts::LOG2_E)).round_int();
    let r = ((pc - n * F8::splat(LN2_C1)) - n * F8::splat(LN2_C2)) + q;
    let z = exp_reduced(p, n, r);
    positive_normal(x).select(z, F8::splat(f32::NAN))
}

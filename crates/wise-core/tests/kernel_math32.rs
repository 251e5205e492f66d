//! The single-precision kernel's transcendental functions (Cephes `single/` ports over eight f32
//! lanes) against the standard library's, computed in f64 and rounded to f32, in f32 units in the
//! last place, over their ranges, and their ends (overflow, underflow, NaN, the domains); and the
//! conversions between one F8 and two F4s.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::kernel::lanes32::{F8, M8};
use wise_core::kernel::math32::{atan, atan2, cbrt, exp, ln, powf, sin_cos, EXP_MAX32, EXP_MIN32, SIN_COS_MAX32};
use wise_core::kernel::{F4, M4};

/// The f32 ulp of `b` (finite): 2^(exponent of b − 23), the smallest subnormal for subnormal b
/// and 0.
fn ulp_of(b: f32) -> f64 {
    let u = f32::from_bits((b.abs().to_bits() >> 23) << 23) as f64 * f32::EPSILON as f64;
    u.max(f32::from_bits(1) as f64)
}

/// Distance between `a` and the reference `b` (finite, computed in f64 and not rounded, so that
/// the distance is a fraction: a correctly rounded result is within ½) in f32 ulp of `b` rounded
/// to f32.
fn ulp(a: f32, b: f64) -> f64 {
    if a as f64 == b {
        return 0.0;
    }
    (a as f64 - b).abs() / ulp_of(b as f32)
}

/// Largest error of `f` against `reference` over `n` draws from `draw`, measured by `metric`
/// (the argument, the result, the reference) and checked against `bound`.
fn worst_by(
    name: &str,
    n: usize,
    bound: f64,
    mut draw: impl FnMut(&mut ChaCha8Rng) -> f32,
    f: impl Fn(F8) -> F8,
    reference: impl Fn(f32) -> f64,
    metric: impl Fn(f32, f32, f64) -> f64,
) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut worst: f64 = 0.0;
    let mut at = 0.0;
    for _ in 0..n / 8 {
        let x = F8(std::array::from_fn(|_| draw(&mut rng)));
        let y = f(x);
        for l in 0..8 {
            let r = reference(x.0[l]);
            let e = metric(x.0[l], y.0[l], r);
            assert!(
                e <= bound,
                "{name}({:e}) = {:e} against {:e} ({e} ulp)",
                x.0[l],
                y.0[l],
                r
            );
            if e > worst {
                worst = e;
                at = x.0[l];
            }
        }
    }
    println!("{name}: worst {worst:.3} ulp (at {at:e}) over {n} arguments, bound {bound}");
    worst
}

/// [`worst_by`] in plain f32 ulp of the reference.
fn worst(
    name: &str,
    n: usize,
    bound: f64,
    draw: impl FnMut(&mut ChaCha8Rng) -> f32,
    f: impl Fn(F8) -> F8,
    reference: impl Fn(f32) -> f64,
) -> f64 {
    worst_by(name, n, bound, draw, f, reference, |_, a, b| ulp(a, b))
}

/// A draw of |x| log-uniform over [10^lo, 10^hi], of either sign if `signed`.
fn log_uniform(r: &mut ChaCha8Rng, lo: f64, hi: f64, signed: bool) -> f32 {
    let x = 10f64.powf(r.random_range(lo..hi)) as f32;
    if signed && r.random_bool(0.5) {
        -x
    } else {
        x
    }
}

#[test]
fn exp_is_within_one_ulp_of_std() {
    let std_exp = |x: f32| (x as f64).exp();
    // Normal results: x from ln 2^-126 up.
    let normal_lo = -87.33654;
    worst(
        "exp [-87.34, 88.72]",
        800_000,
        1.0,
        |r| r.random_range(normal_lo..EXP_MAX32),
        exp,
        std_exp,
    );
    worst("exp [-2, 2]", 400_000, 1.0, |r| r.random_range(-2.0..2.0), exp, std_exp);
    worst(
        "exp [0, 40] (the stall weight)",
        400_000,
        1.0,
        |r| r.random_range(0.0..40.0),
        exp,
        std_exp,
    );
    // Subnormal results: the ulp there is the smallest subnormal, so this is the absolute error.
    worst(
        "exp [EXP_MIN32, -87.34] (subnormal results, absolute in 2^-149)",
        200_000,
        0.8,
        |r| r.random_range(EXP_MIN32..normal_lo),
        exp,
        std_exp,
    );
    let ends = exp(F8([
        EXP_MAX32,
        f32::from_bits(EXP_MAX32.to_bits() + 1),
        1e30,
        f32::INFINITY,
        EXP_MIN32,
        f32::from_bits(EXP_MIN32.to_bits() + 1),
        f32::NEG_INFINITY,
        f32::NAN,
    ]));
    assert!(ends.0[0].is_finite() && ends.0[0] > 3.4e38, "{}", ends.0[0]);
    assert_eq!(ends.0[1..4], [f32::INFINITY; 3]);
    assert_eq!(ends.0[4], f32::from_bits(1), "exp(EXP_MIN32) is the smallest subnormal");
    assert_eq!(ends.0[5..7], [0.0; 2]);
    assert!(ends.0[7].is_nan());
    assert_eq!(std_exp(f32::from_bits(EXP_MAX32.to_bits() + 1)) as f32, f32::INFINITY);
    assert_eq!(std_exp(f32::from_bits(EXP_MIN32.to_bits() + 1)) as f32, 0.0);
    assert_eq!(exp(F8::splat(0.0)).0, [1.0; 8]);
}

/// The error of sin or cos in f32 ulp of the reference, except where the reference is below
/// 2^-10, near a zero: there the cancellation in x − kπ/2 leaves the reduction's absolute error
/// (the rounding of k·DP3, of order |x| 2^-47) and the error is measured in ulp of 2^-10 (2^-33).
fn trig_error(a: f32, b: f64) -> f64 {
    if a as f64 == b {
        return 0.0;
    }
    (a as f64 - b).abs() / ulp_of(b as f32).max(ulp_of(2f32.powi(-10)))
}

#[test]
fn sin_and_cos_are_within_1_6_ulp_of_std() {
    let std_sin = |x: f32| (x as f64).sin();
    let std_cos = |x: f32| (x as f64).cos();
    let bound = 1.6;
    for (lo, hi) in [(-1.6, 1.6), (-10.0, 10.0), (-1e4, 1e4), (-SIN_COS_MAX32, SIN_COS_MAX32)] {
        let name = format!("sin [{lo}, {hi}]");
        let draw = |r: &mut ChaCha8Rng| r.random_range(lo..hi);
        worst_by(
            &name,
            400_000,
            bound,
            draw,
            |x| sin_cos(x).0,
            std_sin,
            |_, a, b| trig_error(a, b),
        );
        let name = format!("cos [{lo}, {hi}]");
        worst_by(
            &name,
            400_000,
            bound,
            draw,
            |x| sin_cos(x).1,
            std_cos,
            |_, a, b| trig_error(a, b),
        );
    }
    // Tiny arguments: sin x = x, cos x = 1, in relative terms throughout.
    let tiny = |r: &mut ChaCha8Rng| log_uniform(r, -37.0, -2.0, true);
    worst("sin, |x| in 1e-37..1e-2", 200_000, 0.5, tiny, |x| sin_cos(x).0, std_sin);
    worst("cos, |x| in 1e-37..1e-2", 200_000, 0.5, tiny, |x| sin_cos(x).1, std_cos);
    // Near the multiples of π/2 up to 1e4, where one of the two is near a zero and the other
    // near ±1: within 2^-4 of k π/2, as f32.
    let near = |r: &mut ChaCha8Rng| {
        let k = r.random_range(-6366i32..=6366) as f64;
        let d = 10f64.powf(r.random_range(-7.0..-1.2)) * if r.random_bool(0.5) { -1.0 } else { 1.0 };
        (k * std::f64::consts::FRAC_PI_2 + d) as f32
    };
    let e_sin = worst_by(
        "sin near k pi/2",
        400_000,
        bound,
        near,
        |x| sin_cos(x).0,
        std_sin,
        |_, a, b| trig_error(a, b),
    );
    let e_cos = worst_by(
        "cos near k pi/2",
        400_000,
        bound,
        near,
        |x| sin_cos(x).1,
        std_cos,
        |_, a, b| trig_error(a, b),
    );
    assert!(e_sin > 0.0 && e_cos > 0.0);
    // The zeros alone: the absolute error where |sin x| or |cos x| < 2^-10, in units of 2^-33.
    let at_zeros = |_: f32, a: f32, b: f64| {
        if b.abs() < 2f64.powi(-10) {
            (a as f64 - b).abs() / 2f64.powi(-33)
        } else {
            0.0
        }
    };
    let z_sin = worst_by(
        "sin at its zeros, absolute in 2^-33",
        400_000,
        0.75,
        near,
        |x| sin_cos(x).0,
        std_sin,
        at_zeros,
    );
    let z_cos = worst_by(
        "cos at its zeros, absolute in 2^-33",
        400_000,
        0.75,
        near,
        |x| sin_cos(x).1,
        std_cos,
        at_zeros,
    );
    assert!(z_sin > 0.0 && z_cos > 0.0);
    let (s, c) = sin_cos(F8([
        0.0,
        std::f32::consts::FRAC_PI_2,
        -std::f32::consts::FRAC_PI_2,
        std::f32::consts::PI,
        SIN_COS_MAX32,
        f32::from_bits(SIN_COS_MAX32.to_bits() + 1),
        f32::INFINITY,
        f32::NAN,
    ]));
    assert_eq!((s.0[0], c.0[0]), (0.0, 1.0));
    assert_eq!((s.0[1], s.0[2]), (1.0, -1.0));
    assert_eq!(c.0[3], -1.0);
    assert!(s.0[4].is_finite() && c.0[4].is_finite());
    for l in 5..8 {
        assert!(s.0[l].is_nan() && c.0[l].is_nan(), "lane {l}: outside the domain, NaN");
    }
}

#[test]
fn atan_within_two_ulp_and_atan2_within_2_5_ulp_of_std() {
    let std_atan = |x: f32| (x as f64).atan();
    worst(
        "atan [-1, 1]",
        400_000,
        1.5,
        |r| r.random_range(-1.0..1.0),
        atan,
        std_atan,
    );
    worst(
        "atan [-50, 50]",
        400_000,
        1.5,
        |r| r.random_range(-50.0..50.0),
        atan,
        std_atan,
    );
    worst(
        "atan, |x| in 1e-37..1e38",
        400_000,
        2.0,
        |r| log_uniform(r, -37.0, 38.0, true),
        atan,
        std_atan,
    );
    use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    let ends = atan(F8([
        f32::INFINITY,
        f32::NEG_INFINITY,
        0.0,
        -0.0,
        1.0,
        -1.0,
        f32::MAX,
        f32::NAN,
    ]));
    assert_eq!(
        ends.0[..7],
        [FRAC_PI_2, -FRAC_PI_2, 0.0, -0.0, FRAC_PI_4, -FRAC_PI_4, FRAC_PI_2]
    );
    assert!(ends.0[3].is_sign_negative());
    assert!(ends.0[7].is_nan());
    // atan2 over the whole circle, at radii from 1e-3 to 1e3, and at radii 1e-30..1e30.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst_atan2: f64 = 0.0;
    for i in 0..100_000 {
        let draw = |r: &mut ChaCha8Rng| {
            if i % 2 == 0 {
                r.random_range(-1e3..1e3)
            } else {
                log_uniform(r, -30.0, 30.0, true)
            }
        };
        let y = F8(std::array::from_fn(|_| draw(&mut rng)));
        let x = F8(std::array::from_fn(|_| draw(&mut rng)));
        let z = atan2(y, x);
        for l in 0..8 {
            let r = (y.0[l] as f64).atan2(x.0[l] as f64);
            let e = ulp(z.0[l], r);
            assert!(
                e <= 2.5,
                "atan2({:e}, {:e}) = {} against {r} ({e} ulp)",
                y.0[l],
                x.0[l],
                z.0[l]
            );
            worst_atan2 = worst_atan2.max(e);
        }
    }
    println!("atan2: worst {worst_atan2:.3} ulp, bound 2.5");
    // The axes and the zeros, either sign, as `math::atan2` treats them: x = ±0 gives ±π/2 by
    // the sign of y (0 at the origin), y = ±0 gives 0 or π by the sign of x.
    let z = atan2(
        F8([0.0, 1.0, -1.0, 0.0, -0.0, -0.0, 1.0, -1.0]),
        F8([0.0, 0.0, 0.0, -2.0, -2.0, 0.0, -0.0, -0.0]),
    );
    assert_eq!(z.0, [0.0, FRAC_PI_2, -FRAC_PI_2, PI, PI, 0.0, FRAC_PI_2, -FRAC_PI_2]);
    let z = atan2(
        F8([-0.0, 0.0, 1.0, f32::NAN, 1.0, 1.0, -1.0, 1.0]),
        F8([3.0, -0.0, f32::NAN, 1.0, 1.0, -1.0, -1.0, 1e-30]),
    );
    assert_eq!((z.0[0], z.0[1]), (0.0, 0.0));
    assert!(z.0[2].is_nan() && z.0[3].is_nan());
    assert_eq!(z.0[4..7], [FRAC_PI_4, 3.0 * FRAC_PI_4, -3.0 * FRAC_PI_4]);
    assert_eq!(z.0[7], FRAC_PI_2);
}

#[test]
fn cbrt_is_within_0_75_ulp_of_std() {
    let std_cbrt = |x: f32| (x as f64).cbrt();
    worst(
        "cbrt, x in 1e-37..1e38",
        800_000,
        0.75,
        |r| log_uniform(r, -37.0, 38.0, false),
        cbrt,
        std_cbrt,
    );
    worst(
        "cbrt [1, 1e6] (the actuator disk)",
        400_000,
        0.75,
        |r| r.random_range(1.0..1e6),
        cbrt,
        std_cbrt,
    );
    assert_eq!(
        cbrt(F8([8.0, 27.0, 0.125, 1.0, 64.0, 1e-36, 1e36, f32::MAX])).0[..5],
        [2.0, 3.0, 0.5, 1.0, 4.0]
    );
    let ends = cbrt(F8([f32::MIN_POSITIVE, f32::MAX, 1e-36, 1e36, 1.0, 1.0, 1.0, 1.0]));
    for l in 0..4 {
        let x = [f32::MIN_POSITIVE, f32::MAX, 1e-36, 1e36][l];
        assert!(ulp(ends.0[l], std_cbrt(x)) <= 0.75, "cbrt({x:e}) = {}", ends.0[l]);
    }
    let bad = cbrt(F8([
        0.0,
        -0.0,
        -8.0,
        f32::from_bits(1),
        1e-39,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ]));
    assert!(bad.0.iter().all(|v| v.is_nan()), "outside the domain: NaN, {bad:?}");
}

#[test]
fn ln_is_within_0_8_ulp_of_std() {
    let std_ln = |x: f32| (x as f64).ln();
    worst(
        "ln, x in 1e-37..1e38",
        800_000,
        0.8,
        |r| log_uniform(r, -37.0, 38.0, false),
        ln,
        std_ln,
    );
    // Near 1, where ln x is small and its relative error the hardest to hold.
    worst("ln [0.5, 2]", 400_000, 0.8, |r| r.random_range(0.5..2.0), ln, std_ln);
    worst(
        "ln, x in 1 ± 1e-7..1e-2",
        400_000,
        0.8,
        |r| 1.0 + log_uniform(r, -7.0, -2.0, true),
        ln,
        std_ln,
    );
    use std::f32::consts::LN_2;
    let ends = ln(F8([1.0, 2.0, 0.5, 4.0, f32::MIN_POSITIVE, f32::MAX, 0.25, 1.5]));
    assert_eq!(ends.0[..4], [0.0, LN_2, -LN_2, 2.0 * LN_2]);
    for (l, x) in [(4, f32::MIN_POSITIVE), (5, f32::MAX), (6, 0.25), (7, 1.5)] {
        assert!(ulp(ends.0[l], std_ln(x)) <= 0.8, "ln({x:e}) = {}", ends.0[l]);
    }
    let bad = ln(F8([
        0.0,
        -0.0,
        -1.0,
        f32::from_bits(1),
        1e-39,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ]));
    assert!(bad.0.iter().all(|v| v.is_nan()), "outside the domain: NaN, {bad:?}");
}

#[test]
fn powers_are_within_1_15_ulp_of_std() {
    let std_pow = |x: f32, y: f32| (x as f64).powf(y as f64);
    // The kernel's water equations raise trims (2-15 deg) to 1.1, lift coefficients (0-1) to 0.6
    // and wetted lengths over beam (0-1) to exponents of 0-2; x over (0, 20] here.
    let bound = 1.15;
    for y in [0.6, 1.1, 0.5, 2.0, 1.0 / 3.0] {
        let name = format!("x^{y}, x in (0, 20]");
        worst(
            &name,
            200_000,
            bound,
            |r| r.random_range(0.0..20.0f32).max(f32::MIN_POSITIVE),
            |x| powf(x, F8::splat(y)),
            |x| std_pow(x, y),
        );
        let name = format!("x^{y}, x in 1e-6..20");
        worst(
            &name,
            200_000,
            bound,
            |r| log_uniform(r, -6.0, 1.3, false),
            |x| powf(x, F8::splat(y)),
            |x| std_pow(x, y),
        );
    }
    // Random exponents |y| ≤ 2 (one per lane).
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut worst_pow: f64 = 0.0;
    for _ in 0..50_000 {
        let x = F8(std::array::from_fn(|_| log_uniform(&mut rng, -6.0, 1.3, false)));
        let y = F8(std::array::from_fn(|_| rng.random_range(-2.0..2.0)));
        let z = powf(x, y);
        for l in 0..8 {
            let r = std_pow(x.0[l], y.0[l]);
            let e = ulp(z.0[l], r);
            assert!(
                e <= bound,
                "powf({:e}, {}) = {:e} against {r:e} ({e} ulp)",
                x.0[l],
                y.0[l],
                z.0[l]
            );
            worst_pow = worst_pow.max(e);
        }
    }
    println!("x^y, x in 1e-6..20, y in [-2, 2]: worst {worst_pow:.3} ulp, bound {bound}");
    let exact = powf(
        F8([4.0, 9.0, 2.0, 8.0, 1.0, 3.0, 20.0, 0.5]),
        F8([0.5, 0.5, 2.0, 1.0 / 3.0, 7.3, 0.0, 1.0, -1.0]),
    );
    assert_eq!(exact.0, [2.0, 3.0, 4.0, 2.0, 1.0, 1.0, 20.0, 2.0]);
    // Overflow and underflow of the power itself.
    let ends = powf(
        F8([1e30, 1e-30, 1e30, 2.0, 2.0, 2.0, 0.5, 1.0]),
        F8([2.0, 2.0, -2.0, 128.0, -150.0, -149.0, 1e35, f32::INFINITY]),
    );
    assert_eq!(ends.0[..3], [f32::INFINITY, 0.0, 0.0]);
    assert_eq!(ends.0[3], f32::INFINITY);
    assert_eq!(ends.0[4], 0.0);
    assert_eq!(ends.0[5], f32::from_bits(1));
    assert_eq!(ends.0[6], 0.0);
    assert!(ends.0[7].is_nan() || ends.0[7] == 1.0, "1^inf: {}", ends.0[7]);
    let bad = powf(
        F8([0.0, -1.0, f32::NAN, 2.0, f32::INFINITY, 1e-39, -0.0, 2.0]),
        F8([1.1, 1.1, 1.1, f32::NAN, 0.5, 0.5, 2.0, f32::NAN]),
    );
    assert!(bad.0.iter().all(|v| v.is_nan()), "outside the domain: NaN, {bad:?}");
}

#[test]
fn halves_round_trip_and_round_to_nearest() {
    // f32 values widen exactly and narrow back to themselves.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..10_000 {
        let v = F8(std::array::from_fn(|_| f32::from_bits(rng.random::<u32>())));
        let (lo, hi) = v.to_halves();
        for l in 0..4 {
            assert_eq!(lo.0[l].to_bits(), (v.0[l] as f64).to_bits());
            assert_eq!(hi.0[l].to_bits(), (v.0[l + 4] as f64).to_bits());
        }
        let back = F8::from_halves(lo, hi);
        for l in 0..8 {
            assert!(back.0[l].to_bits() == v.0[l].to_bits() || (v.0[l].is_nan() && back.0[l].is_nan()));
        }
    }
    // Narrowing rounds to nearest, ties to even, and saturates to ±inf.
    let one = 1.0f64;
    let e = f32::EPSILON as f64;
    let lo = F4([one + 0.5 * e, one + 1.5 * e, one + 0.75 * e, one + 0.25 * e]);
    let hi = F4([-(one + 0.5 * e), 1e300, -1e300, f64::NAN]);
    let n = F8::from_halves(lo, hi);
    let next = 1.0 + f32::EPSILON;
    assert_eq!(
        n.0[..7],
        [
            1.0,
            1.0 + 2.0 * f32::EPSILON,
            next,
            1.0,
            -1.0,
            f32::INFINITY,
            f32::NEG_INFINITY
        ]
    );
    assert!(n.0[7].is_nan());
    // Random doubles: the narrowed lane is the nearest f32.
    for _ in 0..10_000 {
        let a = F4(std::array::from_fn(|_| rng.random_range(-1e6..1e6)));
        let b = F4(std::array::from_fn(|_| rng.random_range(-1e-6..1e-6)));
        let n = F8::from_halves(a, b);
        for l in 0..8 {
            let w = if l < 4 { a.0[l] } else { b.0[l - 4] };
            let f = n.0[l];
            let d = (f as f64 - w).abs();
            let up = f32::from_bits(f.to_bits() + 1) as f64;
            let down = f32::from_bits(f.to_bits() - 1) as f64;
            assert!(d <= (up - w).abs() && d <= (down - w).abs(), "{w:e} narrowed to {f:e}");
        }
    }
    // Masks: set lanes stay all ones both ways.
    let m = M8([u32::MAX, 0, u32::MAX, u32::MAX, 0, 0, u32::MAX, 0]);
    let (a, b) = m.to_halves();
    assert_eq!(a, M4([u64::MAX, 0, u64::MAX, u64::MAX]));
    assert_eq!(b, M4([0, 0, u64::MAX, 0]));
    assert_eq!(M8::from_halves(a, b), m);
    assert_eq!(m.to_bools(), [true, false, true, true, false, false, true, false]);
    // f64 scalars round to f32 first; literals infer as f64 without ambiguity.
    let x = F8::splat(1.0) * 2.0 + 0.1;
    assert_eq!(x.0, [2.0 + 0.1f32; 8]);
    assert_eq!((1.0 - F8::splat(0.25)).0, [0.75; 8]);
    assert_eq!((3.0 / F8::splat(2.0) - 0.5).0, [1.0; 8]);
}

//! The kernel's transcendental functions (Cephes ports over lanes) against the standard
//! library's, in units in the last place, over their ranges, and their ends (overflow, NaN).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::kernel::math::{atan, atan2, cbrt, exp, ln, powf, sin_cos, EXP_MAX, EXP_MIN, SIN_COS_MAX};
use wise_core::kernel::F4;

/// Distance in ulp between `a` and the reference `b` (finite, same sign or zero).
fn ulp(a: f64, b: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let spacing = if b == 0.0 {
        f64::MIN_POSITIVE
    } else {
        b.abs() * f64::EPSILON
    };
    // The ulp of b: 2^(exponent of b − 52), from the bits.
    let u = f64::from_bits((b.abs().to_bits() >> 52) << 52) * f64::EPSILON;
    (a - b).abs() / u.max(spacing * 0.5).max(f64::from_bits(1))
}

/// Largest ulp error of `f` against `reference` over `n` draws from `draw`, checked against
/// `bound` (the reference's own error, under 1 ulp, counts in it).
fn worst(
    name: &str,
    n: usize,
    bound: f64,
    mut draw: impl FnMut(&mut ChaCha8Rng) -> f64,
    f: impl Fn(F4) -> F4,
    reference: impl Fn(f64) -> f64,
) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut worst: f64 = 0.0;
    for _ in 0..n / 4 {
        let x = F4(std::array::from_fn(|_| draw(&mut rng)));
        let y = f(x);
        for l in 0..4 {
            let e = ulp(y.0[l], reference(x.0[l]));
            assert!(
                e <= bound,
                "{name}({}) = {} against {} ({e} ulp)",
                x.0[l],
                y.0[l],
                reference(x.0[l])
            );
            worst = worst.max(e);
        }
    }
    println!("{name}: worst {worst} ulp over {n} arguments");
    worst
}

#[test]
fn exp_is_within_two_ulp_of_std() {
    worst(
        "exp [-708, 709.78]",
        400_000,
        2.0,
        |r| r.random_range(-708.0..EXP_MAX),
        exp,
        f64::exp,
    );
    worst(
        "exp [-2, 2]",
        400_000,
        2.0,
        |r| r.random_range(-2.0..2.0),
        exp,
        f64::exp,
    );
    worst(
        "exp [0, 40] (the stall weight)",
        400_000,
        2.0,
        |r| r.random_range(0.0..40.0),
        exp,
        f64::exp,
    );
    let ends = exp(F4([EXP_MAX + 1e-3, 1e300, EXP_MIN - 1.0, f64::NAN]));
    assert_eq!(ends.0[0], f64::INFINITY);
    assert_eq!(ends.0[1], f64::INFINITY);
    assert_eq!(ends.0[2], 0.0);
    assert!(ends.0[3].is_nan());
    assert_eq!(exp(F4::splat(0.0)).0, [1.0; 4]);
    // Subnormal results keep their absolute accuracy.
    let sub = exp(F4::splat(-740.0)).0[0];
    assert!((sub - (-740f64).exp()).abs() <= 2.0 * f64::from_bits(1), "{sub}");
}

#[test]
fn sin_and_cos_are_within_two_ulp_of_std() {
    for (lo, hi) in [(-1.6, 1.6), (-10.0, 10.0), (-1e4, 1e4)] {
        let name = format!("sin [{lo}, {hi}]");
        worst(
            &name,
            200_000,
            2.0,
            |r| r.random_range(lo..hi),
            |x| sin_cos(x).0,
            f64::sin,
        );
        let name = format!("cos [{lo}, {hi}]");
        worst(
            &name,
            200_000,
            2.0,
            |r| r.random_range(lo..hi),
            |x| sin_cos(x).1,
            f64::cos,
        );
    }
    let (s, c) = sin_cos(F4([0.0, std::f64::consts::FRAC_PI_2, SIN_COS_MAX * 2.0, f64::INFINITY]));
    assert_eq!((s.0[0], c.0[0]), (0.0, 1.0));
    assert_eq!(s.0[1], 1.0);
    assert!(s.0[2].is_nan() && c.0[2].is_nan() && s.0[3].is_nan() && c.0[3].is_nan());
}

#[test]
fn atan_and_atan2_are_within_two_ulp_of_std() {
    worst(
        "atan [-1, 1]",
        400_000,
        2.0,
        |r| r.random_range(-1.0..1.0),
        atan,
        f64::atan,
    );
    worst(
        "atan [-50, 50]",
        400_000,
        2.0,
        |r| r.random_range(-50.0..50.0),
        atan,
        f64::atan,
    );
    worst(
        "atan, |x| in 1e-300..1e300",
        400_000,
        2.0,
        |r| {
            let x = 10f64.powf(r.random_range(-300.0..300.0));
            if r.random_bool(0.5) {
                -x
            } else {
                x
            }
        },
        atan,
        f64::atan,
    );
    assert_eq!(atan(F4::splat(f64::INFINITY)).0[0], std::f64::consts::FRAC_PI_2);
    // atan2 over the whole circle, at radii from 1e-3 to 1e3.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst_atan2: f64 = 0.0;
    for _ in 0..100_000 {
        let y = F4(std::array::from_fn(|_| rng.random_range(-1e3..1e3)));
        let x = F4(std::array::from_fn(|_| rng.random_range(-1e3..1e3)));
        let z = atan2(y, x);
        for l in 0..4 {
            let e = ulp(z.0[l], y.0[l].atan2(x.0[l]));
            assert!(e <= 2.0, "atan2({}, {}) {e} ulp", y.0[l], x.0[l]);
            worst_atan2 = worst_atan2.max(e);
        }
    }
    println!("atan2: worst {worst_atan2} ulp");
    let z = atan2(F4([0.0, 1.0, -1.0, 0.0]), F4([0.0, 0.0, 0.0, -2.0]));
    use std::f64::consts::{FRAC_PI_2, PI};
    assert_eq!(z.0, [0.0, FRAC_PI_2, -FRAC_PI_2, PI]);
}

#[test]
fn cbrt_is_within_two_ulp_of_std() {
    worst(
        "cbrt, x in 1e-300..1e300",
        400_000,
        2.0,
        |r| 10f64.powf(r.random_range(-300.0..300.0)),
        cbrt,
        f64::cbrt,
    );
    worst(
        "cbrt [1, 1e6] (the actuator disk)",
        400_000,
        2.0,
        |r| r.random_range(1.0..1e6),
        cbrt,
        f64::cbrt,
    );
    assert_eq!(cbrt(F4([8.0, 27.0, 0.125, 1.0])).0, [2.0, 3.0, 0.5, 1.0]);
    let bad = cbrt(F4([0.0, -8.0, f64::INFINITY, f64::NAN]));
    assert!(bad.0.iter().all(|v| v.is_nan()), "outside the domain: NaN, {bad:?}");
}

#[test]
fn ln_is_within_four_ulp_of_std() {
    worst(
        "ln, x in 1e-300..1e300",
        400_000,
        4.0,
        |r| 10f64.powf(r.random_range(-300.0..300.0)),
        ln,
        f64::ln,
    );
    // Near 1, where ln x is small and its relative error the hardest to hold.
    worst("ln [0.5, 2]", 400_000, 4.0, |r| r.random_range(0.5..2.0), ln, f64::ln);
    assert_eq!(
        ln(F4([1.0, 2.0, 0.5, 4.0])).0,
        [
            0.0,
            std::f64::consts::LN_2,
            -std::f64::consts::LN_2,
            2.0 * std::f64::consts::LN_2
        ]
    );
    let bad = ln(F4([0.0, -1.0, f64::INFINITY, f64::NAN]));
    assert!(bad.0.iter().all(|v| v.is_nan()), "outside the domain: NaN, {bad:?}");
}

#[test]
fn powers_of_the_planing_equations_are_within_eight_ulp_of_std() {
    // The kernel's water equations raise trims (2-15 deg) to 1.1, lift coefficients (0-1) to 0.6
    // and wetted lengths over beam (0-1) to exponents of 0-2.
    for (name, lo, hi, y) in [
        ("trim^1.1", 2.0, 15.0, 1.1),
        ("C_L0^0.6", 1e-6, 1.0, 0.6),
        ("lambda^0.05", 1e-3, 1.0, 0.05),
        ("lambda^2", 1e-3, 1.0, 2.0),
    ] {
        worst(
            name,
            100_000,
            8.0,
            |r| r.random_range(lo..hi),
            |x| powf(x, F4::splat(y)),
            |x| x.powf(y),
        );
    }
    let bad = powf(F4([0.0, -1.0, f64::NAN, 2.0]), F4([1.1, 1.1, 1.1, f64::NAN]));
    assert!(bad.0.iter().all(|v| v.is_nan()), "outside the domain: NaN, {bad:?}");
}

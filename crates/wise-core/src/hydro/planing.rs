//! Savitsky's (1964) planing-surface method (paper eqs. 13–22), with Shuford's (1958)
//! low-trim buoyancy (eq. 28) and the Schoenherr friction line (eqs. 20, 23–24).
//!
//! Trim and deadrise enter the empirical fits in degrees, as they were fitted.
//!
//! Physical limits, which Savitsky's fits do not know:
//! - **Short wetted lengths.** Savitsky's dynamic term C_L = 0.0120 λ^½ τ^1.1 is, per unit
//!   wetted planform area λb², 0.0120 τ^1.1 / λ^½: it grows without bound as λ → 0, where a
//!   real surface tends to the 2-D planing plate. Below [`validity::LAMBDA_MIN`] the lift per
//!   unit area is bridged (C¹) into the 2-D limit [`two_d_lift_coefficient`], πτ (see
//!   [`dynamic_lift_coefficient`]).
//! - **Stagnation.** In steady flow Bernoulli bounds the pressure anywhere on the bottom by
//!   ½ρV², so the vertical dynamic lift cannot exceed ½ρV² λb² cosτ; the dynamic coefficient
//!   is capped there as a safety net (the bridge alone keeps it at most πτ ≤ 0.83 for
//!   τ ≤ 15°, below cos 15° = 0.97, so the cap does not act).
//! - **Dry chines.** With the chines dry the water planes on a vee narrower than the beam:
//!   [`wetted_beam`] gives its width at the transom, on which the caller evaluates
//!   Savitsky's equations (λ, C_v and b² all on that width).
//!
//! Everything here is allocation-free and continuous in its inputs.

use super::friction::schoenherr_cf;

/// Validity box of Savitsky's fits (MODEL.md §5): 0.6 ≤ C_v ≤ 13, 2° ≤ τ ≤ 15°,
/// 1 ≤ λ ≤ 4 for the dynamic lift, β ≤ 30°. C_v, τ, β and the upper λ are clamped to it
/// before the fits are evaluated; below the lower λ the dynamic lift is bridged into the
/// 2-D planing plate instead ([`dynamic_lift_coefficient`]).
pub mod validity {
    /// Lowest speed coefficient.
    pub const CV_MIN: f64 = 0.6;
    /// Highest speed coefficient.
    pub const CV_MAX: f64 = 13.0;
    /// Lowest trim, deg.
    pub const TRIM_MIN_DEG: f64 = 2.0;
    /// Highest trim, deg.
    pub const TRIM_MAX_DEG: f64 = 15.0;
    /// Highest mean wetted length over beam.
    pub const LAMBDA_MAX: f64 = 4.0;
    /// Lowest mean wetted length over beam of the λ^½ dynamic lift. Savitsky (1964) states no
    /// lower bound, but his λ^½ law is the slender-surface (virtual-mass) lift, which Payne
    /// (1981, "The normal force on a planing surface", J. Hydronautics 15, AIAA 81-4257) finds
    /// to break down at very short wetted lengths and fairs, below l/b ≈ 1, into the
    /// two-dimensional (infinite aspect ratio) solution by a bridging function (Payne's later
    /// note, "Contributions to the virtual mass theory of hydrodynamic planing").
    /// Below it [`super::dynamic_lift_coefficient`] bridges into
    /// [`super::two_d_lift_coefficient`]; at and above it Savitsky's term is unchanged.
    pub const LAMBDA_MIN: f64 = 1.0;
    /// Highest deadrise, deg.
    pub const DEADRISE_MAX_DEG: f64 = 30.0;
}

/// Below this trim (deg) the buoyant part of the lift comes from Shuford's wedge volume
/// rather than Savitsky's fit; the two are blended over ±1° about it.
pub const SHUFORD_TRIM_DEG: f64 = 4.0;

/// Inputs of one planing-surface evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaningInput {
    /// Speed over the water, m/s, ≥ 0.
    pub speed: f64,
    /// Trim τ of the planing bottom, deg.
    pub trim_deg: f64,
    /// Mean wetted length over beam λ.
    pub lambda: f64,
    /// Beam b, m.
    pub beam: f64,
    /// Deadrise β, deg.
    pub deadrise_deg: f64,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Kinematic viscosity, m²/s.
    pub nu: f64,
    /// Roughness allowance added to C_f.
    pub roughness: f64,
    /// Angle of the surface's vertical motion, deg: atan(−v_z/V) with v_z the upward
    /// velocity of the centre of pressure. It adds to the trim seen by the dynamic lift
    /// (a sinking hull meets the water at a steeper angle), the heave and pitch damping
    /// of a planing hull (Martin 1978; Faltinsen 2005 §9.4). 0 for steady planing.
    pub heave_angle_deg: f64,
}

/// Forces of one planing surface (Earth axes: lift up, drag aft), and the coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlaningForces {
    /// Total hydrodynamic lift L_H, N (dynamic plus buoyant).
    pub lift: f64,
    /// The dynamic part of the lift, N.
    pub lift_dynamic: f64,
    /// The buoyant part of the lift, N.
    pub lift_buoyant: f64,
    /// Pressure drag L_H tanτ, N.
    pub pressure_drag: f64,
    /// Friction drag D_f / cosτ, N.
    pub friction_drag: f64,
    /// Total drag D_H (eq. 19), N.
    pub drag: f64,
    /// Centre of pressure, m forward of the transom (the step) along the keel.
    pub cp_from_step: f64,
    /// Flat-plate lift coefficient C_L0 (eq. 15).
    pub c_l0: f64,
    /// Vee lift coefficient C_Lβ (eq. 14).
    pub c_lbeta: f64,
    /// Speed coefficient C_v = V/√(g b).
    pub cv: f64,
    /// Mean bottom velocity V_m, m/s.
    pub bottom_speed: f64,
    /// Friction coefficient used (Schoenherr plus roughness).
    pub cf: f64,
}

/// Deadrise correction C_Lβ = C_L0 − 0.0065 β C_L0^0.6 (eq. 14), floored at 0.
#[inline]
pub fn deadrise_lift(c_l0: f64, deadrise_deg: f64) -> f64 {
    if c_l0 <= 0.0 {
        return 0.0;
    }
    (c_l0 - 0.0065 * deadrise_deg * c_l0.powf(0.6)).max(0.0)
}

/// Savitsky's centre of pressure from the transom, l_p/(λb) = 0.75 − 1/(5.21 C_v²/λ² + 2.39).
#[inline]
pub fn savitsky_cp_fraction(cv: f64, lambda: f64) -> f64 {
    0.75 - 1.0 / (5.21 * cv * cv / (lambda * lambda) + 2.39)
}

/// Lift per unit wetted area over ½ρV² of the 2-D (infinite aspect ratio) flat planing plate
/// at trim `trim` (rad), C_L = π τ: the linearised (small-τ) planing plate at infinite Froude
/// number (Wagner 1932, ZAMM 12, "Über Stoß- und Gleitvorgänge an der Oberfläche von
/// Flüssigkeiten"; Green 1936 for the nonlinear solution). With φ = 0 on the free surface
/// the plate's odd image in it is the thin aerofoil, and the water presses on one face only,
/// so the lift is half the aerofoil's 2πτ, with its centre of pressure at the quarter chord,
/// 0.75 of the wetted length forward of the trailing edge, where Savitsky puts his dynamic
/// part. At τ = 15° it is 0.82: the mean pressure stays below the stagnation pressure over
/// the whole validity box.
#[inline]
pub fn two_d_lift_coefficient(trim: f64) -> f64 {
    std::f64::consts::PI * trim.max(0.0)
}

/// The dynamic (first) term of Savitsky's C_L0 (eq. 15) on b², with the physical limits, for
/// trim `trim_deg` (deg) and mean wetted length over beam `lambda`:
///
/// - λ ≥ λ₁ = [`validity::LAMBDA_MIN`]: Savitsky's 0.0120 λ^½ τ^1.1, unchanged;
/// - 0 < λ < λ₁: λ c_A(λ), with the lift per unit wetted area
///   c_A = c₂ − (c₂ − c₁)(λ/λ₁)^m, c₁ = 0.0120 τ^1.1 / λ₁^½ (Savitsky's at λ₁),
///   c₂ = [`two_d_lift_coefficient`] (the 2-D plate) and m = c₁ / (2 (c₂ − c₁)), so that the
///   lift and its slope in λ match Savitsky's at λ₁ (C¹), c_A rises monotonically to the 2-D
///   value as λ → 0 instead of diverging as λ^−½, and the lift λ c_A keeps rising with λ
///   (its slope stays ≥ half Savitsky's at λ₁). The bridge's form is ours; its ends are
///   Savitsky's fit and the published 2-D plate (Payne 1981 likewise fairs l/b < 1 into
///   the 2-D solution, with his own bridging function);
/// - then, as a safety net, c_A ≤ cos τ: the stagnation bound (Bernoulli: p ≤ ½ρV² on the
///   whole bottom, so the vertical lift is at most ½ρV² λb² cosτ). The bridge keeps c_A at
///   most πτ ≤ 0.86 cos τ for τ ≤ 15°, and Savitsky's term is below 0.25 at λ ≥ 1, so the
///   cap never acts on the model as it stands; it is there so that no later change of the
///   fits can report water pressures beyond stagnation.
///
/// Allocation-free, continuous in τ and λ, 0 at λ ≤ 0 or τ ≤ 0.
#[inline]
pub fn dynamic_lift_coefficient(trim_deg: f64, lambda: f64) -> f64 {
    if lambda <= 0.0 || trim_deg <= 0.0 {
        return 0.0;
    }
    let k = 0.0120 * trim_deg.powf(1.1);
    let lambda1 = validity::LAMBDA_MIN;
    let per_area = if lambda >= lambda1 {
        k * lambda.sqrt() / lambda
    } else {
        let c1 = k / lambda1.sqrt();
        let c2 = two_d_lift_coefficient(trim_deg.to_radians());
        // c₂ > c₁ whenever 0.2189 τ^0.1 < 1 (τ in degrees), i.e. at every trim of interest.
        let gap = (c2 - c1).max(1e-9 * c1);
        let m = c1 / (2.0 * gap);
        c1 + gap * (1.0 - (lambda / lambda1).powf(m))
    };
    let cap = trim_deg.to_radians().cos();
    if per_area <= cap {
        if lambda >= lambda1 {
            // Bit-identical to Savitsky's product, as before the limits were added.
            k * lambda.sqrt()
        } else {
            lambda * per_area
        }
    } else {
        lambda * cap
    }
}

/// Chord of the dry-chine region: the keel length over which the spray root runs from the
/// keel out to the chine, x_s = b tanβ /(π tanτ) (Savitsky 1964, eq. 18: l_k − l_c = x_s;
/// the same as Faltinsen's 2005 eq. 9.10, as OpenPlaning implements it, with Wagner's
/// pile-up factor π/2). `trim` and `deadrise` in rad.
#[inline]
pub fn dry_chine_length(trim: f64, beam: f64, deadrise: f64) -> f64 {
    dry_chine_length_at(&VeeAngles::new(trim, deadrise), beam)
}

/// The trigonometry of a vee surface at one trim τ (rad) and deadrise β: made once per
/// evaluation and handed to the `_at` forms of the geometry below, which take no sine,
/// cosine or tangent of their own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VeeAngles {
    /// Trim τ, rad.
    pub trim: f64,
    /// sin τ.
    pub sin_trim: f64,
    /// cos τ.
    pub cos_trim: f64,
    /// tan β.
    pub tan_deadrise: f64,
}

impl VeeAngles {
    /// At trim `trim` and deadrise `deadrise` (rad).
    #[inline]
    pub fn new(trim: f64, deadrise: f64) -> Self {
        Self::with_tan_deadrise(trim, deadrise.tan())
    }

    /// At trim `trim` (rad), with tan β given (a hull has it).
    #[inline]
    pub fn with_tan_deadrise(trim: f64, tan_deadrise: f64) -> Self {
        let (sin_trim, cos_trim) = trim.sin_cos();
        VeeAngles {
            trim,
            sin_trim,
            cos_trim,
            tan_deadrise,
        }
    }
}

/// [`dry_chine_length`] at the angles `a`: b tanβ cosτ /(π sinτ).
#[inline]
pub fn dry_chine_length_at(a: &VeeAngles, beam: f64) -> f64 {
    if a.trim <= 0.0 {
        return f64::INFINITY;
    }
    beam * a.tan_deadrise * a.cos_trim / (std::f64::consts::PI * a.sin_trim)
}

/// Wetted beam at the transom of a vee surface whose keel is wetted over `lk` (m), at trim
/// `trim` and deadrise `deadrise` (rad), beam `beam` (m): the beam when the chines are wet
/// (l_k ≥ x_s, [`dry_chine_length`]); with them dry, the width of the spray root at the
/// transom, b_w = b l_k / x_s = π d /(tanβ cosτ) for a keel draft d = l_k sinτ there.
///
/// This is Savitsky's own spray-root line (eq. 18) read at the transom, the same width that
/// Wagner's wedge gives a section immersed d/cosτ normal to the keel (c = (π/2) ζ / tanβ per
/// side; Wagner 1932, Faltinsen 2005 ch. 9, and this crate's `strip` method), and the
/// dry-chine wetted area of OpenPlaning (after Savitsky 1964 and Faltinsen 2005): the
/// triangle l_k b_w / 2. It equals the beam exactly when the chines start to wet, so that
/// the surface, its λ = l_k/(2 b_w) and its forces are continuous there. (The calm-water
/// width 2d/(tanβ cosτ), without the pile-up, would make them jump by π/2 as the chines
/// wet.) With dry chines λ = x_s/(2b) = tanβ/(2π tanτ), whatever the draft, and the surface
/// scales with d.
#[inline]
pub fn wetted_beam(lk: f64, trim: f64, beam: f64, deadrise: f64) -> f64 {
    wetted_beam_at(lk, &VeeAngles::new(trim, deadrise), beam)
}

/// [`wetted_beam`] at the angles `a`.
#[inline]
pub fn wetted_beam_at(lk: f64, a: &VeeAngles, beam: f64) -> f64 {
    let xs = dry_chine_length_at(a, beam);
    if lk <= 0.0 {
        0.0
    } else if xs > lk {
        beam * lk / xs
    } else {
        beam
    }
}

/// Wetted keel and chine lengths (l_k, l_c) of a vee surface whose keel is `keel_draft`
/// below the surface at the transom, at trim τ (rad) and deadrise β (rad):
/// l_k = draft / sinτ, l_k − l_c = b tanβ /(π tanτ) (eq. 18), l_c ≥ 0.
#[inline]
pub fn wetted_lengths(keel_draft: f64, trim: f64, beam: f64, deadrise: f64) -> (f64, f64) {
    wetted_lengths_at(keel_draft, &VeeAngles::new(trim, deadrise), beam)
}

/// [`wetted_lengths`] at the angles `a`.
#[inline]
pub fn wetted_lengths_at(keel_draft: f64, a: &VeeAngles, beam: f64) -> (f64, f64) {
    if keel_draft <= 0.0 || a.trim <= 0.0 {
        return (0.0, 0.0);
    }
    let lk = keel_draft / a.sin_trim;
    let lc = (lk - dry_chine_length_at(a, beam)).max(0.0);
    (lk, lc)
}

/// Shuford's buoyant lift: the weight of water displaced by a vee prism below the calm
/// surface, ρ g Vol cosτ, with Vol = b l_c² tanτ/2 + b² tanβ (l_k + 2 l_c)/12
/// (the volume behind eq. 28 of the paper).
#[inline]
pub fn shuford_buoyant_lift(lk: f64, lc: f64, trim: f64, beam: f64, deadrise: f64, rho: f64, g: f64) -> f64 {
    shuford_buoyant_lift_at(lk, lc, &VeeAngles::new(trim, deadrise), beam, rho, g)
}

/// [`shuford_buoyant_lift`] at the angles `a`.
#[inline]
pub fn shuford_buoyant_lift_at(lk: f64, lc: f64, a: &VeeAngles, beam: f64, rho: f64, g: f64) -> f64 {
    let tan_trim = a.sin_trim / a.cos_trim;
    let vol = 0.5 * beam * lc * lc * tan_trim + beam * beam * a.tan_deadrise * (lk + 2.0 * lc) / 12.0;
    rho * g * vol * a.cos_trim
}

/// Savitsky's lift, drag and centre of pressure for a vee planing surface of beam `beam`
/// (with dry chines the caller passes the wetted beam, [`wetted_beam`]), with inputs clamped
/// to the validity box and the dynamic lift held to the physical limits below
/// [`validity::LAMBDA_MIN`] ([`dynamic_lift_coefficient`]). The buoyant share is the second
/// term of C_L0, written as ½ρ g b³ 0.0055 λ^2.5 τ^1.1 so that it stays finite as V → 0.
pub fn savitsky(inp: &PlaningInput) -> PlaningForces {
    savitsky_with_buoyancy(inp, None)
}

/// As [`savitsky`], but with the buoyant part of the lift replaced by `buoyant_lift` (N)
/// when given (the low-trim Shuford blend). The deadrise correction is shared in
/// proportion between the dynamic and buoyant parts.
pub fn savitsky_with_buoyancy(inp: &PlaningInput, buoyant_lift: Option<f64>) -> PlaningForces {
    savitsky_blended(inp, |savitsky_buoyant| buoyant_lift.unwrap_or(savitsky_buoyant))
}

/// As [`savitsky`], with the buoyant part of the lift replaced by `buoyant(savitsky's)` (N):
/// one evaluation where a blend of Savitsky's buoyant lift and another's is wanted (the
/// friction and the dynamic part do not depend on it).
pub fn savitsky_blended(inp: &PlaningInput, buoyant: impl FnOnce(f64) -> f64) -> PlaningForces {
    use validity::*;
    let b = inp.beam;
    let speed = inp.speed.max(0.0);
    let cv_raw = speed / (inp.g * b).sqrt();
    let cv = cv_raw.clamp(CV_MIN, CV_MAX);
    let tau = inp.trim_deg.clamp(TRIM_MIN_DEG, TRIM_MAX_DEG);
    let lambda = inp.lambda.clamp(0.0, LAMBDA_MAX);
    let beta = inp.deadrise_deg.clamp(0.0, DEADRISE_MAX_DEG);
    if lambda <= 0.0 || inp.rho <= 0.0 {
        return PlaningForces {
            cv: cv_raw,
            ..PlaningForces::default()
        };
    }
    let tau11 = tau.powf(1.1);
    let tau_dyn = (tau + inp.heave_angle_deg).clamp(0.0, TRIM_MAX_DEG);
    let q_b2 = 0.5 * inp.rho * speed * speed * b * b;
    // Savitsky's dynamic term for λ ≥ LAMBDA_MIN, bridged into the 2-D plate below it and
    // held under the stagnation pressure (see `dynamic_lift_coefficient`).
    let c_dyn = dynamic_lift_coefficient(tau_dyn, lambda);
    let lambda25 = lambda * lambda * lambda.sqrt();
    let c_buo = tau11 * 0.0055 * lambda25 / (cv * cv);
    let c_l0 = c_dyn + c_buo;
    let c_lbeta = deadrise_lift(c_l0, beta);
    let reduction = if c_l0 > 0.0 { c_lbeta / c_l0 } else { 0.0 };
    let lift_dynamic = q_b2 * c_dyn * reduction;
    let savitsky_buoyant = 0.5 * inp.rho * inp.g * b * b * b * tau11 * 0.0055 * lambda25 * reduction;
    let lift_buoyant = buoyant(savitsky_buoyant);
    let lift = lift_dynamic + lift_buoyant;
    // Centre of pressure: dynamic part at 0.75 λb, buoyant part at λb/3 (Savitsky 1964).
    let cp_from_step = if lift > 0.0 {
        lambda * b * (0.75 * lift_dynamic + lift_buoyant / 3.0) / lift
    } else {
        0.75 * lambda * b
    };
    // Mean bottom velocity (Savitsky 1964): V_m = V √(1 − C_Ld,β/(λ cosτ)).
    let (sin_tau, cos_tau) = tau.to_radians().sin_cos();
    let c_ld_beta = deadrise_lift(c_dyn, beta);
    let vm = speed * (1.0 - c_ld_beta / (lambda * cos_tau)).max(0.0).sqrt();
    let re = vm * lambda * b / inp.nu;
    let cf = schoenherr_cf(re) + inp.roughness;
    let d_f = 0.5 * inp.rho * vm * vm * lambda * b * b * cf / beta.to_radians().cos();
    let pressure_drag = lift * sin_tau / cos_tau;
    let friction_drag = d_f / cos_tau;
    PlaningForces {
        lift,
        lift_dynamic,
        lift_buoyant,
        pressure_drag,
        friction_drag,
        drag: pressure_drag + friction_drag,
        cp_from_step,
        c_l0,
        c_lbeta,
        cv: cv_raw,
        bottom_speed: vm,
        cf,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(speed: f64, trim: f64, lambda: f64, beta: f64) -> PlaningInput {
        PlaningInput {
            speed,
            trim_deg: trim,
            lambda,
            beam: 2.0,
            deadrise_deg: beta,
            rho: 1025.0,
            g: 9.81,
            nu: 1.19e-6,
            roughness: 0.0,
            heave_angle_deg: 0.0,
        }
    }

    #[test]
    fn flat_plate_lift_is_savitskys_formula() {
        // Savitsky (1964) eq. 15 by hand at τ = 4°, λ = 2, C_v = 4.
        let b: f64 = 2.0;
        let v = 4.0 * (9.81 * b).sqrt();
        let f = savitsky(&input(v, 4.0, 2.0, 0.0));
        let c_l0 = 4f64.powf(1.1) * (0.012 * 2f64.sqrt() + 0.0055 * 2f64.powf(2.5) / 16.0);
        assert!((f.c_l0 - c_l0).abs() < 1e-12);
        let lift = 0.5 * 1025.0 * v * v * b * b * c_l0;
        assert!((f.lift - lift).abs() < 1e-9 * lift);
    }

    #[test]
    fn deadrise_correction_is_eq_14() {
        let c = 0.05_f64;
        assert!((deadrise_lift(c, 20.0) - (c - 0.0065 * 20.0 * c.powf(0.6))).abs() < 1e-15);
        assert_eq!(deadrise_lift(c, 0.0), c);
        // Light loads at high deadrise would go negative; the floor holds it at zero.
        assert_eq!(deadrise_lift(1e-5, 30.0), 0.0);
    }

    #[test]
    fn centre_of_pressure_is_savitskys_fit() {
        // The lift-weighted split (dynamic at 0.75λb, buoyant at λb/3) reproduces
        // l_p/(λb) = 0.75 − 1/(5.21 C_v²/λ² + 2.39) to within 0.5 % of λb.
        for &(cv, lam) in &[(2.0, 1.0), (3.0, 4.0), (6.0, 2.5), (10.0, 1.0)] {
            let v = cv * (9.81f64 * 2.0).sqrt();
            let f = savitsky(&input(v, 5.0, lam, 15.0));
            let frac = f.cp_from_step / (lam * 2.0);
            let want = savitsky_cp_fraction(cv, lam);
            assert!((frac - want).abs() < 5e-3, "Cv={cv} λ={lam}: {frac} vs {want}");
        }
    }

    #[test]
    fn inputs_are_clamped_to_the_validity_box() {
        let a = savitsky(&input(15.0, 30.0, 9.0, 40.0));
        let b = savitsky(&input(15.0, 15.0, 4.0, 30.0));
        assert_eq!(a.lift, b.lift);
        assert!(a.lift.is_finite() && a.drag.is_finite());
    }

    #[test]
    fn buoyant_part_stays_finite_at_rest() {
        let f = savitsky(&input(0.0, 5.0, 2.0, 15.0));
        assert!(f.lift.is_finite());
        assert!(f.lift_dynamic == 0.0);
    }

    #[test]
    fn drag_is_eq_19() {
        let f = savitsky(&input(15.0, 6.0, 2.0, 18.0));
        let tau = 6f64.to_radians();
        assert!((f.drag - (f.lift * tau.tan() + f.friction_drag)).abs() < 1e-9 * f.drag);
        assert!(f.friction_drag > 0.0 && f.cf > 1e-3 && f.cf < 5e-3);
    }

    #[test]
    fn wetted_lengths_follow_eq_18() {
        let (tau, beta, b) = (5f64.to_radians(), 20f64.to_radians(), 2.0);
        let (lk, lc) = wetted_lengths(0.5, tau, b, beta);
        assert!((lk - 0.5 / tau.sin()).abs() < 1e-12);
        assert!((lk - lc - b * beta.tan() / (std::f64::consts::PI * tau.tan())).abs() < 1e-12);
        assert_eq!(wetted_lengths(-0.1, tau, b, beta), (0.0, 0.0));
    }

    #[test]
    fn shuford_wedge_is_a_volume() {
        // Flat plate (β = 0): a wedge of length l_c, b l_c² tanτ / 2.
        let (lk, lc, tau) = (3.0, 3.0, 0.05_f64);
        let l = shuford_buoyant_lift(lk, lc, tau, 2.0, 0.0, 1000.0, 10.0);
        assert!((l - 1000.0 * 10.0 * 0.5 * 2.0 * 9.0 * tau.tan() * tau.cos()).abs() < 1e-9);
    }
}

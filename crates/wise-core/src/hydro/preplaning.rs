//! Pre-planing resistance of transom-stern craft: the regression of Mercier & Savitsky
//! (1973) for the total resistance over displacement weight in the volumetric Froude number
//! range F∇ = 1.0–2.0 (the "hump" between displacement running and planing).
//!
//! # Sources
//!
//! - **\[MS73\]** J. A. Mercier & D. Savitsky, *Resistance of transom-stern craft in the
//!   pre-planing regime*, Davidson Laboratory, Stevens Institute of Technology, Report
//!   SIT-DL-73-1667 (June 1973; DTIC AD-764 958): the regression and its coefficient table
//!   (eq. 6 and Table VI, as \[C3\] cites them), from the resistance of the 118 models of
//!   seven transom-stern series (so its abstract, in the OCR fragment reachable here).
//! - **\[SB76\]** D. Savitsky & P. W. Brown, *Procedures for hydrodynamic evaluation of
//!   planing hulls in smooth and rough water*, Marine Technology 13(4):381–400 (1976),
//!   which republishes the \[MS73\] regression for design use.
//!
//! The report itself could not be read here (only a garbled OCR fragment of its front
//! matter was reachable). The coefficients were therefore read from three public, mutually
//! independent transcriptions and cross-checked cell by cell:
//!
//! - **\[HF\]** Hullform (P. Rye, 2011), `hullform_src/windows_source_dist/savits.c`, GitHub
//!   `jesshaas/hullform`; cites \[SB76\]. Table `af[14][11]`.
//! - **\[VB\]** a public VB.NET resistance program (Spanish; module `Variables`, arrays
//!   `A1`…`A27`), stored-file id 41595479405 of the code index used for this work (its
//!   repository name was not recoverable from the index).
//! - **\[C3\]** a public C++ ship-resistance header (class `Resistance`, array `MS_A[14][11]`,
//!   commented "Table VI" of R-1667 / DTIC AD-764958), stored-file id 55382929672 of the same
//!   index (repository name likewise not recoverable).
//!
//! The three agree on the fourteen terms and on 143 of the 154 cells; each of the 11 cells
//! where they differ is decided in [`COEFFICIENTS`] (two against one, or, for A6 at
//! F∇ = 2.0, by continuity), and listed there. No physical number in this file is the
//! author's own: every coefficient is a transcribed \[MS73\] value, every constant a unit
//! definition or the reference ship's stated condition; the rest are numerical settings.
//!
//! # The regression
//!
//! ```text
//! R_T/Δ = A1 + A2 X + A4 U + A5 W + A6 X Z + A7 X U + A8 X W + A9 Z U + A10 Z W
//!       + A15 W² + A18 X W² + A19 Z X² + A24 U W² + A27 W U²
//! X = ∇^(1/3)/L,  Z = ∇/B³,  U = √(2 i_E) (i_E in degrees),  W = A_T/A_X
//! ```
//!
//! with ∇ the displaced volume at rest, L the waterline length at rest, B the maximum beam
//! over the chines (B_PX of \[SB76\]; \[HF\] notes that the waterline beam may stand in for it),
//! i_E the half angle of entrance of the load waterline in degrees, A_T the immersed transom
//! area and A_X the maximum immersed section area, all at rest. The coefficients A1…A27 are
//! tabulated at F∇ = V/√(g ∇^(1/3)) = 1.0, 1.1, …, 2.0 (the numbering, kept from the
//! sources, suggests a 27-term candidate set of which these 14 were retained).
//!
//! **Basis.** The regression gives R_T/Δ of a geometrically similar ship of Δ = 100,000 lb
//! in salt water (64 lb/ft³, so ∇ = 1562.5 ft³) with no correlation allowance. For another
//! size the residuary part R_R/Δ is kept at equal F∇ (Froude) and the friction part is
//! re-scaled with the friction line (the standard ITTC two-dimensional extrapolation):
//!
//! ```text
//! R_T/Δ = (R_T/Δ)_100k + (C_F(Re) + C_A − C_F(Re_100k)) · ½ (S/∇^(2/3)) F∇²
//! ```
//!
//! because the friction resistance over weight is C_F ½ρV²S/(ρ g ∇) = C_F ½ F∇² S/∇^(2/3).
//! Re = V L/ν is on the waterline length, and C_F is the ITTC-1957 line, as in all three
//! transcriptions (\[HF\] `prepla`, \[VB\] `calculo_savitsky`, \[C3\]
//! `get_mercier_savitsky_residuary`), with the reference ship at ν = 1.2817e-5 ft²/s (salt
//! water at 59 °F; \[HF\] rounds it to 1.282e-5). Which line \[MS73\] itself used could not be
//! checked; the choice only moves the small scale correction, never the 100,000-lb value.
//!
//! **Validity.** F∇ must lie in [1.0, 2.0] (the tabulated range, stated by every source);
//! outside it [`mercier_savitsky`] refuses with an error naming `fn_vol`. The ranges of X, Z,
//! i_E and W spanned by the 118 models are given in \[MS73\] but were not found in any source
//! reachable here; they are therefore not enforced, and the parameters are returned
//! ([`HullParameters`]) so that a caller can check them once the report is at hand. Only
//! definitional limits are enforced (positive sizes, 0 ≤ A_T ≤ A_X, 0 < i_E < 90°).
//!
//! **Interpolation in F∇.** Linear between the tabulated speeds (as \[C3\]; \[HF\] uses a
//! spline). The result is continuous in F∇ and exact at the eleven tabulated points.

use crate::craft::Craft;
use crate::environment::Environment;
use crate::error::{Result, WiseError};
use crate::hydro::friction::ittc57_cf;
use crate::hydro::hull::{HullGeometry, HullPart};
use crate::hydro::hydrostatics::integrate_part;

/// One foot, m (exact, international foot).
const FOOT: f64 = 0.3048;

/// Lowest volumetric Froude number of the regression (\[MS73\] table).
pub const FN_VOL_MIN: f64 = 1.0;
/// Highest volumetric Froude number of the regression (\[MS73\] table).
pub const FN_VOL_MAX: f64 = 2.0;
/// The volumetric Froude numbers at which the coefficients are tabulated: 1.0 to 2.0 by 0.1.
pub const FN_VOL_NODES: [f64; 11] = [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0];

/// Displaced volume of the regression's reference ship, m³: 100,000 lb in salt water of
/// 64 lb/ft³ is 1562.5 ft³ (\[MS73\] basis; the salt-water weight density used by \[VB\], \[C3\]).
pub const REFERENCE_VOLUME: f64 = 1562.5 * FOOT * FOOT * FOOT;
/// Kinematic viscosity of the reference ship's water, m²/s: 1.2817e-5 ft²/s, salt water at
/// 59 °F, as used for the 100,000-lb ship by \[VB\] and \[C3\] (\[HF\]: 1.282e-5 ft²/s).
pub const REFERENCE_VISCOSITY: f64 = 1.2817e-5 * FOOT * FOOT;
/// Gravity for the reference ship's Reynolds number, m/s² (standard gravity, 32.174 ft/s²).
pub const REFERENCE_GRAVITY: f64 = 9.80665;

/// Names of the fourteen terms, in the row order of [`COEFFICIENTS`].
#[rustfmt::skip]
pub const TERM_NAMES: [&str; 14] = [
    "A1·1", "A2·X", "A4·U", "A5·W", "A6·XZ", "A7·XU", "A8·XW", "A9·ZU", "A10·ZW", "A15·W²", "A18·XW²", "A19·ZX²",
    "A24·UW²", "A27·WU²",
];

/// The \[MS73\] coefficients (its Table VI): row k is the coefficient of term k of
/// [`TERM_NAMES`], column j is F∇ = [`FN_VOL_NODES`]\[j\].
///
/// Cells where the three transcriptions differ (\[HF\] / \[VB\] / \[C3\]), and the value kept:
/// - A1 at 2.0: 0.05697 / 0.05967 / 0.05967 → 0.05967 (two against one).
/// - A2 at 1.0: −0.48680 / −0.48680 / −0.48630 → −0.48680.
/// - A5 at 1.0: −0.06490 / +0.06490 / −0.06490 → −0.06490 (the sign of its neighbours too).
/// - A5 at 1.6: −0.08559 / −0.08599 / −0.08599 → −0.08599.
/// - A6 at 2.0: +0.20152 / +0.20152 / −0.20152 → **−0.20152**, against two: every other A6
///   is negative (−0.16 to −0.22), and with +0.20152 R_T/Δ of an ordinary hull jumps by
///   0.4·XZ (+0.03, a third of its value) between F∇ = 1.9 and 2.0 while every other step is
///   smooth (see the continuity test); \[HF\] and \[VB\] plausibly share one printed source with a
///   lost minus sign, \[C3\] cites the report's Table VI directly.
/// - A7 at 2.0: 0.04655 / 0.04645 / 0.04645 → 0.04645.
/// - A8 at 1.5: 0.58320 / 0.58230 / 0.58230 → 0.58230.
/// - A8 at 1.6: 0.52049 / 0.52049 / 0.52349 → 0.52049.
/// - A15 at 1.6: 0.07336 / 0.07366 / 0.07366 → 0.07366.
/// - A15 at 2.0: 0.01769 / 0.19769 / 0.19769 → 0.19769.
/// - A24 at 1.0: +0.02971 / −0.02971 / +0.02971 → +0.02971.
///
/// \[VB\] carries one more digit for A18 (−1.40962 …); \[HF\] rounds it to −1.4096 ….
#[rustfmt::skip]
pub const COEFFICIENTS: [[f64; 11]; 14] = [
    // A1 (constant)
    [0.06473, 0.10776, 0.09483, 0.03475, 0.03013, 0.03163, 0.03194, 0.04343, 0.05036, 0.05612, 0.05967],
    // A2 · X
    [-0.48680, -0.88787, -0.63720, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    // A4 · U
    [-0.01030, -0.01634, -0.01540, -0.00978, -0.00664, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    // A5 · W
    [-0.06490, -0.13444, -0.13580, -0.05097, -0.05540, -0.10543, -0.08599, -0.13289, -0.15597, -0.18661, -0.19758],
    // A6 · X Z
    [0.0, 0.0, -0.16046, -0.21880, -0.19359, -0.20540, -0.19442, -0.18062, -0.17813, -0.18288, -0.20152],
    // A7 · X U
    [0.10628, 0.18186, 0.16803, 0.10434, 0.09612, 0.06007, 0.06191, 0.05487, 0.05099, 0.04744, 0.04645],
    // A8 · X W
    [0.97310, 1.83080, 1.55972, 0.43510, 0.51820, 0.58230, 0.52049, 0.78195, 0.92859, 1.18569, 1.30026],
    // A9 · Z U
    [-0.00272, -0.00389, -0.00309, -0.00198, -0.00215, -0.00372, -0.00360, -0.00332, -0.00308, -0.00244, -0.00212],
    // A10 · Z W
    [0.01089, 0.01467, 0.03481, 0.04113, 0.03901, 0.04794, 0.04436, 0.04187, 0.04111, 0.04124, 0.04343],
    // A15 · W²
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.08317, 0.07366, 0.12147, 0.14928, 0.18090, 0.19769],
    // A18 · X W²
    [-1.40962, -2.46696, -2.15556, -0.92663, -0.95276, -0.70895, -0.72057, -0.95929, -1.12178, -1.38644, -1.55127],
    // A19 · Z X²
    [0.29136, 0.47305, 1.02992, 1.06392, 0.97757, 1.19737, 1.18119, 1.01562, 0.93144, 0.78414, 0.78282],
    // A24 · U W²
    [0.02971, 0.05877, 0.05198, 0.02209, 0.02413, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    // A27 · W U²
    [-0.00150, -0.00356, -0.00303, -0.00105, -0.00140, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
];

/// The four hull parameters of the regression, all dimensionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullParameters {
    /// X = ∇^(1/3)/L, the inverse slenderness.
    pub x: f64,
    /// Z = ∇/B³, the beam loading (B the maximum chine beam).
    pub z: f64,
    /// U = √(2 i_E), i_E the half angle of entrance in degrees.
    pub u: f64,
    /// W = A_T/A_X, the transom area ratio, in [0, 1].
    pub w: f64,
}

impl HullParameters {
    /// The fourteen term values, in the row order of [`COEFFICIENTS`].
    #[inline]
    pub fn terms(&self) -> [f64; 14] {
        let HullParameters { x, z, u, w } = *self;
        [
            1.0,
            x,
            u,
            w,
            x * z,
            x * u,
            x * w,
            z * u,
            z * w,
            w * w,
            x * w * w,
            z * x * x,
            u * w * w,
            w * u * u,
        ]
    }
}

/// R_T/Δ of the 100,000-lb reference ship at tabulated speed `node` (index into
/// [`FN_VOL_NODES`], 0–10).
#[inline]
pub fn r_over_w_at_node(node: usize, p: &HullParameters) -> f64 {
    p.terms()
        .iter()
        .zip(COEFFICIENTS.iter())
        .map(|(t, row)| t * row[node])
        .sum()
}

/// R_T/Δ of the geometrically similar 100,000-lb ship (no correlation allowance) at volumetric
/// Froude number `fn_vol`, linearly interpolated between the tabulated speeds.
///
/// Errors when `fn_vol` is outside [1.0, 2.0] (field `fn_vol`) or not finite.
pub fn r_over_w_reference(fn_vol: f64, p: &HullParameters) -> Result<f64> {
    let f = check_fn_vol(fn_vol)?;
    let s = (f - FN_VOL_MIN) / 0.1;
    let i = (s.floor() as usize).min(FN_VOL_NODES.len() - 2);
    let t = (s - i as f64).clamp(0.0, 1.0);
    let a = r_over_w_at_node(i, p);
    let b = r_over_w_at_node(i + 1, p);
    Ok(a + (b - a) * t)
}

/// Accept F∇ in [1, 2], forgiving only round-off at the ends (1e-9 relative).
fn check_fn_vol(fn_vol: f64) -> Result<f64> {
    const SLACK: f64 = 1e-9;
    if !(fn_vol.is_finite() && (FN_VOL_MIN * (1.0 - SLACK)..=FN_VOL_MAX * (1.0 + SLACK)).contains(&fn_vol)) {
        return Err(WiseError::invalid(
            "fn_vol",
            fn_vol,
            "volumetric Froude number V/√(g∇^(1/3)) in [1.0, 2.0], the range of the Mercier & Savitsky (1973) regression",
        ));
    }
    Ok(fn_vol.clamp(FN_VOL_MIN, FN_VOL_MAX))
}

/// Inputs of one pre-planing resistance evaluation, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreplaningInput {
    /// The hull at rest: ∇ > 0, L > 0, B > 0, 0 ≤ A_T ≤ A_X, A_X > 0, i_E in (0, 90) deg, and
    /// S > 0 (for the friction scale correction only).
    pub hull: PreplaningHull,
    /// Speed V, m/s, ≥ 0 (the regression needs F∇ in [1, 2]).
    pub speed: f64,
    /// Gravity g, m/s², > 0.
    pub g: f64,
    /// Water density ρ, kg/m³, > 0.
    pub rho: f64,
    /// Kinematic viscosity ν, m²/s, > 0.
    pub nu: f64,
    /// Correlation (roughness) allowance C_A added to the craft's C_F, ≥ 0; 0 is the
    /// regression's own basis.
    pub correlation_allowance: f64,
}

/// Result of [`mercier_savitsky`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreplaningResistance {
    /// Total resistance R_T, N.
    pub resistance: f64,
    /// R_T/W of the craft itself (W = ρ g ∇), after the friction scale correction.
    pub r_over_w: f64,
    /// R_T/Δ of the geometrically similar 100,000-lb ship, the regression's raw output.
    pub r_over_w_reference: f64,
    /// Volumetric Froude number F∇ = V/√(g ∇^(1/3)).
    pub fn_vol: f64,
    /// The regression's hull parameters.
    pub params: HullParameters,
    /// Reynolds number of the craft, V L/ν.
    pub reynolds: f64,
    /// Reynolds number of the 100,000-lb ship at the same F∇.
    pub reynolds_reference: f64,
    /// ITTC-1957 C_F of the craft (without C_A).
    pub cf: f64,
    /// ITTC-1957 C_F of the 100,000-lb ship.
    pub cf_reference: f64,
}

fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(WiseError::invalid(field, v, "a finite value > 0"))
    }
}

impl PreplaningHull {
    /// The regression's hull parameters, checked for definitional limits.
    pub fn parameters(&self) -> Result<HullParameters> {
        let vol = positive("volume", self.volume)?;
        let l = positive("length_wl", self.length_wl)?;
        let b = positive("beam", self.beam)?;
        let ax = positive("max_section_area", self.max_section_area)?;
        let at = self.transom_area;
        if !(at.is_finite() && (0.0..=ax).contains(&at)) {
            return Err(WiseError::invalid(
                "transom_area",
                at,
                format!("0 ≤ A_T ≤ A_X = {ax} m² (W = A_T/A_X in [0, 1])"),
            ));
        }
        let ie = self.half_entrance_deg;
        if !(ie.is_finite() && ie > 0.0 && ie < 90.0) {
            return Err(WiseError::invalid("half_entrance_deg", ie, "an angle in (0, 90) deg"));
        }
        Ok(HullParameters {
            x: vol.cbrt() / l,
            z: vol / (b * b * b),
            u: (2.0 * ie).sqrt(),
            w: at / ax,
        })
    }
}

/// Mercier & Savitsky (1973) pre-planing resistance of a transom-stern craft.
///
/// Errors name the offending input: `fn_vol` outside [1.0, 2.0] (the regression's range), or
/// a non-physical hull, water or speed value (see [`PreplaningInput`]).
pub fn mercier_savitsky(input: &PreplaningInput) -> Result<PreplaningResistance> {
    let hull = &input.hull;
    let params = hull.parameters()?;
    let g = positive("g", input.g)?;
    let rho = positive("rho", input.rho)?;
    let nu = positive("nu", input.nu)?;
    let s = positive("wetted_area", hull.wetted_area)?;
    let ca = input.correlation_allowance;
    if !(ca.is_finite() && ca >= 0.0) {
        return Err(WiseError::invalid("correlation_allowance", ca, "a finite value ≥ 0"));
    }
    let v = input.speed;
    if !(v.is_finite() && v >= 0.0) {
        return Err(WiseError::invalid("speed", v, "a finite speed ≥ 0 m/s"));
    }
    let vol13 = hull.volume.cbrt();
    let fn_vol = v / (g * vol13).sqrt();
    let rw_ref = r_over_w_reference(fn_vol, &params)?;

    // Friction scale correction (ITTC two-dimensional): same F∇, same S/∇^(2/3) and L/∇^(1/3).
    let slenderness = hull.length_wl / vol13; // L/∇^(1/3) = 1/X
    let reynolds = v * hull.length_wl / nu;
    let ref13 = REFERENCE_VOLUME.cbrt();
    let v_ref = fn_vol * (REFERENCE_GRAVITY * ref13).sqrt();
    let reynolds_reference = v_ref * slenderness * ref13 / REFERENCE_VISCOSITY;
    let cf = ittc57_cf(reynolds);
    let cf_reference = ittc57_cf(reynolds_reference);
    let s_ratio = s / (vol13 * vol13);
    let r_over_w = rw_ref + (cf + ca - cf_reference) * 0.5 * s_ratio * fn_vol * fn_vol;
    Ok(PreplaningResistance {
        resistance: r_over_w * rho * g * hull.volume,
        r_over_w,
        r_over_w_reference: rw_ref,
        fn_vol,
        params,
        reynolds,
        reynolds_reference,
        cf,
        cf_reference,
    })
}

/// The hull quantities of the regression for one craft at rest, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreplaningHull {
    /// Displaced volume ∇, m³.
    pub volume: f64,
    /// Waterline length L along the water surface, m.
    pub length_wl: f64,
    /// Maximum chine beam B, m.
    pub beam: f64,
    /// Immersed transom area A_T, m².
    pub transom_area: f64,
    /// Maximum immersed section area A_X, m².
    pub max_section_area: f64,
    /// Half angle of entrance of the waterline i_E, deg.
    pub half_entrance_deg: f64,
    /// Wetted surface S, m².
    pub wetted_area: f64,
}

impl PreplaningHull {
    /// The evaluation input at `speed` (m/s) in `env`, with correlation allowance `ca`.
    pub fn input(&self, speed: f64, env: &Environment, ca: f64) -> PreplaningInput {
        PreplaningInput {
            hull: *self,
            speed,
            g: env.gravity,
            rho: env.water_density,
            nu: env.water_viscosity,
            correlation_allowance: ca,
        }
    }

    /// Speed coefficient C_v = V/√(g b) at which F∇ = `fn_vol` (b the chine beam).
    pub fn cv_at_fn_vol(&self, fn_vol: f64) -> f64 {
        fn_vol * (self.volume.cbrt() / self.beam).sqrt()
    }
}

/// Immersion of one section at body station `x` under the water plane of (h, θ).
fn section_at(hull: &HullGeometry, part: HullPart, x: f64, h: f64, s: f64, c: f64) -> (f64, f64) {
    let zw = (h + x * s) / c; // the water plane h + x sinθ − z cosθ = 0, as in `integrate_part`
    let si = hull.section(x, part).immerse(zw);
    (si.area, 0.5 * si.waterline_beam)
}

/// The immersed interval [a, b] of body x of one part, ends refined by bisection on
/// "section area > 0"; None when the part is dry.
fn immersed_interval(hull: &HullGeometry, part: HullPart, h: f64, s: f64, c: f64, n: usize) -> Option<(f64, f64)> {
    let (x0, x1) = hull.extent(part);
    let dx = (x1 - x0) / n as f64;
    let wet = |x: f64| section_at(hull, part, x, h, s, c).0 > 0.0;
    let idx: Vec<usize> = (0..=n).filter(|&i| wet(x0 + dx * i as f64)).collect();
    let (&first, &last) = (idx.first()?, idx.last()?);
    let refine = |mut dry: f64, mut wetx: f64| {
        for _ in 0..60 {
            let m = 0.5 * (dry + wetx);
            if wet(m) {
                wetx = m;
            } else {
                dry = m;
            }
        }
        wetx
    };
    let a = if first == 0 {
        x0
    } else {
        refine(x0 + dx * (first - 1) as f64, x0 + dx * first as f64)
    };
    let b = if last == n {
        x1
    } else {
        refine(x0 + dx * (last + 1) as f64, x0 + dx * last as f64)
    };
    Some((a, b))
}

/// The regression's hull quantities of `craft` at its static float (the sea-water float the
/// craft was built with): volume and wetted surface by the hull's section integration;
/// waterline ends by bisection; A_X the largest immersed section of a fine sampling
/// (8 × `sections` stations a part); A_T the immersed section at the stern; i_E the angle
/// of the chord of the waterline's entrance, from its forward end to the first station
/// where it reaches its full half-breadth. That is the tangent at the bow for a
/// straight-sided entrance (the vee forebody's, where the half-breadth grows as the keel
/// depth over tan β) and, like Holtrop's i_E, it ignores the local shape at the stem (here
/// the elliptic closing of the planform); a convex or hollow entrance is averaged.
pub fn hull_at_static_float(craft: &Craft) -> Result<PreplaningHull> {
    let hull = &craft.hull;
    let (h, theta) = (craft.static_float.height, craft.static_float.pitch);
    let (s, c) = theta.sin_cos();
    let n = craft.config.hull.sections.max(2);
    let fore = integrate_part(hull, HullPart::Forebody, h, theta, n);
    let aft = integrate_part(hull, HullPart::Afterbody, h, theta, n);
    let volume = fore.volume + aft.volume;
    let wetted_area = fore.wetted_area + aft.wetted_area;
    let fine = 8 * n;
    let fi = immersed_interval(hull, HullPart::Forebody, h, s, c, fine);
    let ai = immersed_interval(hull, HullPart::Afterbody, h, s, c, fine);
    let (x_aft, x_fwd, fwd_part) = match (ai, fi) {
        (Some((a0, _)), Some((_, f1))) => (a0, f1, HullPart::Forebody),
        (Some((a0, a1)), None) => (a0, a1, HullPart::Afterbody),
        (None, Some((f0, f1))) => (f0, f1, HullPart::Forebody),
        (None, None) => return Err(WiseError::argument("craft", "the hull is dry at its static float")),
    };
    let length_wl = (x_fwd - x_aft) / c;
    let mut max_section_area: f64 = 0.0;
    for part in [HullPart::Afterbody, HullPart::Forebody] {
        let (x0, x1) = hull.extent(part);
        for i in 0..=fine {
            let x = x0 + (x1 - x0) * i as f64 / fine as f64;
            max_section_area = max_section_area.max(section_at(hull, part, x, h, s, c).0);
        }
    }
    let transom_area = section_at(hull, HullPart::Afterbody, hull.stern_x, h, s, c).0;
    // Entrance: from the forward end of the waterline aft to the first station where the
    // waterline reaches its full half-breadth.
    let mut y_max: f64 = 0.0;
    for part in [HullPart::Afterbody, HullPart::Forebody] {
        let (x0, x1) = hull.extent(part);
        for i in 0..=fine {
            let x = x0 + (x1 - x0) * i as f64 / fine as f64;
            y_max = y_max.max(section_at(hull, part, x, h, s, c).1);
        }
    }
    let (part_start, _) = hull.extent(fwd_part);
    let mut entrance = (part_start, section_at(hull, fwd_part, part_start, h, s, c).1);
    for i in 1..=fine {
        let x = x_fwd - (x_fwd - part_start) * i as f64 / fine as f64;
        let y = section_at(hull, fwd_part, x, h, s, c).1;
        if y >= y_max * (1.0 - 1e-9) {
            entrance = (x, y);
            break;
        }
    }
    let (x_e, y_e) = entrance;
    if !(x_fwd > x_e && y_e > 0.0) {
        return Err(WiseError::argument(
            "craft",
            "no waterline entrance at the static float",
        ));
    }
    let half_entrance_deg = (y_e * c / (x_fwd - x_e)).atan().to_degrees();
    Ok(PreplaningHull {
        volume,
        length_wl,
        beam: hull.beam,
        transom_area,
        max_section_area,
        half_entrance_deg,
        wetted_area,
    })
}

/// One point of the pre-planing resistance against the speed coefficient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumpPoint {
    /// Speed coefficient C_v = V/√(g b).
    pub cv: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// The full evaluation.
    pub result: PreplaningResistance,
}

/// R/W against C_v for `hull` over the whole range of the regression: `n` ≥ 2 points evenly
/// spaced in C_v from F∇ = 1.0 to F∇ = 2.0, in `env`, with correlation allowance `ca`.
pub fn hump_curve(hull: &PreplaningHull, env: &Environment, ca: f64, n: usize) -> Result<Vec<HumpPoint>> {
    let n = n.max(2);
    let g = positive("gravity", env.gravity)?;
    let (cv0, cv1) = (hull.cv_at_fn_vol(FN_VOL_MIN), hull.cv_at_fn_vol(FN_VOL_MAX));
    (0..n)
        .map(|k| {
            let cv = cv0 + (cv1 - cv0) * k as f64 / (n - 1) as f64;
            let speed = cv * (g * hull.beam).sqrt();
            let result = mercier_savitsky(&hull.input(speed, env, ca))?;
            Ok(HumpPoint { cv, speed, result })
        })
        .collect()
}

/// [`hump_curve`] for `craft` at its static float, with the craft's own roughness
/// allowance as C_A (the allowance its simulated friction uses).
pub fn craft_hump_curve(craft: &Craft, env: &Environment, n: usize) -> Result<(PreplaningHull, Vec<HumpPoint>)> {
    let hull = hull_at_static_float(craft)?;
    let curve = hump_curve(&hull, env, craft.config.hull.roughness_allowance, n)?;
    Ok((hull, curve))
}

/// Nodes of [`ResiduaryResistance`] in F∇ over the regression's range.
pub const RESIDUARY_NODES: usize = 21;

/// The residuary (wave-making) part of the hull's pre-planing resistance over weight, R_R/W,
/// against F∇, from the regression at the static float: its reference ship's R/W less that
/// ship's ITTC-57 friction, ½ (S/∇^{2/3}) F∇² C_F,ref (\[MS73\]'s own split; at equal F∇ and
/// form R_R/W is the same at any size). The planing method adds it to its Schoenherr friction
/// on the displacement share of the hull ([`super::hydro_forces`]), so that the hump comes from
/// the hull's resistance before Savitsky's planing takes over.
///
/// Outside the regression's range it is continued, as an assumption of this crate: below
/// F∇ = 1 as (F∇)⁴ from its value at 1 (wave resistance dies away quickly at low speed), above
/// F∇ = 2 held at its value at 2 until the planing model's weight takes the forebody over.
#[derive(Debug, Clone, PartialEq)]
pub struct ResiduaryResistance {
    /// R_R/W at F∇ = 1 + k/(RESIDUARY_NODES − 1), k = 0…
    over_weight: [f64; RESIDUARY_NODES],
    /// ∇^{1/3} at the static float, m.
    volume_cbrt: f64,
    /// ∇ at the static float, m³.
    volume: f64,
}

impl ResiduaryResistance {
    /// For `craft` at its static float; an error if its hull is outside the regression's
    /// parameter range.
    pub fn for_craft(craft: &Craft) -> Result<Self> {
        let hull = hull_at_static_float(craft)?;
        let params = hull.parameters()?;
        let vol13 = hull.volume.cbrt();
        let s_ratio = hull.wetted_area / (vol13 * vol13);
        let mut over_weight = [0.0; RESIDUARY_NODES];
        for (k, rr) in over_weight.iter_mut().enumerate() {
            let f = FN_VOL_MIN + (FN_VOL_MAX - FN_VOL_MIN) * k as f64 / (RESIDUARY_NODES - 1) as f64;
            let rw = r_over_w_reference(f, &params)?;
            let v_ref = f * (REFERENCE_GRAVITY * REFERENCE_VOLUME.cbrt()).sqrt();
            let re = v_ref * (hull.length_wl / vol13) * REFERENCE_VOLUME.cbrt() / REFERENCE_VISCOSITY;
            *rr = (rw - 0.5 * s_ratio * f * f * ittc57_cf(re)).max(0.0);
        }
        Ok(ResiduaryResistance {
            over_weight,
            volume_cbrt: vol13,
            volume: hull.volume,
        })
    }

    /// R_R/W at volumetric Froude number `fn_vol` (≥ 0), continued as the type's docs say.
    #[inline]
    pub fn over_weight(&self, fn_vol: f64) -> f64 {
        let f = fn_vol.max(0.0);
        if f < FN_VOL_MIN {
            let r = f / FN_VOL_MIN;
            return self.over_weight[0] * (r * r) * (r * r);
        }
        let s = ((f - FN_VOL_MIN) / (FN_VOL_MAX - FN_VOL_MIN) * (RESIDUARY_NODES - 1) as f64)
            .min((RESIDUARY_NODES - 1) as f64);
        let i = (s as usize).min(RESIDUARY_NODES - 2);
        let t = s - i as f64;
        self.over_weight[i] * (1.0 - t) + self.over_weight[i + 1] * t
    }

    /// The residuary resistance, N, at speed `speed` (m/s) through water of density `rho` under
    /// gravity `g`, scaled by the share of the static float's volume still immersed,
    /// `displaced_volume`/∇ (≤ 1), as the hull rises out of the water.
    #[inline]
    pub fn force(&self, speed: f64, displaced_volume: f64, rho: f64, g: f64) -> f64 {
        if speed <= 0.0 || displaced_volume <= 0.0 || g <= 0.0 {
            return 0.0;
        }
        let fn_vol = speed / (g * self.volume_cbrt).sqrt();
        let share = (displaced_volume / self.volume).min(1.0);
        self.over_weight(fn_vol) * rho * g * self.volume * share
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_ship_constants() {
        // 1562.5 ft³ = 44.245 m³; 1.2817e-5 ft²/s = 1.1907e-6 m²/s.
        assert!((REFERENCE_VOLUME - 44.2451).abs() < 1e-3, "{REFERENCE_VOLUME}");
        assert!(
            (REFERENCE_VISCOSITY - 1.19073e-6).abs() < 1e-10,
            "{REFERENCE_VISCOSITY}"
        );
    }

    #[test]
    fn interpolation_is_exact_at_the_nodes() {
        let p = HullParameters {
            x: 0.16,
            z: 0.5,
            u: 30f64.sqrt(),
            w: 0.6,
        };
        for (j, &f) in FN_VOL_NODES.iter().enumerate() {
            let a = r_over_w_reference(f, &p).unwrap();
            assert!((a - r_over_w_at_node(j, &p)).abs() < 1e-12, "node {j}");
        }
    }
}

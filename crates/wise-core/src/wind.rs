//! The air a craft flies through near the sea: a mean wind with its surface profile, Dryden
//! turbulence and discrete 1-cosine gusts.
//!
//! Axes: x forward along the track, z **up** (Earth axes). A gust `(u_g, w_g)` is the air's
//! own velocity, m/s: `u_g` along +x (a tail-wind gust when positive), `w_g` upwards.
//!
//! **Mean wind** (MIL-F-8785C §3.7, the low-altitude wind-speed profile): the
//! logarithmic profile `U(h) = W₂₀ ln(h/z₀)/ln(h₂₀/z₀)`, h₂₀ = 20 ft = 6.096 m, with the
//! specification's roughness z₀ = 0.15 ft (0.0457 m) for Category C (terminal) flight phases,
//! the default here: a WiSE craft is always within a few metres of the surface. Open sea is
//! smoother (z₀ ≈ 10⁻⁴–10⁻² m, DNV-RP-C205 §2.3.2); z₀ is a parameter. The specification
//! states the law for 3 ft < h < 1000 ft; below 3 ft the same surface-layer law is continued
//! down to U(z₀) = 0, and U = 0 for h ≤ z₀.
//!
//! **Dryden turbulence**, low altitude (MIL-F-8785C §3.7, Dryden form; MIL-HDBK-1797, its
//! vertical filter with √3; h in ft, floored at 10 ft, at most 1000 ft):
//!
//! ```text
//! L_w = h,  L_u = h / (0.177 + 0.000823 h)^1.2                         (ft)
//! σ_w = 0.1 W₂₀,  σ_u = σ_w / (0.177 + 0.000823 h)^0.4
//! Φ_u(Ω) = σ_u² (2 L_u/π) / (1 + (L_u Ω)²)
//! Φ_w(Ω) = σ_w² (L_w/π) (1 + 3 (L_w Ω)²) / (1 + (L_w Ω)²)²            (one-sided, Ω rad/m)
//! H_u(s) = σ_u √(2L_u/(πV)) / (1 + L_u s/V)
//! H_w(s) = σ_w √(L_w/(πV)) (1 + √3 L_w s/V) / (1 + L_w s/V)²
//! ```
//!
//! with W₂₀ the wind at 20 ft: 15 kt light, 30 kt moderate, 45 kt severe (MIL-F-8785C
//! §3.7, low-altitude intensities). Each ∫₀^∞ Φ dΩ = σ².
//!
//! **Discretisation: exact** (the zero-order hold of the state-space form, with the noise
//! integrated over the step). The filters are written in state space over distance ξ
//! (Taylor's frozen field: ξ = V t, the form MIL-F-8785C states the spectra in), driven by
//! white noise of one-sided spectral density 1 per rad/m (autocorrelation π δ(Δξ)). Over a
//! step Δξ = V Δt the state moves as `x ← Φ x + q`, `Φ = e^{AΔξ}`, `q ~ N(0, Q)`,
//! `Q = π ∫₀^{Δξ} e^{As} B Bᵀ e^{Aᵀs} ds` (Van Loan 1978, IEEE Trans. Autom. Control
//! 23(3)), both in closed form (below). This samples the continuous process exactly: the
//! samples have its autocovariance at every lag whatever the step, with no stability limit
//! and no frequency warping; all a record cannot hold is the spectrum above the Nyquist
//! frequency π/Δt, which is why the step is still kept well below L_w/V. Tustin (bilinear)
//! would warp the frequency axis and need the white-noise variance matched to the step; a
//! held noise input of variance 1/Δξ would be right only to first order in Δξ. The initial
//! state is drawn from the stationary distribution, so a record is stationary from its
//! first sample.
//!
//! **Random stream.** Each step draws three standard normals from the caller's generator
//! (the craft's own stream, [`crate::batch::craft_rng`]) in the order u, w₁, w₂; a reset
//! draws three more, in the same order.
//!
//! **Discrete gusts** (MIL-F-8785C §3.7, the discrete gust model):
//! `v(x) = (v_m/2)(1 − cos(π x/d_m))` for 0 ≤ x ≤ d_m, 0 before, `v_m` after (the gust builds
//! up over d_m and holds). The same shape returning to 0 over 2 d_m (the "1-cos" gust of
//! CS-25.341 with gradient distance H = d_m) is [`OneMinusCosine::hold`]` = false`.

use std::f64::consts::PI;

use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::error::{Result, WiseError};

/// One foot, m (exact, international foot).
pub const FOOT: f64 = 0.3048;
/// One knot, m/s (exact: 1852 m per hour).
pub const KNOT: f64 = 1852.0 / 3600.0;
/// Reference height of W₂₀, m (20 ft).
pub const H20: f64 = 20.0 * FOOT;
/// Lowest height of the Dryden low-altitude model, m (10 ft; lower heights use it).
pub const DRYDEN_FLOOR: f64 = 10.0 * FOOT;
/// Highest height of the Dryden low-altitude model, m (1000 ft).
pub const DRYDEN_CEILING: f64 = 1000.0 * FOOT;
/// Roughness length of MIL-F-8785C for Category C flight phases, m (0.15 ft).
pub const Z0_CATEGORY_C: f64 = 0.15 * FOOT;

/// The turbulence intensities of MIL-F-8785C by W₂₀.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// W₂₀ = 15 kt.
    Light,
    /// W₂₀ = 30 kt.
    Moderate,
    /// W₂₀ = 45 kt.
    Severe,
}

impl Severity {
    /// Its wind at 20 ft, m/s (MIL-F-8785C §3.7: 15, 30, 45 kt).
    pub fn w20(self) -> f64 {
        KNOT * match self {
            Severity::Light => 15.0,
            Severity::Moderate => 30.0,
            Severity::Severe => 45.0,
        }
    }

    /// Parse `"light"`, `"moderate"` or `"severe"`.
    pub fn parse(name: &str) -> Option<Severity> {
        match name {
            "light" => Some(Severity::Light),
            "moderate" => Some(Severity::Moderate),
            "severe" => Some(Severity::Severe),
            _ => None,
        }
    }
}

fn finite(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(WiseError::argument(name, format!("must be finite, got {v}")))
    }
}

fn positive(name: &str, v: f64) -> Result<f64> {
    if finite(name, v)? > 0.0 {
        Ok(v)
    } else {
        Err(WiseError::argument(name, format!("must be > 0, got {v}")))
    }
}

/// The logarithmic mean-wind profile of MIL-F-8785C (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogProfile {
    /// Wind speed at 20 ft (6.096 m), m/s, ≥ 0.
    pub w20: f64,
    /// Roughness length z₀, m, in (0, 6.096). Default [`Z0_CATEGORY_C`].
    pub z0: f64,
}

impl LogProfile {
    /// A profile with W₂₀ `w20` m/s and roughness `z0` m, checked.
    pub fn new(w20: f64, z0: f64) -> Result<LogProfile> {
        if finite("w20", w20)? < 0.0 {
            return Err(WiseError::argument("w20", format!("must be ≥ 0, got {w20}")));
        }
        if positive("z0", z0)? >= H20 {
            return Err(WiseError::argument(
                "z0",
                format!("must be below 20 ft (6.096 m), got {z0}"),
            ));
        }
        Ok(LogProfile { w20, z0 })
    }

    /// Mean wind speed at height `h` m above the mean surface, m/s; 0 at and below z₀.
    pub fn speed(&self, h: f64) -> f64 {
        if h <= self.z0 {
            return 0.0;
        }
        // MIL-F-8785C §3.7 (wind speed below 1000 ft): u = W₂₀ ln(h/z₀) / ln(20 ft/z₀).
        self.w20 * (h / self.z0).ln() / (H20 / self.z0).ln()
    }
}

/// The Dryden intensities and scale lengths at one height (MIL-F-8785C low altitude).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DrydenScales {
    /// Longitudinal intensity σ_u, m/s.
    pub sigma_u: f64,
    /// Vertical intensity σ_w, m/s.
    pub sigma_w: f64,
    /// Longitudinal scale length L_u, m.
    pub length_u: f64,
    /// Vertical scale length L_w, m.
    pub length_w: f64,
}

impl DrydenScales {
    /// The low-altitude scales for W₂₀ `w20` m/s (≥ 0) at height `height` m (> 0, at most
    /// [`DRYDEN_CEILING`]; below [`DRYDEN_FLOOR`] the 10 ft values).
    pub fn low_altitude(w20: f64, height: f64) -> Result<DrydenScales> {
        if finite("w20", w20)? < 0.0 {
            return Err(WiseError::argument("w20", format!("must be ≥ 0, got {w20}")));
        }
        if positive("height", height)? > DRYDEN_CEILING {
            return Err(WiseError::argument(
                "height",
                format!("must be at most 1000 ft (304.8 m), the top of the low-altitude model, got {height}"),
            ));
        }
        // MIL-F-8785C §3.7 (low altitude): h in ft, floored at 10 ft.
        let h = (height / FOOT).max(10.0);
        let base = 0.177 + 0.000823 * h;
        // MIL-F-8785C: σ_w = 0.1 W₂₀, σ_u = σ_w/(0.177 + 0.000823 h)^0.4.
        let sigma_w = 0.1 * w20;
        let sigma_u = sigma_w / base.powf(0.4);
        // MIL-F-8785C: L_w = h, L_u = h/(0.177 + 0.000823 h)^1.2 (ft).
        Ok(DrydenScales {
            sigma_u,
            sigma_w,
            length_u: h / base.powf(1.2) * FOOT,
            length_w: h * FOOT,
        })
    }

    /// The Dryden spectra (Φ_u, Φ_w) at temporal frequency `omega` rad/s for airspeed
    /// `speed` m/s: one-sided, (m/s)² per rad/s, `Φ(ω) = Φ(Ω = ω/V)/V`.
    pub fn psd(&self, omega: f64, speed: f64) -> (f64, f64) {
        let big_omega = omega / speed;
        let (lu, lw) = (self.length_u, self.length_w);
        // MIL-F-8785C: Φ_u(Ω) = σ_u² (2L_u/π) / (1 + (L_u Ω)²).
        let xu = lu * big_omega;
        let phi_u = self.sigma_u * self.sigma_u * 2.0 * lu / PI / (1.0 + xu * xu);
        // MIL-F-8785C: Φ_w(Ω) = σ_w² (L_w/π) (1 + 3(L_w Ω)²) / (1 + (L_w Ω)²)².
        let xw = lw * big_omega;
        let den = 1.0 + xw * xw;
        let phi_w = self.sigma_w * self.sigma_w * lw / PI * (1.0 + 3.0 * xw * xw) / (den * den);
        (phi_u / speed, phi_w / speed)
    }
}

/// Dryden turbulence along a track: the two forming filters in state space, stepped exactly
/// (see the module docs).
///
/// States, in the spatial form with λ = 1/L_w: `x_u` the u gust itself; `(x₁, x₂)` with
/// `x₂' = −λ x₂ + n`, `x₁' = −λ x₁ + x₂` (′ = d/dξ, n the white noise), so that
/// `w_g = c₁ x₁ + c₂ x₂`, `c₁ = K λ² (1 − √3)`, `c₂ = √3 K λ`, `K = σ_w √(L_w/π)`, realises
/// `K (1 + √3 L_w p)/(1 + L_w p)²` (p the spatial Laplace variable; p = s/V gives H_w).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dryden {
    scales: DrydenScales,
    /// Distance flown per step, m.
    step: f64,
    /// u: transition e^{−Δξ/L_u} and innovation standard deviation σ_u √(1 − e^{−2Δξ/L_u}).
    phi_u: f64,
    noise_u: f64,
    /// w: transition e^{−λΔξ}[[1, Δξ], [0, 1]] and the Cholesky factor of Q.
    phi_w: [[f64; 2]; 2],
    chol_w: [[f64; 2]; 2],
    /// Cholesky factor of the stationary covariance of (x₁, x₂).
    chol_stationary: [[f64; 2]; 2],
    /// Output row (c₁, c₂).
    c_w: [f64; 2],
    x_u: f64,
    x_w: [f64; 2],
}

/// `1 − e^{−x}(1 + x)` for x ≥ 0, by its series where the closed form cancels.
fn f1(x: f64) -> f64 {
    if x < 0.1 {
        // Σ_{m≥2} (−1)^m (m−1) x^m / m!
        let (mut term, mut sum) = (x * x / 2.0, 0.0);
        for m in 2..20 {
            sum += term * (m - 1) as f64;
            term *= -x / (m + 1) as f64;
        }
        sum
    } else {
        1.0 - (-x).exp() * (1.0 + x)
    }
}

/// `2 − e^{−x}(2 + 2x + x²)` for x ≥ 0, by its series where the closed form cancels.
fn f2(x: f64) -> f64 {
    if x < 0.1 {
        // Σ_{m≥3} (−1)^{m+1} (m−1)(m−2) x^m / m!
        let (mut term, mut sum) = (x * x * x / 6.0, 0.0);
        for m in 3..22 {
            sum += term * ((m - 1) * (m - 2)) as f64;
            term *= -x / (m + 1) as f64;
        }
        sum
    } else {
        2.0 - (-x).exp() * (2.0 + x * (2.0 + x))
    }
}

/// Lower Cholesky factor of a symmetric positive (semi-)definite 2×2 matrix.
fn cholesky2(m: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let l11 = m[0][0].max(0.0).sqrt();
    let l21 = if l11 > 0.0 { m[1][0] / l11 } else { 0.0 };
    let l22 = (m[1][1] - l21 * l21).max(0.0).sqrt();
    [[l11, 0.0], [l21, l22]]
}

impl Dryden {
    /// The filters for `scales` flown at airspeed `speed` m/s (> 0) with time step `dt` s
    /// (> 0): Δξ = V Δt. The state starts at zero: call [`Dryden::reset`] to draw it from
    /// the stationary distribution.
    pub fn new(scales: DrydenScales, speed: f64, dt: f64) -> Result<Dryden> {
        positive("speed", speed)?;
        positive("dt", dt)?;
        let step = speed * dt;
        if !step.is_finite() {
            return Err(WiseError::argument(
                "dt",
                format!("speed × dt is not finite ({speed} × {dt})"),
            ));
        }
        let mut d = Dryden {
            scales,
            step,
            phi_u: 0.0,
            noise_u: 0.0,
            phi_w: [[0.0; 2]; 2],
            chol_w: [[0.0; 2]; 2],
            chol_stationary: [[0.0; 2]; 2],
            c_w: [0.0; 2],
            x_u: 0.0,
            x_w: [0.0, 0.0],
        };
        d.discretise();
        Ok(d)
    }

    /// Set the one-step transitions, noise factors and output row for the current scales and
    /// step (the closed forms of the module docs).
    fn discretise(&mut self) {
        let (scales, step) = (self.scales, self.step);
        let (lu, lw) = (scales.length_u, scales.length_w);
        let phi_u = (-step / lu).exp();
        // Exact AR(1) of the first-order filter: var = σ_u² (1 − e^{−2Δξ/L_u}).
        let noise_u = scales.sigma_u * (-(-2.0 * step / lu).exp_m1()).sqrt();
        let lambda = 1.0 / lw;
        let e = (-lambda * step).exp();
        let phi_w = [[e, e * step], [0.0, e]];
        // Q = π ∫₀^Δξ e^{−2λs} [[s², s], [s, 1]] ds, with x = 2λΔξ:
        //   I₀ = (1 − e^{−x})/(2λ), I₁ = (1 − e^{−x}(1 + x))/(4λ²),
        //   I₂ = (2 − e^{−x}(2 + 2x + x²))/(8λ³).
        let x = 2.0 * lambda * step;
        let i0 = -(-x).exp_m1() / (2.0 * lambda);
        let i1 = f1(x) / (4.0 * lambda * lambda);
        let i2 = f2(x) / (8.0 * lambda * lambda * lambda);
        let q = [[PI * i2, PI * i1], [PI * i1, PI * i0]];
        // Stationary P = π [[1/(4λ³), 1/(4λ²)], [1/(4λ²), 1/(2λ)]] (the integrals to ∞).
        let p = [
            [PI / (4.0 * lambda.powi(3)), PI / (4.0 * lambda * lambda)],
            [PI / (4.0 * lambda * lambda), PI / (2.0 * lambda)],
        ];
        let k = scales.sigma_w * (lw / PI).sqrt();
        self.phi_u = phi_u;
        self.noise_u = noise_u;
        self.phi_w = phi_w;
        self.chol_w = cholesky2(q);
        self.chol_stationary = cholesky2(p);
        self.c_w = [k * lambda * lambda * (1.0 - 3f64.sqrt()), 3f64.sqrt() * k * lambda];
    }

    /// Advance over a step of `step` m (> 0) with the scales `scales`, both of which may
    /// differ from the last step's (a craft's airspeed and height change along its track):
    /// the transitions are rebuilt exactly for them when they do, the filter states carry
    /// over. Three normals, as [`Dryden::step`]; returns the new gust.
    pub fn advance<R: Rng + ?Sized>(&mut self, scales: DrydenScales, step: f64, rng: &mut R) -> (f64, f64) {
        if scales != self.scales || step != self.step {
            self.scales = scales;
            self.step = step;
            self.discretise();
        }
        self.step(rng)
    }

    /// The intensities and scale lengths.
    pub fn scales(&self) -> &DrydenScales {
        &self.scales
    }

    /// Distance flown per step, m.
    pub fn step_length(&self) -> f64 {
        self.step
    }

    /// The transition matrix of (x₁, x₂) over one step and the covariance `Q` of its noise
    /// (for the tests' independent check).
    pub fn w_transition(&self) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let l = self.chol_w;
        let q = [
            [l[0][0] * l[0][0], l[0][0] * l[1][0]],
            [l[1][0] * l[0][0], l[1][0] * l[1][0] + l[1][1] * l[1][1]],
        ];
        (self.phi_w, q)
    }

    /// The output row (c₁, c₂) of the w filter.
    pub fn w_output(&self) -> [f64; 2] {
        self.c_w
    }

    /// The current gust (u_g, w_g), m/s.
    pub fn gust(&self) -> (f64, f64) {
        (self.x_u, self.c_w[0] * self.x_w[0] + self.c_w[1] * self.x_w[1])
    }

    /// Draw the state from the stationary distribution (three normals: u, w₁, w₂) and
    /// return the gust.
    pub fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> (f64, f64) {
        let (a, b, c): (f64, f64, f64) = (
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        );
        let l = self.chol_stationary;
        self.x_u = self.scales.sigma_u * a;
        self.x_w = [l[0][0] * b, l[1][0] * b + l[1][1] * c];
        self.gust()
    }

    /// Advance one step Δξ (three normals: u, w₁, w₂) and return the new gust.
    #[inline]
    pub fn step<R: Rng + ?Sized>(&mut self, rng: &mut R) -> (f64, f64) {
        let (a, b, c): (f64, f64, f64) = (
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        );
        self.x_u = self.phi_u * self.x_u + self.noise_u * a;
        let (p, l) = (self.phi_w, self.chol_w);
        let [x1, x2] = self.x_w;
        self.x_w = [
            p[0][0] * x1 + p[0][1] * x2 + l[0][0] * b,
            p[1][1] * x2 + l[1][0] * b + l[1][1] * c,
        ];
        self.gust()
    }
}

/// A discrete 1-cosine gust along the track (MIL-F-8785C §3.7; see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OneMinusCosine {
    /// Peak gust velocity v_m, m/s (any sign).
    pub amplitude: f64,
    /// Gust length d_m, m, > 0: the distance over which it builds up to v_m.
    pub length: f64,
    /// `true` (MIL-F-8785C): v_m is held after d_m; `false`: back to 0 at 2 d_m.
    pub hold: bool,
}

impl OneMinusCosine {
    /// A gust of peak `amplitude` m/s and length `length` m, checked.
    pub fn new(amplitude: f64, length: f64, hold: bool) -> Result<OneMinusCosine> {
        finite("amplitude", amplitude)?;
        positive("length", length)?;
        Ok(OneMinusCosine {
            amplitude,
            length,
            hold,
        })
    }

    /// The gust velocity, m/s, at distance `x` m from its start.
    pub fn at(&self, x: f64) -> f64 {
        let (vm, dm) = (self.amplitude, self.length);
        let end = if self.hold { f64::INFINITY } else { 2.0 * dm };
        if x <= 0.0 || x >= end {
            0.0
        } else if self.hold && x >= dm {
            vm
        } else {
            // MIL-F-8785C §3.7 (discrete gust); CS-25.341(a) for the return to 0:
            // v = (v_m/2)(1 − cos(π x/d_m)).
            0.5 * vm * (1.0 - (PI * x / dm).cos())
        }
    }
}

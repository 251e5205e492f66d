//! Long-crested irregular waves on deep water: the sea surface a craft runs over.
//!
//! Linear (Airy) theory, deep water, waves travelling along ±x only (the craft's plane of
//! motion). Axes of this module: x forward along the track, m; z **up** from the mean water
//! level, m (z ≤ 0 in the water); t in s. These are the Earth axes of the simulator, not the
//! body axes (z down).
//!
//! A realisation is a sum of `N` regular components with random phases (Faltinsen 1990,
//! *Sea loads on ships and offshore structures*, ch. 2, "Irregular waves"):
//!
//! ```text
//! η(x, t) = Σ a_i cos(θ_i),   θ_i = d k_i x − ω_i t + φ_i,   k_i = ω_i² / g
//! ```
//!
//! with `d = +1` for a following sea (waves travel towards +x, as the craft does) and
//! `d = −1` for a head sea (waves travel towards −x, against the craft). Each component's
//! kinematics below the mean surface (Faltinsen 1990, Table 2.1, deep water, z up):
//!
//! ```text
//! u = d ω a e^{kz} cos θ,   w = ω a e^{kz} sin θ,   ∂η/∂x = −d k a sin θ
//! ```
//!
//! **Spectra** (one-sided, ω in rad/s, S in m²·s/rad; DNV-RP-C205 (2010) §3.5.5):
//! - Pierson–Moskowitz: `S_PM(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴)`,
//!   `ω_p = 2π/T_p`;
//! - JONSWAP: `S_J(ω) = A_γ S_PM(ω) γ^exp(−(ω−ω_p)²/(2σ²ω_p²))`,
//!   `A_γ = 1 − 0.287 ln γ`, `σ = 0.07` for ω ≤ ω_p and `0.09` above, γ = 3.3 standard.
//!   The normalising factor `A_γ` holds `m₀ = H_s²/16` within 2 % for 1 ≤ γ ≤ 7 (checked in
//!   `tests/sea_wind.rs`); at γ = 10 it is 7 % low, so γ is limited to [1, 7]
//!   (DNV-RP-C205 §3.5.5.5 itself gives γ between 1 and 5).
//! - Regular: one component, `a = H/2` (here `hs` is the wave height H, `tp` its period).
//!
//! **Discretisation.** `N` equal bins over [`BAND`] = [0.5 ω_p, 4 ω_p]. Of a PM spectrum the
//! band holds all but `1 − exp(−(5/4)/4⁴) = 0.49 %` of m₀ (its cumulative is
//! `(H_s²/16) exp(−(5/4)(ω_p/ω)⁴)`, so below 0.5 ω_p lies `e⁻²⁰` of it): H_s comes out
//! 0.24 % short. A JONSWAP spectrum (γ = 3.3) keeps 99.7 % of its m₀ in the band, and its
//! A_γ puts m₀ 0.24 % above H_s²/16: H_s comes out 0.04 % short. The shortest wave is 1/16
//! of the peak wavelength, finer than any hull section that matters. Each component's
//! frequency is drawn uniformly inside its bin: equally spaced frequencies would repeat the
//! record every 2π/Δω (18 T_p with 64 bins); jittered ones do not. Its amplitude is
//! `a_i = √(2 S(ω_i) Δω)` with `S(ω_i) Δω` taken as the bin's energy `∫_bin S dω`
//! (8-point Gauss–Legendre), so that every realisation carries the band's m₀ exactly;
//! sampling S at the jittered ω_i instead scatters m₀ by 3.3 % (1σ) between seeds with 64
//! bins. Phases are uniform in [0, 2π).
//!
//! **Random stream.** A realisation is drawn from the caller's generator (each craft's own
//! `ChaCha8Rng`, see [`crate::batch::craft_rng`]): for each bin in order of frequency, first
//! the jitter `U[0,1)`, then the phase `2π U[0,1)`: `2N` draws. A regular wave draws its
//! phase only. The component table is built once; evaluations allocate nothing and take
//! their sines and cosines from [`sin_cos`], which gives the same bits on every platform.

use std::f64::consts::TAU;
use std::sync::Arc;

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::error::{Result, WiseError};

/// Default number of components of an irregular sea.
pub const DEFAULT_COMPONENTS: usize = 64;
/// Largest number of components.
pub const MAX_COMPONENTS: usize = 4096;
/// Frequency band of an irregular sea, in units of the peak frequency ω_p (see the module
/// docs for why).
pub const BAND: (f64, f64) = (0.5, 4.0);
/// Standard JONSWAP peak enhancement (DNV-RP-C205 §3.5.5).
pub const DEFAULT_GAMMA: f64 = 3.3;
/// Range of the JONSWAP peak enhancement γ accepted (see the module docs).
pub const GAMMA_RANGE: (f64, f64) = (1.0, 7.0);
/// JONSWAP spectral width below the peak (DNV-RP-C205 §3.5.5).
pub const SIGMA_BELOW: f64 = 0.07;
/// JONSWAP spectral width above the peak (DNV-RP-C205 §3.5.5).
pub const SIGMA_ABOVE: f64 = 0.09;

/// The wave spectrum of a sea.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Spectrum {
    /// Pierson–Moskowitz: a fully developed sea.
    #[serde(rename = "pm")]
    PiersonMoskowitz,
    /// JONSWAP: a fetch-limited sea with peak enhancement `gamma` in [`GAMMA_RANGE`]
    /// (default [`DEFAULT_GAMMA`]).
    Jonswap {
        /// Peak enhancement factor γ, ≥ 1.
        gamma: f64,
    },
    /// One regular (Airy) wave of height `hs` and period `tp`.
    Regular,
}

impl Spectrum {
    /// Its name in the Python API: `"pm"`, `"jonswap"` or `"regular"`.
    pub fn name(&self) -> &'static str {
        match self {
            Spectrum::PiersonMoskowitz => "pm",
            Spectrum::Jonswap { .. } => "jonswap",
            Spectrum::Regular => "regular",
        }
    }
}

/// The direction the waves travel in, relative to the craft's +x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Heading {
    /// Head sea: the waves travel towards −x, meeting the craft (phase speed −g/ω).
    Head,
    /// Following sea: the waves travel towards +x, with the craft (phase speed +g/ω).
    Following,
}

impl Heading {
    /// The sign `d` of the phase speed along +x: −1 (head) or +1 (following).
    pub fn sign(self) -> f64 {
        match self {
            Heading::Head => -1.0,
            Heading::Following => 1.0,
        }
    }

    /// Its name in the Python API: `"head"` or `"following"`.
    pub fn name(self) -> &'static str {
        match self {
            Heading::Head => "head",
            Heading::Following => "following",
        }
    }
}

/// What a sea is made of. Every field is checked by [`SeaConfig::validate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeaConfig {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// Significant wave height H_s = 4√m₀, m, > 0 (for [`Spectrum::Regular`]: the wave
    /// height H, crest to trough).
    pub hs: f64,
    /// Peak period T_p = 2π/ω_p, s, > 0 (for [`Spectrum::Regular`]: the wave period).
    pub tp: f64,
    /// Direction of travel of the waves.
    pub heading: Heading,
    /// Number of frequency bins, 1 ..= [`MAX_COMPONENTS`], default [`DEFAULT_COMPONENTS`];
    /// ignored by a regular wave (always one component).
    pub components: usize,
    /// Gravitational acceleration, m/s², > 0. Default 9.81 (as [`crate::Environment`]).
    pub gravity: f64,
}

impl Default for SeaConfig {
    fn default() -> Self {
        SeaConfig {
            spectrum: Spectrum::Jonswap { gamma: DEFAULT_GAMMA },
            hs: 1.0,
            tp: 5.0,
            heading: Heading::Head,
            components: DEFAULT_COMPONENTS,
            gravity: 9.81,
        }
    }
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(WiseError::argument(
            name,
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

impl SeaConfig {
    /// Check every field; the error names the first one out of its range.
    pub fn validate(&self) -> Result<()> {
        positive("hs", self.hs)?;
        positive("tp", self.tp)?;
        positive("gravity", self.gravity)?;
        if let Spectrum::Jonswap { gamma } = self.spectrum {
            let (lo, hi) = GAMMA_RANGE;
            if !(lo..=hi).contains(&gamma) {
                return Err(WiseError::argument(
                    "gamma",
                    format!("must be in [{lo}, {hi}] (the range the JONSWAP normalisation holds), got {gamma}"),
                ));
            }
        }
        if !(1..=MAX_COMPONENTS).contains(&self.components) {
            return Err(WiseError::argument(
                "components",
                format!("must be in [1, {MAX_COMPONENTS}], got {}", self.components),
            ));
        }
        Ok(())
    }

    /// Peak angular frequency ω_p = 2π/T_p, rad/s.
    pub fn omega_peak(&self) -> f64 {
        TAU / self.tp
    }

    /// The target spectral density S(ω), m²·s/rad, one-sided, at ω rad/s (0 for ω ≤ 0 and
    /// for a regular wave, whose spectrum is a line).
    pub fn spectral_density(&self, omega: f64) -> f64 {
        let wp = self.omega_peak();
        match self.spectrum {
            Spectrum::PiersonMoskowitz => pierson_moskowitz(omega, self.hs, wp),
            Spectrum::Jonswap { gamma } => jonswap(omega, self.hs, wp, gamma),
            Spectrum::Regular => 0.0,
        }
    }
}

/// Pierson–Moskowitz spectral density, m²·s/rad, at ω rad/s, for significant height `hs` m
/// and peak frequency `omega_p` rad/s; 0 for ω ≤ 0.
///
/// `S_PM(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴)` (DNV-RP-C205 §3.5.5).
pub fn pierson_moskowitz(omega: f64, hs: f64, omega_p: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let r = omega_p / omega;
    // DNV-RP-C205 §3.5.5: (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴), written as
    // (5/16) H_s² r⁴ / ω · exp(−(5/4) r⁴) with r = ω_p/ω.
    let r4 = r * r * r * r;
    5.0 / 16.0 * hs * hs * r4 / omega * (-1.25 * r4).exp()
}

/// JONSWAP spectral density, m²·s/rad, at ω rad/s, for significant height `hs` m, peak
/// frequency `omega_p` rad/s and peak enhancement `gamma` (≥ 1); 0 for ω ≤ 0.
///
/// `S_J(ω) = (1 − 0.287 ln γ) S_PM(ω) γ^exp(−(ω−ω_p)²/(2σ²ω_p²))`, σ = 0.07 (ω ≤ ω_p) /
/// 0.09 (DNV-RP-C205 §3.5.5).
pub fn jonswap(omega: f64, hs: f64, omega_p: f64, gamma: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    // DNV-RP-C205 §3.5.5: σ_a = 0.07 for ω ≤ ω_p, σ_b = 0.09 for ω > ω_p.
    let sigma = if omega <= omega_p { SIGMA_BELOW } else { SIGMA_ABOVE };
    let d = (omega - omega_p) / (sigma * omega_p);
    // DNV-RP-C205 §3.5.5: normalising factor A_γ = 1 − 0.287 ln γ.
    let a_gamma = 1.0 - 0.287 * gamma.ln();
    // DNV-RP-C205 §3.5.5: S_J = A_γ S_PM γ^exp(−0.5 ((ω − ω_p)/(σ ω_p))²).
    a_gamma * pierson_moskowitz(omega, hs, omega_p) * gamma.powf((-0.5 * d * d).exp())
}

/// A WMO sea state (WMO-No. 306, *Manual on Codes*, code table 3700), codes 0–5, as the
/// range of significant wave height it covers, m: 0 calm (glassy) 0; 1 calm (rippled)
/// 0–0.1; 2 smooth (wavelets) 0.1–0.5; 3 slight 0.5–1.25; 4 moderate 1.25–2.5; 5 rough
/// 2.5–4. Codes 6–9 (4 m and more) are beyond any WiSE craft and refused.
pub fn sea_state_range(code: u32) -> Result<(f64, f64)> {
    // WMO-No. 306 code table 3700 (sea state: height of wind waves, m).
    const TABLE: [(f64, f64); 6] = [(0.0, 0.0), (0.0, 0.1), (0.1, 0.5), (0.5, 1.25), (1.25, 2.5), (2.5, 4.0)];
    TABLE
        .get(code as usize)
        .copied()
        .ok_or_else(|| WiseError::argument("code", format!("must be a WMO sea state 0 ..= 5, got {code}")))
}

/// Peak period of a fully developed Pierson–Moskowitz sea of significant height `hs` m, s.
///
/// Pierson & Moskowitz (1964, J. Geophys. Res. 69(24)): `S = α g² ω⁻⁵ exp(−β (g/(U ω))⁴)`,
/// α = 8.1·10⁻³, β = 0.74, U the wind at 19.5 m. Its peak is `ω_p = (4β/5)^{1/4} g/U` and its
/// `H_s = 4√m₀ = 2 √(α/β) U²/g`; eliminating U gives `T_p = 2π/ω_p = C √(H_s/g)` with
/// `C = 2π (5/(4β))^{1/4} (2√(α/β))^{-1/2} = 15.6`, i.e. `T_p ≈ 5.0 √H_s` with H_s in m:
/// the boundary T_p/√H_s = 5 above which DNV-RP-C205 §3.5.5.5 uses the PM spectrum (γ = 1).
pub fn fully_developed_peak_period(hs: f64, gravity: f64) -> f64 {
    // Pierson & Moskowitz (1964): α = 0.0081, β = 0.74.
    const ALPHA: f64 = 8.1e-3;
    const BETA: f64 = 0.74;
    // ω_p U / g = (4β/5)^{1/4};  H_s g / U² = 2 √(α/β).
    let peak = (4.0 * BETA / 5.0).powf(0.25);
    let height = 2.0 * (ALPHA / BETA).sqrt();
    // U = √(H_s g / height);  T_p = 2π U / (peak g).
    let u = (hs * gravity / height).sqrt();
    TAU * u / (peak * gravity)
}

/// The (H_s m, T_p s) shorthand of WMO sea state `code` (1–5): H_s the middle of the code's
/// band ([`sea_state_range`]), T_p the fully developed PM peak period of that H_s
/// ([`fully_developed_peak_period`], ≈ 5√H_s): 1: (0.05, 1.1); 2: (0.30, 2.7);
/// 3: (0.875, 4.7); 4: (1.875, 6.8); 5: (3.25, 9.0). Code 0 (glassy) has no waves: `None`.
pub fn sea_state(code: u32, gravity: f64) -> Result<Option<(f64, f64)>> {
    let (lo, hi) = sea_state_range(code)?;
    if hi == 0.0 {
        return Ok(None);
    }
    let hs = 0.5 * (lo + hi);
    Ok(Some((hs, fully_developed_peak_period(hs, gravity))))
}

/// One component of a realisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Component {
    /// Angular frequency ω, rad/s, > 0.
    pub omega: f64,
    /// Wavenumber k = ω²/g, rad/m, > 0 (its direction is the sea's [`Heading`]).
    pub k: f64,
    /// Amplitude a, m, ≥ 0.
    pub amplitude: f64,
    /// Phase φ, rad, in [0, 2π).
    pub phase: f64,
}

/// The surface over one Earth station at one instant, to first order ([`Sea::kinematics`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceKinematics {
    /// Elevation η above the mean water level, m.
    pub eta: f64,
    /// Slope ∂η/∂x (positive: the surface rises towards +x).
    pub slope: f64,
    /// Horizontal velocity of the surface water along +x, m/s.
    pub u: f64,
    /// Vertical velocity of the surface water, up, m/s.
    pub w: f64,
}

/// A realisation of a sea: its component table, built once, evaluated anywhere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sea {
    #[serde(with = "flat_config")]
    config: Option<SeaConfig>,
    /// Sign of the phase speed along +x (see [`Heading::sign`]).
    direction: f64,
    /// Fixed once drawn, and shared: a copy of the sea copies no table.
    components: Arc<[Component]>,
}

/// A sea's configuration in a snapshot. Snapshots are postcard, which cannot read the
/// internally tagged [`Spectrum`] of the files (`{ kind = "jonswap", gamma = 3.3 }`): there it
/// travels as a variant index and γ.
mod flat_config {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::{Heading, SeaConfig, Spectrum};

    #[derive(Serialize, Deserialize)]
    struct Flat {
        /// 0 Pierson–Moskowitz, 1 JONSWAP, 2 regular.
        kind: u8,
        gamma: f64,
        hs: f64,
        tp: f64,
        heading: Heading,
        components: usize,
        gravity: f64,
    }

    pub fn serialize<S: Serializer>(c: &Option<SeaConfig>, s: S) -> Result<S::Ok, S::Error> {
        c.map(|c| {
            let (kind, gamma) = match c.spectrum {
                Spectrum::PiersonMoskowitz => (0, 1.0),
                Spectrum::Jonswap { gamma } => (1, gamma),
                Spectrum::Regular => (2, 1.0),
            };
            Flat {
                kind,
                gamma,
                hs: c.hs,
                tp: c.tp,
                heading: c.heading,
                components: c.components,
                gravity: c.gravity,
            }
        })
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<SeaConfig>, D::Error> {
        let flat = Option::<Flat>::deserialize(d)?;
        flat.map(|f| {
            let spectrum = match f.kind {
                0 => Spectrum::PiersonMoskowitz,
                1 => Spectrum::Jonswap { gamma: f.gamma },
                2 => Spectrum::Regular,
                k => return Err(serde::de::Error::custom(format!("unknown spectrum index {k}"))),
            };
            Ok(SeaConfig {
                spectrum,
                hs: f.hs,
                tp: f.tp,
                heading: f.heading,
                components: f.components,
                gravity: f.gravity,
            })
        })
        .transpose()
    }
}

/// Largest |θ| the fast sine and cosine take, rad: 2²⁰ π/2, below which n π/2 is exact in
/// the three-part reduction.
const FAST_LIMIT: f64 = 1_048_576.0 * std::f64::consts::FRAC_PI_2;

/// The kernel of [`sin_cos`], for |θ| ≤ [`FAST_LIMIT`].
#[inline(always)]
fn sin_cos_reduced(theta: f64) -> (f64, f64) {
    const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
    const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
    const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
    const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
    const S: [f64; 6] = [
        f64::from_bits(0xBFC5_5555_5555_5549),
        f64::from_bits(0x3F81_1111_1110_F8A6),
        f64::from_bits(0xBF2A_01A0_19C1_61D5),
        f64::from_bits(0x3EC7_1DE3_57B1_FE7D),
        f64::from_bits(0xBE5A_E5E6_8A2B_9CEB),
        f64::from_bits(0x3DE5_D93A_5ACF_D57C),
    ];
    const C: [f64; 6] = [
        f64::from_bits(0x3FA5_5555_5555_554C),
        f64::from_bits(0xBF56_C16C_16C1_5177),
        f64::from_bits(0x3EFA_01A0_19CB_1590),
        f64::from_bits(0xBE92_7E4F_809C_52AD),
        f64::from_bits(0x3E21_EE9E_BDB4_B1C4),
        f64::from_bits(0xBDA8_FAE9_BE88_38D4),
    ];
    // Round to nearest by the 1.5·2⁵² shift (exact for |θ 2/π| < 2⁵¹); n mod 4 sits in the
    // low bits of the shifted value.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let shifted = theta * INV_PIO2 + SHIFT;
    let quadrant = shifted.to_bits() & 3;
    let n = shifted - SHIFT;
    let r = ((theta - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let sin = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos = 1.0 - 0.5 * z + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    // sin and cos of r + nπ/2 by quadrant: (s, c), (c, −s), (−s, −c), (−c, s), selected by
    // bit masks rather than branches (successive components' quadrants are random).
    let swap = (quadrant & 1).wrapping_neg();
    let (sb, cb) = (sin.to_bits(), cos.to_bits());
    let s = (sb & !swap) | (cb & swap);
    let c = (cb & !swap) | (sb & swap);
    let s_sign = (quadrant & 2) << 62;
    let c_sign = ((quadrant + 1) & 2) << 62;
    (f64::from_bits(s ^ s_sign), f64::from_bits(c ^ c_sign))
}

/// (sin θ, cos θ) as every evaluation of a [`Sea`] computes them.
///
/// For |θ| ≤ 2²⁰ π/2 (1.6·10⁶ rad; a 25 rad/s component reaches it after 18 hours): within
/// about 1 ulp (2·10⁻¹⁶ absolute, checked against the platform's in `tests/sea_wind.rs`),
/// branch-free: Cody & Waite (1980, *Software manual for the elementary functions*)
/// reduction θ = n π/2 + r, |r| ≤ π/4, with fdlibm's three-part π/2 (33 bits each, so n·part
/// is exact for |n| < 2²⁰; Sun fdlibm 5.3, e_rem_pio2.c), and fdlibm's minimax kernels on
/// [−π/4, π/4] (k_sin.c, k_cos.c; the coefficients by their bit patterns). Beyond, the
/// platform's `sin_cos`.
///
/// Why not the platform's everywhere: this one gives the same bits on every platform
/// (libm's last bits differ between systems, and a record must repeat bit for bit wherever
/// the wheel runs), and it computes both at once (Rust's `sin_cos` is two calls): the
/// evaluations are 1.3–1.6 times faster with it.
#[inline(always)]
pub fn sin_cos(theta: f64) -> (f64, f64) {
    if theta.abs() <= FAST_LIMIT {
        sin_cos_reduced(theta)
    } else {
        theta.sin_cos()
    }
}

/// 8-point Gauss–Legendre nodes on [−1, 1] (Abramowitz & Stegun 1964, Table 25.4).
const GL_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_2,
];
/// Their weights.
const GL_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// ∫ f over [a, b] by 8-point Gauss–Legendre.
fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut s = 0.0;
    for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS) {
        s += w * (f(mid - half * x) + f(mid + half * x));
    }
    s * half
}

impl Sea {
    /// Draw a realisation of `config` from `rng` (each craft's own stream; see the module
    /// docs for the order of the draws).
    pub fn new<R: Rng + ?Sized>(config: &SeaConfig, rng: &mut R) -> Result<Sea> {
        config.validate()?;
        let g = config.gravity;
        let wp = config.omega_peak();
        let components = match config.spectrum {
            Spectrum::Regular => {
                let phase = TAU * rng.random::<f64>();
                vec![Component {
                    omega: wp,
                    k: wp * wp / g,
                    amplitude: 0.5 * config.hs,
                    phase,
                }]
            }
            _ => {
                let n = config.components;
                let (lo, hi) = (BAND.0 * wp, BAND.1 * wp);
                let dw = (hi - lo) / n as f64;
                (0..n)
                    .map(|i| {
                        let left = lo + i as f64 * dw;
                        let omega = left + dw * rng.random::<f64>();
                        let phase = TAU * rng.random::<f64>();
                        // a_i = √(2 S Δω) with S Δω the bin's energy (module docs).
                        let energy = gauss_legendre(|w| config.spectral_density(w), left, left + dw);
                        Component {
                            omega,
                            // Deep-water dispersion ω² = g k (Faltinsen 1990, Table 2.1).
                            k: omega * omega / g,
                            amplitude: (2.0 * energy).sqrt(),
                            phase,
                        }
                    })
                    .collect()
            }
        };
        Ok(Sea::from_parts(Some(*config), config.heading.sign(), components))
    }

    /// A flat calm sea (WMO 0): no components, η = 0 everywhere.
    pub fn calm() -> Sea {
        Sea::from_parts(None, -1.0, Vec::new())
    }

    fn from_parts(config: Option<SeaConfig>, direction: f64, components: Vec<Component>) -> Sea {
        Sea {
            config,
            direction,
            components: components.into(),
        }
    }

    /// The sea of WMO sea state `code` (0–5, see [`sea_state`]), with the given spectrum,
    /// heading and number of components, drawn from `rng`; code 0 is [`Sea::calm`] (no draw).
    pub fn from_sea_state<R: Rng + ?Sized>(
        code: u32,
        spectrum: Spectrum,
        heading: Heading,
        components: usize,
        gravity: f64,
        rng: &mut R,
    ) -> Result<Sea> {
        positive("gravity", gravity)?;
        match sea_state(code, gravity)? {
            None => Ok(Sea::calm()),
            Some((hs, tp)) => Sea::new(
                &SeaConfig {
                    spectrum,
                    hs,
                    tp,
                    heading,
                    components,
                    gravity,
                },
                rng,
            ),
        }
    }

    /// What the sea was drawn from (`None` for a calm sea).
    pub fn config(&self) -> Option<&SeaConfig> {
        self.config.as_ref()
    }

    /// The component table, in order of frequency.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// Sign of the phase speed along +x: −1 head sea, +1 following sea.
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// Variance of the elevation of this realisation, m²: `m₀ = Σ a_i²/2` (a regular wave:
    /// H²/8).
    pub fn variance(&self) -> f64 {
        self.components.iter().map(|c| 0.5 * c.amplitude * c.amplitude).sum()
    }

    #[inline(always)]
    fn theta(&self, c: &Component, x: f64, t: f64) -> f64 {
        self.direction * c.k * x - c.omega * t + c.phase
    }

    /// Visit every component with (sin θ, cos θ) at (x, t).
    #[inline(always)]
    fn each(&self, x: f64, t: f64, mut f: impl FnMut(&Component, f64, f64)) {
        for c in self.components.iter() {
            let (s, co) = sin_cos(self.theta(c, x, t));
            f(c, s, co);
        }
    }

    /// Surface elevation η above the mean water level, m, at `x` m and time `t` s.
    #[inline]
    pub fn elevation(&self, x: f64, t: f64) -> f64 {
        // η = Σ a cos θ (Faltinsen 1990, Table 2.1, summed over the components).
        let mut eta = 0.0;
        self.each(x, t, |c, _, cos| eta += c.amplitude * cos);
        eta
    }

    /// Surface slope ∂η/∂x at `x` m and `t` s (dimensionless; positive: the surface rises
    /// towards +x).
    #[inline]
    pub fn slope(&self, x: f64, t: f64) -> f64 {
        // ∂/∂x of a cos(d k x − ω t + φ) = −d k a sin θ.
        let mut s = 0.0;
        self.each(x, t, |c, sin, _| s += c.k * c.amplitude * sin);
        -self.direction * s
    }

    /// Elevation η, m, and slope ∂η/∂x together (one sine and cosine per component).
    #[inline]
    pub fn surface(&self, x: f64, t: f64) -> (f64, f64) {
        let (mut eta, mut s) = (0.0, 0.0);
        self.each(x, t, |c, sin, cos| {
            eta += c.amplitude * cos;
            s += c.k * c.amplitude * sin;
        });
        (eta, -self.direction * s)
    }

    /// Orbital velocity (u along +x, w up), m/s, of the water at `x` m, depth `z` m (up from
    /// the mean level, ≤ 0 in the water) and `t` s, by linear deep-water theory:
    /// `u = d ω a e^{kz} cos θ`, `w = ω a e^{kz} sin θ` (Faltinsen 1990, Table 2.1).
    ///
    /// Linear theory stops at the mean level: above it (z > 0, under a crest) the velocity
    /// at z = 0 is held ("vertical stretching", DNV-RP-C205 §3.3); Wheeler stretching would
    /// lower it there.
    #[inline]
    pub fn orbital_velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64) {
        let z = z.min(0.0);
        let (mut u, mut w) = (0.0, 0.0);
        self.each(x, t, |c, sin, cos| {
            let speed = c.omega * c.amplitude * (c.k * z).exp();
            u += speed * cos;
            w += speed * sin;
        });
        (self.direction * u, w)
    }

    /// The surface at `x` m and `t` s to first order in the wave steepness, from one sine and
    /// cosine per component: the elevation η, m, its slope ∂η/∂x, and the water's velocity
    /// at the mean level (`u` along +x, `w` up, m/s; [`Sea::orbital_velocity`] at z = 0).
    /// Evaluating the velocity at z = 0 rather than at z = η is linear theory's own
    /// statement of the surface condition (Faltinsen 1990, §2.1): the difference is of
    /// second order in the steepness k a.
    #[inline]
    pub fn kinematics(&self, x: f64, t: f64) -> SurfaceKinematics {
        self.weighted_kinematics(x, t, std::iter::repeat(1.0))
    }

    /// The sums of [`Sea::kinematics`] with each component's amplitude times its weight.
    #[inline(always)]
    fn weighted_kinematics(&self, x: f64, t: f64, weights: impl Iterator<Item = f64>) -> SurfaceKinematics {
        let (mut eta, mut slope, mut u, mut w) = (0.0, 0.0, 0.0, 0.0);
        for (c, f) in self.components.iter().zip(weights) {
            let (sin, cos) = sin_cos(self.theta(c, x, t));
            let a = c.amplitude * f;
            eta += a * cos;
            slope += c.k * a * sin;
            let speed = c.omega * a;
            u += speed * cos;
            w += speed * sin;
        }
        SurfaceKinematics {
            eta,
            slope: -self.direction * slope,
            u: self.direction * u,
            w,
        }
    }

    /// Per component, the factor that turns its elevation at the middle of a level segment
    /// of length `length` m into its mean over the segment: `sinc(k ℓ/2) = sin(k ℓ/2)/(k ℓ/2)`
    /// (the mean of `a cos(d k x' − ω t + φ)` over `x' ∈ [x − ℓ/2, x + ℓ/2]` is
    /// `a cos θ(x) sinc(k ℓ/2)`, exactly). For [`Sea::mean_elevation`].
    pub fn segment_factors(&self, length: f64) -> Vec<f64> {
        self.components
            .iter()
            .map(|c| {
                let half = 0.5 * c.k * length;
                if half.abs() < 1e-8 {
                    1.0
                } else {
                    half.sin() / half
                }
            })
            .collect()
    }

    /// Mean elevation, m, over the level segment centred on `x` m at `t` s whose
    /// [`Sea::segment_factors`] are `factors` (one per component).
    #[inline]
    pub fn mean_elevation(&self, x: f64, t: f64, factors: &[f64]) -> f64 {
        debug_assert_eq!(factors.len(), self.components.len(), "one factor per component");
        let mut eta = 0.0;
        for (c, f) in self.components.iter().zip(factors) {
            let (_, cos) = sin_cos(self.theta(c, x, t));
            eta += c.amplitude * f * cos;
        }
        eta
    }

    /// [`Sea::kinematics`] averaged over the level segment centred on `x` m at `t` s whose
    /// [`Sea::segment_factors`] are `factors`: the mean elevation, the mean slope (the rise
    /// from one end to the other over the length), the mean water velocity at the mean level.
    /// Each component's sin θ and cos θ average to the value at the middle times its factor,
    /// so the cost is that of one point.
    #[inline]
    pub fn mean_kinematics(&self, x: f64, t: f64, factors: &[f64]) -> SurfaceKinematics {
        debug_assert_eq!(factors.len(), self.components.len(), "one factor per component");
        self.weighted_kinematics(x, t, factors.iter().copied())
    }

    /// Whether the sea is flat calm (no components).
    pub fn is_calm(&self) -> bool {
        self.components.is_empty()
    }

    /// Phase speed of a component of frequency `omega` rad/s along +x, m/s: `d g/ω` (deep
    /// water); `None` for a calm sea.
    pub fn phase_speed(&self, omega: f64) -> Option<f64> {
        self.config.map(|c| self.direction * c.gravity / omega)
    }
}

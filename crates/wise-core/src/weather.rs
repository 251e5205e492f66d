//! The weather of one craft's episode: its own realisation of the sea ([`crate::sea`]) and of
//! the wind ([`crate::wind`]), drawn from its own random stream at each reset, and what its
//! equations of motion see of them at an instant ([`Local`]).
//!
//! **What the craft sees.**
//! - *Wing.* The ground effect is a function of the height above a flat surface. Over waves
//!   that surface is the mean of the sea's elevation over the wing's chord, taken level
//!   along the track and centred on the mid-chord station: for each component the mean of
//!   `a cos θ` over the chord is `a cos θ(mid-chord) sinc(k c/2)` exactly (the factors are
//!   precomputed per episode, [`Sea::segment_factors`]), so the chord average costs one
//!   cosine per component. The wing's height (its ground-effect reference point, the
//!   trailing edge) is measured above that mean surface, for the aerodynamics and the force
//!   breakdown. The chord is taken level: at 10° of pitch its
//!   horizontal projection is 1.5 % shorter.
//! - *Air.* The air moves with the mean wind at the height of the wing's reference point
//!   above the mean water level ([`LogProfile`]; 0 below its roughness length), plus the
//!   Dryden turbulence and the discrete gust, held over each control step (the gust is
//!   sampled at the start of the step, as a zero-order hold). The aerodynamics and the
//!   propeller (through the axial airspeed) see the air-relative velocity.
//! - *Hull.* The `strip` hull meets the surface section by section: each section's
//!   penetration is measured from the local elevation and its velocity relative to the local
//!   orbital velocity of the surface water (Zarnick 1978's relative-motion form). The
//!   `planing` and `hydrostatic` hulls are tables and fits for a plane water surface; over
//!   waves they see the sea's mean plane under the keel: per component, the mean over the
//!   keel's length ℓ (bow to stern, level) of its elevation, slope and surface velocity,
//!   which is the value at mid-length times `sinc(k ℓ/2)` exactly, as for the wing. The
//!   hull's height and trim are measured from that plane, its velocity relative to the
//!   plane's water ([`hull_water_plane`]; the long-wave approximation of low-order
//!   seakeeping models, right while the waves are long against the hull; waves shorter than
//!   it average out instead of tilting the plane, so the slope does not grow with the
//!   spectrum's tail as a point's slope would). Its buoyancy then acts normal to the plane,
//!   as the Froude–Krylov pressure's gradient does under a long wave to first order. The
//!   plane's own rotation rate (of order ω k a) is not added to the pitch rate.
//!
//! **Random stream.** At each reset of a craft with weather configured, after its start
//! state: the sea (one uniform for the sea-state draw when a range is given, then the
//! realisation's own draws, [`Sea::new`]), then the wind (one uniform for a W₂₀ range, then
//! three normals for the Dryden state when turbulence is on). At each control step, after the
//! step's integration, three normals advance the turbulence. A calm craft draws nothing, so
//! tasks without weather keep their streams (and their episodes) unchanged.

use std::sync::Arc;

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::craft::Craft;
use crate::error::{Result, WiseError};
use crate::sea::{
    Heading, Sea, SeaConfig, Spectrum, SurfaceKinematics, DEFAULT_COMPONENTS, DEFAULT_GAMMA, MAX_COMPONENTS,
};
use crate::state::{StateVector, H, THETA, U, W, X};
use crate::wind::{Dryden, DrydenScales, LogProfile, OneMinusCosine, DRYDEN_CEILING, DRYDEN_FLOOR, Z0_CATEGORY_C};

/// A value, or a range `[low, high]` drawn uniformly per episode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Drawn<T> {
    /// Always this value.
    Fixed(T),
    /// Drawn per episode from `[low, high]` (inclusive for integers).
    Range([T; 2]),
}

impl<T: Copy> Drawn<T> {
    /// (low, high): the value twice when fixed.
    pub fn bounds(&self) -> (T, T) {
        match *self {
            Drawn::Fixed(v) => (v, v),
            Drawn::Range([a, b]) => (a, b),
        }
    }
}

fn default_spectrum() -> Spectrum {
    Spectrum::Jonswap { gamma: DEFAULT_GAMMA }
}

fn default_heading() -> Heading {
    Heading::Head
}

fn default_components() -> usize {
    DEFAULT_COMPONENTS
}

/// The sea of an episode (a task file's `[sea]`, the Simulator's `sea=`): either a WMO sea
/// state (`sea_state`, a code 0–5 or a range of codes drawn per episode;
/// [`crate::sea::sea_state`] gives its H_s and T_p) or an explicit `hs_m` and `tp_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeaSpec {
    /// The spectrum; default JONSWAP with γ = 3.3 (`{ kind = "jonswap", gamma = 3.3 }`,
    /// `{ kind = "pm" }`, `{ kind = "regular" }`).
    #[serde(default = "default_spectrum")]
    pub spectrum: Spectrum,
    /// WMO sea state, 0 ..= 5, or a range of them drawn uniformly per episode.
    #[serde(default)]
    pub sea_state: Option<Drawn<u32>>,
    /// Significant wave height, m (> 0; a regular wave's height), with `tp_s`, instead of
    /// a sea state: a value or a range drawn per episode.
    #[serde(default)]
    pub hs_m: Option<Drawn<f64>>,
    /// Peak period, s (> 0; a regular wave's period), with `hs_m`.
    #[serde(default)]
    pub tp_s: Option<Drawn<f64>>,
    /// Direction the waves travel: `"head"` (towards −x, against the craft; default) or
    /// `"following"`.
    #[serde(default = "default_heading")]
    pub heading: Heading,
    /// Components of an irregular sea, 1 ..= 4096; default 64.
    #[serde(default = "default_components")]
    pub components: usize,
}

fn default_z0() -> f64 {
    Z0_CATEGORY_C
}

fn default_true() -> bool {
    true
}

/// A discrete 1-cosine gust (MIL-F-8785C §3.7), met at a given time of the episode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// Peak longitudinal gust, m/s, along +x (positive: a tail-wind gust).
    #[serde(default)]
    pub u_ms: f64,
    /// Peak vertical gust, m/s, up.
    #[serde(default)]
    pub w_ms: f64,
    /// Gust length d_m, m (> 0): the distance flown over which it builds up.
    pub length_m: f64,
    /// Episode time at which the craft enters it, s (≥ 0).
    pub start_s: f64,
    /// `true` (MIL-F-8785C, default): held at its peak after d_m; `false`: back to 0 at 2 d_m.
    #[serde(default = "default_true")]
    pub hold: bool,
}

/// The wind of an episode (a task file's `[wind]`, the Simulator's `wind=`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// Mean wind at 20 ft (6.096 m), m/s, ≥ 0: a value or a range drawn per episode. It sets
    /// the turbulence intensities too (MIL-F-8785C: 7.7 m/s light, 15.4 moderate, 23.2
    /// severe).
    pub w20_ms: Drawn<f64>,
    /// Where the air goes: `"head"` (towards −x, against the craft; default) or
    /// `"following"` (a tail wind).
    #[serde(default = "default_heading")]
    pub heading: Heading,
    /// Roughness length of the profile, m, in (0, 6.096); default 0.0457 (0.15 ft,
    /// MIL-F-8785C Category C).
    #[serde(default = "default_z0")]
    pub z0_m: f64,
    /// Dryden turbulence at the intensities of W₂₀ (default true).
    #[serde(default = "default_true")]
    pub turbulence: bool,
    /// A discrete gust (default none).
    #[serde(default)]
    pub gust: Option<GustSpec>,
}

/// The weather of an episode: the sea and the wind, each optional (absent: calm water, still
/// air).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeatherConfig {
    /// The sea; `None`: flat calm.
    #[serde(default)]
    pub sea: Option<SeaSpec>,
    /// The wind; `None`: still air.
    #[serde(default)]
    pub wind: Option<WindSpec>,
}

fn range_check(name: &str, lo: f64, hi: f64, min: f64, strict: bool) -> Result<()> {
    let ok_lo = if strict { lo > min } else { lo >= min };
    if !(lo.is_finite() && hi.is_finite() && ok_lo && hi >= lo) {
        let rel = if strict { ">" } else { "≥" };
        return Err(WiseError::argument(
            name,
            format!("must be finite and {rel} {min}, a range as [low, high] with low ≤ high; got [{lo}, {hi}]"),
        ));
    }
    Ok(())
}

impl SeaSpec {
    /// `base` (a task file's sea, or the defaults when `None`) with its sea state replaced by
    /// `sea_state` and any explicit H_s and T_p dropped.
    pub fn at_sea_state(base: Option<SeaSpec>, sea_state: Drawn<u32>) -> SeaSpec {
        SeaSpec {
            sea_state: Some(sea_state),
            hs_m: None,
            tp_s: None,
            ..base.unwrap_or(SeaSpec {
                spectrum: default_spectrum(),
                sea_state: None,
                hs_m: None,
                tp_s: None,
                heading: default_heading(),
                components: default_components(),
            })
        }
    }

    /// Check every field; the error names the first one out of its range.
    pub fn validate(&self) -> Result<()> {
        match (self.sea_state, self.hs_m, self.tp_s) {
            (Some(code), None, None) => {
                let (lo, hi) = code.bounds();
                if hi < lo || hi > 5 {
                    return Err(WiseError::argument(
                        "sea_state",
                        format!("must be a WMO sea state 0 ..= 5 or a range [low, high] of them, got [{lo}, {hi}]"),
                    ));
                }
            }
            (None, Some(hs), Some(tp)) => {
                let (a, b) = hs.bounds();
                range_check("hs_m", a, b, 0.0, true)?;
                let (a, b) = tp.bounds();
                range_check("tp_s", a, b, 0.0, true)?;
            }
            _ => {
                return Err(WiseError::argument(
                    "sea",
                    "give either `sea_state` or both `hs_m` and `tp_s`",
                ))
            }
        }
        if !(1..=MAX_COMPONENTS).contains(&self.components) {
            return Err(WiseError::argument(
                "components",
                format!("must be in [1, {MAX_COMPONENTS}], got {}", self.components),
            ));
        }
        // The spectrum's own checks (γ) with a representative height and period.
        SeaConfig {
            spectrum: self.spectrum,
            hs: 1.0,
            tp: 5.0,
            heading: self.heading,
            components: self.components,
            gravity: 9.81,
        }
        .validate()
    }

    /// Draw this episode's realisation (see the module docs for the order of the draws).
    pub fn draw<R: Rng + ?Sized>(&self, gravity: f64, rng: &mut R) -> Result<Sea> {
        if let Some(code) = self.sea_state {
            let (lo, hi) = code.bounds();
            let code = if hi > lo {
                lo + ((rng.random::<f64>() * f64::from(hi - lo + 1)) as u32).min(hi - lo)
            } else {
                lo
            };
            return Sea::from_sea_state(code, self.spectrum, self.heading, self.components, gravity, rng);
        }
        let (hs, tp) = match (self.hs_m, self.tp_s) {
            (Some(hs), Some(tp)) => (draw_f64(hs, rng), draw_f64(tp, rng)),
            _ => {
                return Err(WiseError::argument(
                    "sea",
                    "give either `sea_state` or both `hs_m` and `tp_s`",
                ))
            }
        };
        Sea::new(
            &SeaConfig {
                spectrum: self.spectrum,
                hs,
                tp,
                heading: self.heading,
                components: self.components,
                gravity,
            },
            rng,
        )
    }
}

/// A value drawn from `d` (one uniform when it is a range of positive width).
pub(crate) fn draw_f64<R: Rng + ?Sized>(d: Drawn<f64>, rng: &mut R) -> f64 {
    let (lo, hi) = d.bounds();
    if hi > lo {
        lo + (hi - lo) * rng.random::<f64>()
    } else {
        lo
    }
}

impl WindSpec {
    /// `base` (a task file's wind, or the defaults when `None`: a head wind over sea-like
    /// roughness with Dryden turbulence) with its mean wind at 20 ft replaced by `w20_ms`.
    pub fn at_w20(base: Option<WindSpec>, w20_ms: Drawn<f64>) -> WindSpec {
        WindSpec {
            w20_ms,
            ..base.unwrap_or(WindSpec {
                w20_ms,
                heading: default_heading(),
                z0_m: default_z0(),
                turbulence: true,
                gust: None,
            })
        }
    }

    /// Check every field; the error names the first one out of its range.
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = self.w20_ms.bounds();
        range_check("w20_ms", lo, hi, 0.0, false)?;
        LogProfile::new(hi, self.z0_m)?;
        if let Some(g) = &self.gust {
            OneMinusCosine::new(g.u_ms, g.length_m, g.hold).map_err(|e| rename(e, "gust.u_ms", "gust.length_m"))?;
            if !g.w_ms.is_finite() {
                return Err(WiseError::argument(
                    "gust.w_ms",
                    format!("must be finite, got {}", g.w_ms),
                ));
            }
            if !(g.start_s.is_finite() && g.start_s >= 0.0) {
                return Err(WiseError::argument(
                    "gust.start_s",
                    format!("must be finite and ≥ 0, got {}", g.start_s),
                ));
            }
        }
        Ok(())
    }
}

/// Give the arguments of a wind-module error their names in a `[wind]` section.
fn rename(e: WiseError, amplitude: &str, length: &str) -> WiseError {
    match e {
        WiseError::InvalidArgument { argument, message } => {
            let name = match argument.as_str() {
                "amplitude" => amplitude,
                "length" => length,
                other => other,
            };
            WiseError::argument(name, message)
        }
        other => other,
    }
}

impl WeatherConfig {
    /// Check both parts.
    pub fn validate(&self) -> Result<()> {
        if let Some(s) = &self.sea {
            s.validate()?;
        }
        if let Some(w) = &self.wind {
            w.validate()?;
        }
        Ok(())
    }

    /// Whether it is calm water in still air.
    pub fn is_calm(&self) -> bool {
        self.sea.is_none() && self.wind.is_none()
    }
}

/// A discrete gust as one craft meets it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct GustState {
    /// The 1-cosine shape of unit peak.
    shape: OneMinusCosine,
    /// Peak u (along +x) and w (up), m/s.
    peak: (f64, f64),
    start_s: f64,
    /// Track distance at which the craft entered it, m (`None` before `start_s`).
    entered_at: Option<f64>,
}

/// One craft's air over its episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Air {
    profile: LogProfile,
    /// Sign of the mean wind along +x: −1 head wind, +1 tail wind.
    direction: f64,
    dryden: Option<Dryden>,
    gust: Option<GustState>,
    /// The gust (turbulence and discrete) held over the current control step, (u along +x,
    /// w up), m/s.
    held: (f64, f64),
}

/// Dryden scales for W₂₀ `w20` m/s at the craft's height `height` m (floored at 10 ft, as the
/// model is).
fn dryden_scales(w20: f64, height: f64) -> DrydenScales {
    DrydenScales::low_altitude(w20, height.clamp(DRYDEN_FLOOR, DRYDEN_CEILING))
        .expect("W20 and the height were checked")
}

/// Lowest airspeed the turbulence is advected at, m/s: Taylor's frozen field moves past the
/// craft at its airspeed, and would stop with it.
pub const TURBULENCE_MIN_SPEED: f64 = 1.0;

impl Air {
    /// The discrete gust at track position `x` m and episode time `t` s (entering it when
    /// `t` reaches its start).
    fn discrete(&mut self, x: f64, t: f64) -> (f64, f64) {
        let Some(g) = self.gust.as_mut() else {
            return (0.0, 0.0);
        };
        if g.entered_at.is_none() && t >= g.start_s {
            g.entered_at = Some(x);
        }
        match g.entered_at {
            Some(x0) => {
                let v = g.shape.at(x - x0);
                (g.peak.0 * v, g.peak.1 * v)
            }
            None => (0.0, 0.0),
        }
    }
}

/// One craft's weather over its episode: its sea realisation, its air and the episode clock
/// the sea is evaluated at. Calm (no sea, no air) costs nothing in the equations of motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Weather {
    sea: Option<Sea>,
    /// The chord-average factors of the sea's components for this craft's wing (shared, fixed
    /// for the episode: a copy of the weather, as a step's backup takes, copies no table).
    chord_factors: Arc<[f64]>,
    /// Its keel-length factors for the hull's water plane.
    hull_factors: Arc<[f64]>,
    air: Option<Air>,
    /// Time since the reset, s.
    time: f64,
}

/// What a craft's equations of motion see of its weather at one instant. [`Local::CALM`]:
/// flat calm water and still air (the surroundings of every model without weather).
#[derive(Debug, Clone, Copy)]
pub struct Local<'a> {
    /// The sea (`None`: flat calm).
    pub sea: Option<&'a Sea>,
    /// Its chord-average factors for the wing.
    pub chord_factors: &'a [f64],
    /// Its keel-length factors for the hull's water plane.
    pub hull_factors: &'a [f64],
    /// Time at which the sea is evaluated, s.
    pub t: f64,
    /// Mean wind profile and its sign along +x (`None`: still air).
    pub wind: Option<(&'a LogProfile, f64)>,
    /// The gust held over the step, (u along +x, w up), m/s.
    pub gust: (f64, f64),
}

impl Local<'static> {
    /// Flat calm water and still air.
    pub const CALM: Local<'static> = Local {
        sea: None,
        chord_factors: &[],
        hull_factors: &[],
        t: 0.0,
        wind: None,
        gust: (0.0, 0.0),
    };
}

impl Local<'_> {
    /// The air's velocity (along +x, up), m/s, at height `height` m above the mean water.
    #[inline]
    pub fn air_velocity(&self, height: f64) -> (f64, f64) {
        match self.wind {
            None => (0.0, 0.0),
            Some((profile, direction)) => (direction * profile.speed(height) + self.gust.0, self.gust.1),
        }
    }

    /// The mean wind along +x, m/s, at height `height` m above the mean water (0 in still
    /// air; the gust and turbulence not included).
    #[inline]
    pub fn mean_wind(&self, height: f64) -> f64 {
        self.wind
            .map_or(0.0, |(profile, direction)| direction * profile.speed(height))
    }

    /// Mean sea elevation under the wing's chord, m, for a craft whose CG is at track
    /// position `x` m with pitch (sinθ, cosθ) (module docs).
    #[inline]
    pub fn elevation_under_wing(&self, craft: &Craft, x: f64, st: f64, ct: f64) -> f64 {
        match self.sea {
            None => 0.0,
            Some(sea) => {
                let (xm, zm) = wing_mid_chord(craft);
                sea.mean_elevation(x + xm * ct + zm * st, self.t, self.chord_factors)
            }
        }
    }
}

/// Body position (x forward, z down), m, of the middle of the wing's chord: half a chord ahead
/// of its trailing edge (the ground-effect reference point).
#[inline]
pub fn wing_mid_chord(craft: &Craft) -> (f64, f64) {
    let w = &craft.config.wing;
    (w.ge_ref_x_m + 0.5 * w.chord_m, w.ge_ref_z_m)
}

impl Weather {
    /// Calm water and still air.
    pub fn calm() -> Weather {
        Weather::default()
    }

    /// Draw a craft's weather for a new episode from `config`, for `craft` starting at
    /// `start`, from `rng` (the order of the draws is in the module docs).
    pub fn draw<R: Rng + ?Sized>(
        config: &WeatherConfig,
        craft: &Craft,
        gravity: f64,
        start: &StateVector,
        rng: &mut R,
    ) -> Result<Weather> {
        let sea = match &config.sea {
            None => None,
            Some(spec) => Some(spec.draw(gravity, rng)?).filter(|s| !s.is_calm()),
        };
        let chord_factors = sea
            .as_ref()
            .map(|s| s.segment_factors(craft.chord()).into())
            .unwrap_or_default();
        let hull_factors = sea
            .as_ref()
            .map(|s| s.segment_factors(keel_length(craft)).into())
            .unwrap_or_default();
        let air = match &config.wind {
            None => None,
            Some(spec) => {
                let w20 = draw_f64(spec.w20_ms, rng);
                let profile = LogProfile::new(w20, spec.z0_m)?;
                let mut air = Air {
                    profile,
                    direction: spec.heading.sign(),
                    dryden: None,
                    gust: spec.gust.map(|g| GustState {
                        shape: OneMinusCosine {
                            amplitude: 1.0,
                            length: g.length_m,
                            hold: g.hold,
                        },
                        peak: (g.u_ms, g.w_ms),
                        start_s: g.start_s,
                        entered_at: None,
                    }),
                    held: (0.0, 0.0),
                };
                if spec.turbulence {
                    let mut d = Dryden::new(dryden_scales(w20, start[H]), TURBULENCE_MIN_SPEED, 1.0)?;
                    let g = d.reset(rng);
                    air.dryden = Some(d);
                    air.held = g;
                }
                let (du, dw) = air.discrete(start[X], 0.0);
                air.held = (air.held.0 + du, air.held.1 + dw);
                Some(air)
            }
        };
        Ok(Weather {
            sea,
            chord_factors,
            hull_factors,
            air,
            time: 0.0,
        })
    }

    /// Whether it is calm water in still air.
    pub fn is_calm(&self) -> bool {
        self.sea.is_none() && self.air.is_none()
    }

    /// The sea realisation (`None`: flat calm).
    pub fn sea(&self) -> Option<&Sea> {
        self.sea.as_ref()
    }

    /// Time since the reset, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The mean wind at 20 ft drawn for this episode, m/s (0 in still air).
    pub fn w20(&self) -> f64 {
        self.air.as_ref().map_or(0.0, |a| a.profile.w20)
    }

    /// The gust held over the current step, (u along +x, w up), m/s.
    pub fn gust(&self) -> (f64, f64) {
        self.air.as_ref().map_or((0.0, 0.0), |a| a.held)
    }

    /// What the equations of motion see at `dt` s into the current step.
    #[inline]
    pub fn local(&self, dt: f64) -> Local<'_> {
        Local {
            sea: self.sea.as_ref(),
            chord_factors: &self.chord_factors,
            hull_factors: &self.hull_factors,
            t: self.time + dt,
            wind: self.air.as_ref().map(|a| (&a.profile, a.direction)),
            gust: self.air.as_ref().map_or((0.0, 0.0), |a| a.held),
        }
    }

    /// After a control step of `dt` s that left the craft at `s` with airspeed `airspeed`
    /// m/s: advance the clock and the turbulence (three normals) and sample the gust held
    /// over the next step.
    pub fn advance<R: Rng + ?Sized>(&mut self, s: &StateVector, airspeed: f64, dt: f64, rng: &mut R) {
        self.time += dt;
        let t = self.time;
        if let Some(air) = self.air.as_mut() {
            let (mut u, mut w) = (0.0, 0.0);
            if let Some(d) = air.dryden.as_mut() {
                let step = airspeed.max(TURBULENCE_MIN_SPEED) * dt;
                (u, w) = d.advance(dryden_scales(air.profile.w20, s[H]), step, rng);
            }
            let (du, dw) = air.discrete(s[X], t);
            air.held = (u + du, w + dw);
        }
    }
}

/// The air-relative body velocity (u_a, w_a), m/s, of a craft at `s` (sinθ, cosθ given) in
/// a steady head wind `head_wind` m/s (the [`crate::Environment`]'s) and the air of `local`
/// at height `height` m.
#[inline]
pub fn air_relative_velocity(
    s: &StateVector,
    st: f64,
    ct: f64,
    head_wind: f64,
    local: &Local<'_>,
    height: f64,
) -> (f64, f64) {
    let (vh, vup) = local.air_velocity(height);
    // The air's velocity in body axes is (v_h cosθ + v_up sinθ, v_h sinθ − v_up cosθ); the
    // head wind is air at (−W, 0).
    let vh = vh - head_wind;
    (s[U] - (vh * ct + vup * st), s[W] - (vh * st - vup * ct))
}

/// Length of the keel along the body x axis, bow to stern, m: the segment the hull's water
/// plane is the mean over.
pub fn keel_length(craft: &Craft) -> f64 {
    let c = &craft.keel_corners;
    (c[0].0 - c[3].0).abs()
}

/// The sea's mean plane under the keel of a craft at `s` (sinθ, cosθ given) at the time
/// `local` sees (module docs), with the Earth station it is referred to (the keel's
/// mid-length); `None` over calm water.
#[inline]
pub fn hull_water_plane(
    craft: &Craft,
    s: &StateVector,
    st: f64,
    ct: f64,
    local: &Local<'_>,
) -> Option<(SurfaceKinematics, f64)> {
    let sea = local.sea?;
    let c = &craft.keel_corners;
    let (x, z) = (0.5 * (c[0].0 + c[3].0), 0.5 * (c[0].1 + c[3].1));
    let xm = station(s, x, z, st, ct);
    Some((sea.mean_kinematics(xm, local.t, local.hull_factors), xm))
}

/// A craft's state seen from the water plane `k` referred to Earth station `xr` (its
/// elevation there, its slope and its water's velocity; module docs): height above the plane
/// along its normal, trim from it, body velocity relative to the plane's water; with sin and
/// cos of the relative trim.
#[inline]
pub fn relative_to_plane(s: &StateVector, st: f64, ct: f64, k: &SurfaceKinematics, xr: f64) -> (StateVector, f64, f64) {
    let n = (1.0 + k.slope * k.slope).sqrt();
    let (sa, ca) = (k.slope / n, 1.0 / n);
    let mut r = *s;
    r[H] = ((s[H] - k.eta) - k.slope * (s[X] - xr)) * ca;
    r[THETA] = s[THETA] - k.slope.atan();
    // Surface water velocity in body axes.
    let wx = k.u * ct + k.w * st;
    let wz = k.u * st - k.w * ct;
    r[U] = s[U] - wx;
    r[W] = s[W] - wz;
    // sin(θ − α), cos(θ − α).
    (r, st * ca - ct * sa, ct * ca + st * sa)
}

/// Earth station (along the track), m, of body point (x, z) of a craft at `s`.
#[inline]
pub fn station(s: &StateVector, x: f64, z: f64, st: f64, ct: f64) -> f64 {
    s[X] + x * ct + z * st
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_validation_names_the_field() {
        let bad = SeaSpec {
            spectrum: default_spectrum(),
            sea_state: Some(Drawn::Range([2, 6])),
            hs_m: None,
            tp_s: None,
            heading: Heading::Head,
            components: 32,
        };
        match bad.validate() {
            Err(WiseError::InvalidArgument { argument, .. }) => assert_eq!(argument, "sea_state"),
            other => panic!("{other:?}"),
        }
        let both = SeaSpec {
            hs_m: Some(Drawn::Fixed(1.0)),
            ..bad
        };
        match both.validate() {
            Err(WiseError::InvalidArgument { argument, .. }) => assert_eq!(argument, "sea"),
            other => panic!("{other:?}"),
        }
    }
}

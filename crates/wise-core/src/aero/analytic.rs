//! The analytic aerodynamic model: a low-aspect-ratio wing in ground effect (span and
//! chord effects, centre-of-pressure shift, stall) and a high tail with downwash, elevator
//! and the pitch damping it brings.

use super::ground_effect::GroundEffect;
use super::stall::{flat_plate, flat_plate_sc, Separation};
use super::{AeroCoefficients, AeroInput};
use crate::craft::config::{TailConfig, WingConfig};
use std::f64::consts::PI;

/// Lowest airspeed used for rate terms, m/s (keeps q l/V finite at rest).
const MIN_RATE_AIRSPEED: f64 = 1.0;

/// Finite-wing lift slope from a section slope and an aspect ratio, Helmbold's formula
/// a = a₀ /(√(1 + k²) + k), k = a₀/(π A): good for low aspect ratios, → a₀ as A → ∞.
#[inline]
pub fn helmbold_slope(section_slope: f64, aspect_ratio: f64) -> f64 {
    let k = section_slope / (PI * aspect_ratio);
    section_slope / ((1.0 + k * k).sqrt() + k)
}

/// Parameters of the analytic model, in SI and radians (see [`WingConfig`], [`TailConfig`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticAero {
    pub(crate) chord: f64,
    /// 1/c, 1/m.
    pub(crate) inv_chord: f64,
    /// (sin, cos) of the incidence.
    pub(crate) incidence_sin_cos: (f64, f64),
    /// i − α₀: the wing's angle from zero lift is α + this, rad.
    pub(crate) alpha_w_offset: f64,
    /// The free-air lift slope of the wing (Helmbold), 1/rad.
    pub(crate) wing_slope_free: f64,
    /// The wing's induced-drag factor in free air, 1/(π e A).
    pub(crate) wing_induced: f64,
    pub(crate) cd0: f64,
    pub(crate) cm0: f64,
    pub(crate) ac_x: f64,
    pub(crate) ac_z: f64,
    /// The wing's separation weight (its stall angle and sharpness).
    pub(crate) wing_separation: Separation,
    /// (sin, cos) of incidence − zero-lift angle: α_w from α by the angle sum.
    pub(crate) wing_offset_sin_cos: (f64, f64),
    /// The tail's separation weight.
    pub(crate) tail_separation: Separation,
    pub(crate) ground_effect: GroundEffect,
    pub(crate) cmq_wing: f64,
    pub(crate) tail_ratio: f64,
    pub(crate) tail_x: f64,
    pub(crate) tail_z: f64,
    pub(crate) tail_incidence: f64,
    pub(crate) tail_slope: f64,
    /// The tail's induced-drag factor, 1/(π e_t A_t).
    pub(crate) tail_induced: f64,
    /// Downwash per unit of φ C_L, k_ε 2/(π A).
    pub(crate) downwash_gain: f64,
    pub(crate) elevator_effectiveness: f64,
}

/// Parts of the analytic model's answer, for reports and plots.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AnalyticBreakdown {
    /// The total, on the wing area.
    pub total: AeroCoefficients,
    /// Wing lift coefficient.
    pub wing_cl: f64,
    /// Tail lift coefficient on the tail's own area.
    pub tail_cl: f64,
    /// Downwash at the tail, rad.
    pub downwash: f64,
    /// Induced-drag factor φ(h/c) at equal lift.
    pub induced_factor: f64,
    /// Ground-effect lift factor K_L(h/c) = C_L/C_L∞.
    pub lift_factor: f64,
}

impl AnalyticAero {
    /// Build from the wing and tail sections of a validated craft file.
    pub fn new(w: &WingConfig, t: &TailConfig) -> Self {
        let aspect_ratio = w.span_m * w.span_m / w.area_m2;
        AnalyticAero {
            chord: w.chord_m,
            inv_chord: 1.0 / w.chord_m,
            incidence_sin_cos: w.incidence_deg.to_radians().sin_cos(),
            alpha_w_offset: w.incidence_deg.to_radians() - w.zero_lift_alpha_deg.to_radians(),
            wing_slope_free: helmbold_slope(w.section_lift_slope_per_rad, aspect_ratio),
            wing_induced: 1.0 / (PI * w.oswald * aspect_ratio),
            cd0: w.cd0,
            cm0: w.cm0,
            ac_x: w.ac_x_m,
            ac_z: w.ac_z_m,
            wing_separation: Separation::new(w.stall_alpha_deg.to_radians(), w.stall_sharpness_per_rad),
            wing_offset_sin_cos: (w.incidence_deg - w.zero_lift_alpha_deg).to_radians().sin_cos(),
            tail_separation: Separation::new(t.stall_alpha_deg.to_radians(), w.stall_sharpness_per_rad),
            ground_effect: GroundEffect::new(&w.ground_effect),
            cmq_wing: w.cmq_wing,
            tail_ratio: t.efficiency * t.area_m2 / w.area_m2,
            tail_x: t.x_m,
            tail_z: t.z_m,
            tail_incidence: t.incidence_deg.to_radians(),
            tail_slope: helmbold_slope(t.section_lift_slope_per_rad, t.aspect_ratio),
            tail_induced: 1.0 / (PI * t.oswald * t.aspect_ratio),
            downwash_gain: t.downwash_factor * 2.0 / (PI * aspect_ratio),
            elevator_effectiveness: t.elevator_effectiveness,
        }
    }

    /// Coefficients at a flight condition.
    #[inline]
    pub fn coefficients(&self, inp: &AeroInput) -> AeroCoefficients {
        self.breakdown(inp).total
    }

    /// Coefficients with their parts.
    pub fn breakdown(&self, inp: &AeroInput) -> AnalyticBreakdown {
        self.breakdown_sc(inp, inp.alpha.sin_cos())
    }

    /// As [`Self::breakdown`], with (sin α, cos α) of `inp.alpha` given.
    #[inline]
    pub fn breakdown_sc(&self, inp: &AeroInput, (sa, ca): (f64, f64)) -> AnalyticBreakdown {
        let ge = &self.ground_effect;
        // sin(α + i) of the chord, from sin α and cos α (needed below anyway).
        let sin_chord = sa * self.incidence_sin_cos.1 + ca * self.incidence_sin_cos.0;
        let h_c = ge.height_at_sin(inp.height * self.inv_chord, sin_chord);
        let phi = ge.induced_drag_factor(h_c);
        let k_lift = ge.lift_factor(h_c);
        // Wing: the free-air slope (Helmbold) raised by the one ground-effect lift factor
        // (span and chord effects together, fitted to the lattice; ground_effect.rs).
        let slope = self.wing_slope_free * k_lift;
        let alpha_w = inp.alpha + self.alpha_w_offset;
        let cl_attached = slope * alpha_w;
        let sep = self.wing_separation.weight(alpha_w);
        // sin and cos of α_w = α + (i − α₀) by the angle sum, from those of α.
        let (so, co) = self.wing_offset_sin_cos;
        let (plate_cl, plate_cd) = flat_plate_sc((sa * co + ca * so, ca * co - sa * so));
        let wing_cl = (1.0 - sep) * cl_attached + sep * plate_cl;
        let wing_cd = self.cd0 + (1.0 - sep) * phi * cl_attached * cl_attached * self.wing_induced + sep * plate_cd;
        // Tail: downwash from the wing's lift, cut near the surface by the image vortices.
        let downwash = self.downwash_gain * phi * wing_cl;
        let inv_v = 1.0 / inp.airspeed.max(MIN_RATE_AIRSPEED);
        let alpha_t = inp.alpha + self.tail_incidence - downwash
            + self.elevator_effectiveness * inp.elevator
            + (inp.q * -self.tail_x * inv_v).atan();
        let tail_attached = self.tail_slope * alpha_t;
        let sep_t = self.tail_separation.weight(alpha_t);
        let (plate_cl_t, plate_cd_t) = flat_plate(alpha_t);
        let tail_cl = (1.0 - sep_t) * tail_attached + sep_t * plate_cl_t;
        let tail_cd = (1.0 - sep_t) * tail_attached * tail_attached * self.tail_induced + sep_t * plate_cd_t;
        // Moments about the CG from each force at its point: M = z F_x − x F_z.
        // Body-axis coefficients (paper eqs. 5–6) of each surface.
        let (wx, wz) = (wing_cl * sa - wing_cd * ca, -wing_cl * ca - wing_cd * sa);
        let (tx, tz) = (tail_cl * sa - tail_cd * ca, -tail_cl * ca - tail_cd * sa);
        let q_hat = inp.q * (0.5 * self.chord) * inv_v;
        let cm = self.cm0
            + ge.pitch_increment(h_c, wing_cl)
            + (self.ac_z * wx - self.ac_x * wz) * self.inv_chord
            + self.tail_ratio * (self.tail_z * tx - self.tail_x * tz) * self.inv_chord
            + self.cmq_wing * q_hat;
        AnalyticBreakdown {
            total: AeroCoefficients {
                cl: wing_cl + self.tail_ratio * tail_cl,
                cd: wing_cd + self.tail_ratio * tail_cd,
                cm,
            },
            wing_cl,
            tail_cl,
            downwash,
            induced_factor: phi,
            lift_factor: k_lift,
        }
    }

    /// Sample the model on a grid (q = 0) as CSV text in the table model's format:
    /// `alpha_deg,h_over_c,elevator_deg,cl,cd,cm`, at airspeed `v` (only rate terms use it).
    pub fn to_csv(&self, alphas_deg: &[f64], heights_over_chord: &[f64], elevators_deg: &[f64]) -> String {
        let mut out = String::from("alpha_deg,h_over_c,elevator_deg,cl,cd,cm\n");
        for &a in alphas_deg {
            for &hc in heights_over_chord {
                for &e in elevators_deg {
                    let c = self.coefficients(&AeroInput {
                        alpha: a.to_radians(),
                        airspeed: 40.0,
                        q: 0.0,
                        height: hc * self.chord,
                        elevator: e.to_radians(),
                    });
                    out.push_str(&format!("{a},{hc},{e},{:.10e},{:.10e},{:.10e}\n", c.cl, c.cd, c.cm));
                }
            }
        }
        out
    }

    /// Mean aerodynamic chord, m.
    pub fn chord(&self) -> f64 {
        self.chord
    }

    /// The pitch-damping derivative C_mq about the CG per unit q̂ = q c/(2V), small-angle:
    /// the wing's own plus the tail's −2 a_t (S_t/S) η (l_t/c)².
    pub fn cmq(&self) -> f64 {
        let lt = -self.tail_x / self.chord;
        self.cmq_wing - 2.0 * self.tail_slope * self.tail_ratio * lt * lt
    }
}

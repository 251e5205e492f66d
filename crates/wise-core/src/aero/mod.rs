//! Aerodynamics behind one interface (paper eqs. 5–8, MODEL.md §3): an analytic model
//! with ground effect, and a table model for DATCOM or CFD data.

pub mod analytic;
pub mod ground_effect;
pub mod ground_effect_fit;
pub mod stall;
pub mod table;
pub mod vlm;

pub use analytic::AnalyticAero;
pub use table::TableAero;

/// What an aerodynamic model needs to know about the flight condition.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroInput {
    /// Angle of attack of body x to the air, rad.
    pub alpha: f64,
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Pitch rate, rad/s.
    pub q: f64,
    /// Height of the wing's ground-effect reference point above the surface, m.
    pub height: f64,
    /// Elevator deflection, rad, positive trailing edge down.
    pub elevator: f64,
}

/// Coefficients on the wing area and chord, in wind axes, moment about the CG.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroCoefficients {
    /// Lift coefficient C_L.
    pub cl: f64,
    /// Drag coefficient C_D.
    pub cd: f64,
    /// Pitching-moment coefficient about the CG, C_m (positive nose up).
    pub cm: f64,
}

/// The aerodynamic model of a craft.
#[derive(Debug, Clone, PartialEq)]
pub enum AeroModel {
    /// The analytic ground-effect model.
    Analytic(AnalyticAero),
    /// Coefficients interpolated from tables.
    Table(TableAero),
}

impl AeroModel {
    /// Coefficients at a flight condition.
    #[inline]
    pub fn coefficients(&self, inp: &AeroInput) -> AeroCoefficients {
        self.coefficients_sc(inp, inp.alpha.sin_cos())
    }

    /// As [`Self::coefficients`], with (sin α, cos α) of `inp.alpha` given (the caller has them
    /// as w/V and u/V of the air-relative velocity, without a sine or cosine).
    #[inline]
    pub fn coefficients_sc(&self, inp: &AeroInput, alpha_sin_cos: (f64, f64)) -> AeroCoefficients {
        match self {
            AeroModel::Analytic(m) => m.breakdown_sc(inp, alpha_sin_cos).total,
            AeroModel::Table(m) => m.coefficients(inp),
        }
    }
}

/// Body-axis force coefficients from wind-axis ones (paper eqs. 5–6), from (sin α, cos α):
/// C_A = C_L sinα − C_D cosα, C_N = −C_L cosα − C_D sinα.
#[inline]
pub fn body_coefficients_sc(cl: f64, cd: f64, (s, c): (f64, f64)) -> (f64, f64) {
    (cl * s - cd * c, -cl * c - cd * s)
}

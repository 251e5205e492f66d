//! Domain randomisation: how one craft departs from its craft file over an episode (a task
//! file's `[randomize]`), drawn at each reset from the craft's own stream.
//!
//! What each entry of a [`Variation`] changes in the equations of motion
//! ([`crate::dynamics::Model::derivatives_varied`]):
//! - `mass_factor`: the mass in eqs. 1–2 and so the weight (the buoyancy comes from the immersed
//!   volume and does not change; the craft starts at the file's float, a heavier one settles);
//! - `iyy_factor`: the pitch inertia of eq. 3;
//! - `cg_shift_m`: the CG moved forward along body x by Δx. Every force's moment is still taken
//!   about the file's CG, where the weight now has the moment M = −Δx m g cosθ (nose down for a
//!   forward CG). The rigid body's equations stay written about the file's CG: the terms
//!   m Δx q̇ (heave), m Δx q² (surge) and m Δx² (inertia) of a moving reference point are left
//!   out, which is the usual small-offset form of a CG-position sweep (Etkin & Reid, *Dynamics
//!   of Flight*, 3rd ed. 1996, §2.4: the moment of the weight is the CG term that matters);
//! - `power_factor`: the power η P into the propellers (the thrust law makes the thrust of it);
//! - `aero_factor`: the aerodynamic force and moment (lift, drag and pitching moment together);
//! - `hydro_factor`: the hydrodynamic forces and moments: the planing pressure, the friction and
//!   the damping (for the `strip` hull its momentum and cross-flow forces); not the buoyancy
//!   (Archimedes, exact) nor the water's added mass (its inertia).
//!
//! The nominal variation (every factor 1, no shift) changes no bit of any result: the engine
//! takes the plain path for it, and the varied path multiplies by exactly 1.

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::error::{Result, WiseError};
use crate::weather::{draw_f64, Drawn};

/// One craft's departure from its craft file (see the module's documentation for what each
/// entry does). [`Variation::NOMINAL`]: none.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Variation {
    /// Mass over the file's; default 1.
    pub mass_factor: f64,
    /// Forward shift of the CG along body x, m; default 0.
    pub cg_shift_m: f64,
    /// Pitch inertia over the file's; default 1.
    pub iyy_factor: f64,
    /// Engine power over the file's; default 1.
    pub power_factor: f64,
    /// Aerodynamic force and moment over the model's; default 1.
    pub aero_factor: f64,
    /// Hydrodynamic force and moment over the model's; default 1.
    pub hydro_factor: f64,
}

/// Names of the entries of [`Variation::to_array`], in order (also the keys of a reset's info).
pub const VARIATION_NAMES: [&str; 6] = [
    "mass_factor",
    "cg_shift_m",
    "iyy_factor",
    "power_factor",
    "aero_factor",
    "hydro_factor",
];

impl Default for Variation {
    fn default() -> Self {
        Variation::NOMINAL
    }
}

impl Variation {
    /// The craft as its file says.
    pub const NOMINAL: Variation = Variation {
        mass_factor: 1.0,
        cg_shift_m: 0.0,
        iyy_factor: 1.0,
        power_factor: 1.0,
        aero_factor: 1.0,
        hydro_factor: 1.0,
    };

    /// Whether it is [`Variation::NOMINAL`].
    #[inline]
    pub fn is_nominal(&self) -> bool {
        *self == Variation::NOMINAL
    }

    /// The entries in the order of [`VARIATION_NAMES`].
    pub fn to_array(&self) -> [f64; VARIATION_NAMES.len()] {
        [
            self.mass_factor,
            self.cg_shift_m,
            self.iyy_factor,
            self.power_factor,
            self.aero_factor,
            self.hydro_factor,
        ]
    }

    /// From entries in the order of [`VARIATION_NAMES`] (the inverse of [`Variation::to_array`]).
    pub fn from_array(v: [f64; VARIATION_NAMES.len()]) -> Self {
        let [mass_factor, cg_shift_m, iyy_factor, power_factor, aero_factor, hydro_factor] = v;
        Variation {
            mass_factor,
            cg_shift_m,
            iyy_factor,
            power_factor,
            aero_factor,
            hydro_factor,
        }
    }
}

/// `[randomize]`: the range each entry of a [`Variation`] is drawn from per episode, uniformly
/// (a value: fixed; absent: nominal). E.g. `mass_factor = [0.9, 1.1]`, `cg_shift_m = [-0.1, 0.1]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomizeConfig {
    /// Mass over the file's, in [0.5, 2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_factor: Option<Drawn<f64>>,
    /// Forward CG shift, m, in [−1, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_shift_m: Option<Drawn<f64>>,
    /// Pitch inertia over the file's, in [0.5, 2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iyy_factor: Option<Drawn<f64>>,
    /// Engine power over the file's, in [0.5, 2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_factor: Option<Drawn<f64>>,
    /// Aerodynamic force and moment over the model's, in [0.5, 2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero_factor: Option<Drawn<f64>>,
    /// Hydrodynamic force and moment over the model's, in [0.5, 2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydro_factor: Option<Drawn<f64>>,
}

/// The largest forward or aft CG shift, m.
pub const MAX_CG_SHIFT_M: f64 = 1.0;
/// The range every factor must lie in.
pub const FACTOR_RANGE: (f64, f64) = (0.5, 2.0);

impl RandomizeConfig {
    /// The entries with their names, in the order of [`VARIATION_NAMES`].
    fn entries(&self) -> [Option<Drawn<f64>>; VARIATION_NAMES.len()] {
        [
            self.mass_factor,
            self.cg_shift_m,
            self.iyy_factor,
            self.power_factor,
            self.aero_factor,
            self.hydro_factor,
        ]
    }

    /// Whether every draw is the nominal craft.
    pub fn is_nominal(&self) -> bool {
        self.entries()
            .iter()
            .zip(Variation::NOMINAL.to_array())
            .all(|(e, nominal)| e.is_none_or(|d| d.bounds() == (nominal, nominal)))
    }

    /// Check every range; the error names the field (`randomize.<name>`).
    pub fn validate(&self) -> Result<()> {
        for (name, entry) in VARIATION_NAMES.iter().zip(self.entries()) {
            let Some(d) = entry else { continue };
            let (lo, hi) = d.bounds();
            let (min, max, what) = if *name == "cg_shift_m" {
                (-MAX_CG_SHIFT_M, MAX_CG_SHIFT_M, "m")
            } else {
                (FACTOR_RANGE.0, FACTOR_RANGE.1, "as a factor")
            };
            let inside = |v: f64| v.is_finite() && (min..=max).contains(&v);
            if !(inside(lo) && inside(hi) && lo <= hi) {
                let given = match d {
                    Drawn::Fixed(v) => format!("{v}"),
                    Drawn::Range([a, b]) => format!("[{a}, {b}]"),
                };
                return Err(WiseError::argument(
                    format!("randomize.{name}"),
                    format!("expected a value or a range [low, high] with {min} <= low <= high <= {max} ({what}), got {given}"),
                ));
            }
        }
        Ok(())
    }

    /// One episode's variation, drawn from `rng`: one uniform per entry given as a range of
    /// positive width, in the order of [`VARIATION_NAMES`] (nothing drawn for the others).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> Variation {
        let mut v = Variation::NOMINAL.to_array();
        for (slot, entry) in v.iter_mut().zip(self.entries()) {
            if let Some(d) = entry {
                *slot = draw_f64(d, rng);
            }
        }
        Variation::from_array(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn config(text: &str) -> RandomizeConfig {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn draws_stay_inside_their_ranges_and_fixed_entries_draw_nothing() {
        let c = config("mass_factor = [0.9, 1.1]\ncg_shift_m = 0.05\nhydro_factor = [0.8, 1.2]");
        c.validate().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut lone = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let v = c.draw(&mut rng);
            assert!((0.9..=1.1).contains(&v.mass_factor));
            assert!((0.8..=1.2).contains(&v.hydro_factor));
            assert_eq!(v.cg_shift_m, 0.05);
            assert_eq!((v.iyy_factor, v.power_factor, v.aero_factor), (1.0, 1.0, 1.0));
            // Two uniforms per draw, nothing for the fixed shift.
            lone.random::<f64>();
            lone.random::<f64>();
        }
        assert_eq!(rng.random::<u64>(), lone.random::<u64>());
    }

    #[test]
    fn bad_ranges_are_named() {
        for (text, field) in [
            ("mass_factor = [1.2, 1.1]", "randomize.mass_factor"),
            ("power_factor = 3.0", "randomize.power_factor"),
            ("cg_shift_m = [-2.0, 0.0]", "randomize.cg_shift_m"),
            ("aero_factor = nan", "randomize.aero_factor"),
        ] {
            match config(text).validate() {
                Err(WiseError::InvalidArgument { argument, .. }) => assert_eq!(argument, field),
                other => panic!("{text}: {other:?}"),
            }
        }
        assert!(toml::from_str::<RandomizeConfig>("mass = [0.9, 1.1]").is_err());
    }

    #[test]
    fn nominal_is_recognised() {
        assert!(RandomizeConfig::default().is_nominal());
        assert!(config("mass_factor = 1.0\ncg_shift_m = [0.0, 0.0]").is_nominal());
        assert!(!config("mass_factor = [1.0, 1.1]").is_nominal());
        assert!(Variation::default().is_nominal());
    }
}

//! The equations of motion (paper eqs. 1–4) as a pure function of state, controls and
//! surroundings, and the breakdown of every force and moment that enters them.

use std::sync::Arc;

use crate::aero::{body_coefficients_sc, AeroInput};
use crate::craft::Craft;
use crate::environment::Environment;
use crate::hydro::strip::AddedMass;
use crate::hydro::{hydro_forces_in, BodyForce, HydroMethod};
use crate::state::{Controls, StateVector, ELEVATOR, H, Q, THETA, THROTTLE, U, W, X};
use crate::variation::Variation;
use crate::weather::{air_relative_velocity, Local};

/// A craft in its surroundings with a chosen hydrodynamic method: everything the
/// right-hand side needs besides state and controls. Cheap to clone (the craft is shared).
#[derive(Debug, Clone)]
pub struct Model {
    /// The craft.
    pub craft: Arc<Craft>,
    /// Air, water, gravity.
    pub env: Environment,
    /// Water-force method.
    pub hydro: HydroMethod,
}

/// Every force and moment on a craft at one instant (body axes, about the CG), with the
/// quantities they were computed from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ForceBreakdown {
    /// Aerodynamic force and moment.
    pub aero: BodyForce,
    /// Hydrostatic buoyancy (the share not replaced by planing).
    pub hydrostatic: BodyForce,
    /// Savitsky planing pressure forces.
    pub planing: BodyForce,
    /// Water skin friction.
    pub friction: BodyForce,
    /// Heave and pitch damping of the water.
    pub damping: BodyForce,
    /// Thrust and its moment.
    pub thrust: BodyForce,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient about the CG.
    pub cm: f64,
    /// Height of the wing's reference point above the water, m (over waves: above the mean
    /// surface under its chord, [`crate::weather`]).
    pub wing_height: f64,
    /// Speed coefficient C_v.
    pub cv: f64,
    /// Planing weight, [0, 1].
    pub planing_weight: f64,
    /// Mean wetted length over beam of the forebody.
    pub lambda: f64,
    /// Immersed volume, m³.
    pub displaced_volume: f64,
    /// Added mass of the water in body axes (the `strip` method; zero for the others),
    /// moved to the left-hand side by [`Model::derivatives`].
    pub added_mass: AddedMass,
    /// Mean dynamic pressure over the wetted bottom over ½ρV² (see
    /// [`HydroForces::dynamic_pressure_ratio`](crate::hydro::HydroForces)). Below 1 wherever
    /// Bernoulli holds.
    pub dynamic_pressure_ratio: f64,
    /// Wetted area of the hull, m² (see [`HydroForces::wetted_area`](crate::hydro::HydroForces)).
    pub wetted_area: f64,
}

/// Names of the entries of [`ForceBreakdown::to_array`], in order.
pub const FORCE_NAMES: [&str; 30] = [
    "aero_fx",
    "aero_fz",
    "aero_m",
    "hydrostatic_fx",
    "hydrostatic_fz",
    "hydrostatic_m",
    "planing_fx",
    "planing_fz",
    "planing_m",
    "friction_fx",
    "friction_fz",
    "friction_m",
    "damping_fx",
    "damping_fz",
    "damping_m",
    "thrust_fx",
    "thrust_fz",
    "thrust_m",
    "hydro_fx",
    "hydro_fz",
    "hydro_m",
    "alpha",
    "airspeed",
    "cl",
    "cd",
    "wing_height",
    "cv",
    "planing_weight",
    "wetted_area",
    "dynamic_pressure_ratio",
];

impl ForceBreakdown {
    /// All water forces together.
    pub fn hydro(&self) -> BodyForce {
        self.hydrostatic
            .plus(self.planing)
            .plus(self.friction)
            .plus(self.damping)
    }

    /// Everything but gravity.
    pub fn total(&self) -> BodyForce {
        self.aero.plus(self.hydro()).plus(self.thrust)
    }

    /// The breakdown as a flat array in the order of [`FORCE_NAMES`].
    pub fn to_array(&self) -> [f64; FORCE_NAMES.len()] {
        let h = self.hydro();
        let f = |b: BodyForce| [b.fx, b.fz, b.m];
        let mut out = [0.0; FORCE_NAMES.len()];
        let parts = [
            self.aero,
            self.hydrostatic,
            self.planing,
            self.friction,
            self.damping,
            self.thrust,
            h,
        ];
        for (i, p) in parts.iter().enumerate() {
            out[3 * i..3 * i + 3].copy_from_slice(&f(*p));
        }
        out[21..].copy_from_slice(&[
            self.alpha,
            self.airspeed,
            self.cl,
            self.cd,
            self.wing_height,
            self.cv,
            self.planing_weight,
            self.wetted_area,
            self.dynamic_pressure_ratio,
        ]);
        out
    }
}

impl Model {
    /// A model of `craft` in `env` with water forces by `hydro`.
    pub fn new(craft: Arc<Craft>, env: Environment, hydro: HydroMethod) -> Self {
        Model { craft, env, hydro }
    }

    /// Every force and moment at state `s` (controls only matter through the actuator
    /// states inside `s`), over calm water in still air.
    pub fn forces(&self, s: &StateVector) -> ForceBreakdown {
        self.forces_in(s, &Local::CALM)
    }

    /// Every force and moment at state `s` in the weather `local` sees.
    pub fn forces_in(&self, s: &StateVector, local: &Local<'_>) -> ForceBreakdown {
        self.forces_varied(s, local, &Variation::NOMINAL)
    }

    /// Every force and moment at state `s` in the weather `local` sees, on the craft varied by
    /// `var` ([`crate::variation`]; the weight's moment of a CG shift is in
    /// [`Model::derivatives_varied`], not here).
    pub fn forces_varied(&self, s: &StateVector, local: &Local<'_>, var: &Variation) -> ForceBreakdown {
        let (st, ct) = s[THETA].sin_cos();
        self.forces_sc(s, st, ct, local, var)
    }

    /// As [`Model::forces_varied`], with sinθ and cosθ of the state given.
    #[inline]
    fn forces_sc(&self, s: &StateVector, st: f64, ct: f64, local: &Local<'_>, var: &Variation) -> ForceBreakdown {
        let craft = &*self.craft;
        let env = &self.env;
        let wing_height_mean = craft.wing_height_sc(s[H], st, ct);
        // Air-relative body velocity: the head wind W adds (W cosθ, W sinθ); the weather's
        // air adds its own (the mean wind at the wing's height, and the gust).
        let (ua, wa) = air_relative_velocity(s, st, ct, env.head_wind, local, wing_height_mean);
        let airspeed = (ua * ua + wa * wa).sqrt();
        let alpha = wa.atan2(ua);
        let wing_height = wing_height_mean - local.elevation_under_wing(craft, s[X], st, ct);
        let mut out = ForceBreakdown {
            alpha,
            airspeed,
            wing_height,
            ..ForceBreakdown::default()
        };
        if env.air_density > 0.0 && airspeed > 0.0 {
            // sin α and cos α of the air-relative velocity, without trigonometry.
            let alpha_sc = (wa / airspeed, ua / airspeed);
            let c = craft.aero.coefficients_sc(
                &AeroInput {
                    alpha,
                    airspeed,
                    q: s[Q],
                    height: wing_height,
                    elevator: s[ELEVATOR],
                },
                alpha_sc,
            );
            let qs = 0.5 * env.air_density * airspeed * airspeed * craft.wing_area() * var.aero_factor;
            let (ca, cn) = body_coefficients_sc(c.cl, c.cd, alpha_sc);
            out.aero = BodyForce {
                fx: qs * ca,
                fz: qs * cn,
                m: qs * craft.chord() * c.cm,
            };
            out.cl = c.cl;
            out.cd = c.cd;
            out.cm = c.cm;
        }
        let hf = hydro_forces_in(craft, env, self.hydro, s, st, ct, local);
        out.hydrostatic = hf.buoyancy;
        out.planing = hf.planing.scaled(var.hydro_factor);
        out.friction = hf.friction.scaled(var.hydro_factor);
        out.damping = hf.damping.scaled(var.hydro_factor);
        out.cv = hf.cv;
        out.planing_weight = hf.planing_weight;
        out.lambda = hf.lambda;
        out.displaced_volume = hf.displaced_volume;
        out.added_mass = hf.added_mass;
        out.dynamic_pressure_ratio = hf.dynamic_pressure_ratio;
        out.wetted_area = hf.wetted_area;
        let thrust = craft
            .propulsion
            .thrust_at_power(s[THROTTLE], var.power_factor, ua, env.air_density);
        let (fx, fz, m) = craft.propulsion.force(thrust);
        out.thrust = BodyForce { fx, fz, m };
        out
    }

    /// d(state)/dt at state `s` under controls `c` (paper eqs. 1–4 and the kinematics), over
    /// calm water in still air.
    /// With a water added mass (the `strip` method) the accelerations solve
    /// (M + A)(u̇, ẇ, q̇) = F + M a_kin instead; with none, the rigid body's equations as they are.
    #[inline]
    pub fn derivatives(&self, s: &StateVector, c: &Controls) -> StateVector {
        self.derivatives_in(s, c, &Local::CALM)
    }

    /// As [`Model::derivatives`], in the weather `local` sees.
    #[inline]
    pub fn derivatives_in(&self, s: &StateVector, c: &Controls, local: &Local<'_>) -> StateVector {
        let (st, ct) = s[THETA].sin_cos();
        let fb = self.forces_sc(s, st, ct, local, &Variation::NOMINAL);
        let f = fb.total();
        let inertia = (self.craft.mass(), self.craft.iyy());
        if fb.added_mass.is_zero() {
            self.rates(s, c, &f, inertia, st, ct)
        } else {
            self.rates_added_mass(s, c, &f, &fb.added_mass, inertia, st, ct)
        }
    }

    /// As [`Model::derivatives_in`], for the craft varied by `var` ([`crate::variation`]): its
    /// forces scaled, its mass and inertia, and the weight's moment about the file's CG when
    /// the CG is shifted, M = −Δx m g cosθ.
    #[inline]
    pub fn derivatives_varied(&self, s: &StateVector, c: &Controls, local: &Local<'_>, var: &Variation) -> StateVector {
        let (st, ct) = s[THETA].sin_cos();
        let fb = self.forces_sc(s, st, ct, local, var);
        let mut f = fb.total();
        let mass = self.craft.mass() * var.mass_factor;
        f.m -= var.cg_shift_m * mass * self.env.gravity * ct;
        let inertia = (mass, self.craft.iyy() * var.iyy_factor);
        if fb.added_mass.is_zero() {
            self.rates(s, c, &f, inertia, st, ct)
        } else {
            self.rates_added_mass(s, c, &f, &fb.added_mass, inertia, st, ct)
        }
    }

    /// The state derivative given the total non-gravity force `f` and the water's added
    /// mass `am` at `s` (as [`Model::derivatives_from`] when `am` is zero).
    #[inline]
    pub fn derivatives_with_added_mass(
        &self,
        s: &StateVector,
        c: &Controls,
        f: &BodyForce,
        am: &AddedMass,
    ) -> StateVector {
        let (st, ct) = s[THETA].sin_cos();
        let inertia = (self.craft.mass(), self.craft.iyy());
        if am.is_zero() {
            self.rates(s, c, f, inertia, st, ct)
        } else {
            self.rates_added_mass(s, c, f, am, inertia, st, ct)
        }
    }

    /// Rates with the added mass A on the left-hand side. The rigid-body rates are
    /// a_rb = M⁻¹ F + a_kin (a_kin the gravity and q × v terms of eqs. 1–3), so the body's
    /// equations M (a − a_kin) = F − A a give (M + A) a = M a_rb, solved by Cholesky on the
    /// stack (M + A is symmetric positive definite: A is a sum of m_a J Jᵀ ≥ 0).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn rates_added_mass(
        &self,
        s: &StateVector,
        c: &Controls,
        f: &BodyForce,
        am: &AddedMass,
        (m, iyy): (f64, f64),
        st: f64,
        ct: f64,
    ) -> StateVector {
        let mut d = self.rates(s, c, f, (m, iyy), st, ct);
        let mut mass = am.matrix();
        mass[(0, 0)] += m;
        mass[(1, 1)] += m;
        mass[(2, 2)] += iyy;
        let rhs = nalgebra::Vector3::new(m * d[U], m * d[W], iyy * d[Q]);
        if let Some(ch) = mass.cholesky() {
            let a = ch.solve(&rhs);
            d[U] = a[0];
            d[W] = a[1];
            d[Q] = a[2];
        }
        d
    }

    /// The state derivative given the total non-gravity force `f` at `s`.
    #[inline]
    pub fn derivatives_from(&self, s: &StateVector, c: &Controls, f: &BodyForce) -> StateVector {
        let (st, ct) = s[THETA].sin_cos();
        self.rates(s, c, f, (self.craft.mass(), self.craft.iyy()), st, ct)
    }

    #[inline]
    /// Rates of the rigid body of mass `m` (kg) and pitch inertia `iyy` (kg m²).
    fn rates(
        &self,
        s: &StateVector,
        c: &Controls,
        f: &BodyForce,
        (m, iyy): (f64, f64),
        st: f64,
        ct: f64,
    ) -> StateVector {
        let craft = &*self.craft;
        let g = self.env.gravity;
        let (u, w, q) = (s[U], s[W], s[Q]);
        let mut d = StateVector::zeros();
        d[X] = u * ct + w * st;
        d[H] = u * st - w * ct;
        d[U] = f.fx / m - q * w - g * st;
        d[W] = f.fz / m + q * u + g * ct;
        d[THETA] = q;
        d[Q] = f.m / iyy;
        d[THROTTLE] = craft.actuators.throttle_rate_of(s[THROTTLE], c.throttle);
        d[ELEVATOR] = craft.actuators.elevator_rate_of(s[ELEVATOR], c.elevator);
        d
    }
}

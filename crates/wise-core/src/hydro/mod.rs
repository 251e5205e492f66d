//! Water forces on the hull: hydrostatics (transitional mode, paper eqs. 9–12), planing
//! (eqs. 13–28), skin friction and heave/pitch damping, combined by the chosen method.
//!
//! Buoyancy is never counted twice: in the planing method the forebody's hydrostatic
//! buoyancy is blended out exactly as Savitsky's lift (whose second term is the buoyant
//! part) is blended in, by one weight that rises smoothly with C_v and the trim.

pub mod friction;
pub mod hull;
pub mod hydrostatics;
pub mod planing;
pub mod preplaning;
pub mod strip;
pub mod towing;

use std::str::FromStr;

use crate::craft::Craft;
use crate::environment::Environment;
use crate::error::WiseError;
use crate::smooth::smoothstep;
use crate::state::{StateVector, H, Q, THETA, U, W};
use crate::weather::{hull_water_plane, relative_to_plane, Local};
use friction::schoenherr_cf;
use hydrostatics::Immersion;
use planing::{
    savitsky_blended, shuford_buoyant_lift_at, wetted_beam_at, wetted_lengths_at, PlaningInput, VeeAngles,
    SHUFORD_TRIM_DEG,
};

/// How the water forces are modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HydroMethod {
    /// The paper's method 1 ("full hydrostatic"): buoyancy at all speeds, plus heave and
    /// pitch damping; no water resistance, as in the paper (its Fig. 25 axial force is the
    /// tilted buoyancy alone). The reference for reproducing the paper's take-off.
    Hydrostatic,
    /// The paper's method 2, working: hydrostatics with Schoenherr skin friction on the
    /// wetted hull, blended into Savitsky planing (its own friction, Shuford's low-trim
    /// buoyancy) around C_v = 3. The realistic model.
    #[default]
    Planing,
    /// A dynamic planing hull by 2-D+t strip theory (Zarnick 1978, Garme 2005; see
    /// [`strip`]): wedge added mass with Wagner's pile-up, cross-flow drag, planing
    /// buoyancy and Schoenherr friction, section by section; its added mass goes to the
    /// left-hand side of the equations of motion. Porpoising and slamming come out of it.
    Strip,
}

impl HydroMethod {
    /// Every method.
    pub const ALL: [HydroMethod; 3] = [HydroMethod::Hydrostatic, HydroMethod::Planing, HydroMethod::Strip];

    /// The method's name as used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            HydroMethod::Hydrostatic => "hydrostatic",
            HydroMethod::Planing => "planing",
            HydroMethod::Strip => "strip",
        }
    }
}

impl FromStr for HydroMethod {
    type Err = WiseError;
    fn from_str(s: &str) -> Result<Self, WiseError> {
        match s {
            "hydrostatic" => Ok(HydroMethod::Hydrostatic),
            "planing" => Ok(HydroMethod::Planing),
            "strip" => Ok(HydroMethod::Strip),
            other => Err(WiseError::argument(
                "hydro",
                format!("unknown hydro method `{other}` (expected \"hydrostatic\", \"planing\" or \"strip\")"),
            )),
        }
    }
}

/// The planing weight rises from 0 to 1 between these speed coefficients (the paper's
/// critical C_v = 3 in the middle).
pub const PLANING_CV_BLEND: (f64, f64) = (2.5, 3.5);
/// ... and between these trims, deg: below 1° the bow is handled by hydrostatics.
pub const PLANING_TRIM_BLEND_DEG: (f64, f64) = (1.0, 2.5);

/// Names of the hull's regimes, as [`regime`] gives them.
pub const REGIME_NAMES: [&str; 5] = ["airborne", "hydrostatic", "transitional", "blending", "planing"];

/// The regime of a hull whose lowest point is `clearance` m above the water, at speed
/// coefficient `cv` under `method`: airborne (clear of the water); on the water,
/// hydrostatic (method 1, buoyancy only), or for method 2 transitional (below
/// [`PLANING_CV_BLEND`]), blending (inside it) or planing (above it). An index into
/// [`REGIME_NAMES`].
pub fn regime(method: HydroMethod, cv: f64, clearance: f64) -> usize {
    if clearance > 0.0 {
        0
    } else if method == HydroMethod::Hydrostatic {
        1
    } else if cv < PLANING_CV_BLEND.0 {
        2
    } else if cv < PLANING_CV_BLEND.1 {
        3
    } else {
        4
    }
}

/// A force and moment in body axes: F_x forward, F_z down, N; M nose up, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyForce {
    /// Axial force, N.
    pub fx: f64,
    /// Normal force (down), N.
    pub fz: f64,
    /// Pitching moment about the CG, N·m.
    pub m: f64,
}

impl BodyForce {
    /// Sum.
    #[inline]
    pub fn plus(self, o: BodyForce) -> BodyForce {
        BodyForce {
            fx: self.fx + o.fx,
            fz: self.fz + o.fz,
            m: self.m + o.m,
        }
    }

    /// Scaled by `k`.
    #[inline]
    pub fn scaled(self, k: f64) -> BodyForce {
        BodyForce {
            fx: self.fx * k,
            fz: self.fz * k,
            m: self.m * k,
        }
    }

    /// An Earth-frame force (horizontal `fh` forward, vertical `fv` up) acting at body
    /// point (x, z), for pitch `theta`.
    #[inline]
    pub fn from_earth(fh: f64, fv: f64, x: f64, z: f64, theta: f64) -> BodyForce {
        let (s, c) = theta.sin_cos();
        Self::from_earth_sc(fh, fv, x, z, s, c)
    }

    /// As [`BodyForce::from_earth`], with sinθ and cosθ given.
    #[inline]
    pub fn from_earth_sc(fh: f64, fv: f64, x: f64, z: f64, s: f64, c: f64) -> BodyForce {
        let fx = fh * c + fv * s;
        let fz = fh * s - fv * c;
        BodyForce {
            fx,
            fz,
            m: z * fx - x * fz,
        }
    }

    /// Earth-frame components (horizontal forward, vertical up) at pitch `theta`.
    #[inline]
    pub fn to_earth(self, theta: f64) -> (f64, f64) {
        let (s, c) = theta.sin_cos();
        (self.fx * c + self.fz * s, self.fx * s - self.fz * c)
    }
}

/// The water forces on a craft at one instant, by component, with the planing state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HydroForces {
    /// Hydrostatic buoyancy actually applied.
    pub buoyancy: BodyForce,
    /// Savitsky pressure lift and drag (with its buoyant share).
    pub planing: BodyForce,
    /// Skin friction (transitional and planing) and, with the planing method, the hull's
    /// pre-planing residuary resistance on its displacement share
    /// ([`preplaning::ResiduaryResistance`]).
    pub friction: BodyForce,
    /// Heave and pitch damping.
    pub damping: BodyForce,
    /// Speed coefficient C_v = V/√(g b).
    pub cv: f64,
    /// Trim of the forebody bottom τ = θ + θ_b0, deg.
    pub trim_deg: f64,
    /// Mean wetted length over beam of the forebody as a planing surface, on the beam it planes
    /// on: the hull's beam with the chines wet, the wetted beam at the step with them dry
    /// ([`planing::wetted_beam`]).
    pub lambda: f64,
    /// Weight of the planing model in the forebody, [0, 1].
    pub planing_weight: f64,
    /// Total immersed volume of the hull, m³.
    pub displaced_volume: f64,
    /// Added mass of the water (strip method; zero for the others).
    pub added_mass: strip::AddedMass,
    /// Mean dynamic pressure over the wetted bottom over ½ρV²: the strip method's from its
    /// sections; the planing method's is Savitsky's dynamic lift (times its weight) over the
    /// wetted planing bottom λ b_w²/cosβ (b_w the beam it planes on, see `lambda`), which the
    /// planing model holds below cosτ cosβ < 1 (the stagnation bound); 0 for the hydrostatic
    /// method and off the water.
    pub dynamic_pressure_ratio: f64,
    /// Wetted area of the hull, m²: the hydrostatic wetted surface, with the forebody's replaced
    /// by Savitsky's wetted bottom λ b_w²/cosβ in proportion to the planing weight; the strip
    /// method's wetted bottom.
    pub wetted_area: f64,
}

impl HydroForces {
    /// Everything together.
    #[inline]
    pub fn total(&self) -> BodyForce {
        self.buoyancy.plus(self.planing).plus(self.friction).plus(self.damping)
    }
}

/// Buoyancy of an immersion: ρ g D upwards through the centroid (eqs. 10–12).
#[inline]
fn buoyancy(im: &Immersion, rho_g: f64, st: f64, ct: f64) -> BodyForce {
    if im.volume <= 0.0 {
        return BodyForce::default();
    }
    let (cx, cz) = im.centroid();
    BodyForce::from_earth_sc(0.0, rho_g * im.volume, cx, cz, st, ct)
}

/// Skin friction of an immersion moving at body speed `u`: ½ρ u|u| S (C_f + ΔC_f) aft,
/// applied at the centroid's depth, with Re on the wetted length.
#[inline]
fn skin_friction(im: &Immersion, u: f64, env: &Environment, roughness: f64) -> BodyForce {
    if im.wetted_area <= 0.0 || u == 0.0 {
        return BodyForce::default();
    }
    let re = u.abs() * im.wetted_length / env.water_viscosity;
    let cf = schoenherr_cf(re) + roughness;
    let fx = -0.5 * env.water_density * u * u.abs() * im.wetted_area * cf;
    let (_, cz) = im.centroid();
    BodyForce {
        fx,
        fz: 0.0,
        m: cz * fx,
    }
}

/// Damping per unit waterplane area and vertical speed, kg/(m²·s), such that heave at
/// static float has the craft's damping ratio ζ: c = 2ζ √(ρ g m / A_wp).
#[inline]
pub fn damping_coefficient(craft: &Craft, env: &Environment) -> f64 {
    craft.damping_per_area * (env.water_density * env.gravity).sqrt()
}

/// The water forces on `craft` in state `s`.
pub fn hydro_forces(craft: &Craft, env: &Environment, method: HydroMethod, s: &StateVector) -> HydroForces {
    let (st, ct) = s[THETA].sin_cos();
    hydro_forces_sc(craft, env, method, s, st, ct)
}

/// The water forces on `craft` in state `s` (sinθ, cosθ given) over the sea `local` sees:
/// over calm water [`hydro_forces_sc`]; over waves the `strip` hull meets the surface
/// section by section, the others the sea's mean plane under the keel
/// ([`crate::weather`] explains both).
#[inline]
pub fn hydro_forces_in(
    craft: &Craft,
    env: &Environment,
    method: HydroMethod,
    s: &StateVector,
    st: f64,
    ct: f64,
    local: &Local<'_>,
) -> HydroForces {
    let Some(sea) = local.sea else {
        return hydro_forces_sc(craft, env, method, s, st, ct);
    };
    if method == HydroMethod::Strip {
        return strip::strip_forces(craft, env, s, st, ct, &strip::WaveSurface { sea, t: local.t }).0;
    }
    let (plane, xr) = hull_water_plane(craft, s, st, ct, local).expect("a sea");
    let (r, sr, cr) = relative_to_plane(s, st, ct, &plane, xr);
    hydro_forces_sc(craft, env, method, &r, sr, cr)
}

/// As [`hydro_forces`], with sinθ and cosθ of the state given.
pub fn hydro_forces_sc(
    craft: &Craft,
    env: &Environment,
    method: HydroMethod,
    s: &StateVector,
    st: f64,
    ct: f64,
) -> HydroForces {
    if method == HydroMethod::Strip {
        return strip::hydro_forces(craft, env, s, st, ct);
    }
    let theta = s[THETA];
    let hull = &craft.hull;
    let vx = s[U] * ct + s[W] * st;
    let vh = s[U] * st - s[W] * ct;
    let cv = vx.max(0.0) / (env.gravity * hull.beam).sqrt();
    let trim_deg = (theta + hull.bottom_angle).to_degrees();
    let mut out = HydroForces {
        cv,
        trim_deg,
        ..HydroForces::default()
    };
    if env.water_density <= 0.0 || hull::lowest_point_height(&craft.keel_corners, s[H], st, ct) >= 0.0 {
        return out;
    }
    let rho_g = env.water_density * env.gravity;
    let roughness = craft.config.hull.roughness_allowance;
    let (fore, aft) = craft.tables.lookup(s[H], theta);
    out.displaced_volume = fore.volume + aft.volume;

    // Damping: −c ∫ B(x) (ḣ + q x cosθ) dx, vertically, over the whole waterplane.
    let c = damping_coefficient(craft, env);
    let wp = fore.plus(&aft);
    let f_up = -c * (wp.waterplane * vh + wp.waterplane_x * s[Q] * ct);
    let m_damp = -c * (wp.waterplane_x * vh * ct + wp.waterplane_xx * s[Q] * ct * ct);
    out.damping = BodyForce {
        fx: f_up * st,
        fz: -f_up * ct,
        m: m_damp,
    };

    // Afterbody: always hydrostatic.
    let aft_b = buoyancy(&aft, rho_g, st, ct);
    let fore_b = buoyancy(&fore, rho_g, st, ct);

    let w = match method {
        HydroMethod::Hydrostatic | HydroMethod::Strip => 0.0,
        HydroMethod::Planing => {
            smoothstep(cv, PLANING_CV_BLEND.0, PLANING_CV_BLEND.1)
                * smoothstep(trim_deg, PLANING_TRIM_BLEND_DEG.0, PLANING_TRIM_BLEND_DEG.1)
        }
    };
    out.planing_weight = w;
    out.wetted_area = aft.wetted_area + fore.wetted_area;
    out.buoyancy = aft_b.plus(fore_b.scaled(1.0 - w));
    if method == HydroMethod::Planing {
        let aft_f = skin_friction(&aft, s[U], env, roughness);
        let fore_f = skin_friction(&fore, s[U], env, roughness);
        out.friction = aft_f.plus(fore_f.scaled(1.0 - w));
        if let Some(rr) = &craft.residuary {
            // The pre-planing residuary resistance of the displacement share, along body x at
            // the depth of the centre of buoyancy (as the friction).
            let r = rr.force(vx.abs(), out.displaced_volume, env.water_density, env.gravity) * (1.0 - w);
            let fx = -r * s[U].signum();
            let (_, cz) = wp.centroid();
            out.friction = out.friction.plus(BodyForce {
                fx,
                fz: 0.0,
                m: cz * fx,
            });
        }
    }
    if w > 0.0 {
        let (p, f, lambda, lift_dynamic, bottom) = planing_forebody(craft, env, s, vx, vh, st, ct);
        out.planing = p.scaled(w);
        out.friction = out.friction.plus(f.scaled(w));
        out.lambda = lambda;
        out.wetted_area = aft.wetted_area + (1.0 - w) * fore.wetted_area + w * bottom;
        let q_bar = 0.5 * env.water_density * vx * vx;
        if bottom > 0.0 && q_bar > 0.0 {
            out.dynamic_pressure_ratio = w * lift_dynamic / (q_bar * bottom);
        }
    }
    out
}

/// Savitsky's forces on the forebody as a planing surface whose transom is the step:
/// (pressure lift and drag, friction, λ, Savitsky's dynamic lift in N, the wetted bottom in m²),
/// body axes about the CG.
///
/// The surface planes on the beam b with the chines wet; with them dry (l_c = 0) it planes on
/// the narrower vee the water really wets, of width b_w = π d/(tanβ cosτ) at the step (d the
/// keel draft there; [`planing::wetted_beam`]: Savitsky's 1964 spray-root line, eq. 18, read
/// at the transom, i.e. Wagner's pile-up), and Savitsky's equations are evaluated on that
/// width: λ = l_k/(2 b_w), C_v = V/√(g b_w), b_w² in the lift, friction and Shuford's wedge.
/// b_w reaches b exactly as the chines start to wet, so nothing jumps there. The wetted
/// bottom is λ b_w²/cosβ: his eq. 20's area with the chines wet, the wetted triangle
/// l_k b_w/2 over cosβ with them dry.
fn planing_forebody(
    craft: &Craft,
    env: &Environment,
    s: &StateVector,
    speed: f64,
    vh: f64,
    st: f64,
    ct: f64,
) -> (BodyForce, BodyForce, f64, f64, f64) {
    let hull = &craft.hull;
    let theta = s[THETA];
    let draft = -(s[H] + hull.step_x * st - hull.step_z * ct);
    let tau = (theta + hull.bottom_angle).max(planing::validity::TRIM_MIN_DEG.to_radians());
    let angles = VeeAngles::with_tan_deadrise(tau, hull.tan_deadrise);
    let (lk, lc) = wetted_lengths_at(draft, &angles, hull.beam);
    let lk = lk.min(craft.config.hull.forebody_length_m);
    let lc = lc.min(lk);
    // The beam the surface planes on: the hull's with the chines wet, the spray root's width
    // at the step with them dry.
    let beam = wetted_beam_at(lk, &angles, hull.beam);
    if lk <= 0.0 || beam <= 0.0 {
        return (BodyForce::default(), BodyForce::default(), 0.0, 0.0, 0.0);
    }
    let lambda = (lk + lc) / (2.0 * beam);
    // Upward velocity of the middle of the wetted keel, for the dynamic trim.
    let (sb, cb) = (craft.bottom_angle_sin_cos.0, craft.bottom_angle_sin_cos.1);
    let x_mid = hull.step_x + 0.5 * lk * cb;
    let v_up = vh + s[Q] * x_mid * ct;
    let heave_angle_deg = (-v_up).atan2(speed.max(1.0)).to_degrees();
    let inp = PlaningInput {
        speed,
        trim_deg: tau.to_degrees(),
        lambda,
        beam,
        deadrise_deg: hull.deadrise.to_degrees(),
        rho: env.water_density,
        g: env.gravity,
        nu: env.water_viscosity,
        roughness: craft.config.hull.roughness_allowance,
        heave_angle_deg,
    };
    // At low trim the buoyant lift blends into Shuford's prism (one Savitsky evaluation).
    let shuford_share = 1.0 - smoothstep(inp.trim_deg, SHUFORD_TRIM_DEG - 1.0, SHUFORD_TRIM_DEG + 1.0);
    let f = savitsky_blended(&inp, |savitsky_buoyant| {
        if shuford_share > 0.0 {
            let lam_c = lambda.min(planing::validity::LAMBDA_MAX) / lambda;
            let sh = shuford_buoyant_lift_at(lk * lam_c, lc * lam_c, &angles, beam, env.water_density, env.gravity);
            (1.0 - shuford_share) * savitsky_buoyant + shuford_share * sh
        } else {
            savitsky_buoyant
        }
    });
    let x_cp = hull.step_x + f.cp_from_step * cb;
    let z_cp = hull.step_z - f.cp_from_step * sb;
    let pressure = BodyForce::from_earth_sc(-f.pressure_drag, f.lift, x_cp, z_cp, st, ct);
    let friction = BodyForce::from_earth_sc(-f.friction_drag, 0.0, x_cp, z_cp, st, ct);
    let bottom = lambda * beam * beam / hull.deadrise.cos();
    (pressure, friction, lambda, f.lift_dynamic, bottom)
}

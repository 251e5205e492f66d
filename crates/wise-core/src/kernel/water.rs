//! The calm-water forces of the `planing` hull over lanes of craft: the kernel's wet regime.
//!
//! The same equations as the scalar [`crate::hydro::hydro_forces_sc`] for
//! [`HydroMethod::Planing`] over calm water (hydrostatic tables for buoyancy and damping,
//! Schoenherr friction and the pre-planing residuary resistance of the displacement share,
//! blended into Savitsky's planing forebody with Shuford's low-trim buoyancy; the formulas and
//! their sources are cited there and in [`crate::hydro::planing`]), with the branches turned into
//! selects. Two pieces stay scalar calls, once per wet lane: the two hydrostatic table lookups
//! (a gather of eight channels on a (height, pitch) grid, inlined so that the channels are
//! interpolated with the caller's vector instructions) and the residuary resistance (a table in
//! the volumetric Froude number, only while the planing weight is below 1); Schoenherr's C_f
//! interpolates its table in lanes, gathering only the two nodes. Differences from the scalar
//! path come from the lane functions ([`super::math`]: sin/cos, atan2, the powers through ln and
//! exp, and log₁₀ Re through ln) and from the trim's sine and cosine, taken by the angle sum
//! from the pitch's and, for Savitsky's clamped trim, from the forebody's (the same angle, not
//! rounded through degrees), a few ulp each.

use std::sync::Arc;

use super::vector::{minus, over, LaneMask, Vector};
use crate::craft::Craft;
use crate::dynamics::Model;
use crate::hydro::friction::{schoenherr_cf, schoenherr_table, MAX_TABLE_REYNOLDS, MIN_REYNOLDS};
use crate::hydro::hydrostatics::Immersion;
use crate::hydro::planing::{validity, SHUFORD_TRIM_DEG};
use crate::hydro::{damping_coefficient, HydroMethod, PLANING_CV_BLEND, PLANING_TRIM_BLEND_DEG};
use crate::state::{H, Q, STATE_DIM, THETA, U, W};

/// The most lanes of any [`Vector`] (the scratch width of the table gathers).
const MAX_LANES: usize = 8;

/// Everything about the hull and the water that the wet equations need, hoisted once per
/// engine.
#[derive(Debug, Clone)]
pub struct WaterConstants {
    /// The craft (its hydrostatic tables and residuary resistance).
    craft: Arc<Craft>,
    /// Water density, kg/m³ (> 0).
    rho: f64,
    /// Gravity, m/s².
    g: f64,
    /// Kinematic viscosity of the water, m²/s.
    nu: f64,
    /// Damping per unit waterplane area and vertical speed, kg/(m² s).
    damping: f64,
    /// ITTC correlation allowance ΔC_f.
    roughness: f64,
    /// √(g b) of the hull's beam, m/s.
    sqrt_g_beam: f64,
    /// Hull beam, m.
    beam: f64,
    /// Forebody bottom angle to the datum, rad.
    bottom_angle: f64,
    /// (sin, cos) of the bottom angle.
    bottom_sin_cos: (f64, f64),
    /// tan β of the forebody deadrise.
    tan_deadrise: f64,
    /// Savitsky's deadrise β, deg, clamped to his validity box.
    beta_deg: f64,
    /// cos β of the clamped deadrise.
    cos_beta: f64,
    /// The step (transom of the forebody's planing surface), body (x, z), m.
    step: (f64, f64),
    /// Forebody length, step to bow, m.
    forebody_length: f64,
    /// (sin, cos) of Savitsky's least trim, [`validity::TRIM_MIN_DEG`].
    min_trim_sin_cos: (f64, f64),
    /// (sin, cos) of Savitsky's largest trim, [`validity::TRIM_MAX_DEG`].
    max_trim_sin_cos: (f64, f64),
}

impl WaterConstants {
    /// The constants of `model`, or `None` when the wet kernel does not cover it: a hull method
    /// other than `planing`, or no water.
    pub fn new(model: &Model) -> Option<Self> {
        let env = &model.env;
        if model.hydro != HydroMethod::Planing || env.water_density.is_nan() || env.water_density <= 0.0 {
            return None;
        }
        let craft = model.craft.clone();
        let hull = &craft.hull;
        let beta_deg = hull.deadrise.to_degrees().clamp(0.0, validity::DEADRISE_MAX_DEG);
        Some(WaterConstants {
            rho: env.water_density,
            g: env.gravity,
            nu: env.water_viscosity,
            damping: damping_coefficient(&craft, env),
            roughness: craft.config.hull.roughness_allowance,
            sqrt_g_beam: (env.gravity * hull.beam).sqrt(),
            beam: hull.beam,
            bottom_angle: hull.bottom_angle,
            bottom_sin_cos: craft.bottom_angle_sin_cos,
            tan_deadrise: hull.tan_deadrise,
            beta_deg,
            cos_beta: beta_deg.to_radians().cos(),
            step: (hull.step_x, hull.step_z),
            forebody_length: craft.config.hull.forebody_length_m,
            min_trim_sin_cos: validity::TRIM_MIN_DEG.to_radians().sin_cos(),
            max_trim_sin_cos: validity::TRIM_MAX_DEG.to_radians().sin_cos(),
            craft,
        })
    }
}

/// A body-axis force over lanes: (X, Z, M), N and N m.
#[derive(Debug, Clone, Copy)]
pub struct LaneForce<V> {
    /// Along body x, N.
    pub fx: V,
    /// Along body z (down), N.
    pub fz: V,
    /// Pitching moment, N m.
    pub m: V,
}

impl<V: Vector> LaneForce<V> {
    /// No force on any lane.
    #[inline(always)]
    pub fn zero() -> Self {
        let zero = V::splat(0.0);
        LaneForce {
            fx: zero,
            fz: zero,
            m: zero,
        }
    }

    #[inline(always)]
    fn plus(self, o: Self) -> Self {
        LaneForce {
            fx: self.fx + o.fx,
            fz: self.fz + o.fz,
            m: self.m + o.m,
        }
    }

    #[inline(always)]
    fn scaled(self, k: V) -> Self {
        LaneForce {
            fx: self.fx * k,
            fz: self.fz * k,
            m: self.m * k,
        }
    }

    /// This force on the lanes of `keep`, zero on the others.
    #[inline(always)]
    fn only(self, keep: V::Mask) -> Self {
        let zero = V::splat(0.0);
        LaneForce {
            fx: keep.select(self.fx, zero),
            fz: keep.select(self.fz, zero),
            m: keep.select(self.m, zero),
        }
    }

    /// [`crate::hydro::BodyForce::from_earth_sc`]: an Earth-frame force (horizontal `fh`
    /// forward, vertical `fv` up) at body point (x, z).
    #[inline(always)]
    fn from_earth(fh: V, fv: V, x: V, z: V, st: V, ct: V) -> Self {
        let fx = fh * ct + fv * st;
        let fz = fh * st - fv * ct;
        LaneForce {
            fx,
            fz,
            m: z * fx - x * fz,
        }
    }
}

/// One part's immersion over lanes ([`crate::hydro::hydrostatics::Immersion`]).
#[derive(Debug, Clone, Copy)]
struct LaneImmersion<V> {
    volume: V,
    volume_x: V,
    volume_z: V,
    wetted_area: V,
    waterplane: V,
    waterplane_x: V,
    waterplane_xx: V,
    wetted_length: V,
}

impl<V: Vector> LaneImmersion<V> {
    /// The centroid (x, z), m; (0, 0) where nothing is immersed.
    #[inline(always)]
    fn centroid(&self) -> (V, V) {
        let some = self.volume.gt(V::splat(0.0));
        let zero = V::splat(0.0);
        (
            some.select(self.volume_x / self.volume, zero),
            some.select(self.volume_z / self.volume, zero),
        )
    }

    /// Buoyancy ρ g D up through the centroid (the scalar `buoyancy`).
    #[inline(always)]
    fn buoyancy(&self, rho_g: f64, st: V, ct: V) -> LaneForce<V> {
        let (cx, cz) = self.centroid();
        let zero = V::splat(0.0);
        LaneForce::from_earth(zero, self.volume * rho_g, cx, cz, st, ct).only(self.volume.gt(zero))
    }
}

/// Forebody and afterbody immersions of the lanes of `wet` at the lanes' (h, θ), by the craft's
/// tables; zero on the other lanes.
#[inline(always)]
fn immersions<V: Vector>(craft: &Craft, s: &[V; STATE_DIM], wet: V::Mask) -> (LaneImmersion<V>, LaneImmersion<V>) {
    let mut fore = [[0.0; MAX_LANES]; Immersion::CHANNELS];
    let mut aft = [[0.0; MAX_LANES]; Immersion::CHANNELS];
    for l in 0..V::LANES {
        if wet.lane(l) {
            let (f, a) = craft.tables.lookup(s[H].lane(l), s[THETA].lane(l));
            for (c, (fv, av)) in f.to_array().into_iter().zip(a.to_array()).enumerate() {
                fore[c][l] = fv;
                aft[c][l] = av;
            }
        }
    }
    let part = |p: [[f64; MAX_LANES]; Immersion::CHANNELS]| LaneImmersion {
        volume: V::from_fn(|l| p[0][l]),
        volume_x: V::from_fn(|l| p[1][l]),
        volume_z: V::from_fn(|l| p[2][l]),
        wetted_area: V::from_fn(|l| p[3][l]),
        waterplane: V::from_fn(|l| p[4][l]),
        waterplane_x: V::from_fn(|l| p[5][l]),
        waterplane_xx: V::from_fn(|l| p[6][l]),
        wetted_length: V::from_fn(|l| p[7][l]),
    };
    (part(fore), part(aft))
}

/// Schoenherr's C_f ([`schoenherr_cf`]) at Reynolds numbers `re`, on the lanes of `on` (0 on the
/// others): the same linear interpolation of 1/√C_f in log₁₀ Re on the same table, log₁₀ Re by
/// the lanes' [`ln`] (a few ulp from libm's `log10`, which moves C_f by about 1e-14 of itself).
/// Lanes beyond the table (Re above [`MAX_TABLE_REYNOLDS`], or NaN) take the scalar function.
#[inline(always)]
fn schoenherr<V: Vector>(re: V, on: V::Mask) -> V {
    let re = on.select(re.max(V::splat(MIN_REYNOLDS)), V::splat(MIN_REYNOLDS));
    if !(re.le(V::splat(MAX_TABLE_REYNOLDS)).all()) {
        return V::from_fn(|l| if on.lane(l) { schoenherr_cf(re.lane(l)) } else { 0.0 });
    }
    let (axis, inv_sqrt) = schoenherr_table();
    let last = (axis.n - 1) as f64;
    let f = ((re.ln() * std::f64::consts::LOG10_E - axis.start) / axis.step).clamp(0.0, last);
    // Each lane's node taken out of the vector once, for the two gathers and the fraction.
    let mut node = [0usize; MAX_LANES];
    for (l, n) in node.iter_mut().enumerate().take(V::LANES) {
        *n = (f.lane(l) as usize).min(axis.n - 2);
    }
    let lo = V::from_fn(|l| inv_sqrt[node[l]]);
    let hi = V::from_fn(|l| inv_sqrt[node[l] + 1]);
    let at = V::from_fn(|l| node[l] as f64);
    let x = lo + (hi - lo) * (f - at);
    on.select(over(1.0, x * x), V::splat(0.0))
}

/// Skin friction of an immersion at body speed `u` (the scalar `skin_friction`), on the lanes of
/// `wet`.
#[inline(always)]
fn skin_friction<V: Vector>(k: &WaterConstants, im: &LaneImmersion<V>, u: V, wet: V::Mask) -> LaneForce<V> {
    let zero = V::splat(0.0);
    let on = wet & im.wetted_area.gt(zero) & !u.eq(zero);
    let re = u.abs() * im.wetted_length / k.nu;
    let cf = schoenherr(re, on) + k.roughness;
    let fx = -(u * (0.5 * k.rho)) * u.abs() * im.wetted_area * cf;
    let (_, cz) = im.centroid();
    LaneForce {
        fx,
        fz: zero,
        m: cz * fx,
    }
    .only(on)
}

/// [`crate::smooth::smoothstep`] over lanes.
#[inline(always)]
fn smoothstep<V: Vector>(x: V, lo: f64, hi: f64) -> V {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * minus(3.0, t * 2.0)
}

/// Savitsky's deadrise correction C_Lβ = C_L0 − 0.0065 β C_L0^0.6, floored at 0, 0 where
/// C_L0 ≤ 0 ([`crate::hydro::planing::deadrise_lift`]).
#[inline(always)]
fn deadrise_lift<V: Vector>(c_l0: V, beta_deg: f64) -> V {
    let zero = V::splat(0.0);
    let positive = c_l0.gt(zero);
    let safe = positive.select(c_l0, V::splat(1.0));
    let c = (safe - safe.powf(V::splat(0.6)) * (0.0065 * beta_deg)).max(zero);
    positive.select(c, zero)
}

/// Savitsky's dynamic lift term on b² with its physical limits
/// ([`crate::hydro::planing::dynamic_lift_coefficient`]) at trim `trim_deg` and λ `lambda`.
#[inline(always)]
fn dynamic_lift_coefficient<V: Vector>(trim_deg: V, lambda: V) -> V {
    let zero = V::splat(0.0);
    let on = lambda.gt(zero) & trim_deg.gt(zero);
    let trim = on.select(trim_deg, V::splat(1.0));
    let lam = on.select(lambda, V::splat(1.0));
    let k = trim.powf(V::splat(1.1)) * 0.0120;
    let lambda1 = validity::LAMBDA_MIN;
    let long = lam.ge(V::splat(lambda1));
    let sqrt_lam = lam.sqrt();
    // λ ≥ λ₁: Savitsky's per unit area; below, the bridge into the 2-D plate.
    let c1 = k / lambda1.sqrt();
    let c2 = (trim * (std::f64::consts::PI / 180.0)).max(zero) * std::f64::consts::PI;
    let per_long = k * sqrt_lam / lam;
    // The bridge's power only where a lane needs it (λ < λ₁ is brief: the hull's first planing).
    let per_area = if (on & !long).any() {
        let gap = (c2 - c1).max(c1 * 1e-9);
        let m = c1 / (gap * 2.0);
        let bridge = c1 + gap * minus(1.0, (lam / lambda1).powf(m));
        long.select(per_long, bridge)
    } else {
        per_long
    };
    // The cap cos τ binds only where the lift per area exceeds it, and cos τ ≥ 1 − τ²/2 (τ in
    // rad); no lane in Savitsky's validity box gets there (per area ≤ 0.82, cos 15° = 0.97). So
    // the cosine is taken only where that bound does not already settle the comparison, with
    // the scalar's result either way.
    let tau_rad = trim * (std::f64::consts::PI / 180.0);
    let uncapped = long.select(k * sqrt_lam, lam * per_area);
    let below_bound = per_area.le(minus(1.0, tau_rad * tau_rad * 0.5));
    let c = if below_bound.all() {
        uncapped
    } else {
        let (_, cap) = tau_rad.sin_cos();
        (below_bound | per_area.le(cap)).select(uncapped, lam * cap)
    };
    on.select(c, zero)
}

/// The forebody's planing forces (the scalar `planing_forebody`): (pressure, friction), body
/// axes about the CG, zero on lanes with no wetted planing surface. `speed` is the forward
/// speed over the water, `vh` the upward one, m/s.
#[inline(always)]
fn planing_forebody<V: Vector>(
    k: &WaterConstants,
    s: &[V; STATE_DIM],
    speed: V,
    vh: V,
    st: V,
    ct: V,
) -> (LaneForce<V>, LaneForce<V>) {
    use std::f64::consts::PI;
    let zero = V::splat(0.0);
    let deg = 180.0 / PI;
    let (step_x, step_z) = k.step;
    let draft = -((s[H] + st * step_x) - ct * step_z);
    let min_trim = validity::TRIM_MIN_DEG * (PI / 180.0);
    let tau = (s[THETA] + k.bottom_angle).max(V::splat(min_trim));
    // sin and cos of the trim θ + bottom angle by the angle sum from the pitch's (an ulp from
    // the scalar's own sine of the sum), Savitsky's least trim's where the trim is held there.
    let (sb, cb) = k.bottom_sin_cos;
    let held = tau.eq(V::splat(min_trim));
    let sin_trim = held.select(V::splat(k.min_trim_sin_cos.0), st * cb + ct * sb);
    let cos_trim = held.select(V::splat(k.min_trim_sin_cos.1), ct * cb - st * sb);
    // wetted_lengths_at (τ ≥ the validity minimum > 0 here, so only the draft can give none).
    let xs = (cos_trim * (k.beam * k.tan_deadrise)) / (sin_trim * PI);
    let drafted = draft.gt(zero);
    let lk = drafted.select(draft / sin_trim, zero);
    let lc = drafted.select((lk - xs).max(zero), zero);
    let lk = lk.min(V::splat(k.forebody_length));
    let lc = lc.min(lk);
    // wetted_beam_at: the beam with the chines wet, the spray root's width with them dry.
    let beam = lk
        .le(zero)
        .select(zero, xs.gt(lk).select(lk * k.beam / xs, V::splat(k.beam)));
    let surface = lk.gt(zero) & beam.gt(zero);
    let beam = surface.select(beam, V::splat(1.0));
    let lambda = (lk + lc) / (beam * 2.0);
    let x_mid = lk * (0.5 * cb) + step_x;
    let v_up = vh + s[Q] * x_mid * ct;
    let heave_angle_deg = (-v_up).atan2(speed.max(V::splat(1.0))) * deg;
    let trim_deg = tau * deg;
    let shuford_share = minus(
        1.0,
        smoothstep(trim_deg, SHUFORD_TRIM_DEG - 1.0, SHUFORD_TRIM_DEG + 1.0),
    );

    // savitsky_blended on the wetted beam.
    let b = beam;
    let v = speed.max(zero);
    let cv = (v / (b * k.g).sqrt()).clamp(validity::CV_MIN, validity::CV_MAX);
    let tau_s = trim_deg.clamp(validity::TRIM_MIN_DEG, validity::TRIM_MAX_DEG);
    let lam_s = lambda.clamp(0.0, validity::LAMBDA_MAX);
    let surface = surface & lam_s.gt(zero);
    let tau11 = tau_s.powf(V::splat(1.1));
    let tau_dyn = (tau_s + heave_angle_deg).clamp(0.0, validity::TRIM_MAX_DEG);
    let q_b2 = v * (0.5 * k.rho) * v * b * b;
    let c_dyn = dynamic_lift_coefficient(tau_dyn, lam_s);
    let lambda25 = lam_s * lam_s * lam_s.sqrt();
    let c_buo = tau11 * 0.0055 * lambda25 / (cv * cv);
    let c_l0 = c_dyn + c_buo;
    let c_lbeta = deadrise_lift(c_l0, k.beta_deg);
    let reduction = c_l0.gt(zero).select(c_lbeta / c_l0, zero);
    let lift_dynamic = q_b2 * c_dyn * reduction;
    let savitsky_buoyant = b * b * b * (0.5 * k.rho * k.g) * tau11 * 0.0055 * lambda25 * reduction;
    // Shuford's prism at low trim, on the wetted lengths held to λ ≤ LAMBDA_MAX.
    let lam_c = lambda.min(V::splat(validity::LAMBDA_MAX)) / lambda;
    let (lk_c, lc_c) = (lk * lam_c, lc * lam_c);
    let tan_trim = sin_trim / cos_trim;
    let vol = b * 0.5 * lc_c * lc_c * tan_trim + b * b * k.tan_deadrise * (lk_c + lc_c * 2.0) / 12.0;
    let shuford = vol * (k.rho * k.g) * cos_trim;
    let lift_buoyant = shuford_share.gt(zero).select(
        minus(1.0, shuford_share) * savitsky_buoyant + shuford_share * shuford,
        savitsky_buoyant,
    );
    let lift = lift_dynamic + lift_buoyant;
    let cp_from_step = lift.gt(zero).select(
        lam_s * b * (lift_dynamic * 0.75 + lift_buoyant / 3.0) / lift,
        lam_s * 0.75 * b,
    );
    // sin and cos of Savitsky's trim: the forebody's own where it is inside his box (the same
    // angle, an ulp apart through the degrees), the box's top where it is clamped.
    let unclamped = trim_deg.le(V::splat(validity::TRIM_MAX_DEG));
    let (sin_tau, cos_tau) = (
        unclamped.select(sin_trim, V::splat(k.max_trim_sin_cos.0)),
        unclamped.select(cos_trim, V::splat(k.max_trim_sin_cos.1)),
    );
    let c_ld_beta = deadrise_lift(c_dyn, k.beta_deg);
    let vm = v * minus(1.0, c_ld_beta / (lam_s * cos_tau)).max(zero).sqrt();
    let re = vm * lam_s * b / k.nu;
    let cf = schoenherr(re, surface) + k.roughness;
    let d_f = vm * (0.5 * k.rho) * vm * lam_s * b * b * cf / k.cos_beta;
    let pressure_drag = lift * sin_tau / cos_tau;
    let friction_drag = d_f / cos_tau;

    let x_cp = cp_from_step * cb + step_x;
    let z_cp = minus(step_z, cp_from_step * sb);
    let pressure = LaneForce::from_earth(-pressure_drag, lift, x_cp, z_cp, st, ct);
    let friction = LaneForce::from_earth(-friction_drag, zero, x_cp, z_cp, st, ct);
    (pressure.only(surface), friction.only(surface))
}

/// The water forces on the lanes `s` (sinθ, cosθ given) whose lowest keel corner is `low` m
/// above the calm water: buoyancy + planing + friction + damping (the scalar
/// `HydroForces::total`), zero on lanes clear of the water.
#[inline(always)]
pub fn forces<V: Vector>(k: &WaterConstants, s: &[V; STATE_DIM], st: V, ct: V, low: V) -> LaneForce<V> {
    let zero = V::splat(0.0);
    let wet = low.lt(zero);
    if !wet.any() {
        return LaneForce::zero();
    }
    let vx = s[U] * ct + s[W] * st;
    let vh = s[U] * st - s[W] * ct;
    let cv = vx.max(zero) / k.sqrt_g_beam;
    let trim_deg = (s[THETA] + k.bottom_angle) * (180.0 / std::f64::consts::PI);
    let (fore, aft) = immersions(&k.craft, s, wet);
    let displaced = fore.volume + aft.volume;

    // Damping over the whole waterplane.
    let wp_area = fore.waterplane + aft.waterplane;
    let wp_x = fore.waterplane_x + aft.waterplane_x;
    let wp_xx = fore.waterplane_xx + aft.waterplane_xx;
    let f_up = -((wp_area * vh + wp_x * s[Q] * ct) * k.damping);
    let m_damp = -((wp_x * vh * ct + wp_xx * s[Q] * ct * ct) * k.damping);
    let damping = LaneForce {
        fx: f_up * st,
        fz: -f_up * ct,
        m: m_damp,
    };

    let rho_g = k.rho * k.g;
    let w = smoothstep(cv, PLANING_CV_BLEND.0, PLANING_CV_BLEND.1)
        * smoothstep(trim_deg, PLANING_TRIM_BLEND_DEG.0, PLANING_TRIM_BLEND_DEG.1);
    let displacement_share = minus(1.0, w);
    // The forebody's buoyancy and friction count by the displacement share; with every lane
    // fully planing they add exact zeros, so they are skipped.
    let mut buoyancy = aft.buoyancy(rho_g, st, ct);
    let mut friction = skin_friction(k, &aft, s[U], wet);
    if !displacement_share.eq(zero).all() {
        buoyancy = buoyancy.plus(fore.buoyancy(rho_g, st, ct).scaled(displacement_share));
        friction = friction.plus(skin_friction(k, &fore, s[U], wet).scaled(displacement_share));
    }
    if let Some(rr) = &k.craft.residuary {
        let blending = wet & w.lt(V::splat(1.0));
        if blending.any() {
            let r = V::from_fn(|l| {
                if blending.lane(l) {
                    rr.force(vx.lane(l).abs(), displaced.lane(l), k.rho, k.g)
                } else {
                    0.0
                }
            }) * displacement_share;
            let fx = -(r * s[U].signum());
            // The depth of the whole immersion's centroid (the scalar `wp.centroid()`).
            let cz = displaced
                .gt(zero)
                .select((fore.volume_z + aft.volume_z) / displaced, zero);
            friction = friction.plus(
                LaneForce {
                    fx,
                    fz: zero,
                    m: cz * fx,
                }
                .only(blending),
            );
        }
    }
    let planes = wet & w.gt(zero);
    let mut planing = LaneForce::zero();
    if planes.any() {
        let (p, f) = planing_forebody(k, s, vx, vh, st, ct);
        planing = p.scaled(w).only(planes);
        friction = friction.plus(f.scaled(w).only(planes));
    }
    buoyancy.plus(planing).plus(friction).plus(damping).only(wet)
}

//! A dynamic planing hull by 2-D+t strip theory (Zarnick 1978, DTNSRDC-78/032, "A nonlinear
//! mathematical model of motions of a planing boat in regular waves"; Keuning 1994, Delft
//! thesis; Garme 2005 for the transom), with Wagner's (1932) wedge added mass.
//!
//! Each transverse section of the real hull ([`HullGeometry::section`]) is a 2-D wedge
//! entering the water: an Earth-fixed cross plane sees the hull slide aft through it at the
//! tangential speed U, so the section's penetration ζ grows as a wedge's in a drop. The force
//! per unit length of keel, normal to the keel and upwards, is (Zarnick 1978)
//!
//! ```text
//! f = C_T D/Dt(m_a V) + ½ ρ C_Dc b_w V|V| + a_B ρ g A cos τ,      D/Dt = ∂/∂t − U ∂/∂ξ,
//! ```
//!
//! with V the section's velocity into the water normal to the keel, U the tangential
//! speed, m_a the wedge's added mass, b_w = 2c the wetted beam, A the section's immersed area
//! under the undisturbed surface, τ the keel's trim and C_T Garme's transom release.
//! Expanded with the product rule, D/Dt(m_a V) = m_a (∂V/∂t + U q) + V Dm_a/Dt
//! (∂V/∂ξ = −q along a rigid keel), and Dm_a/Dt = (dm_a/dζ) V − U (∂m_a/∂ξ)|geometry
//! (Zarnick: Dζ/Dt = V); a section leaving the water (Dm_a/Dt < 0) gets no momentum-rate
//! force (Zarnick). The acceleration term m_a ∂V/∂t is linear in (u̇, ẇ, q̇): it is
//! returned as an [`AddedMass`] matrix, which [`crate::dynamics::Model::derivatives`] moves
//! to the left-hand side. Everything else is returned as forces.
//!
//! Choices, each checked against Savitsky (1964) in `tests/strip.rs`:
//! - m_a = (1 − sin β) (π/2) ρ c², c = (π/2) ζ / tan β (Wagner's pile-up) until the chine
//!   wets, then c = b/2 held (Zarnick); the factor is Shuford's (1958) deadrise factor;
//! - C_Dc = (4/3) cos β (Shuford 1958), a_B = 0.5 (Zarnick 1978);
//! - Garme's (2005) release C_T applies to the added-mass (momentum and acceleration)
//!   terms, the 2-D+t lift that his correction was derived for; Shuford's cross-flow and
//!   Zarnick's buoyancy coefficients were fitted to whole surfaces, transom included, so they
//!   are not reduced again (reducing them too put the trim 1.4° above Savitsky's on
//!   average, 3.8° at worst, over a 50-case grid).
//!
//! A wedge dropped at a sink speed meets Wagner's (1932) closed-form peak force within 2 %
//! (β = 10°, 20°; the deadrise factor lowers the momentum force by √(1 − sin β), the
//! cross-flow drag adds about as much back), above von Kármán's (1929) lower bound.
//!
//! The mean dynamic pressure over the wetted bottom, over ½ρ(U² + V²), is reported: Bernoulli
//! needs it below 1 in planing, and it sets the mean bottom velocity of the friction.
//!
//! Integration is over the wetted length of each hull part, cell by cell, each cell split at
//! the points where the keel enters the water and where the chine wets, with 3-point
//! Gauss–Legendre on each piece, so that the forces are continuous functions of the state.
//! Nothing is allocated.
//!
//! Waves: each section reads the water surface through [`WaterSurface`] (its elevation and
//! orbital velocity at the section's Earth station): [`CalmWater`], or a sea at one instant
//! ([`WaveSurface`], to first order: the water's velocity at the mean level).

use nalgebra::Matrix3;

use super::friction::schoenherr_cf;
use super::hull::{HullGeometry, HullPart, Section};
use super::{BodyForce, HydroForces};
use crate::craft::Craft;
use crate::environment::Environment;
use crate::sea::Sea;
use crate::state::{StateVector, H, Q, THETA, U, W, X};

/// Cross-flow drag coefficient C_Dc of a vee section of deadrise β (tan β given), referred
/// to its wetted beam: Shuford's (1958, NACA Report 1355, "A theoretical and experimental
/// study of planing surfaces including effects of cross section and plan form") cross-flow
/// term (4/3) cos β sin²τ cos τ of the planing lift, i.e. C_Dc = (4/3) cos β (1.31 at 10°,
/// 1.25 at 20°). Zarnick (1978) used 1.0; Shuford's value is the one fitted, with the
/// deadrise, to whole planing surfaces.
#[inline]
pub fn crossflow_drag_coefficient(tan_beta: f64) -> f64 {
    4.0 / 3.0 / (1.0 + tan_beta * tan_beta).sqrt()
}

/// Deadrise factor of the wedge's added mass, 1 − sin β (tan β given): Shuford's (1958)
/// factor on the linear (added-mass) term of the planing lift. It reproduces Savitsky's
/// (1964) deadrise correction of eq. 14 (at C_L0 = 0.08: 0.82 at 10°, 0.64 at 20°, against
/// 1 − sin β = 0.83, 0.66); Wagner's flat-plate value alone would make the lift independent
/// of the deadrise once the chines are wet.
#[inline]
pub fn deadrise_factor(tan_beta: f64) -> f64 {
    1.0 - tan_beta / (1.0 + tan_beta * tan_beta).sqrt()
}

/// Buoyancy correction a_B: the share of the section's hydrostatic force that acts in
/// planing, where the water is pushed down ahead of the transom and the transom is dry.
/// Zarnick (1978) uses a_B = 0.5; Savitsky's (1964) buoyant term
/// 0.0055 λ^2.5 τ^1.1 / C_v² is 0.50 of the wedge's hydrostatic lift λ² τ / C_v² at λ = 2,
/// τ = 4°. A planing value: at displacement speeds it halves the buoyancy.
pub const BUOYANCY_FACTOR: f64 = 0.5;

/// Garme's (2005, Int. Shipbuilding Progress 52(3), "Improved time domain simulation of
/// planing hulls in waves by correction of the near-transom lift") transom pressure release:
/// the added-mass force is multiplied by C_T = tanh(A (ξ − ξ_T) / (B b C_v)), with ξ − ξ_T
/// the distance forward of the transom, b the beam and C_v = U/√(g b); A = 2.5.
pub const GARME_A: f64 = 2.5;
/// Garme's B = 0.34 (see [`GARME_A`]).
pub const GARME_B: f64 = 0.34;

/// Smallest deadrise, deg, of the wedge whose added mass a section is given. Wagner's
/// theory is singular for a flat bottom (infinite entry force); below about 3° the air
/// trapped under the plate cushions the impact (Chuang 1966, "Experiments on flat-bottom
/// slamming", J. Ship Res. 10(1)). Only the added mass uses it; buoyancy and friction use
/// the real deadrise.
pub const MIN_DEADRISE_DEG: f64 = 3.0;

/// Cell length of the integration, beams. Inside a cell the penetration is linear and the
/// integrand a low-degree polynomial between the split points, which the 3-point rule
/// integrates exactly; the cells only resolve the transom release and the bow taper.
pub const CELL_BEAMS: f64 = 0.1;

/// 3-point Gauss–Legendre nodes on [−1, 1].
const GAUSS_X: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
/// ... and weights.
const GAUSS_W: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];

/// The added mass of the water in body axes, kg, kg·m, kg·m²: the matrix A such that the
/// water's acceleration reaction is −A (u̇, ẇ, q̇) on (F_x, F_z, M). Symmetric, positive
/// semi-definite; all zeros for the methods without added mass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AddedMass {
    /// Rows and columns in the order (u̇, ẇ, q̇).
    pub m: [[f64; 3]; 3],
}

impl AddedMass {
    /// True when every entry is zero (then the equations of motion are the rigid body's).
    #[inline]
    pub fn is_zero(&self) -> bool {
        self.m.iter().flatten().all(|&v| v == 0.0)
    }

    /// As a matrix.
    #[inline]
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.m[i][j])
    }

    /// Heave added mass A_ww, kg.
    #[inline]
    pub fn heave(&self) -> f64 {
        self.m[1][1]
    }
}

/// The water surface over one section: elevation above the calm level, m, and the water's
/// velocity there, m/s (Earth axes: horizontal forward, vertical up).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfacePoint {
    /// Surface elevation above the calm mean level, m.
    pub elevation: f64,
    /// Horizontal (forward) orbital velocity of the surface water, m/s.
    pub velocity_h: f64,
    /// Vertical (up) orbital velocity of the surface water, m/s.
    pub velocity_up: f64,
}

/// A water surface that sections can sample at an Earth station x (m, along the course).
/// Waves implement it; the strip forces are generic over it.
pub trait WaterSurface {
    /// The surface over Earth station `x`, m.
    fn at(&self, x: f64) -> SurfacePoint;
}

/// Calm water: the surface at rest at height 0 everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CalmWater;

impl WaterSurface for CalmWater {
    #[inline]
    fn at(&self, _x: f64) -> SurfacePoint {
        SurfacePoint::default()
    }
}

/// A sea at one instant, as the sections meet it ([`Sea::kinematics`]).
#[derive(Debug, Clone, Copy)]
pub struct WaveSurface<'a> {
    /// The sea.
    pub sea: &'a Sea,
    /// Time, s.
    pub t: f64,
}

impl WaterSurface for WaveSurface<'_> {
    #[inline]
    fn at(&self, x: f64) -> SurfacePoint {
        let k = self.sea.kinematics(x, self.t);
        SurfacePoint {
            elevation: k.eta,
            velocity_h: k.u,
            velocity_up: k.w,
        }
    }
}

/// Diagnostics of one strip evaluation, beside the forces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripDetail {
    /// Mean dynamic pressure over the wetted bottom (the velocity-dependent normal force over
    /// the wetted planform) divided by ½ρ q², q² the mean of U² + V² over it. Bernoulli
    /// needs it below 1 (the bottom flow cannot be slower than rest); 0 when dry.
    pub dynamic_pressure_ratio: f64,
    /// Velocity-dependent (momentum and cross-flow) normal force, N, upwards.
    pub dynamic_normal_force: f64,
    /// Wetted planform area ∫ 2c dξ (spray-root line to spray-root line), m².
    pub planform_area: f64,
    /// Wetted bottom area ∫ 2c / cos β dξ, m².
    pub wetted_area: f64,
    /// Wetted keel length of the deepest part (forebody or stepless hull), m.
    pub keel_length: f64,
    /// Mean wetted length over beam λ = planform area / b².
    pub lambda: f64,
    /// Mean bottom velocity used for friction, m/s (Bernoulli: q √(1 − ratio)).
    pub bottom_speed: f64,
    /// Friction coefficient used (Schoenherr plus roughness allowance).
    pub cf: f64,
    /// Immersed volume under the calm plane, m³.
    pub volume: f64,
}

/// Running sums of the integration.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    /// Velocity-dependent hydrodynamic normal forces, generalized (F_x, F_z, M).
    pressure: [f64; 3],
    /// Buoyancy, generalized.
    buoyancy: [f64; 3],
    /// Added mass.
    am: [[f64; 3]; 3],
    /// Velocity-dependent normal force, N (for the pressure ratio).
    n_dyn: f64,
    /// Planform area and ∫ 2c (U² + V²) dξ.
    plan: f64,
    plan_q2: f64,
    /// Per part: wetted bottom area, ∫ S x, ∫ S z, ∫ S U.
    fric: [[f64; 4]; 2],
    volume: f64,
    beam_max: f64,
    keel_min: [f64; 2],
    keel_max: [f64; 2],
}

/// One hull part's frame: its keel angle κ to body x (positive: the keel rises forward)
/// and its transom.
#[derive(Debug, Clone, Copy)]
struct Part {
    part: HullPart,
    index: usize,
    /// sin κ, cos κ.
    sk: f64,
    ck: f64,
    /// cos of the keel's trim τ = θ + κ.
    c_tau: f64,
    /// Body x of the part's transom (its pressure release), m.
    x_transom: f64,
    /// Whether the part's forward end is a free leading edge (a bow, or the afterbody's
    /// front behind a step) rather than joined to a wetted part ahead.
    free_front: bool,
}

/// The state seen by the sections.
#[derive(Debug, Clone, Copy)]
struct Kin {
    h: f64,
    x0: f64,
    u: f64,
    w: f64,
    q: f64,
    st: f64,
    ct: f64,
}

/// Penetration ζ (m, along the keel normal, positive under water) of the keel at body
/// station `x` of `part`, and the section there.
#[inline]
fn penetration<S: WaterSurface>(hull: &HullGeometry, p: &Part, k: &Kin, x: f64, surface: &S) -> (Section, f64) {
    let sec = hull.section(x, p.part);
    // Earth height and station of the keel point (x, z_k): h + x sinθ − z cosθ, x0 + x cosθ + z sinθ.
    let height = k.h + x * k.st - sec.keel_z * k.ct;
    let xe = k.x0 + x * k.ct + sec.keel_z * k.st;
    let eta = surface.at(xe).elevation;
    // Vertical depth over cos τ: the depth measured along the keel normal (Zarnick 1978).
    (sec, (eta - height) / p.c_tau)
}

/// Wagner's (1932) wedge: half-width of the wetted section with the pile-up,
/// c = (π/2) ζ / tan β, until the chine wets (c = b/2), then held (Zarnick 1978).
#[inline]
fn wetted_half_width(zeta: f64, half_beam: f64, tan_beta: f64) -> (f64, bool) {
    let c = 0.5 * std::f64::consts::PI * zeta / tan_beta;
    if c >= half_beam {
        (half_beam, true)
    } else {
        (c, false)
    }
}

/// Garme's (2005) transom pressure release C_T = tanh(A d / (B b C_v)), d the distance
/// forward of the transom (m) and `cv_b` = C_v b (m); 1 at rest.
#[inline]
fn transom_factor(d: f64, cv_b: f64) -> f64 {
    if cv_b <= 1e-9 {
        return 1.0;
    }
    let arg = GARME_A * d.max(0.0) / (GARME_B * cv_b);
    // tanh(20) rounds to 1 in f64: no need to evaluate it further aft.
    if arg >= 20.0 {
        1.0
    } else {
        arg.tanh()
    }
}

/// The strip-theory water forces on `craft` in state `s` (sinθ, cosθ given) over `surface`,
/// with the added mass and the diagnostics.
pub fn strip_forces<S: WaterSurface>(
    craft: &Craft,
    env: &Environment,
    s: &StateVector,
    st: f64,
    ct: f64,
    surface: &S,
) -> (HydroForces, StripDetail) {
    let hull = &craft.hull;
    let theta = s[THETA];
    let vx_earth = s[U] * ct + s[W] * st;
    let mut out = HydroForces {
        cv: vx_earth.max(0.0) / (env.gravity * hull.beam).sqrt(),
        trim_deg: (theta + hull.bottom_angle).to_degrees(),
        ..HydroForces::default()
    };
    let mut detail = StripDetail::default();
    if env.water_density <= 0.0 {
        return (out, detail);
    }
    let rho = env.water_density;
    let k = Kin {
        h: s[H],
        x0: s[X],
        u: s[U],
        w: s[W],
        q: s[Q],
        st,
        ct,
    };
    let stepped = hull.step_height > 0.0;
    let (sb, cb) = craft.bottom_angle_sin_cos;
    let (sa, ca) = (-hull.afterbody_angle.sin(), hull.afterbody_angle.cos());
    let parts = [
        Part {
            part: HullPart::Forebody,
            index: 0,
            sk: sb,
            ck: cb,
            c_tau: ct * cb - st * sb,
            x_transom: if stepped { hull.step_x } else { hull.stern_x },
            free_front: true,
        },
        Part {
            part: HullPart::Afterbody,
            index: 1,
            sk: sa,
            ck: ca,
            c_tau: ct * ca - st * sa,
            x_transom: hull.stern_x,
            free_front: stepped,
        },
    ];
    let mut sums = Sums {
        keel_min: [f64::INFINITY; 2],
        keel_max: [f64::NEG_INFINITY; 2],
        ..Sums::default()
    };
    let min_tan = MIN_DEADRISE_DEG.to_radians().tan();
    for p in &parts {
        if p.c_tau <= 0.0 {
            continue; // keel vertical or beyond: no planing sections
        }
        let (x0, x1) = hull.extent(p.part);
        let n = ((x1 - x0) / (CELL_BEAMS * hull.beam)).ceil().clamp(4.0, 400.0) as usize;
        let dx = (x1 - x0) / n as f64;
        let (_, mut za) = penetration(hull, p, &k, x0, surface);
        for i in 0..n {
            let xa = x0 + dx * i as f64;
            let xb = if i + 1 == n { x1 } else { xa + dx };
            let (_, zb) = penetration(hull, p, &k, xb, surface);
            let (z_lo, z_hi) = (za, zb);
            za = zb;
            if z_lo <= 0.0 && z_hi <= 0.0 {
                continue;
            }
            // Split the cell where the (linear) penetration crosses 0, the pile-up chine
            // wetting ζ_c = 2 (b/2) tanβ / π and the geometric chine (b/2) tanβ.
            let mid = hull.section(0.5 * (xa + xb), p.part);
            let tb = mid.tan_deadrise.max(min_tan);
            let levels = [
                0.0,
                2.0 * mid.half_beam * tb / std::f64::consts::PI,
                mid.half_beam * mid.tan_deadrise,
            ];
            let mut cuts = [xa, xb, xb, xb, xb];
            let mut nc = 1;
            let dz = z_hi - z_lo;
            if dz != 0.0 {
                for &lv in &levels {
                    let t = (lv - z_lo) / dz;
                    if t > 0.0 && t < 1.0 {
                        cuts[nc] = xa + t * (xb - xa);
                        nc += 1;
                    }
                }
            }
            cuts[nc] = xb;
            // Insertion sort of the interior cuts.
            for a in 1..nc {
                let mut b = a;
                while b > 1 && cuts[b - 1] > cuts[b] {
                    cuts.swap(b - 1, b);
                    b -= 1;
                }
            }
            for piece in 0..nc {
                let (pa, pb) = (cuts[piece], cuts[piece + 1]);
                let half = 0.5 * (pb - pa);
                if half <= 0.0 {
                    continue;
                }
                let centre = 0.5 * (pa + pb);
                for g in 0..3 {
                    let x = centre + half * GAUSS_X[g];
                    // dξ = dx / cos κ along the keel.
                    section_point(
                        hull,
                        env,
                        p,
                        &k,
                        x,
                        GAUSS_W[g] * half / p.ck,
                        min_tan,
                        surface,
                        &mut sums,
                    );
                }
            }
        }
        if p.free_front {
            leading_edge(hull, env, p, &k, x1, min_tan, surface, &mut sums);
        }
    }

    // Friction on the wetted bottom (Schoenherr, the planing method's line) at the mean
    // bottom velocity that Bernoulli gives for the mean dynamic pressure (Savitsky 1964:
    // V_m = V √(1 − C_Ld/(λ cos τ)) is the same statement with his lift).
    let wetted_area = sums.fric[0][0] + sums.fric[1][0];
    detail.planform_area = sums.plan;
    detail.wetted_area = wetted_area;
    detail.volume = sums.volume;
    detail.dynamic_normal_force = sums.n_dyn;
    if sums.plan > 0.0 {
        let q2 = sums.plan_q2 / sums.plan;
        let ratio = if q2 > 0.0 {
            sums.n_dyn / (sums.plan * 0.5 * rho * q2)
        } else {
            0.0
        };
        detail.dynamic_pressure_ratio = ratio;
        detail.lambda = sums.plan / (hull.beam * hull.beam);
        let vm = (q2 * (1.0 - ratio).max(0.0)).sqrt();
        detail.bottom_speed = vm;
        // Reynolds number on the mean wetted length, planform over the widest wetted beam.
        let l_mean = sums.plan / sums.beam_max.max(1e-9);
        let re = vm * l_mean / env.water_viscosity;
        let cf = schoenherr_cf(re) + craft.config.hull.roughness_allowance;
        detail.cf = cf;
        let mut friction = BodyForce::default();
        for p in &parts {
            let f = &sums.fric[p.index];
            if f[0] <= 0.0 {
                continue;
            }
            let sign = f[3].signum();
            let drag = 0.5 * rho * vm * vm * cf * f[0] * sign;
            let (xf, zf) = (f[1] / f[0], f[2] / f[0]);
            // Along −e_ξ = (−cos κ, sin κ) at the bottom's centroid.
            let fx = -drag * p.ck;
            let fz = drag * p.sk;
            friction = friction.plus(BodyForce {
                fx,
                fz,
                m: zf * fx - xf * fz,
            });
        }
        out.friction = friction;
        out.planing_weight = 1.0;
    }
    let deep = if sums.keel_max[0] > sums.keel_min[0] { 0 } else { 1 };
    if sums.keel_max[deep] > sums.keel_min[deep] {
        detail.keel_length = sums.keel_max[deep] - sums.keel_min[deep];
    }
    out.planing = BodyForce {
        fx: sums.pressure[0],
        fz: sums.pressure[1],
        m: sums.pressure[2],
    };
    out.buoyancy = BodyForce {
        fx: sums.buoyancy[0],
        fz: sums.buoyancy[1],
        m: sums.buoyancy[2],
    };
    out.lambda = detail.lambda;
    out.displaced_volume = sums.volume;
    out.added_mass = AddedMass { m: sums.am };
    out.dynamic_pressure_ratio = detail.dynamic_pressure_ratio;
    out.wetted_area = detail.wetted_area;
    (out, detail)
}

/// As [`strip_forces`] over calm water, forces only: the `strip` method of
/// [`super::hydro_forces_sc`].
#[inline]
pub fn hydro_forces(craft: &Craft, env: &Environment, s: &StateVector, st: f64, ct: f64) -> HydroForces {
    strip_forces(craft, env, s, st, ct, &CalmWater).0
}

/// The body-axis velocity (normal V into the water, tangential U forward along the keel)
/// of the keel point (x, z) relative to the surface water there.
#[inline]
fn relative_velocity<S: WaterSurface>(p: &Part, k: &Kin, x: f64, z: f64, surface: &S) -> (f64, f64) {
    let xe = k.x0 + x * k.ct + z * k.st;
    let sp = surface.at(xe);
    // Water velocity in body axes: (v_h cosθ + v_up sinθ, v_h sinθ − v_up cosθ).
    let wx = sp.velocity_h * k.ct + sp.velocity_up * k.st;
    let wz = sp.velocity_h * k.st - sp.velocity_up * k.ct;
    // Point velocity v + ω × r = (u + q z, w − q x).
    let vx = k.u + k.q * z - wx;
    let vz = k.w - k.q * x - wz;
    (vx * p.sk + vz * p.ck, vx * p.ck - vz * p.sk)
}

/// Add one Gauss point at body station `x`, keel-length weight `dxi` (m).
#[inline]
fn section_point<S: WaterSurface>(
    hull: &HullGeometry,
    env: &Environment,
    p: &Part,
    k: &Kin,
    x: f64,
    dxi: f64,
    min_tan: f64,
    surface: &S,
    sums: &mut Sums,
) {
    let (sec, zeta) = penetration(hull, p, k, x, surface);
    if zeta <= 0.0 || sec.half_beam <= 0.0 {
        return;
    }
    let rho = env.water_density;
    let pi = std::f64::consts::PI;
    let zk = sec.keel_z;
    let tb = sec.tan_deadrise.max(min_tan);
    let (v, ut) = relative_velocity(p, k, x, zk, surface);
    let (c, chine_wet) = wetted_half_width(zeta, sec.half_beam, tb);
    // Wagner's added mass m_a = (π/2) ρ c² (a flat plate of the wetted width) with
    // Shuford's (1958) deadrise factor (1 − sin β).
    let ka = deadrise_factor(sec.tan_deadrise);
    let ma = ka * 0.5 * pi * rho * c * c;
    let dma_dzeta = if chine_wet {
        0.0
    } else {
        ka * pi * rho * c * 0.5 * pi / tb
    };
    // Geometric change of the held added mass along the keel where the beam tapers.
    let dma_dxi = if chine_wet && p.part == HullPart::Forebody && x > hull.taper_x {
        let d = 1e-4 * hull.beam;
        let hb2 = |xx: f64| {
            let h = hull.section(xx, p.part).half_beam;
            h * h
        };
        ka * 0.5 * pi * rho * (hb2(x + d) - hb2(x - d)) / (2.0 * d) * p.ck
    } else {
        0.0
    };
    // Zarnick's rule: a section leaving the water gets no momentum-rate force.
    let dma_dt = (dma_dzeta * v - ut * dma_dxi).max(0.0);
    let cv_b = ut.abs() / (env.gravity * hull.beam).sqrt() * hull.beam;
    // Garme's release on the added-mass (momentum) terms; the cross-flow and buoyancy
    // coefficients were fitted to whole planing surfaces, transom included (see the module).
    let ct_factor = transom_factor((x - p.x_transom) / p.ck, cv_b);
    let cdc = crossflow_drag_coefficient(sec.tan_deadrise);
    let f_dyn = ct_factor * (ma * ut * k.q + v * dma_dt) + cdc * rho * c * v * v.abs();
    let area = sec.immerse(zk - zeta).area;
    let f_b = BUOYANCY_FACTOR * rho * env.gravity * area * p.c_tau;
    // Generalized direction of the upward normal force: (F_x, F_z, M) = −f J.
    let j = [p.sk, p.ck, zk * p.sk - x * p.ck];
    for r in 0..3 {
        sums.pressure[r] -= f_dyn * j[r] * dxi;
        sums.buoyancy[r] -= f_b * j[r] * dxi;
        for col in 0..3 {
            sums.am[r][col] += ct_factor * ma * j[r] * j[col] * dxi;
        }
    }
    sums.n_dyn += f_dyn * dxi;
    sums.plan += 2.0 * c * dxi;
    sums.plan_q2 += 2.0 * c * (ut * ut + v * v) * dxi;
    sums.beam_max = sums.beam_max.max(2.0 * c);
    sums.volume += area * dxi * p.ck;
    // Wetted bottom (girth 2c / cos β), its centroid c tanβ / 2 above the keel.
    let cos_b = 1.0 / (1.0 + sec.tan_deadrise * sec.tan_deadrise).sqrt();
    let girth = 2.0 * c / cos_b * dxi;
    let zf = zk - 0.5 * c * sec.tan_deadrise * p.ck;
    let f = &mut sums.fric[p.index];
    f[0] += girth;
    f[1] += girth * x;
    f[2] += girth * zf;
    f[3] += girth * ut;
    sums.keel_min[p.index] = sums.keel_min[p.index].min(x);
    sums.keel_max[p.index] = sums.keel_max[p.index].max(x);
}

/// A submerged free leading edge (a part's front at `x1`): the cross plane meets a section
/// already in the water, so the added mass jumps from 0 to m_a there and the momentum
/// U V m_a enters at that point (the integral of −U ∂(m_a V)/∂ξ across the jump).
#[inline]
fn leading_edge<S: WaterSurface>(
    hull: &HullGeometry,
    env: &Environment,
    p: &Part,
    k: &Kin,
    x1: f64,
    min_tan: f64,
    surface: &S,
    sums: &mut Sums,
) {
    let (sec, zeta) = penetration(hull, p, k, x1, surface);
    if zeta <= 0.0 || sec.half_beam <= 0.0 {
        return;
    }
    let (v, ut) = relative_velocity(p, k, x1, sec.keel_z, surface);
    if ut <= 0.0 {
        return;
    }
    let (c, _) = wetted_half_width(zeta, sec.half_beam, sec.tan_deadrise.max(min_tan));
    let ma = deadrise_factor(sec.tan_deadrise) * 0.5 * std::f64::consts::PI * env.water_density * c * c;
    let cv_b = ut / (env.gravity * hull.beam).sqrt() * hull.beam;
    let f = transom_factor((x1 - p.x_transom) / p.ck, cv_b) * ut * v * ma;
    let j = [p.sk, p.ck, sec.keel_z * p.sk - x1 * p.ck];
    for (p_r, j_r) in sums.pressure.iter_mut().zip(j) {
        *p_r -= f * j_r;
    }
    sums.n_dyn += f;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wagner_half_width_wets_the_chine_at_b_tan_beta_over_pi() {
        // c = (π/2) ζ / tanβ reaches b/2 at ζ = b tanβ / π: Savitsky's (1964) eq. 18,
        // l_k − l_c = b tanβ / (π tanτ), is the same pile-up seen along the keel.
        let (b, tb) = (2.0_f64, 20f64.to_radians().tan());
        let zc = b * tb / std::f64::consts::PI;
        let (c, wet) = wetted_half_width(zc * (1.0 - 1e-9), 0.5 * b, tb);
        assert!(!wet && (c - 0.5 * b).abs() < 1e-8);
        let (c, wet) = wetted_half_width(2.0 * zc, 0.5 * b, tb);
        assert!(wet && c == 0.5 * b);
    }

    #[test]
    fn transom_factor_is_garmes_tanh() {
        assert_eq!(transom_factor(1.0, 0.0), 1.0);
        assert_eq!(transom_factor(0.0, 4.0), 0.0);
        let want = (2.5 * 0.5 / (0.34 * 4.0_f64)).tanh();
        assert!((transom_factor(0.5, 4.0) - want).abs() < 1e-15);
    }

    #[test]
    fn added_mass_zero_test() {
        assert!(AddedMass::default().is_zero());
        let mut a = AddedMass::default();
        a.m[2][2] = 1e-300;
        assert!(!a.is_zero());
    }
}

//! Hull geometry: a stepped hull with a vee forebody and a flat afterbody (the paper's
//! Fig. 8), described section by section in body axes (x forward, z down from the CG).

use crate::craft::config::HullConfig;

/// Which part of the hull a section belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HullPart {
    /// Ahead of the step: vee bottom, the planing surface.
    Forebody,
    /// Behind the step: flat bottom.
    Afterbody,
}

/// One transverse section: keel depth, half beam at the chine, deadrise and deck.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Depth of the keel below the CG, m.
    pub keel_z: f64,
    /// Half beam at the chine, m.
    pub half_beam: f64,
    /// tan of the deadrise angle (0 for a flat bottom).
    pub tan_deadrise: f64,
    /// Depth of the deck below the CG, m (the hull is closed there).
    pub deck_z: f64,
}

/// Immersed properties of one section cut by a waterline.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionImmersion {
    /// Immersed area, m².
    pub area: f64,
    /// z of the immersed area's centroid below the CG, m.
    pub centroid_z: f64,
    /// Wetted girth, m.
    pub girth: f64,
    /// Waterline beam, m (0 when the whole section is under water).
    pub waterline_beam: f64,
}

impl Section {
    /// Cut the section by the waterline at body depth `waterline_z` (water where z > it).
    #[inline]
    pub fn immerse(&self, waterline_z: f64) -> SectionImmersion {
        let full = self.keel_z - self.deck_z;
        let raw = self.keel_z - waterline_z;
        if raw <= 0.0 || self.half_beam <= 0.0 {
            return SectionImmersion::default();
        }
        let submerged = raw >= full;
        let d = raw.min(full);
        let yc = self.half_beam;
        let tb = self.tan_deadrise;
        let dc = yc * tb; // chine depth above the keel
        let (area, moment, girth, beam) = if d <= dc {
            // Triangle below the chine: half-width d / tanβ.
            let a = d * d / tb;
            let cos_b = 1.0 / (1.0 + tb * tb).sqrt();
            let sin_b = tb * cos_b;
            (a, a * (self.keel_z - 2.0 * d / 3.0), 2.0 * d / sin_b, 2.0 * d / tb)
        } else {
            let a1 = yc * dc;
            let a2 = 2.0 * yc * (d - dc);
            let cos_b = 1.0 / (1.0 + tb * tb).sqrt();
            let m = a1 * (self.keel_z - 2.0 * dc / 3.0) + a2 * (self.keel_z - dc - 0.5 * (d - dc));
            (a1 + a2, m, 2.0 * yc / cos_b + 2.0 * (d - dc), 2.0 * yc)
        };
        SectionImmersion {
            area,
            centroid_z: if area > 0.0 { moment / area } else { self.keel_z },
            girth: if submerged { girth + 2.0 * yc } else { girth },
            waterline_beam: if submerged { 0.0 } else { beam },
        }
    }
}

/// The hull's geometry, derived once from its configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct HullGeometry {
    /// Chine beam b, m.
    pub beam: f64,
    /// Forebody deadrise β, rad.
    pub deadrise: f64,
    /// Step position, m forward of the CG.
    pub step_x: f64,
    /// Keel depth at the step (forebody side), m below the CG.
    pub step_z: f64,
    /// Forebody keel angle to body x (θ_b0), rad.
    pub bottom_angle: f64,
    /// Bow position, m forward of the CG.
    pub bow_x: f64,
    /// Stern position, m forward of the CG (negative).
    pub stern_x: f64,
    /// Start of the bow taper, m forward of the CG.
    pub taper_x: f64,
    /// Step height, m.
    pub step_height: f64,
    /// Afterbody keel rise angle, rad.
    pub afterbody_angle: f64,
    /// Deck depth below the CG, m.
    pub deck_z: f64,
    /// tan β of the forebody.
    pub tan_deadrise: f64,
    /// tan θ_b0.
    pub tan_bottom_angle: f64,
    /// tan of the afterbody keel rise.
    pub tan_afterbody_angle: f64,
    /// tan of the afterbody deadrise (0: flat, the default).
    pub afterbody_tan_deadrise: f64,
}

impl HullGeometry {
    /// Geometry from a validated configuration.
    pub fn from_config(c: &HullConfig) -> Self {
        let bow_x = c.step_x_m + c.forebody_length_m;
        HullGeometry {
            beam: c.beam_m,
            deadrise: c.deadrise_deg.to_radians(),
            tan_deadrise: c.deadrise_deg.to_radians().tan(),
            tan_bottom_angle: c.bottom_angle_deg.to_radians().tan(),
            tan_afterbody_angle: c.afterbody_keel_angle_deg.to_radians().tan(),
            step_x: c.step_x_m,
            step_z: c.step_keel_z_m,
            bottom_angle: c.bottom_angle_deg.to_radians(),
            bow_x,
            stern_x: c.step_x_m - c.afterbody_length_m,
            taper_x: bow_x - c.bow_taper_length_m,
            step_height: c.step_height_m,
            afterbody_angle: c.afterbody_keel_angle_deg.to_radians(),
            deck_z: c.step_keel_z_m - c.depth_m,
            afterbody_tan_deadrise: c.afterbody_deadrise_deg.to_radians().tan(),
        }
    }

    /// The section at body station `x` (`part` picks the side at the step itself).
    pub fn section(&self, x: f64, part: HullPart) -> Section {
        match part {
            HullPart::Forebody => {
                let taper = if x > self.taper_x && self.bow_x > self.taper_x {
                    let r = ((x - self.taper_x) / (self.bow_x - self.taper_x)).min(1.0);
                    (1.0 - r * r).max(0.0).sqrt()
                } else {
                    1.0
                };
                Section {
                    keel_z: self.step_z - (x - self.step_x) * self.tan_bottom_angle,
                    half_beam: 0.5 * self.beam * taper,
                    tan_deadrise: self.tan_deadrise,
                    deck_z: self.deck_z,
                }
            }
            HullPart::Afterbody => Section {
                keel_z: self.step_z - self.step_height - (self.step_x - x) * self.tan_afterbody_angle,
                half_beam: 0.5 * self.beam,
                tan_deadrise: self.afterbody_tan_deadrise,
                deck_z: self.deck_z,
            },
        }
    }

    /// Station range `[aft, fore]` of a part.
    pub fn extent(&self, part: HullPart) -> (f64, f64) {
        match part {
            HullPart::Forebody => (self.step_x, self.bow_x),
            HullPart::Afterbody => (self.stern_x, self.step_x),
        }
    }

    /// The hull's side view, sampled at `n` ≥ 2 stations per part from stern to bow:
    /// rows of (x, keel z, chine z, half beam), body axes, m. The step appears as two rows
    /// at the same x (afterbody side, then forebody side).
    pub fn profile(&self, n: usize) -> Vec<[f64; 4]> {
        let n = n.max(2);
        let mut rows = Vec::with_capacity(2 * n);
        for part in [HullPart::Afterbody, HullPart::Forebody] {
            let (aft, fore) = self.extent(part);
            for k in 0..n {
                let x = aft + (fore - aft) * k as f64 / (n - 1) as f64;
                let s = self.section(x, part);
                rows.push([x, s.keel_z, s.keel_z - s.half_beam * s.tan_deadrise, s.half_beam]);
            }
        }
        rows
    }

    /// Keel points where the keel line bends: the lowest hull point is always among them.
    pub fn keel_corners(&self) -> [(f64, f64); 4] {
        let fore = self.section(self.bow_x, HullPart::Forebody);
        let aft = self.section(self.stern_x, HullPart::Afterbody);
        [
            (self.bow_x, fore.keel_z),
            (self.step_x, self.step_z),
            (self.step_x, self.step_z - self.step_height),
            (self.stern_x, aft.keel_z),
        ]
    }

    /// Height above the calm water of the lowest hull point, m (negative: immersed).
    #[inline]
    pub fn lowest_point_height(&self, h: f64, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        lowest_point_height(&self.keel_corners(), h, s, c)
    }
}

/// Height above the calm water of the lowest of the keel `corners` at state `s`, m
/// ([`lowest_point_height`] at its height and pitch).
#[inline]
pub fn clearance(corners: &[(f64, f64); 4], s: &crate::state::StateVector) -> f64 {
    let (st, ct) = s[crate::state::THETA].sin_cos();
    lowest_point_height(corners, s[crate::state::H], st, ct)
}

/// Height above the calm water of the lowest of the keel `corners` (body (x, z), m) for CG
/// height `h` (m) and pitch θ given as `s` = sinθ, `c` = cosθ; the keel is straight between them.
#[inline]
pub fn lowest_point_height(corners: &[(f64, f64); 4], h: f64, s: f64, c: f64) -> f64 {
    corners
        .iter()
        .map(|&(x, z)| h + x * s - z * c)
        .fold(f64::INFINITY, f64::min)
}

//! Hydrostatics by section integration (paper eqs. 9–12): immersed volume, its centroid,
//! wetted surface and waterplane moments of each hull part, tabulated over (h, θ) once
//! per craft and interpolated bilinearly at run time.

use super::hull::{HullGeometry, HullPart};
use crate::interp::{Grid2, UniformAxis};

/// Immersed properties of one hull part at one attitude (body axes, about the CG).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Immersion {
    /// Immersed volume D, m³.
    pub volume: f64,
    /// ∫ x dD, m⁴ (volume times the centroid's x).
    pub volume_x: f64,
    /// ∫ z dD, m⁴ (volume times the centroid's z).
    pub volume_z: f64,
    /// Wetted surface, m².
    pub wetted_area: f64,
    /// Waterplane area ∫ B dx, m².
    pub waterplane: f64,
    /// First moment of the waterplane ∫ B x dx, m³.
    pub waterplane_x: f64,
    /// Second moment of the waterplane ∫ B x² dx, m⁴.
    pub waterplane_xx: f64,
    /// Wetted length along x, m.
    pub wetted_length: f64,
}

impl Immersion {
    /// Number of its entries.
    pub(crate) const CHANNELS: usize = 8;

    /// Its entries in field order (volume, volume_x, volume_z, wetted_area, waterplane,
    /// waterplane_x, waterplane_xx, wetted_length).
    pub(crate) fn to_array(self) -> [f64; Self::CHANNELS] {
        [
            self.volume,
            self.volume_x,
            self.volume_z,
            self.wetted_area,
            self.waterplane,
            self.waterplane_x,
            self.waterplane_xx,
            self.wetted_length,
        ]
    }

    fn from_array(a: [f64; Self::CHANNELS]) -> Self {
        Immersion {
            volume: a[0],
            volume_x: a[1],
            volume_z: a[2],
            wetted_area: a[3],
            waterplane: a[4],
            waterplane_x: a[5],
            waterplane_xx: a[6],
            wetted_length: a[7],
        }
    }

    /// Centroid (x, z) of the immersed volume, or (0, 0) when dry.
    pub fn centroid(&self) -> (f64, f64) {
        if self.volume > 0.0 {
            (self.volume_x / self.volume, self.volume_z / self.volume)
        } else {
            (0.0, 0.0)
        }
    }

    /// Sum of two parts.
    pub fn plus(&self, o: &Immersion) -> Immersion {
        let a = self.to_array();
        let b = o.to_array();
        let mut c = [0.0; Self::CHANNELS];
        for i in 0..Self::CHANNELS {
            c[i] = a[i] + b[i];
        }
        Immersion::from_array(c)
    }
}

/// Integrate the immersed properties of one part exactly as cut by the calm water plane
/// for CG height `h` (m) and pitch `theta` (rad), with composite Simpson over `n` sections.
pub fn integrate_part(hull: &HullGeometry, part: HullPart, h: f64, theta: f64, n: usize) -> Immersion {
    let (x0, x1) = hull.extent(part);
    let n = n.max(2) & !1; // Simpson needs an even count
    let dx = (x1 - x0) / n as f64;
    let (s, c) = theta.sin_cos();
    let mut out = Immersion::default();
    let mut wet_min = f64::INFINITY;
    let mut wet_max = f64::NEG_INFINITY;
    for i in 0..=n {
        let x = x0 + dx * i as f64;
        // Water plane in body axes: h + x sinθ − z cosθ = 0.
        let zw = (h + x * s) / c;
        let si = hull.section(x, part).immerse(zw);
        let wgt = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        } * dx
            / 3.0;
        out.volume += wgt * si.area;
        out.volume_x += wgt * si.area * x;
        out.volume_z += wgt * si.area * si.centroid_z;
        out.wetted_area += wgt * si.girth;
        out.waterplane += wgt * si.waterline_beam;
        out.waterplane_x += wgt * si.waterline_beam * x;
        out.waterplane_xx += wgt * si.waterline_beam * x * x;
        if si.area > 0.0 {
            wet_min = wet_min.min(x);
            wet_max = wet_max.max(x);
        }
    }
    if wet_max > wet_min {
        out.wetted_length = wet_max - wet_min;
    }
    out
}

/// Tabulated hydrostatics of one craft: the forebody and the afterbody separately, so
/// that the planing model can replace the forebody's buoyancy without counting it twice.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticTables {
    fore: Grid2<{ Immersion::CHANNELS }>,
    aft: Grid2<{ Immersion::CHANNELS }>,
}

/// Pitch range covered by the tables, rad (±35°); beyond it the values are clamped.
pub const TABLE_PITCH_LIMIT: f64 = 35.0 * std::f64::consts::PI / 180.0;
/// Height spacing of the tables, m.
pub const TABLE_HEIGHT_STEP: f64 = 0.02;
/// Pitch spacing of the tables, rad (0.5°).
pub const TABLE_PITCH_STEP: f64 = 0.5 * std::f64::consts::PI / 180.0;

impl HydrostaticTables {
    /// Tabulate a hull: heights from fully sunk to clear of the water over the pitch range.
    pub fn build(hull: &HullGeometry, sections: usize) -> Self {
        let pitch = UniformAxis::new(
            -TABLE_PITCH_LIMIT,
            TABLE_PITCH_LIMIT,
            (2.0 * TABLE_PITCH_LIMIT / TABLE_PITCH_STEP).round() as usize + 1,
        );
        let (h_lo, h_hi) = Self::height_range(hull);
        let nh = ((h_hi - h_lo) / TABLE_HEIGHT_STEP).ceil() as usize + 1;
        let height = UniformAxis::new(h_lo, h_lo + TABLE_HEIGHT_STEP * (nh - 1) as f64, nh);
        let tab = |part| {
            Grid2::tabulate(height, pitch, |h, th| {
                integrate_part(hull, part, h, th, sections).to_array()
            })
        };
        HydrostaticTables {
            fore: tab(HullPart::Forebody),
            aft: tab(HullPart::Afterbody),
        }
    }

    /// CG heights between which the hull goes from fully sunk to just clear, over the
    /// tabulated pitch range, with a margin of two cells.
    fn height_range(hull: &HullGeometry) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for k in 0..=70 {
            let th = -TABLE_PITCH_LIMIT + 2.0 * TABLE_PITCH_LIMIT * k as f64 / 70.0;
            let (s, c) = th.sin_cos();
            for x in [hull.bow_x, hull.step_x, hull.stern_x] {
                // Point (x, z) is at the surface when h = z cosθ − x sinθ.
                for part in [HullPart::Forebody, HullPart::Afterbody] {
                    let sec = hull.section(x, part);
                    hi = hi.max(sec.keel_z * c - x * s);
                    lo = lo.min(sec.deck_z * c - x * s);
                }
            }
        }
        (lo - 2.0 * TABLE_HEIGHT_STEP, hi + 2.0 * TABLE_HEIGHT_STEP)
    }

    /// Forebody and afterbody immersion at CG height `h` (m) and pitch `theta` (rad) (always
    /// inlined, as [`Grid2::lookup`]).
    #[inline(always)]
    pub fn lookup(&self, h: f64, theta: f64) -> (Immersion, Immersion) {
        (
            Immersion::from_array(self.fore.lookup(h, theta)),
            Immersion::from_array(self.aft.lookup(h, theta)),
        )
    }

    /// Height axis of the tables (for plots of the paper's Figs. 5–7).
    pub fn height_axis(&self) -> UniformAxis {
        self.fore.a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::hull::Section;

    /// A box hull: flat bottom, no step, no taper, no rise.
    fn box_hull(length: f64, beam: f64, depth: f64) -> HullGeometry {
        HullGeometry {
            beam,
            deadrise: 0.0,
            step_x: 0.0,
            step_z: 1.0,
            bottom_angle: 0.0,
            bow_x: 0.5 * length,
            stern_x: -0.5 * length,
            taper_x: 0.5 * length,
            step_height: 0.0,
            afterbody_angle: 0.0,
            deck_z: 1.0 - depth,
            tan_deadrise: 0.0,
            tan_bottom_angle: 0.0,
            tan_afterbody_angle: 0.0,
            afterbody_tan_deadrise: 0.0,
        }
    }

    #[test]
    fn box_volume_and_centroid_match_closed_form() {
        let (l, b) = (10.0, 2.0);
        let hull = box_hull(l, b, 3.0);
        // Level: draft T = keel depth − h.
        for &h in &[0.9, 0.5, 0.0, -1.0] {
            let t = 1.0 - h;
            let f = integrate_part(&hull, HullPart::Forebody, h, 0.0, 200);
            let a = integrate_part(&hull, HullPart::Afterbody, h, 0.0, 200);
            let v = f.plus(&a);
            let want = l * b * t;
            assert!((v.volume - want).abs() < 1e-9 * want, "h={h}: {} vs {want}", v.volume);
            let (cx, cz) = v.centroid();
            assert!(cx.abs() < 1e-9);
            assert!((cz - (1.0 - t / 2.0)).abs() < 1e-9);
            assert!((v.waterplane - l * b).abs() < 1e-9);
            assert!((v.waterplane_xx - b * l.powi(3) / 12.0).abs() < 1e-6);
            assert!((v.wetted_area - l * (b + 2.0 * t)).abs() < 1e-9);
        }
    }

    #[test]
    fn trimmed_box_matches_the_trapezoid() {
        // At pitch θ the draft varies linearly along the hull (body axes):
        // d(x) = keel − (h + x sinθ)/cosθ.
        let (l, b) = (10.0, 2.0);
        let hull = box_hull(l, b, 5.0);
        let (h, th) = (0.2_f64, 0.05_f64);
        let d = |x: f64| 1.0 - (h + x * th.sin()) / th.cos();
        let want = b * 0.5 * (d(-5.0) + d(5.0)) * l;
        let x_mom = b * (-th.sin() / th.cos()) * l.powi(3) / 12.0;
        let v = integrate_part(&hull, HullPart::Forebody, h, th, 200).plus(&integrate_part(
            &hull,
            HullPart::Afterbody,
            h,
            th,
            200,
        ));
        assert!((v.volume - want).abs() < 1e-9 * want);
        assert!((v.volume_x - x_mom).abs() < 1e-8);
    }

    #[test]
    fn vee_wedge_volume_matches_closed_form() {
        // A vee prism below its chine: area d²/tanβ per unit length.
        let beta = 20f64.to_radians();
        let sec = Section {
            keel_z: 1.0,
            half_beam: 1.0,
            tan_deadrise: beta.tan(),
            deck_z: -1.0,
        };
        let d = 0.2;
        let im = sec.immerse(1.0 - d);
        assert!((im.area - d * d / beta.tan()).abs() < 1e-12);
        assert!((im.centroid_z - (1.0 - 2.0 * d / 3.0)).abs() < 1e-12);
        assert!((im.girth - 2.0 * d / beta.sin()).abs() < 1e-12);
        // Above the chine: triangle plus rectangle.
        let d = 0.8;
        let dc = beta.tan();
        let im = sec.immerse(1.0 - d);
        assert!((im.area - (dc + 2.0 * (d - dc))).abs() < 1e-12);
        // A whole vee prism hull at level trim, 6 m long, wetted below the chine.
        let hull = HullGeometry {
            deadrise: beta,
            tan_deadrise: beta.tan(),
            taper_x: 3.0,
            ..box_hull(6.0, 2.0, 3.0)
        };
        let f = integrate_part(&hull, HullPart::Forebody, 1.0 - 0.2, 0.0, 100);
        assert!((f.volume - 3.0 * 0.04 / beta.tan()).abs() < 1e-9);
    }

    #[test]
    fn vee_wedge_at_trim_matches_the_pyramid_integral() {
        // Keel immersion d(x) = d0 − k x on a vee prism below the chine: ∫ d²/tanβ dx.
        let beta = 15f64.to_radians();
        let hull = HullGeometry {
            deadrise: beta,
            tan_deadrise: beta.tan(),
            ..box_hull(4.0, 4.0, 5.0)
        };
        let th = 0.02_f64;
        let h = 0.8;
        let d = |x: f64| 1.0 - (h + x * th.sin()) / th.cos();
        // integral over the forebody 0..2 of d² / tanβ, with d linear: exact formula
        let (a, b) = (d(0.0), d(2.0));
        let want = 2.0 * (a * a + a * b + b * b) / 3.0 / beta.tan();
        let got = integrate_part(&hull, HullPart::Forebody, h, th, 64).volume;
        assert!((got - want).abs() < 1e-10, "{got} vs {want}");
    }

    #[test]
    fn tables_interpolate_the_integration() {
        let hull = box_hull(10.0, 2.0, 2.0);
        let t = HydrostaticTables::build(&hull, 60);
        let (f, a) = t.lookup(0.51, 0.013);
        let direct = integrate_part(&hull, HullPart::Forebody, 0.51, 0.013, 60).plus(&integrate_part(
            &hull,
            HullPart::Afterbody,
            0.51,
            0.013,
            60,
        ));
        let v = f.plus(&a).volume;
        assert!((v - direct.volume).abs() < 2e-3 * direct.volume);
        // Clear of the water: nothing.
        let (f, a) = t.lookup(5.0, 0.0);
        assert_eq!(f.volume + a.volume, 0.0);
    }
}

//! Tabulated aerodynamics: C_L, C_D, C_m on a full grid of (α, h/c, δ_e) read from CSV,
//! interpolated trilinearly and clamped at the grid's edges; pitch damping added as
//! C_mq q̂.

use super::{AeroCoefficients, AeroInput};
use crate::error::{Result, WiseError};
use crate::interp::locate_sorted;

/// A table aerodynamic model.
#[derive(Debug, Clone, PartialEq)]
pub struct TableAero {
    alpha: Vec<f64>,
    h_over_c: Vec<f64>,
    elevator: Vec<f64>,
    /// [cl, cd, cm] at (i_alpha, i_h, i_e), row-major.
    values: Vec<[f64; 3]>,
    chord: f64,
    cmq: f64,
}

const COLUMNS: [&str; 6] = ["alpha_deg", "h_over_c", "elevator_deg", "cl", "cd", "cm"];

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup();
    v
}

impl TableAero {
    /// Parse CSV text (header `alpha_deg,h_over_c,elevator_deg,cl,cd,cm`, any row order).
    /// Every combination of the three axes must appear exactly once (no ragged grids);
    /// each axis needs at least two values. `chord` in m, `cmq` per unit q̂.
    pub fn from_csv(text: &str, source: &str, chord: f64, cmq: f64) -> Result<Self> {
        let err = |msg: String| WiseError::Parse {
            source_name: source.to_string(),
            message: msg,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| err("empty table".into()))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        if cols != COLUMNS {
            return Err(err(format!(
                "header must be `{}`, found `{}`",
                COLUMNS.join(","),
                header.trim()
            )));
        }
        let mut rows = Vec::new();
        for (n, line) in lines {
            let vals: Vec<f64> = line
                .split(',')
                .map(|f| f.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| err(format!("line {}: {e}", n + 1)))?;
            if vals.len() != 6 {
                return Err(err(format!("line {}: expected 6 values, found {}", n + 1, vals.len())));
            }
            if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
                return Err(err(format!("line {}: non-finite value {bad}", n + 1)));
            }
            rows.push(vals);
        }
        let alpha = sorted_unique(rows.iter().map(|r| r[0]).collect());
        let h_over_c = sorted_unique(rows.iter().map(|r| r[1]).collect());
        let elevator = sorted_unique(rows.iter().map(|r| r[2]).collect());
        for (name, axis) in [
            ("alpha_deg", &alpha),
            ("h_over_c", &h_over_c),
            ("elevator_deg", &elevator),
        ] {
            if axis.len() < 2 {
                return Err(err(format!("axis `{name}` needs at least two values")));
            }
        }
        let (na, nh, ne) = (alpha.len(), h_over_c.len(), elevator.len());
        if rows.len() != na * nh * ne {
            return Err(err(format!(
                "ragged grid: {} rows, but the axes ({na} alpha × {nh} h/c × {ne} elevator) need {}",
                rows.len(),
                na * nh * ne
            )));
        }
        let mut values = vec![[f64::NAN; 3]; na * nh * ne];
        for r in &rows {
            let ia = alpha.partition_point(|&v| v < r[0]);
            let ih = h_over_c.partition_point(|&v| v < r[1]);
            let ie = elevator.partition_point(|&v| v < r[2]);
            let slot = &mut values[(ia * nh + ih) * ne + ie];
            if !slot[0].is_nan() {
                return Err(err(format!(
                    "ragged grid: point ({}, {}, {}) appears twice",
                    r[0], r[1], r[2]
                )));
            }
            *slot = [r[3], r[4], r[5]];
        }
        Ok(TableAero {
            alpha: alpha.iter().map(|a| a.to_radians()).collect(),
            h_over_c,
            elevator: elevator.iter().map(|e| e.to_radians()).collect(),
            values,
            chord,
            cmq,
        })
    }

    #[inline]
    fn at(&self, ia: usize, ih: usize, ie: usize) -> &[f64; 3] {
        &self.values[(ia * self.h_over_c.len() + ih) * self.elevator.len() + ie]
    }

    /// Coefficients at a flight condition.
    pub fn coefficients(&self, inp: &AeroInput) -> AeroCoefficients {
        let (ia, ta) = locate_sorted(&self.alpha, inp.alpha);
        let (ih, th) = locate_sorted(&self.h_over_c, inp.height / self.chord);
        let (ie, te) = locate_sorted(&self.elevator, inp.elevator);
        let mut out = [0.0; 3];
        for (da, wa) in [(0, 1.0 - ta), (1, ta)] {
            for (dh, wh) in [(0, 1.0 - th), (1, th)] {
                for (de, we) in [(0, 1.0 - te), (1, te)] {
                    let w = wa * wh * we;
                    if w != 0.0 {
                        let v = self.at(ia + da, ih + dh, ie + de);
                        for k in 0..3 {
                            out[k] += w * v[k];
                        }
                    }
                }
            }
        }
        let q_hat = inp.q * self.chord / (2.0 * inp.airspeed.max(1.0));
        AeroCoefficients {
            cl: out[0],
            cd: out[1],
            cm: out[2] + self.cmq * q_hat,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "alpha_deg,h_over_c,elevator_deg,cl,cd,cm\n\
        0,0.1,0,0.5,0.05,0.0\n0,0.1,10,0.4,0.05,-0.1\n0,1,0,0.3,0.06,0.0\n0,1,10,0.2,0.06,-0.1\n\
        10,0.1,0,1.5,0.15,-0.2\n10,0.1,10,1.4,0.15,-0.3\n10,1,0,1.1,0.2,-0.2\n10,1,10,1.0,0.2,-0.3\n";

    fn input(alpha_deg: f64, hc: f64, e_deg: f64) -> AeroInput {
        AeroInput {
            alpha: alpha_deg.to_radians(),
            airspeed: 30.0,
            q: 0.0,
            height: hc * 2.0,
            elevator: e_deg.to_radians(),
        }
    }

    #[test]
    fn interpolates_and_hits_nodes() {
        let t = TableAero::from_csv(GOOD, "t", 2.0, 0.0).unwrap();
        let c = t.coefficients(&input(10.0, 1.0, 0.0));
        assert!((c.cl - 1.1).abs() < 1e-12);
        let c = t.coefficients(&input(5.0, 0.1, 0.0));
        assert!((c.cl - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ragged_grid_is_rejected() {
        let ragged: String = GOOD.lines().take(8).collect::<Vec<_>>().join("\n");
        let e = TableAero::from_csv(&ragged, "t", 2.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("ragged grid"), "{e}");
        let dup = GOOD.replace("10,1,10,1.0,0.2,-0.3", "10,1,0,1.0,0.2,-0.3");
        let e = TableAero::from_csv(&dup, "t", 2.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("ragged grid"), "{e}");
    }

    #[test]
    fn bad_header_and_values_are_rejected() {
        assert!(TableAero::from_csv("a,b,c\n1,2,3", "t", 2.0, 0.0).is_err());
        let nan = GOOD.replace("0.5,0.05", "nan,0.05");
        assert!(TableAero::from_csv(&nan, "t", 2.0, 0.0)
            .unwrap_err()
            .to_string()
            .contains("non-finite"));
    }
}

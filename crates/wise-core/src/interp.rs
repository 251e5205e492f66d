//! Interpolation on regular grids, used by the hydrostatic tables, the friction line and
//! the tabulated aerodynamics. Lookups clamp to the grid's edges and never allocate.

/// A uniform 1-D axis: `n` nodes from `start` with spacing `step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformAxis {
    /// First node.
    pub start: f64,
    /// Spacing between nodes, > 0.
    pub step: f64,
    /// Number of nodes, ≥ 2.
    pub n: usize,
}

impl UniformAxis {
    /// An axis of `n ≥ 2` nodes spanning `[start, end]`.
    pub fn new(start: f64, end: f64, n: usize) -> Self {
        assert!(n >= 2 && end > start, "axis needs n >= 2 and end > start");
        UniformAxis {
            start,
            step: (end - start) / (n - 1) as f64,
            n,
        }
    }

    /// Coordinate of node `i`.
    #[inline]
    pub fn node(&self, i: usize) -> f64 {
        self.start + self.step * i as f64
    }

    /// Last node.
    #[inline]
    pub fn end(&self) -> f64 {
        self.node(self.n - 1)
    }

    /// Cell index `i` (in `0..n-1`) and fraction `t` in [0, 1] of `x`, clamped to the axis.
    #[inline]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let f = ((x - self.start) / self.step).clamp(0.0, (self.n - 1) as f64);
        let i = (f as usize).min(self.n - 2);
        (i, f - i as f64)
    }
}

/// A table of `C` channels over a uniform 2-D grid (`a` major, `b` minor), interpolated
/// bilinearly: continuous everywhere, exact at the nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2<const C: usize> {
    /// First axis.
    pub a: UniformAxis,
    /// Second axis.
    pub b: UniformAxis,
    values: Vec<[f64; C]>,
}

impl<const C: usize> Grid2<C> {
    /// Tabulate `f(a, b)` on the grid.
    pub fn tabulate(a: UniformAxis, b: UniformAxis, mut f: impl FnMut(f64, f64) -> [f64; C]) -> Self {
        let mut values = Vec::with_capacity(a.n * b.n);
        for i in 0..a.n {
            for j in 0..b.n {
                values.push(f(a.node(i), b.node(j)));
            }
        }
        Grid2 { a, b, values }
    }

    /// Value at node (i, j).
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> &[f64; C] {
        &self.values[i * self.b.n + j]
    }

    /// Bilinear interpolation at (a, b), clamped to the grid. Always inlined, so that it is
    /// compiled for the instruction set of its caller (the SIMD kernel's AVX2 instantiation
    /// interpolates the eight hydrostatic channels in two 256-bit halves).
    #[inline(always)]
    pub fn lookup(&self, a: f64, b: f64) -> [f64; C] {
        let (i, ta) = self.a.locate(a);
        let (j, tb) = self.b.locate(b);
        let v00 = self.at(i, j);
        let v01 = self.at(i, j + 1);
        let v10 = self.at(i + 1, j);
        let v11 = self.at(i + 1, j + 1);
        let mut out = [0.0; C];
        for k in 0..C {
            let lo = v00[k] + (v01[k] - v00[k]) * tb;
            let hi = v10[k] + (v11[k] - v10[k]) * tb;
            out[k] = lo + (hi - lo) * ta;
        }
        out
    }
}

/// Index and fraction of `x` in a sorted, strictly increasing node list (clamped).
#[inline]
pub fn locate_sorted(nodes: &[f64], x: f64) -> (usize, f64) {
    let n = nodes.len();
    if n < 2 || x <= nodes[0] {
        return (0, 0.0);
    }
    if x >= nodes[n - 1] {
        return (n - 2, 1.0);
    }
    // partition_point: first index whose node is > x
    let hi = nodes.partition_point(|&v| v <= x);
    let i = hi - 1;
    (i, (x - nodes[i]) / (nodes[i + 1] - nodes[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_is_exact_for_bilinear_functions() {
        let g = Grid2::<1>::tabulate(UniformAxis::new(0.0, 1.0, 5), UniformAxis::new(-1.0, 1.0, 7), |a, b| {
            [1.0 + 2.0 * a - 3.0 * b + 0.5 * a * b]
        });
        for &(a, b) in &[(0.1, 0.2), (0.77, -0.93), (0.5, 0.0)] {
            let want = 1.0 + 2.0 * a - 3.0 * b + 0.5 * a * b;
            assert!((g.lookup(a, b)[0] - want).abs() < 1e-12);
        }
    }

    #[test]
    fn lookup_clamps_outside() {
        let g = Grid2::<1>::tabulate(UniformAxis::new(0.0, 1.0, 3), UniformAxis::new(0.0, 1.0, 3), |a, b| {
            [a + b]
        });
        assert!((g.lookup(5.0, -5.0)[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn locate_sorted_finds_cells() {
        let nodes = [0.0, 1.0, 3.0];
        assert_eq!(locate_sorted(&nodes, 2.0), (1, 0.5));
        assert_eq!(locate_sorted(&nodes, -1.0), (0, 0.0));
        assert_eq!(locate_sorted(&nodes, 9.0), (1, 1.0));
    }
}

//! Hermite bicubic interpolation on a regular grid: values and first derivatives at the
//! nodes (and the cross derivative), giving a C1 surface whose analytic gradient is returned
//! with the value. Where a force is the gradient of an interpolated potential, it is then the
//! exact gradient of a smooth function: energy is conserved by the interpolated model itself.

/// A regular 1-D axis: `n` nodes from `start` with spacing `step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub start: f64,
    pub step: f64,
    pub n: usize,
}

impl Axis {
    pub fn new(start: f64, end: f64, n: usize) -> Self {
        Self {
            start,
            step: (end - start) / (n - 1) as f64,
            n,
        }
    }

    pub fn end(&self) -> f64 {
        self.start + self.step * (self.n - 1) as f64
    }

    pub fn node(&self, i: usize) -> f64 {
        self.start + self.step * i as f64
    }

    pub fn contains(&self, x: f64) -> bool {
        x >= self.start && x <= self.end()
    }

    /// Cell index and local coordinate in [0, 1].
    fn locate(&self, x: f64) -> (usize, f64) {
        let r = (x - self.start) / self.step;
        let i = (r.floor() as usize).min(self.n - 2);
        (i, r - i as f64)
    }
}

/// Nodal data of one grid: value, d/dx, d/dy, d2/dxdy per node (row-major in x).
#[derive(Debug, Clone, PartialEq)]
pub struct Bicubic {
    pub x: Axis,
    pub y: Axis,
    f: Vec<[f64; 4]>,
}

/// Value and gradient of the interpolant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Interpolated {
    pub value: f64,
    pub d_dx: f64,
    pub d_dy: f64,
}

/// Hermite basis at `t`: (h00, h10, h01, h11) and their derivatives.
#[inline]
fn hermite(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    (
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        ],
        [
            6.0 * t2 - 6.0 * t,
            3.0 * t2 - 4.0 * t + 1.0,
            -6.0 * t2 + 6.0 * t,
            3.0 * t2 - 2.0 * t,
        ],
    )
}

impl Bicubic {
    /// From nodal `[f, f_x, f_y, f_xy]`, indexed `i + nx * j`.
    pub fn from_nodes(x: Axis, y: Axis, f: Vec<[f64; 4]>) -> Self {
        assert_eq!(f.len(), x.n * y.n, "one entry per node");
        Self { x, y, f }
    }

    /// From nodal values only: derivatives by central differences (one-sided at the edges),
    /// the cross derivative by differencing the x-derivatives in y.
    pub fn from_values(x: Axis, y: Axis, values: &[f64]) -> Self {
        let (nx, ny) = (x.n, y.n);
        let at = |i: usize, j: usize| values[i + nx * j];
        let diff = |n: usize, step: f64, k: usize, get: &dyn Fn(usize) -> f64| -> f64 {
            if k == 0 {
                (get(1) - get(0)) / step
            } else if k == n - 1 {
                (get(n - 1) - get(n - 2)) / step
            } else {
                (get(k + 1) - get(k - 1)) / (2.0 * step)
            }
        };
        let fx: Vec<f64> = (0..nx * ny)
            .map(|k| diff(nx, x.step, k % nx, &|i| at(i, k / nx)))
            .collect();
        let nodes = (0..nx * ny)
            .map(|k| {
                let (i, j) = (k % nx, k / nx);
                let fy = diff(ny, y.step, j, &|jj| at(i, jj));
                let fxy = diff(ny, y.step, j, &|jj| fx[i + nx * jj]);
                [at(i, j), fx[k], fy, fxy]
            })
            .collect();
        Self { x, y, f: nodes }
    }

    pub fn contains(&self, x: f64, y: f64) -> bool {
        self.x.contains(x) && self.y.contains(y)
    }

    /// Value and gradient at `(x, y)`; `None` outside the grid.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> Option<Interpolated> {
        if !self.contains(x, y) {
            return None;
        }
        let ((i, t), (j, s)) = (self.x.locate(x), self.y.locate(y));
        let ((ht, dt), (hs, ds)) = (hermite(t), hermite(s));
        let (hx, hy) = (self.x.step, self.y.step);
        let mut out = Interpolated::default();
        for (ci, cj, a, b) in [(0, 0, 0, 0), (1, 0, 2, 0), (0, 1, 0, 2), (1, 1, 2, 2)] {
            let n = &self.f[(i + ci) + self.x.n * (j + cj)];
            // Basis pairs for value and x-derivative (a), value and y-derivative (b).
            let (vx, dvx, gx, dgx) = (ht[a], dt[a], ht[a + 1] * hx, dt[a + 1] * hx);
            let (vy, dvy, gy, dgy) = (hs[b], ds[b], hs[b + 1] * hy, ds[b + 1] * hy);
            out.value += n[0] * vx * vy + n[1] * gx * vy + n[2] * vx * gy + n[3] * gx * gy;
            out.d_dx += (n[0] * dvx * vy + n[1] * dgx * vy + n[2] * dvx * gy + n[3] * dgx * gy) / hx;
            out.d_dy += (n[0] * vx * dvy + n[1] * gx * dvy + n[2] * vx * dgy + n[3] * gx * dgy) / hy;
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_bicubic_is_exact_for_bicubic_polynomials() {
        // f = x^3 y^2 - 2 x y^3 + x: in the Hermite bicubic space, so exact with exact nodal data.
        let f = |x: f64, y: f64| x.powi(3) * y * y - 2.0 * x * y.powi(3) + x;
        let fx = |x: f64, y: f64| 3.0 * x * x * y * y - 2.0 * y.powi(3) + 1.0;
        let fy = |x: f64, y: f64| 2.0 * x.powi(3) * y - 6.0 * x * y * y;
        let fxy = |x: f64, y: f64| 6.0 * x * x * y - 6.0 * y * y;
        let (ax, ay) = (Axis::new(-1.0, 2.0, 7), Axis::new(0.0, 1.5, 4));
        let mut nodes = Vec::new();
        for j in 0..ay.n {
            for i in 0..ax.n {
                let (x, y) = (ax.node(i), ay.node(j));
                nodes.push([f(x, y), fx(x, y), fy(x, y), fxy(x, y)]);
            }
        }
        let b = Bicubic::from_nodes(ax, ay, nodes);
        for &(x, y) in &[(0.3, 0.7), (-0.9, 1.4), (1.99, 0.01), (2.0, 1.5)] {
            let r = b.eval(x, y).unwrap();
            assert!((r.value - f(x, y)).abs() < 1e-12);
            assert!((r.d_dx - fx(x, y)).abs() < 1e-11 && (r.d_dy - fy(x, y)).abs() < 1e-11);
        }
        assert!(b.eval(2.1, 0.5).is_none());
    }

    #[test]
    fn analytic_from_values_converges_at_third_order_or_better() {
        let f = |x: f64, y: f64| (x * 1.3).sin() * (y * 0.7).cos();
        let err = |n: usize| {
            let (ax, ay) = (Axis::new(0.0, 3.0, n), Axis::new(0.0, 3.0, n));
            let v: Vec<f64> = (0..n * n).map(|k| f(ax.node(k % n), ay.node(k / n))).collect();
            let b = Bicubic::from_values(ax, ay, &v);
            (0..50)
                .map(|k| {
                    let (x, y) = (0.5 + 0.04 * k as f64, 2.3 - 0.03 * k as f64);
                    (b.eval(x, y).unwrap().value - f(x, y)).abs()
                })
                .fold(0.0, f64::max)
        };
        // Central-difference derivatives are O(h^2): the interpolant converges at least as h^3.
        let ratio = err(31) / err(61);
        assert!(ratio > 7.0, "error ratio {ratio} for halving h");
    }
}

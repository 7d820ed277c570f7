//! Bicubic spline interpolation on a regular grid, for several quantities at once.
//!
//! Node slopes come from cubic-spline conditions along each axis (a tridiagonal solve per grid
//! line, clamped ends from one-sided second-order differences), and the cross derivatives from
//! the same solve applied to the x-slopes along y: the Hermite bicubic patches built on them
//! form the tensor-product cubic spline, which is C2. That matters to the integrator: a merely
//! C1 surface puts kinks into the force's derivatives at every cell edge, and a high-order
//! method rejects the steps that cross them. The analytic gradient of the surface is returned
//! with its value, so a force taken as the gradient of an interpolated potential is the exact
//! gradient of a smooth function (energy is conserved by the interpolated model itself).

/// A regular 1-D axis: `n` nodes from `start` with spacing `step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub start: f64,
    pub step: f64,
    pub n: usize,
}

impl Axis {
    pub fn new(start: f64, end: f64, n: usize) -> Self {
        Self { start, step: (end - start) / (n - 1) as f64, n }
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
    #[inline]
    fn locate(&self, x: f64) -> (usize, f64) {
        let r = (x - self.start) / self.step;
        let i = (r.floor() as usize).min(self.n - 2);
        (i, r - i as f64)
    }
}

/// Value and gradient of one interpolated quantity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Interpolated {
    pub value: f64,
    pub d_dx: f64,
    pub d_dy: f64,
}

/// `K` quantities on one grid, each with `[f, f_x, f_y, f_xy]` per node (index `i + nx j`).
#[derive(Debug, Clone, PartialEq)]
pub struct Bicubic<const K: usize> {
    pub x: Axis,
    pub y: Axis,
    nodes: Vec<[[f64; 4]; K]>,
}

/// Hermite basis at `t`: (h00, h10, h01, h11) and their derivatives.
#[inline]
fn hermite(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    (
        [2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + t, -2.0 * t3 + 3.0 * t2, t3 - t2],
        [6.0 * t2 - 6.0 * t, 3.0 * t2 - 4.0 * t + 1.0, -6.0 * t2 + 6.0 * t, 3.0 * t2 - 2.0 * t],
    )
}

/// Cubic-spline slopes of `f` on a uniform grid of spacing `h`, clamped at both ends with
/// second-order one-sided differences: `s[i-1] + 4 s[i] + s[i+1] = 3 (f[i+1] - f[i-1]) / h`.
pub fn spline_slopes(f: &[f64], h: f64) -> Vec<f64> {
    let n = f.len();
    let mut s = vec![0.0; n];
    if n < 3 {
        if n == 2 {
            s.fill((f[1] - f[0]) / h);
        }
        return s;
    }
    s[0] = (-3.0 * f[0] + 4.0 * f[1] - f[2]) / (2.0 * h);
    s[n - 1] = (3.0 * f[n - 1] - 4.0 * f[n - 2] + f[n - 3]) / (2.0 * h);
    // Thomas algorithm on the interior unknowns 1..n-1.
    let m = n - 2;
    let mut c = vec![0.0; m];
    let mut d = vec![0.0; m];
    for k in 0..m {
        let i = k + 1;
        let mut rhs = 3.0 * (f[i + 1] - f[i - 1]) / h;
        if k == 0 {
            rhs -= s[0];
        }
        if k == m - 1 {
            rhs -= s[n - 1];
        }
        let (b, a) = (4.0, if k == 0 { 0.0 } else { 1.0 });
        let denom = b - a * if k == 0 { 0.0 } else { c[k - 1] };
        c[k] = 1.0 / denom;
        d[k] = (rhs - a * if k == 0 { 0.0 } else { d[k - 1] }) / denom;
    }
    s[m] = d[m - 1];
    for k in (0..m - 1).rev() {
        s[k + 1] = d[k] - c[k] * s[k + 2];
    }
    s
}

impl<const K: usize> Bicubic<K> {
    /// The bicubic spline through `values[q][i + nx j]` for each quantity `q`.
    pub fn spline(x: Axis, y: Axis, values: [&[f64]; K]) -> Self {
        let (nx, ny) = (x.n, y.n);
        let mut nodes = vec![[[0.0; 4]; K]; nx * ny];
        for (q, v) in values.iter().enumerate() {
            assert_eq!(v.len(), nx * ny, "one value per node");
            let mut fx = vec![0.0; nx * ny];
            for j in 0..ny {
                let row: Vec<f64> = (0..nx).map(|i| v[i + nx * j]).collect();
                for (i, s) in spline_slopes(&row, x.step).into_iter().enumerate() {
                    fx[i + nx * j] = s;
                }
            }
            for i in 0..nx {
                let col: Vec<f64> = (0..ny).map(|j| v[i + nx * j]).collect();
                let col_x: Vec<f64> = (0..ny).map(|j| fx[i + nx * j]).collect();
                let fy = spline_slopes(&col, y.step);
                let fxy = spline_slopes(&col_x, y.step);
                for j in 0..ny {
                    let k = i + nx * j;
                    nodes[k][q] = [v[k], fx[k], fy[j], fxy[j]];
                }
            }
        }
        Self { x, y, nodes }
    }

    pub fn contains(&self, x: f64, y: f64) -> bool {
        self.x.contains(x) && self.y.contains(y)
    }

    /// Values and gradients of all quantities at `(x, y)`; `None` outside the grid.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> Option<[Interpolated; K]> {
        if !self.contains(x, y) {
            return None;
        }
        let ((i, t), (j, s)) = (self.x.locate(x), self.y.locate(y));
        let ((ht, dt), (hs, ds)) = (hermite(t), hermite(s));
        let (hx, hy) = (self.x.step, self.y.step);
        let mut out = [Interpolated::default(); K];
        for (ci, cj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let (a, b) = (2 * ci, 2 * cj);
            // Weights of (f, f_x, f_y, f_xy) for the value and the two derivatives.
            let (vx, gx, dvx, dgx) = (ht[a], ht[a + 1] * hx, dt[a] / hx, dt[a + 1]);
            let (vy, gy, dvy, dgy) = (hs[b], hs[b + 1] * hy, ds[b] / hy, ds[b + 1]);
            let wv = [vx * vy, gx * vy, vx * gy, gx * gy];
            let wx = [dvx * vy, dgx * vy, dvx * gy, dgx * gy];
            let wy = [vx * dvy, gx * dvy, vx * dgy, gx * dgy];
            let node = &self.nodes[(i + ci) + self.x.n * (j + cj)];
            for (o, n) in out.iter_mut().zip(node) {
                o.value += n[0] * wv[0] + n[1] * wv[1] + n[2] * wv[2] + n[3] * wv[3];
                o.d_dx += n[0] * wx[0] + n[1] * wx[1] + n[2] * wx[2] + n[3] * wx[3];
                o.d_dy += n[0] * wy[0] + n[1] * wy[1] + n[2] * wy[2] + n[3] * wy[3];
            }
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(f: impl Fn(f64, f64) -> f64, ax: Axis, ay: Axis) -> Vec<f64> {
        (0..ax.n * ay.n).map(|k| f(ax.node(k % ax.n), ay.node(k / ax.n))).collect()
    }

    #[test]
    fn analytic_spline_is_exact_for_quadratics_in_each_variable() {
        // A cubic spline with second-order clamped ends reproduces quadratics exactly (the
        // end differences are exact for them and the interior conditions hold).
        let f = |x: f64, y: f64| 0.5 * x * x * y * y - 2.0 * x * y + 3.0 * y * y + x - 1.0;
        let (ax, ay) = (Axis::new(-1.0, 2.0, 7), Axis::new(0.0, 1.5, 5));
        let v = grid(f, ax, ay);
        let b = Bicubic::spline(ax, ay, [&v]);
        for &(x, y) in &[(0.3, 0.7), (-0.9, 1.4), (1.99, 0.01), (2.0, 1.5)] {
            let [r] = b.eval(x, y).unwrap();
            let (fx, fy) = (x * y * y - 2.0 * y + 1.0, x * x * y - 2.0 * x + 6.0 * y);
            assert!((r.value - f(x, y)).abs() < 1e-12, "{} vs {}", r.value, f(x, y));
            assert!((r.d_dx - fx).abs() < 1e-11 && (r.d_dy - fy).abs() < 1e-11);
        }
        assert!(b.eval(2.1, 0.5).is_none());
    }

    #[test]
    fn analytic_spline_converges_at_fourth_order() {
        let f = |x: f64, y: f64| (x * 1.3).sin() * (y * 0.7).cos();
        let err = |n: usize| {
            let (ax, ay) = (Axis::new(0.0, 3.0, n), Axis::new(0.0, 3.0, n));
            let v = grid(f, ax, ay);
            let b = Bicubic::spline(ax, ay, [&v]);
            (0..50)
                .map(|k| {
                    let (x, y) = (0.5 + 0.04 * k as f64, 2.3 - 0.03 * k as f64);
                    (b.eval(x, y).unwrap()[0].value - f(x, y)).abs()
                })
                .fold(0.0, f64::max)
        };
        let ratio = err(31) / err(61);
        assert!(ratio > 12.0, "error ratio {ratio} for halving h (16 for fourth order)");
    }

    #[test]
    fn analytic_spline_has_continuous_second_derivative_across_cells() {
        // C2: the x-derivative's slope matches on both sides of a node.
        let f = |x: f64, y: f64| (2.0 * x).exp() * (1.0 + y * y);
        let (ax, ay) = (Axis::new(0.0, 1.0, 11), Axis::new(0.0, 1.0, 11));
        let v = grid(f, ax, ay);
        let b = Bicubic::spline(ax, ay, [&v]);
        let (x0, y0, e) = (0.5, 0.33, 1e-7);
        let d = |x: f64| b.eval(x, y0).unwrap()[0].d_dx;
        let left = (d(x0) - d(x0 - e)) / e;
        let right = (d(x0 + e) - d(x0)) / e;
        assert!((left - right).abs() < 1e-4 * left.abs(), "{left} vs {right}");
    }
}

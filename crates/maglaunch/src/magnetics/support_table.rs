//! Per-support field quantities, averaged over the support's width and tabulated over
//! (lateral offset `u` from the rail centre, gap `g`), for the superconducting support model.
//!
//! The field is taken on the superconductor's effective plane, `w = g + plane_height`, and
//! averaged over `u +- width/2` by 8-point Gauss-Legendre quadrature. Three quantities are
//! tabulated and interpolated by one C2 bicubic spline (`bicubic`), which gives their
//! gradients too:
//!
//! ```text
//!   U(u, g)   = V_eff / (2 mu0) <|B|^2>     Meissner energy of an ideal diamagnet (J)
//!   By(u, g)  = <B_y>,  Bw(u, g) = <B_w>    field seen by the frozen moment (T)
//! ```
//!
//! The Meissner force is `-grad U`, the exact gradient of the interpolated energy; the lateral
//! limit `u_b(g)` is where its restoring lateral component first vanishes on either side of
//! the centre (parameters.md section 3: past it the cart derails).
//!
//! Tabulating the default 0.25 mm grid from the default rail costs ~300 M instructions (~40 ms
//! of one core), its gap rows spread over rayon's threads, and is done once per geometry (see
//! `cached`); one lookup is a few tens of nanoseconds, which keeps the field model within a
//! small factor of the closed-form law in the right-hand side.

use super::bicubic::{Axis, Bicubic};
use super::{FieldSample, FieldSource};
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// Vacuum permeability, H/m (the SI value to 10 digits).
pub const MU0_H_M: f64 = 1.256_637_062e-6;

/// 8-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30), as printed.
#[allow(clippy::excessive_precision)]
const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// The superconductor's geometry as the field sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportGeometry {
    /// Height of the effective superconducting plane above the support bottom (m).
    pub plane_height_m: f64,
    /// Lateral width over which the field is averaged (m).
    pub width_m: f64,
    /// Effective diamagnetic volume of the support's bulks (m^3).
    pub meissner_volume_m3: f64,
}

/// Where the table is built: lateral offsets and gaps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableRange {
    pub u_max_m: f64,
    pub g_min_m: f64,
    pub g_max_m: f64,
    pub step_m: f64,
}

/// Averaged field quantities at one (u, g), with their gradients.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportField {
    pub energy_j: f64,
    pub denergy_du_n: f64,
    pub denergy_dg_n: f64,
    pub by_t: f64,
    pub dby_du_t_m: f64,
    pub dby_dg_t_m: f64,
    pub bw_t: f64,
    pub dbw_du_t_m: f64,
    pub dbw_dg_t_m: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    #[error("the field source has no field at y = {y_m} m, w = {w_m} m (needed for the support table: u up to +-{u_max_m} m, gaps {g_min_m}..{g_max_m} m); extend the field map or shrink the table")]
    OutsideSource { y_m: f64, w_m: f64, u_max_m: f64, g_min_m: f64, g_max_m: f64 },
    /// The field at the reference cooling height is zero: the frozen moment cannot be scaled
    /// to the cooling height (a field map of zeros, a rail without magnets).
    #[error("the field source has no field over the rail at w = {w_m} m, the reference cooling height of the frozen moment: a rail without field levitates nothing")]
    NoField { w_m: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct SupportFieldTable {
    pub geometry: SupportGeometry,
    /// Energy U, <B_y>, <B_w> over (u, g).
    grid: Bicubic<3>,
    /// Per gap node: (u_b-, u_b+), the lateral limits on either side.
    limits: Vec<(f64, f64)>,
}

/// Width-averaged `(<|B|^2>, <B_y>, <B_w>)` at (u, g).
fn averaged(src: &dyn FieldSource, geom: &SupportGeometry, u: f64, g: f64) -> Option<[f64; 3]> {
    let w = g + geom.plane_height_m;
    let half = 0.5 * geom.width_m;
    let mut acc = [0.0; 3];
    for (x, wt) in GAUSS8 {
        let s: FieldSample = src.sample(u + x * half, w)?;
        let w2 = 0.5 * wt;
        acc[0] += w2 * s.magnitude_squared_t2();
        acc[1] += w2 * s.by_t;
        acc[2] += w2 * s.bw_t;
    }
    Some(acc)
}

impl SupportFieldTable {
    pub fn build(
        src: &dyn FieldSource,
        geometry: SupportGeometry,
        range: TableRange,
    ) -> Result<Self, TableError> {
        let nu = (2.0 * range.u_max_m / range.step_m).round() as usize + 1;
        let ng = ((range.g_max_m - range.g_min_m) / range.step_m).round() as usize + 1;
        let (ua, ga) =
            (Axis::new(-range.u_max_m, range.u_max_m, nu), Axis::new(range.g_min_m, range.g_max_m, ng));
        let c = geometry.meissner_volume_m3 / (2.0 * MU0_H_M);
        // Each gap row of nodes on its own thread (the nodes are independent, so the table
        // is the same whatever the thread count); the first node outside the source, in
        // row order, is the error.
        let row = |j: usize| -> Result<Vec<[f64; 3]>, TableError> {
            (0..nu)
                .map(|i| {
                    let (u, g) = (ua.node(i), ga.node(j));
                    averaged(src, &geometry, u, g).ok_or(TableError::OutsideSource {
                        y_m: u,
                        w_m: g + geometry.plane_height_m,
                        u_max_m: range.u_max_m,
                        g_min_m: range.g_min_m,
                        g_max_m: range.g_max_m,
                    })
                })
                .collect()
        };
        let rows: Vec<_> = (0..ng).into_par_iter().map(row).collect();
        let mut cols: [Vec<f64>; 3] = Default::default();
        for a in rows.into_iter().collect::<Result<Vec<_>, _>>()?.into_iter().flatten() {
            cols[0].push(c * a[0]);
            cols[1].push(a[1]);
            cols[2].push(a[2]);
        }
        let grid = Bicubic::spline(ua, ga, [&cols[0], &cols[1], &cols[2]]);
        let mut table = Self { geometry, grid, limits: Vec::new() };
        table.limits = (0..ng).map(|j| table.limits_at_node(ga.node(j), 0.0)).collect();
        Ok(table)
    }

    /// The quantities at `(u, g)`; `None` outside the table.
    #[inline]
    pub fn eval(&self, u_m: f64, g_m: f64) -> Option<SupportField> {
        let [e, by, bw] = self.grid.eval(u_m, g_m)?;
        Some(SupportField {
            energy_j: e.value,
            denergy_du_n: e.d_dx,
            denergy_dg_n: e.d_dy,
            by_t: by.value,
            dby_du_t_m: by.d_dx,
            dby_dg_t_m: by.d_dy,
            bw_t: bw.value,
            dbw_du_t_m: bw.d_dx,
            dbw_dg_t_m: bw.d_dy,
        })
    }

    /// `(u_min, u_max, g_min, g_max)` of the table.
    pub fn range_m(&self) -> (f64, f64, f64, f64) {
        (self.grid.x.start, self.grid.x.end(), self.grid.y.start, self.grid.y.end())
    }

    /// Lateral limits `(u_b-, u_b+)` at gap `g` (linear between gap nodes).
    pub fn lateral_limits_m(&self, g_m: f64) -> (f64, f64) {
        let a = self.grid.y;
        let r = ((g_m - a.start) / a.step).clamp(0.0, (a.n - 1) as f64);
        let j = (r.floor() as usize).min(a.n - 2);
        let t = r - j as f64;
        let (l0, l1) = (self.limits[j], self.limits[j + 1]);
        (l0.0 + t * (l1.0 - l0.0), l0.1 + t * (l1.1 - l0.1))
    }

    /// Lateral force of a level support at (u, g): Meissner `-dU/du`, plus the lateral pinning
    /// `m_up d<B_w>/du` of a frozen moment `m_up` (0: Meissner only).
    fn lateral_force(&self, u: f64, g: f64, moment_up_a_m2: f64) -> f64 {
        self.grid.eval(u, g).map_or(0.0, |[e, _, bw]| -e.d_dx + moment_up_a_m2 * bw.d_dx)
    }

    /// The lateral limits at every gap node where the restoring force is Meissner's plus the
    /// lateral pinning of `moment_up_a_m2` (the full pinning model's derailment limits).
    pub fn lateral_limits_with_pinning(&self, moment_up_a_m2: f64) -> LateralLimits {
        let ga = self.grid.y;
        LateralLimits {
            gap: ga,
            nodes: (0..ga.n).map(|j| self.limits_at_node(ga.node(j), moment_up_a_m2)).collect(),
        }
    }

    /// The Meissner-only lateral limits (the reduced pinning model's).
    pub fn meissner_lateral_limits(&self) -> LateralLimits {
        LateralLimits { gap: self.grid.y, nodes: self.limits.clone() }
    }

    /// First sign change of the restoring lateral force on each side of u = 0, refined by
    /// bisection on the interpolant; the table edge if the force restores all the way.
    fn limits_at_node(&self, g: f64, moment_up_a_m2: f64) -> (f64, f64) {
        let ua = self.grid.x;
        let side = |sign: f64| {
            let steps = ua.n / 2;
            for k in 1..=steps {
                let u = sign * k as f64 * ua.step;
                if sign * self.lateral_force(u, g, moment_up_a_m2) >= 0.0 {
                    let (mut lo, mut hi) = ((k - 1) as f64 * ua.step, k as f64 * ua.step);
                    for _ in 0..50 {
                        let mid = 0.5 * (lo + hi);
                        if sign * self.lateral_force(sign * mid, g, moment_up_a_m2) >= 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    return sign * 0.5 * (lo + hi);
                }
            }
            sign * ua.end().abs()
        };
        (side(-1.0), side(1.0))
    }

    /// Vertical and lateral Meissner stiffness at (u, g): `(-dF_z/dg, -dF_y/du)`, N/m.
    pub fn meissner_stiffness_n_m(&self, u: f64, g: f64) -> Option<(f64, f64)> {
        let h = 1e-6;
        let energy = |u: f64, g: f64| self.grid.eval(u, g).map(|q| q[0]);
        let (p, m) = (energy(u, g + h)?, energy(u, g - h)?);
        let (r, l) = (energy(u + h, g)?, energy(u - h, g)?);
        Some(((p.d_dy - m.d_dy) / (2.0 * h), (r.d_dx - l.d_dx) / (2.0 * h)))
    }
}

/// Lateral limits `(u_b-, u_b+)` per gap node, where a support's restoring lateral force
/// first vanishes on either side of its rail's centre: past them it derails.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralLimits {
    gap: Axis,
    nodes: Vec<(f64, f64)>,
}

impl LateralLimits {
    /// `(u_b-, u_b+)` at gap `g` (linear between gap nodes).
    pub fn at(&self, g_m: f64) -> (f64, f64) {
        let a = self.gap;
        let r = ((g_m - a.start) / a.step).clamp(0.0, (a.n - 1) as f64);
        let j = (r.floor() as usize).min(a.n - 2);
        let t = r - j as f64;
        let (l0, l1) = (self.nodes[j], self.nodes[j + 1]);
        (l0.0 + t * (l1.0 - l0.0), l0.1 + t * (l1.1 - l0.1))
    }
}

/// Tables already built in this process, by the exact description of their source and grid:
/// sweeps and envelope searches rebuild simulations many times over one geometry.
type CacheEntry = (String, Arc<SupportFieldTable>);
static CACHE: Mutex<Vec<CacheEntry>> = Mutex::new(Vec::new());

/// The table for `key` (a complete description of source, geometry and range), built by
/// `build` the first time.
pub fn cached(
    key: String,
    build: impl FnOnce() -> Result<SupportFieldTable, TableError>,
) -> Result<Arc<SupportFieldTable>, TableError> {
    if let Some((_, t)) = CACHE.lock().expect("cache lock").iter().find(|(k, _)| *k == key) {
        return Ok(Arc::clone(t));
    }
    let table = Arc::new(build()?);
    let mut cache = CACHE.lock().expect("cache lock");
    if cache.len() >= 16 {
        cache.remove(0);
    }
    cache.push((key, Arc::clone(&table)));
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::magnetics::bars::BarLayout;

    fn gabriel() -> SupportFieldTable {
        let geom = SupportGeometry { plane_height_m: 4.38e-3, width_m: 10.7e-3, meissner_volume_m3: 2.0e-6 };
        let range = TableRange { u_max_m: 20e-3, g_min_m: -2e-3, g_max_m: 25e-3, step_m: 0.25e-3 };
        SupportFieldTable::build(&BarLayout::gabriel_effective(), geom, range).unwrap()
    }

    /// The gap rows are built on rayon's threads: the table must not depend on how many
    /// there are or in which order they finish (one thread, and three on however many CPUs),
    /// and a source that ends inside the table names its first node outside, in row order.
    #[test]
    fn analytic_the_table_is_the_same_on_one_thread_and_on_three() {
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(gabriel)
        };
        let (one, three) = (on(1), on(3));
        assert_eq!(format!("{:?}", one.grid), format!("{:?}", three.grid));
        assert_eq!(one.limits, three.limits);

        /// The bars' field below a height only: the table's upper gap rows lie outside.
        struct Capped(BarLayout);
        impl FieldSource for Capped {
            fn sample(&self, y_m: f64, w_m: f64) -> Option<FieldSample> {
                (w_m <= 10e-3).then(|| self.0.sample(y_m, w_m)).flatten()
            }
        }
        let geom = SupportGeometry { plane_height_m: 4.38e-3, width_m: 10.7e-3, meissner_volume_m3: 2.0e-6 };
        let range = TableRange { u_max_m: 20e-3, g_min_m: -2e-3, g_max_m: 25e-3, step_m: 0.25e-3 };
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let err = pool
                .install(|| SupportFieldTable::build(&Capped(BarLayout::gabriel_effective()), geom, range));
            let Err(TableError::OutsideSource { y_m, w_m, .. }) = err else {
                panic!("{threads} threads: {err:?}")
            };
            // The first gap node above 10 mm - 4.38 mm, at the row's first lateral node.
            assert_eq!(y_m, -20e-3, "{threads} threads");
            assert!(w_m > 10e-3 && w_m < 10e-3 + 0.25e-3 + 1e-12, "{threads} threads: w = {w_m}");
        }
    }

    #[test]
    fn xval_lateral_stiffness_and_limit_match_parameters_md() {
        // docs/parameters.md section 3 lists k_y and u_b from the same rail model (computed there
        // independently of this code): g = 2.0/2.88/5.0/6.6 mm -> k_y = 156/85/35/28 N/m and
        // u_b = 5.7/5.7/7.4/10.9 mm. Tolerance 4 % (their figures are rounded, and their
        // quadrature is not ours).
        let t = gabriel();
        for (g, ky, ub) in [
            (2.0e-3, 156.0, 5.7e-3),
            (2.88e-3, 85.0, 5.7e-3),
            (5.0e-3, 35.0, 7.4e-3),
            (6.6e-3, 28.0, 10.9e-3),
        ] {
            let (_, k) = t.meissner_stiffness_n_m(0.0, g).unwrap();
            let (lo, hi) = t.lateral_limits_m(g);
            assert!((k / ky - 1.0).abs() < 0.04, "g = {g}: k_y {k} vs {ky}");
            assert!(
                (hi / ub - 1.0).abs() < 0.04 && (lo + hi).abs() < 1e-6,
                "g = {g}: u_b {lo}..{hi} vs {ub}"
            );
        }
    }

    #[test]
    fn xval_averaged_gradient_is_the_papers_20_6_t_per_m_at_5_2_mm() {
        // Paper section 3: |grad B| = 20.6 T/m at 5.2 mm (its FE model). Ours: 20.9 (1.5 %).
        let f = gabriel().eval(0.0, 5.2e-3).unwrap();
        assert!((f.dbw_dg_t_m.abs() / 20.6 - 1.0).abs() < 0.03, "{}", f.dbw_dg_t_m);
    }

    #[test]
    fn analytic_table_reproduces_the_direct_average_between_nodes() {
        // Between nodes the bicubic must match a direct evaluation of the averaged field; the
        // grid is 0.25 mm against field scales of ~3 mm: 1e-4 relative.
        let t = gabriel();
        let geom = t.geometry;
        let src = BarLayout::gabriel_effective();
        for &(u, g) in &[(0.37e-3, 3.11e-3), (4.13e-3, 6.07e-3), (-7.7e-3, 1.3e-3)] {
            let direct = averaged(&src, &geom, u, g).unwrap();
            let c = geom.meissner_volume_m3 / (2.0 * MU0_H_M);
            let f = t.eval(u, g).unwrap();
            assert!((f.energy_j / (c * direct[0]) - 1.0).abs() < 1e-4);
            assert!((f.bw_t / direct[2] - 1.0).abs() < 1e-4);
            // The gradient of the interpolant against a central difference of the direct average.
            let h = 1e-6;
            let slope = (averaged(&src, &geom, u, g + h).unwrap()[0]
                - averaged(&src, &geom, u, g - h).unwrap()[0])
                / (2.0 * h);
            assert!((f.denergy_dg_n / (c * slope) - 1.0).abs() < 1e-3);
        }
    }
}

//! A rail field map from a finite-element program: a CSV grid of `y_m, z_m, by_t, bz_t`
//! (lateral position from the rail centre, height above the magnet tops, both in metres, and
//! the field components in tesla, `bz_t` up-positive), on a regular grid in any row order.
//! Each component is interpolated by a bicubic spline; the gradient is that of the
//! interpolant. Outside the grid there is no field:
//! a support that leaves the map stops the run with an error naming it.

use super::bicubic::{Axis, Bicubic};
use super::{FieldSample, FieldSource};

#[derive(Debug, Clone, PartialEq)]
pub struct FieldMap {
    /// `B_y` and `B_w` on the map's grid.
    b: Bicubic<2>,
    /// The map's content (grid and values) as a key for the support-table cache.
    content_key: String,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    #[error("field map {origin}: {message}")]
    Invalid { origin: String, message: String },
}

fn invalid(origin: &str, message: String) -> MapError {
    MapError::Invalid { origin: origin.to_owned(), message }
}

/// Sorted distinct values, and a check that they are evenly spaced.
fn regular_axis(origin: &str, name: &str, mut v: Vec<f64>) -> Result<Axis, MapError> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    if v.len() < 4 {
        return Err(invalid(
            origin,
            format!("{name} needs at least 4 distinct grid values, found {}", v.len()),
        ));
    }
    let axis = Axis::new(v[0], *v.last().unwrap(), v.len());
    if let Some(bad) = v.iter().enumerate().find(|(i, x)| (*x - axis.node(*i)).abs() > 1e-6 * axis.step) {
        return Err(invalid(
            origin,
            format!("{name} is not evenly spaced: value {} at index {} (step {})", bad.1, bad.0, axis.step),
        ));
    }
    Ok(axis)
}

impl FieldMap {
    /// Parses a map from CSV text; `origin` names it in errors.
    pub fn from_csv(text: &str, origin: &str) -> Result<Self, MapError> {
        let mut rdr =
            csv::ReaderBuilder::new().comment(Some(b'#')).trim(csv::Trim::All).from_reader(text.as_bytes());
        let headers = rdr.headers().map_err(|e| invalid(origin, e.to_string()))?.clone();
        let col = |name: &str| {
            headers.iter().position(|h| h == name).ok_or_else(|| {
                invalid(origin, format!("missing column `{name}` (need y_m, z_m, by_t, bz_t)"))
            })
        };
        let (cy, cz, cby, cbz) = (col("y_m")?, col("z_m")?, col("by_t")?, col("bz_t")?);
        let mut rows = Vec::new();
        for (n, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| invalid(origin, e.to_string()))?;
            let get = |c: usize| -> Result<f64, MapError> {
                let v: f64 = rec.get(c).unwrap_or("").parse().map_err(|_| {
                    invalid(origin, format!("row {}: `{}` is not a number", n + 2, rec.get(c).unwrap_or("")))
                })?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(invalid(origin, format!("row {}: non-finite value", n + 2)))
                }
            };
            rows.push([get(cy)?, get(cz)?, get(cby)?, get(cbz)?]);
        }
        let ya = regular_axis(origin, "y_m", rows.iter().map(|r| r[0]).collect())?;
        let za = regular_axis(origin, "z_m", rows.iter().map(|r| r[1]).collect())?;
        if rows.len() != ya.n * za.n {
            return Err(invalid(
                origin,
                format!(
                    "{} rows for a {} x {} grid: every (y, z) node must appear once",
                    rows.len(),
                    ya.n,
                    za.n
                ),
            ));
        }
        let mut by = vec![f64::NAN; rows.len()];
        let mut bz = vec![f64::NAN; rows.len()];
        for r in &rows {
            let i = ((r[0] - ya.start) / ya.step).round() as usize;
            let j = ((r[1] - za.start) / za.step).round() as usize;
            by[i + ya.n * j] = r[2];
            bz[i + ya.n * j] = r[3];
        }
        if by.iter().any(|v| v.is_nan()) {
            return Err(invalid(origin, "a grid node appears twice and another is missing".into()));
        }
        let content_key = content_key(&[ya.start, ya.step, za.start, za.step], &by, &bz);
        Ok(Self { b: Bicubic::spline(ya, za, [&by, &bz]), content_key })
    }

    /// A key that identifies the map by its content: equal for equal grids and values, so
    /// two maps with the same numbers share a cached table and different ones never do.
    pub fn content_key(&self) -> &str {
        &self.content_key
    }
}

/// The grid and every value's bits, hashed twice (SipHash with two fixed keys: 128 bits).
fn content_key(grid: &[f64], by: &[f64], bz: &[f64]) -> String {
    use std::hash::{Hash, Hasher};
    let digest = |salt: u64| {
        let mut h = std::hash::DefaultHasher::new();
        salt.hash(&mut h);
        for v in grid.iter().chain(by).chain(bz) {
            v.to_bits().hash(&mut h);
        }
        h.finish()
    };
    format!("map {}x{:?} {:016x}{:016x}", by.len(), grid, digest(1), digest(2))
}

impl FieldSource for FieldMap {
    fn sample(&self, y_m: f64, w_m: f64) -> Option<FieldSample> {
        let [by, bw] = self.b.eval(y_m, w_m)?;
        Some(FieldSample {
            by_t: by.value,
            bw_t: bw.value,
            dby_dy_t_m: by.d_dx,
            dby_dw_t_m: by.d_dy,
            dbw_dy_t_m: bw.d_dx,
            dbw_dw_t_m: bw.d_dy,
        })
    }

    fn domain_m(&self) -> (f64, f64, f64, f64) {
        (self.b.x.start, self.b.x.end(), self.b.y.start, self.b.y.end())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::magnetics::bars::BarLayout;

    /// A map sampled from the closed-form rail, as a finite-element program would write it.
    pub(crate) fn map_csv_of_bars(step: f64) -> String {
        let l = BarLayout::gabriel_effective();
        let mut s = String::from("# sampled from BarLayout::gabriel_effective\ny_m,z_m,by_t,bz_t\n");
        let (ny, nz) = ((0.06 / step).round() as i64, (0.03 / step).round() as i64);
        for j in 0..=nz {
            for i in -ny / 2..=ny / 2 {
                let (y, z) = (i as f64 * step, 1e-3 + j as f64 * step);
                let f = l.sample(y, z).unwrap();
                s += &format!("{y},{z},{},{}\n", f.by_t, f.bw_t);
            }
        }
        s
    }

    #[test]
    fn xval_map_of_the_analytic_rail_reproduces_it() {
        // 0.25 mm grid sampled from the closed form: the bicubic gives B to 1e-4 of its value
        // and the gradient to 1e-3 (central-difference node slopes).
        let map = FieldMap::from_csv(&map_csv_of_bars(0.25e-3), "test").unwrap();
        let l = BarLayout::gabriel_effective();
        for &(y, w) in &[(0.1e-3, 7.3e-3), (5.55e-3, 9.1e-3), (-12.3e-3, 14.9e-3)] {
            let (a, b) = (map.sample(y, w).unwrap(), l.sample(y, w).unwrap());
            assert!((a.bw_t - b.bw_t).abs() < 1e-4 * b.bw_t.abs().max(0.01), "{a:?} vs {b:?}");
            assert!((a.dbw_dw_t_m - b.dbw_dw_t_m).abs() < 1e-3 * b.dbw_dw_t_m.abs().max(1.0));
        }
        assert!(map.sample(0.0, 40e-3).is_none(), "no field outside the map");
    }

    #[test]
    fn regress_irregular_or_incomplete_maps_are_rejected_with_reasons() {
        let e = FieldMap::from_csv("y_m,z_m,by_t\n0,0,0\n", "m.csv").unwrap_err();
        assert!(e.to_string().contains("bz_t"), "{e}");
        let mut text = map_csv_of_bars(1e-3);
        text.push_str("0.0001,0.001,0,0\n");
        let e = FieldMap::from_csv(&text, "m.csv").unwrap_err();
        assert!(e.to_string().contains("evenly spaced"), "{e}");
    }
}

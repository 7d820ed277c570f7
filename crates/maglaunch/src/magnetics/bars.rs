//! Closed-form 2-D field of a rail of rectangular permanent-magnet bars, infinitely long along
//! the track, each magnetised vertically (surface-charge model; e.g. Furlani, *Permanent
//! Magnet and Electromechanical Devices*, 2001, ch. 4).
//!
//! A bar magnetised along `+w` with remanence `B_r` is two sheets of magnetic charge: `+B_r` on
//! its top face, `-B_r` on its bottom face. A sheet of density `s B_r` spanning `y1..y2` at
//! height `w_s` gives, with `a = y - y1`, `b = y - y2`, `d = w - w_s`:
//!
//! ```text
//!   B_y = s B_r / (4 pi) ln((a^2 + d^2) / (b^2 + d^2))
//!   B_w = s B_r / (2 pi) [atan2(-b, d) - atan2(-a, d)]        (the angle the sheet subtends)
//!   dB_y/dy = s B_r / (2 pi) [a / (a^2 + d^2) - b / (b^2 + d^2)] = -dB_w/dw
//!   dB_y/dw = s B_r / (2 pi) [d / (a^2 + d^2) - d / (b^2 + d^2)] =  dB_w/dy
//! ```
//!
//! Outside the magnets the field is divergence- and curl-free (the last two identities).
//! Valid outside the bars; linear, rigid magnets (no demagnetisation of NdFeB, recoil
//! permeability 1).
//!
//! Default layout (parameters.md section 3, an *effective* rail fitted to the paper's numbers):
//! a 17.2 mm centre bar magnetised down (+z of the track frame) between two 21.6 mm bars
//! magnetised up, all 10.6 mm high, B_r = 1.2 T.

use super::{FieldSample, FieldSource};
use std::f64::consts::PI;

/// One bar: lateral extent, height, magnetisation (+1 up, -1 down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    pub y_min_m: f64,
    pub y_max_m: f64,
    pub height_m: f64,
    /// +1 magnetised up (-z of the track frame), -1 down.
    pub direction: f64,
    pub remanence_t: f64,
}

/// A rail made of bars whose tops are flush at `w = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct BarLayout {
    pub bars: Vec<Bar>,
}

impl BarLayout {
    /// docs/parameters.md section 3: three bars, centre down, sides up, 1.2 T.
    pub fn gabriel_effective() -> Self {
        let bar = |y_min_m: f64, y_max_m: f64, direction: f64| Bar {
            y_min_m,
            y_max_m,
            height_m: 10.6e-3,
            direction,
            remanence_t: 1.2,
        };
        Self {
            bars: vec![bar(-30.2e-3, -8.6e-3, 1.0), bar(-8.6e-3, 8.6e-3, -1.0), bar(8.6e-3, 30.2e-3, 1.0)],
        }
    }
}

/// Adds the field and gradient of one charged sheet to `acc`: the point is `(a, b, d)` from
/// the sheet's edges and plane, with the angle terms `atan2(-a, d)` and `atan2(-b, d)` given.
#[inline]
fn add_sheet(
    acc: &mut FieldSample,
    (a, b, d): (f64, f64, f64),
    (angle_a, angle_b): (f64, f64),
    strength_t: f64,
) {
    let (ra, rb) = (a * a + d * d, b * b + d * d);
    let k = strength_t / (2.0 * PI);
    acc.by_t += 0.5 * k * (ra / rb).ln();
    acc.bw_t += k * (angle_b - angle_a);
    let dby_dy = k * (a / ra - b / rb);
    let dby_dw = k * (d / ra - d / rb);
    acc.dby_dy_t_m += dby_dy;
    acc.dby_dw_t_m += dby_dw;
    acc.dbw_dy_t_m += dby_dw;
    acc.dbw_dw_t_m -= dby_dy;
}

/// A bar's right edge as the next bar may share it: its `y` and height (bits), and the angle
/// terms of its top and bottom faces there.
type SharedEdge = (u64, u64, (f64, f64));

impl FieldSource for BarLayout {
    fn sample(&self, y_m: f64, w_m: f64) -> Option<FieldSample> {
        let mut acc = FieldSample::default();
        // A bar whose left edge is the last bar's right edge, at the same height (the default
        // rail's bars touch), has there the same `atan2` of the same arguments, bit for bit:
        // the last bar's. That is a third of a support table build's `atan2` calls.
        let mut shared: Option<SharedEdge> = None;
        for bar in &self.bars {
            let s = bar.direction * bar.remanence_t;
            let (a, b) = (y_m - bar.y_min_m, y_m - bar.y_max_m);
            // The top face is at w = 0, the bottom face at w = -height.
            let (d_top, d_bottom) = (w_m, w_m - -bar.height_m);
            let left = match shared {
                Some((y, h, angles)) if (y, h) == (bar.y_min_m.to_bits(), bar.height_m.to_bits()) => angles,
                _ => ((-a).atan2(d_top), (-a).atan2(d_bottom)),
            };
            let right = ((-b).atan2(d_top), (-b).atan2(d_bottom));
            add_sheet(&mut acc, (a, b, d_top), (left.0, right.0), s);
            add_sheet(&mut acc, (a, b, d_bottom), (left.1, right.1), -s);
            shared = Some((bar.y_max_m.to_bits(), bar.height_m.to_bits(), right));
        }
        Some(acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(l: &BarLayout, y: f64, w: f64) -> (f64, f64) {
        let s = l.sample(y, w).unwrap();
        (s.by_t, s.bw_t)
    }

    #[test]
    fn analytic_field_is_divergence_and_curl_free_in_free_space() {
        // Central differences of B itself (not the analytic gradient), h = 1 um: truncation
        // ~h^2 B''' ~ 1e-9 of |grad B|; round-off ~eps B / h ~ 1e-10. Tolerance 1e-6 relative.
        let l = BarLayout::gabriel_effective();
        let h = 1e-6;
        for &(y, w) in
            &[(0.0, 3e-3), (5e-3, 6e-3), (-12e-3, 2e-3), (25e-3, 10e-3), (40e-3, 1e-3), (3e-3, 20e-3)]
        {
            let (byp, _) = b(&l, y + h, w);
            let (bym, _) = b(&l, y - h, w);
            let (_, bwp) = b(&l, y, w + h);
            let (_, bwm) = b(&l, y, w - h);
            let (byu, _) = b(&l, y, w + h);
            let (byd, _) = b(&l, y, w - h);
            let (_, bwr) = b(&l, y + h, w);
            let (_, bwl) = b(&l, y - h, w);
            let div = (byp - bym) / (2.0 * h) + (bwp - bwm) / (2.0 * h);
            let curl = (bwr - bwl) / (2.0 * h) - (byu - byd) / (2.0 * h);
            let s = l.sample(y, w).unwrap();
            let scale = s.dby_dy_t_m.abs() + s.dby_dw_t_m.abs() + s.dbw_dw_t_m.abs();
            assert!(div.abs() < 1e-6 * scale, "div at ({y}, {w}): {div:e} vs {scale:e}");
            assert!(curl.abs() < 1e-6 * scale, "curl at ({y}, {w}): {curl:e}");
            // The analytic gradient agrees with the differences.
            assert!(((byp - bym) / (2.0 * h) - s.dby_dy_t_m).abs() < 1e-6 * scale);
            assert!(((bwp - bwm) / (2.0 * h) - s.dbw_dw_t_m).abs() < 1e-6 * scale);
        }
    }

    /// Bars that touch reuse the angle terms at their common edge; the field is still, bit
    /// for bit, the sum of every sheet's own terms in the layout's order: with touching
    /// bars of one height, touching bars of different heights (whose bottom faces differ)
    /// and a bar apart.
    #[test]
    fn analytic_shared_edges_give_each_sheets_own_bits() {
        let bar = |y_min_m: f64, y_max_m: f64, height_m: f64, direction: f64| Bar {
            y_min_m,
            y_max_m,
            height_m,
            direction,
            remanence_t: 1.2,
        };
        let layout = BarLayout {
            bars: vec![
                bar(-30.2e-3, -8.6e-3, 10.6e-3, 1.0),
                bar(-8.6e-3, 8.6e-3, 10.6e-3, -1.0),
                bar(8.6e-3, 30.2e-3, 5.0e-3, 1.0),
                bar(35.0e-3, 40.0e-3, 10.6e-3, -1.0),
            ],
        };
        let unshared = |y: f64, w: f64| {
            let mut acc = FieldSample::default();
            for bar in &layout.bars {
                let s = bar.direction * bar.remanence_t;
                for (w_s, strength) in [(0.0, s), (-bar.height_m, -s)] {
                    let (a, b, d) = (y - bar.y_min_m, y - bar.y_max_m, w - w_s);
                    add_sheet(&mut acc, (a, b, d), ((-a).atan2(d), (-b).atan2(d)), strength);
                }
            }
            acc
        };
        for (y, w) in [(0.0, 3e-3), (-8.6e-3, 1e-3), (9e-3, 4e-3), (-31e-3, 12e-3), (37e-3, 2e-3)] {
            assert_eq!(
                format!("{:?}", layout.sample(y, w).unwrap()),
                format!("{:?}", unshared(y, w)),
                "({y}, {w})"
            );
        }
    }

    #[test]
    fn analytic_symmetric_layout_gives_mirror_symmetric_field() {
        // Mirror y -> -y: B_w even, B_y odd.
        let l = BarLayout::gabriel_effective();
        for &(y, w) in &[(2e-3, 4e-3), (9e-3, 7e-3), (20e-3, 15e-3)] {
            let (by1, bw1) = b(&l, y, w);
            let (by2, bw2) = b(&l, -y, w);
            assert!((bw1 - bw2).abs() < 1e-14 && (by1 + by2).abs() < 1e-14);
        }
        assert!(b(&l, 0.0, 5e-3).0.abs() < 1e-15, "no lateral field on the centre line");
    }

    #[test]
    fn analytic_far_field_decays_as_the_net_dipole() {
        // Net charge: the layout's top sheets sum to B_r (43.2 - 17.2) mm of charge, the bottom
        // ones the opposite: far away the rail is a 2-D dipole of moment p = 26 mm x 10.6 mm x
        // B_r, whose field is p / (2 pi r^2) (|B| independent of direction). Checked at
        // r = 2 and 4 m: within 1 % of the dipole value, and |B| r^2 constant.
        let l = BarLayout::gabriel_effective();
        let p = 1.2 * 26e-3 * 10.6e-3;
        for r in [2.0, 4.0] {
            let (by, bw) = b(&l, 0.0, r);
            let mag = by.hypot(bw);
            let dipole = p / (2.0 * PI * r * r);
            assert!((mag / dipole - 1.0).abs() < 0.01, "r = {r}: {mag:e} vs {dipole:e}");
        }
    }

    #[test]
    fn xval_gradient_matches_the_papers_20_6_t_per_m_at_5_2_mm() {
        // Paper section 3: |dB/dz| = 20.6 T/m at 5.2 mm (its FE model); ours on the centre line
        // at the superconductor's effective plane (4.38 mm above the support bottom), averaged
        // over the 10.7 mm support width, is compared in support_table; here the point value
        // must be of that size (within 15 %).
        let l = BarLayout::gabriel_effective();
        let s = l.sample(0.0, 5.2e-3 + 4.38e-3).unwrap();
        assert!((s.dbw_dw_t_m.abs() / 20.6 - 1.0).abs() < 0.15, "{}", s.dbw_dw_t_m);
    }
}

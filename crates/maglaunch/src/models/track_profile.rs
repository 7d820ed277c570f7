//! Track irregularities: the rails' deviation from straight and level along the track, seen by
//! each support at its own position `x` (so the front and rear supports meet a joint at
//! different times).
//!
//! ```text
//!   rail top height (up):   h(x) = joints(x) + sum_i a_i cos(2 pi n_i x + phi_i)
//!   rail centre (right):    l(x) =             sum_j b_j cos(2 pi n_j x + psi_j)
//!   joints(x) = -d (1 + cos(2 pi s / w)) / 2   for |s| < w / 2, else 0,
//!               s = x - p round(x / p)          (a smooth dip of depth d, width w, every p m)
//!   a_i = sqrt(2 S_v dn), b_j = sqrt(2 S_l dn)  (a one-sided PSD S, flat over the band)
//! ```
//!
//! The random parts are sums of `HARMONICS` cosines evenly spaced in spatial frequency `n`
//! (cycles/m) over `[1/lambda_max, 1/lambda_min]`, with phases from a ChaCha8 stream of the
//! scenario's seed: the same seed gives the same rails. Their variance is `S (n_max - n_min)`.
//! A support's gap is measured from the local rail top, its offset from the local rail
//! centre, and their rates include `h'(x) dx/dt` and `l'(x) dx/dt`.
//!
//! Units SI: heights m, PSD m^2 per cycle/m (m^3). Validity: irregularities small against the
//! gap (micrometres to a fraction of a millimetre) and wavelengths long against a support's
//! width (the support averages nothing over them). WARNING: a flat PSD in a band is a simple
//! stand-in for a measured track spectrum; one profile for both rails (no cross-level).

use rand::{Rng, SeedableRng};

/// Cosines per random profile.
pub const HARMONICS: usize = 256;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Harmonic {
    /// 2 pi n, rad/m.
    k_rad_m: f64,
    amplitude_m: f64,
    phase_rad: f64,
}

/// Magnet-joint dips at a pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joints {
    pub pitch_m: f64,
    pub depth_m: f64,
    pub width_m: f64,
}

/// The rails' vertical and lateral deviations along the track (`Default`: straight and level).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackProfile {
    joints: Option<Joints>,
    vertical: Vec<Harmonic>,
    lateral: Vec<Harmonic>,
    /// No joints and no random parts (fixed at construction: the context asks in every RHS
    /// call, and three tests there cost 1 % of a cart RHS).
    flat: bool,
    /// The random parts tabulated along the track (value and slope at every node, cubic
    /// Hermite between): 256 cosines per support and RHS call would cost more than the
    /// rest of the cart's right-hand side.
    table: Option<std::sync::Arc<Table>>,
}

/// `(h, h', l, l')` at `x0 + i dx`.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    x0_m: f64,
    dx_m: f64,
    nodes: Vec<[f64; 4]>,
}

/// Node spacing of the table: 1/50 of the shortest wavelength.
const NODES_PER_WAVELENGTH: f64 = 50.0;

impl Table {
    fn at(&self, x_m: f64) -> Option<[f64; 4]> {
        let r = (x_m - self.x0_m) / self.dx_m;
        if !(r >= 0.0 && r < (self.nodes.len() - 1) as f64) {
            return None;
        }
        let i = r as usize;
        let t = r - i as f64;
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        let (t2, t3) = (t * t, t * t * t);
        let (h00, h10, h01, h11) =
            (2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + t, -2.0 * t3 + 3.0 * t2, t3 - t2);
        let (d00, d10, d01, d11) =
            (6.0 * t2 - 6.0 * t, 3.0 * t2 - 4.0 * t + 1.0, -6.0 * t2 + 6.0 * t, 3.0 * t2 - 2.0 * t);
        let dx = self.dx_m;
        let value = |v: usize, d: usize| h00 * a[v] + h10 * dx * a[d] + h01 * b[v] + h11 * dx * b[d];
        let slope = |v: usize, d: usize| (d00 * a[v] + d01 * b[v]) / dx + d10 * a[d] + d11 * b[d];
        Some([value(0, 1), slope(0, 1), value(2, 3), slope(2, 3)])
    }
}

/// The deviations at one point: rail top height (up) and its slope, rail centre (right) and
/// its slope.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Deviation {
    pub height_m: f64,
    pub height_slope: f64,
    pub lateral_m: f64,
    pub lateral_slope: f64,
}

/// A random band-limited profile of one-sided PSD `psd_m3`.
fn random_profile(
    psd_m3: f64,
    wavelengths_m: (f64, f64),
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Vec<Harmonic> {
    if psd_m3 <= 0.0 {
        return Vec::new();
    }
    let (n_lo, n_hi) = (1.0 / wavelengths_m.1, 1.0 / wavelengths_m.0);
    let dn = (n_hi - n_lo) / HARMONICS as f64;
    (0..HARMONICS)
        .map(|i| Harmonic {
            k_rad_m: 2.0 * std::f64::consts::PI * (n_lo + (i as f64 + 0.5) * dn),
            amplitude_m: (2.0 * psd_m3 * dn).sqrt(),
            phase_rad: rng.random_range(0.0..2.0 * std::f64::consts::PI),
        })
        .collect()
}

fn sum(h: &[Harmonic], x_m: f64) -> (f64, f64) {
    h.iter().fold((0.0, 0.0), |(v, d), c| {
        let (s, co) = (c.k_rad_m * x_m + c.phase_rad).sin_cos();
        (v + c.amplitude_m * co, d - c.amplitude_m * c.k_rad_m * s)
    })
}

impl Default for TrackProfile {
    fn default() -> Self {
        Self { joints: None, vertical: Vec::new(), lateral: Vec::new(), flat: true, table: None }
    }
}

impl TrackProfile {
    /// Joints (if any) and random vertical and lateral profiles of PSDs `psd_m3` (0: none)
    /// over `wavelengths_m = (lambda_min, lambda_max)`, from `seed`.
    pub fn new(joints: Option<Joints>, psd_m3: (f64, f64), wavelengths_m: (f64, f64), seed: u64) -> Self {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let vertical = random_profile(psd_m3.0, wavelengths_m, &mut rng);
        let lateral = random_profile(psd_m3.1, wavelengths_m, &mut rng);
        let flat = joints.is_none() && vertical.is_empty() && lateral.is_empty();
        Self { joints, vertical, lateral, flat, table: None }
    }

    /// The same profile with its random parts tabulated over `x_m = (from, to)` (exact
    /// outside, by the sums).
    #[must_use]
    pub fn tabulated(mut self, x_m: (f64, f64), wavelength_min_m: f64) -> Self {
        if self.vertical.is_empty() && self.lateral.is_empty() {
            return self;
        }
        let dx_m = wavelength_min_m / NODES_PER_WAVELENGTH;
        // Tables built in this process, by the content they tabulate (every harmonic, the
        // span and the spacing): a sweep or Monte Carlo rebuilds the same rails many times.
        static TABLES: std::sync::Mutex<Vec<(u64, std::sync::Arc<Table>)>> =
            std::sync::Mutex::new(Vec::new());
        let key = {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            for c in self.vertical.iter().chain(&self.lateral) {
                (c.k_rad_m.to_bits(), c.amplitude_m.to_bits(), c.phase_rad.to_bits()).hash(&mut h);
            }
            (self.vertical.len(), x_m.0.to_bits(), x_m.1.to_bits(), dx_m.to_bits()).hash(&mut h);
            h.finish()
        };
        let cached =
            TABLES.lock().ok().and_then(|t| t.iter().find(|(k, _)| *k == key).map(|(_, t)| t.clone()));
        let table = cached.unwrap_or_else(|| {
            let n = ((x_m.1 - x_m.0) / dx_m).ceil() as usize + 2;
            let nodes = (0..n)
                .map(|i| {
                    let x = x_m.0 + i as f64 * dx_m;
                    let ((h, dh), (l, dl)) = (sum(&self.vertical, x), sum(&self.lateral, x));
                    [h, dh, l, dl]
                })
                .collect();
            let t = std::sync::Arc::new(Table { x0_m: x_m.0, dx_m, nodes });
            if let Ok(mut all) = TABLES.lock() {
                if all.len() >= 8 {
                    all.remove(0);
                }
                all.push((key, t.clone()));
            }
            t
        });
        self.table = Some(table);
        self
    }

    /// A straight, level track.
    #[inline]
    pub fn is_flat(&self) -> bool {
        self.flat
    }

    /// Measures a support's gap and lateral offset (and their rates) from the rail under it:
    /// the support bottom at track `x_m`, moving along the track at `vx_m_s`.
    #[inline]
    pub fn measure_from_rail(&self, k: &mut super::SupportKinematics, x_m: f64, vx_m_s: f64) {
        let d = self.at(x_m);
        k.gap_m -= d.height_m;
        k.gap_rate_m_s -= d.height_slope * vx_m_s;
        k.offset_m -= d.lateral_m;
        k.lateral_rate_m_s -= d.lateral_slope * vx_m_s;
    }

    /// The deviations at `x_m` along the track.
    pub fn at(&self, x_m: f64) -> Deviation {
        let [mut h, mut dh, l, dl] = match self.table.as_ref().and_then(|t| t.at(x_m)) {
            Some(v) => v,
            None => {
                let ((h, dh), (l, dl)) = (sum(&self.vertical, x_m), sum(&self.lateral, x_m));
                [h, dh, l, dl]
            }
        };
        if let Some(j) = &self.joints {
            let s = x_m - j.pitch_m * (x_m / j.pitch_m).round();
            if s.abs() < 0.5 * j.width_m {
                let arg = 2.0 * std::f64::consts::PI * s / j.width_m;
                h -= 0.5 * j.depth_m * (1.0 + arg.cos());
                dh += 0.5 * j.depth_m * arg.sin() * 2.0 * std::f64::consts::PI / j.width_m;
            }
        }
        Deviation { height_m: h, height_slope: dh, lateral_m: l, lateral_slope: dl }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Flat exactly when there is nothing to measure: the context skips the rails then.
    #[test]
    fn analytic_flat_means_no_deviation_anywhere() {
        let joints = Some(Joints { pitch_m: 0.25, depth_m: 1e-4, width_m: 0.05 });
        let cases = [
            (TrackProfile::default(), true),
            (TrackProfile::new(None, (0.0, 0.0), (0.2, 5.0), 1), true),
            (TrackProfile::new(joints, (0.0, 0.0), (0.2, 5.0), 1), false),
            (TrackProfile::new(None, (1e-9, 0.0), (0.2, 5.0), 1), false),
            (TrackProfile::new(None, (0.0, 1e-9), (0.2, 5.0), 1).tabulated((0.0, 10.0), 0.2), false),
        ];
        for (i, (p, flat)) in cases.iter().enumerate() {
            assert_eq!(p.is_flat(), *flat, "case {i}");
            let moved = (0..200).map(|k| p.at(0.05 * f64::from(k))).any(|d| d != Deviation::default());
            assert_eq!(moved, !flat, "case {i}: deviations");
        }
    }

    #[test]
    fn analytic_joint_dips_repeat_at_the_pitch_with_their_depth_and_a_consistent_slope() {
        let p = TrackProfile::new(
            Some(Joints { pitch_m: 0.25, depth_m: 1e-4, width_m: 0.05 }),
            (0.0, 0.0),
            (0.1, 1.0),
            1,
        );
        assert_eq!(p.at(0.5).height_m, -1e-4, "the bottom of a dip at a joint");
        assert_eq!(p.at(0.125).height_m, 0.0, "level between joints");
        assert!((p.at(0.51).height_m - p.at(0.26).height_m).abs() < 1e-18, "periodic");
        for x in [0.49, 0.505, 0.52, 1.01] {
            let h = 1e-7;
            let fd = (p.at(x + h).height_m - p.at(x - h).height_m) / (2.0 * h);
            assert!((fd - p.at(x).height_slope).abs() < 1e-6, "slope at {x}");
        }
    }

    #[test]
    fn analytic_random_profiles_have_the_psds_variance_and_are_seeded() {
        // Variance S (n_max - n_min) over a long stretch; the same seed, the same rails.
        let (s_v, band) = (1e-9, (0.2, 5.0));
        let p = TrackProfile::new(None, (s_v, 4e-9), band, 7);
        let n = 200_000;
        let (mut v, mut l) = (0.0, 0.0);
        for i in 0..n {
            let d = p.at(i as f64 * 0.01);
            v += d.height_m * d.height_m;
            l += d.lateral_m * d.lateral_m;
        }
        let expect = s_v * (1.0 / band.0 - 1.0 / band.1);
        assert!((v / n as f64 / expect - 1.0).abs() < 0.05, "{} vs {expect}", v / n as f64);
        assert!((l / n as f64 / (4.0 * expect) - 1.0).abs() < 0.05);
        assert_eq!(p, TrackProfile::new(None, (s_v, 4e-9), band, 7));
        assert_ne!(p, TrackProfile::new(None, (s_v, 4e-9), band, 8));
        // The table agrees with the sums (value and slope) between its nodes, and outside it.
        let t = p.clone().tabulated((0.0, 20.0), band.0);
        for x in [0.0, 0.0013, 3.1, 19.99, 25.0] {
            let (a, b) = (p.at(x), t.at(x));
            assert!((a.height_m - b.height_m).abs() < 1e-6 * 5e-5 + 1e-12, "h at {x}");
            assert!(
                (a.lateral_slope - b.lateral_slope).abs() < 1e-4 * 1e-3 + 1e-9,
                "l' at {x}: {} {}",
                a.lateral_slope,
                b.lateral_slope
            );
        }
    }
}

//! Track irregularities: the rails' deviation from straight and level along the track, seen by
//! each support at its own position `x` (so the front and rear supports meet a joint at
//! different times).
//!
//! ```text
//!   rail top height (up):   h(x) = joints(x) + sum_i a_i cos(2 pi n_i x + phi_i)
//!   rail centre (right):    l(x) =             sum_j b_j cos(2 pi n_j x + psi_j)
//!   joints(x) = -d g(2 pi x / p),  g(theta) = (e^(k (cos theta - 1)) - e^(-2k)) / (1 - e^(-2k))
//!               (a dip of depth d at every joint, level 0 midway, C-infinity; k set so that its
//!               full width at half depth is w / 2, as for a raised cosine of length w; w = p
//!               is the raised cosine over the whole pitch, the k -> 0 limit)
//!   a_i = sqrt(2 S_v dn), b_j = sqrt(2 S_l dn)  (a one-sided PSD S, flat over the band)
//! ```
//!
//! The random parts are sums of `HARMONICS` cosines, one in each of equal bins of spatial
//! frequency `n` (cycles/m) over `[1/lambda_max, 1/lambda_min]`, at a frequency drawn uniformly
//! in its bin (the flat PSD's own density, so the expected power in any band is S times its
//! width, and the rails do not repeat) with a phase, both from a ChaCha8 stream of the
//! scenario's seed: the same seed gives the same rails. Their variance is `S (n_max - n_min)`.
//! A support's gap is measured from the local rail top, its offset from the local rail
//! centre, and their rates include `h'(x) dx/dt` and `l'(x) dx/dt`.
//!
//! Evaluation: the random parts are tabulated along the track once per process (value, slope
//! and curvature at nodes 1/10 of the shortest wavelength apart, by rotating each harmonic's
//! phasor from node to node: one complex product, no `sin_cos`, per harmonic and node) and
//! interpolated by quintic Hermite polynomials, C2 across nodes (1.4e-6 of the amplitude at the
//! shortest wavelength), kept per interval in monomial form; the joints are evaluated directly. Both are smooth enough for the
//! integrator to step across (a raised cosine's curvature jumps at its ends, a cubic table's
//! at every node: each rejected steps).
//!
//! Units SI: heights m, PSD m^2 per cycle/m (m^3). Validity: irregularities small against the
//! gap (micrometres to a fraction of a millimetre) and wavelengths long against a support's
//! width (the support averages nothing over them). WARNING: a flat PSD in a band is a simple
//! stand-in for a measured track spectrum; one profile for both rails (no cross-level); the
//! joints' dip shape is a smooth stand-in for the measured field dip at a magnet joint.

use super::spectral::cos_turns;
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

/// The joints' dip shape `g(theta)` with its concentration `k` (see the module docs) and its
/// normalisation `e^(-2k) / (1 - e^(-2k))`, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DipShape {
    kappa: f64,
    scale: f64,
}

/// Below this concentration `g` is evaluated with `expm1` (no cancellation as k -> 0); above
/// it `e - 1` loses at most 2^-52 of `scale`, far below a micrometre's rounding.
const SMALL_KAPPA: f64 = 0.5;

/// Above this concentration `e^(k (1 + c))` could overflow and `e^(-2k)` (below 1e-260) is
/// dropped: `g = e^(k (c - 1))`.
const NARROW_KAPPA: f64 = 300.0;

impl DipShape {
    fn new(kappa: f64) -> Self {
        let scale = if kappa == 0.0 { 0.0 } else { (-2.0 * kappa).exp() / -(-2.0 * kappa).exp_m1() };
        Self { kappa, scale }
    }

    /// The concentration whose dip is `width_m / 2` wide at half depth over `pitch_m`.
    fn for_width(width_m: f64, pitch_m: f64) -> Self {
        let theta_half = std::f64::consts::PI * width_m / (2.0 * pitch_m);
        if theta_half >= std::f64::consts::FRAC_PI_2 {
            return Self::new(0.0);
        }
        // g(theta_half) falls with k from (1 + cos theta_half) / 2 > 1/2 at k = 0: bisect.
        let (mut lo, mut hi) = (0.0, 2.0 / (0.5 * theta_half).sin().powi(2) + 1.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if Self::new(mid).g(2.0 * (0.5 * theta_half).sin().powi(2)).0 > 0.5 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Self::new(0.5 * (lo + hi))
    }

    /// `(g, dg/dtheta / (-sin theta))` from `1 - cos theta` (given as `2 sin^2(theta / 2)`,
    /// exact near the joint, where a narrow dip multiplies its error by k):
    /// `g = scale (e^(k (1 + c)) - 1)`, the module's `g` with `e^(-2k)` taken out.
    #[inline]
    fn g(&self, one_minus_cos: f64) -> (f64, f64) {
        let k = self.kappa;
        if k == 0.0 {
            return (1.0 - 0.5 * one_minus_cos, 0.5);
        }
        if k > NARROW_KAPPA {
            let e = (-k * one_minus_cos).exp();
            return (e, k * e);
        }
        let x = k * (2.0 - one_minus_cos);
        let e = x.exp();
        let rise = if k < SMALL_KAPPA { x.exp_m1() } else { e - 1.0 };
        (self.scale * rise, self.scale * k * e)
    }
}

/// The rails' vertical and lateral deviations along the track (`Default`: straight and level).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackProfile {
    joints: Option<(Joints, DipShape)>,
    vertical: Vec<Harmonic>,
    lateral: Vec<Harmonic>,
    /// No joints and no random parts (fixed at construction: the context asks in every RHS
    /// call, and three tests there cost 1 % of a cart RHS).
    flat: bool,
    /// The random parts tabulated along the track (value, slope and curvature at every node,
    /// quintic Hermite between): 256 cosines per support and RHS call would cost more than
    /// the rest of the cart's right-hand side.
    table: Option<std::sync::Arc<Table>>,
}

/// The quintic Hermite interpolant of each interval in monomial form, for the height and the
/// lateral deviation: `p(t) = c0 + c1 t + ... + c5 t^5` with `t = (x - x_i) / dx`, and its
/// slope `dp/dx` as `d0 + d1 t + ... + d4 t^4` (the `c`'s derivative divided by `dx`): the
/// basis is combined with the nodes' data once at build, so an evaluation is two Horner sums per
/// channel.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    x0_m: f64,
    dx_m: f64,
    intervals: Vec<[Quintic; 2]>,
}

/// One channel's interpolant over one interval (see [`Table`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Quintic {
    value: [f64; 6],
    slope: [f64; 5],
}

impl Quintic {
    /// The quintic with values `v`, slopes `s` and curvatures `q` at `t = 0` and `t = 1` (the
    /// derivatives in `t`: `dx h'` and `dx^2 h''`), its slope per metre with `dx_m`.
    fn hermite(v: [f64; 2], s: [f64; 2], q: [f64; 2], dx_m: f64) -> Self {
        let dv = v[1] - v[0];
        let value = [
            v[0],
            s[0],
            0.5 * q[0],
            10.0 * dv - 6.0 * s[0] - 4.0 * s[1] - 1.5 * q[0] + 0.5 * q[1],
            -15.0 * dv + 8.0 * s[0] + 7.0 * s[1] + 1.5 * q[0] - q[1],
            6.0 * dv - 3.0 * s[0] - 3.0 * s[1] - 0.5 * q[0] + 0.5 * q[1],
        ];
        let slope = std::array::from_fn(|k| (k + 1) as f64 * value[k + 1] / dx_m);
        Self { value, slope }
    }

    #[inline]
    fn at(&self, t: f64) -> (f64, f64) {
        let horner = |c: &[f64]| c.iter().rev().fold(0.0, |acc, c| acc * t + c);
        (horner(&self.value), horner(&self.slope))
    }
}

/// Node spacing of the table: 1/10 of the shortest wavelength (quintic Hermite: an error of
/// `(k dx)^6 / 46080`, 1.4e-6 of the amplitude there).
const NODES_PER_WAVELENGTH: f64 = 10.0;

/// Nodes between exact re-seedings of a rotated phasor (its rounding grows with the steps).
const RESEED_NODES: usize = 64;

impl Table {
    /// The sums at `n` nodes from `x0_m`, `dx_m` apart (each harmonic's phasor rotated node to
    /// node), and the interpolant between each two.
    fn build(x0_m: f64, dx_m: f64, n: usize, vertical: &[Harmonic], lateral: &[Harmonic]) -> Self {
        let (v, l) = (sums_at_nodes(x0_m, dx_m, n, vertical), sums_at_nodes(x0_m, dx_m, n, lateral));
        let quintic = |a: &[f64; 3], b: &[f64; 3]| {
            Quintic::hermite(
                [a[0], b[0]],
                [dx_m * a[1], dx_m * b[1]],
                [dx_m * dx_m * a[2], dx_m * dx_m * b[2]],
                dx_m,
            )
        };
        let intervals =
            v.windows(2).zip(l.windows(2)).map(|(v, l)| [quintic(&v[0], &v[1]), quintic(&l[0], &l[1])]);
        Self { x0_m, dx_m, intervals: intervals.collect() }
    }

    /// `[h, h', l, l']` at `x_m`, if inside the table.
    #[inline]
    fn at(&self, x_m: f64) -> Option<[f64; 4]> {
        let r = (x_m - self.x0_m) / self.dx_m;
        if !(r >= 0.0 && r < self.intervals.len() as f64) {
            return None;
        }
        let i = r as usize;
        let [h, l] = self.intervals.get(i)?;
        let t = r - i as f64;
        let ((h, dh), (l, dl)) = (h.at(t), l.at(t));
        Some([h, dh, l, dl])
    }
}

/// Harmonics rotated side by side (independent phasors and partial sums: their products
/// pipeline and vectorise).
const LANES: usize = 4;

/// `[sum a cos, -sum a k sin, -sum a k^2 cos]` of `harmonics` at `n` nodes from `x0_m`,
/// `dx_m` apart: the phasor of each harmonic rotated by `e^(i k dx)` from node to node, and
/// set exactly every [`RESEED_NODES`] nodes. Each lane keeps its own partial sums (so the
/// lanes are independent), added in one fixed order at the end.
fn sums_at_nodes(x0_m: f64, dx_m: f64, n: usize, harmonics: &[Harmonic]) -> Vec<[f64; 3]> {
    let mut partial = vec![[[0.0; LANES]; 3]; n];
    for start in (0..n).step_by(RESEED_NODES) {
        let chunk_len = RESEED_NODES.min(n - start);
        let x_start = x0_m + start as f64 * dx_m;
        for group in harmonics.chunks(LANES) {
            let lane = |f: &dyn Fn(&Harmonic) -> f64| -> [f64; LANES] {
                std::array::from_fn(|j| group.get(j).map_or(0.0, f))
            };
            let (a, ak, ak2) = (
                lane(&|c| c.amplitude_m),
                lane(&|c| c.amplitude_m * c.k_rad_m),
                lane(&|c| c.amplitude_m * c.k_rad_m * c.k_rad_m),
            );
            let unzip = |angle: &dyn Fn(&Harmonic) -> f64| {
                let sc: [(f64, f64); LANES] =
                    std::array::from_fn(|j| group.get(j).map_or((0.0, 1.0), |c| angle(c).sin_cos()));
                (sc.map(|p| p.0), sc.map(|p| p.1))
            };
            let (rs, rc) = unzip(&|c| c.k_rad_m * dx_m);
            let (mut s, mut co) = unzip(&|c| c.k_rad_m * x_start + c.phase_rad);
            for node in &mut partial[start..start + chunk_len] {
                for j in 0..LANES {
                    node[0][j] += a[j] * co[j];
                    node[1][j] -= ak[j] * s[j];
                    node[2][j] -= ak2[j] * co[j];
                    (s[j], co[j]) = (s[j] * rc[j] + co[j] * rs[j], co[j] * rc[j] - s[j] * rs[j]);
                }
            }
        }
    }
    let total = |l: &[f64; LANES]| (l[0] + l[1]) + (l[2] + l[3]);
    partial.iter().map(|p| [total(&p[0]), total(&p[1]), total(&p[2])]).collect()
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

/// A random band-limited profile of one-sided PSD `psd_m3`: one cosine per equal bin, at a
/// frequency uniform in its bin.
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
        .map(|i| {
            let within: f64 = rng.random();
            Harmonic {
                k_rad_m: 2.0 * std::f64::consts::PI * (n_lo + (i as f64 + within) * dn),
                amplitude_m: (2.0 * psd_m3 * dn).sqrt(),
                phase_rad: rng.random_range(0.0..2.0 * std::f64::consts::PI),
            }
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
        let joints = joints.map(|j| (j, DipShape::for_width(j.width_m, j.pitch_m)));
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
            let t = std::sync::Arc::new(Table::build(x_m.0, dx_m, n, &self.vertical, &self.lateral));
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
        if let Some((j, shape)) = &self.joints {
            // theta = 2 pi x / p: sin(theta / 2) = sin(pi turns), sin(theta), by the IEEE-only
            // kernel.
            let turns = x_m / j.pitch_m;
            let half = cos_turns(0.5 * turns - 0.25);
            let sin_theta = cos_turns(turns - 0.25);
            let (g, slope_factor) = shape.g(2.0 * half * half);
            h -= j.depth_m * g;
            // dg/dx = -slope_factor sin(theta) 2 pi / p.
            dh += j.depth_m * slope_factor * sin_theta * std::f64::consts::TAU / j.pitch_m;
        }
        Deviation { height_m: h, height_slope: dh, lateral_m: l, lateral_slope: dl }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rails with joints and no random parts.
    fn joints_only(pitch_m: f64, depth_m: f64, width_m: f64) -> TrackProfile {
        TrackProfile::new(Some(Joints { pitch_m, depth_m, width_m }), (0.0, 0.0), (0.1, 1.0), 1)
    }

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
    fn analytic_joint_dips_repeat_at_the_pitch_with_their_depth_width_and_a_consistent_slope() {
        let p = joints_only(0.25, 1e-4, 0.05);
        assert!(
            (p.at(0.5).height_m + 1e-4).abs() < 1e-16,
            "the bottom of a dip at a joint: {}",
            p.at(0.5).height_m
        );
        assert!(p.at(0.125).height_m.abs() < 1e-16, "level midway between joints");
        // Half depth at a quarter of the width either side, as a raised cosine of that width.
        for x in [0.5 - 0.0125, 0.5 + 0.0125] {
            assert!((p.at(x).height_m + 0.5e-4).abs() < 1e-12, "half depth at {x}: {}", p.at(x).height_m);
        }
        assert!((p.at(0.51).height_m - p.at(0.26).height_m).abs() < 1e-18, "periodic");
        for x in [0.49, 0.505, 0.52, 1.01, 0.125] {
            let h = 1e-7;
            let fd = (p.at(x + h).height_m - p.at(x - h).height_m) / (2.0 * h);
            assert!((fd - p.at(x).height_slope).abs() < 1e-6, "slope at {x}");
        }
    }

    #[test]
    fn analytic_the_dip_is_smooth_and_a_pitch_wide_dip_is_the_raised_cosine() {
        // C-infinity: the curvature (slope differences) has no jump anywhere, where the raised
        // cosine's jumped by d (2 pi / w)^2 / 2 at its ends.
        let p = joints_only(0.1, 2e-5, 0.02);
        let h = 1e-5;
        let curvature = |x: f64| (p.at(x + h).height_slope - p.at(x - h).height_slope) / (2.0 * h);
        let worst = (1..2000)
            .map(|i| {
                let x = 0.2 + 1e-4 * f64::from(i);
                (curvature(x + 2e-5) - 2.0 * curvature(x) + curvature(x - 2e-5)).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst < 0.05, "second differences of the curvature: {worst}");
        // A very narrow dip (k ~ 5.6e11): depth and half-depth width hold (with 1 - cos taken
        // as cos_turns' 1 - 4e-14 the dip was 2.5 % too deep here).
        let narrow = joints_only(100.0, 1e-4, 1e-4);
        assert!((narrow.at(200.0).height_m + 1e-4).abs() < 1e-16, "{}", narrow.at(200.0).height_m);
        assert!(
            (narrow.at(200.0 + 2.5e-5).height_m + 0.5e-4).abs() < 1e-10,
            "{}",
            narrow.at(200.0 + 2.5e-5).height_m
        );
        assert!(narrow.at(200.0 + 1e-5).height_slope.is_finite());
        let wide = joints_only(0.1, 2e-5, 0.1);
        for i in 0..50 {
            let x = 0.002 * f64::from(i);
            let raised = -1e-5 * (1.0 + (std::f64::consts::TAU * x / 0.1).cos());
            assert!((wide.at(x).height_m - raised).abs() < 1e-17, "x = {x}");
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
        // The table (rotated phasors, quintic Hermite) agrees with the sums (value and slope)
        // between its nodes, and outside it.
        let t = p.clone().tabulated((0.0, 20.0), band.0);
        let between_nodes = (0..4000).map(|i| 0.004_999 * f64::from(i));
        // Bounds from the quintic's remainder (k dx)^6 / 46080 = 1.4e-6 of the amplitudes'
        // sum at the shortest wavelength (k dx = 2 pi / 10); the slope's is taken 10x the
        // value's per radian (a wrong coefficient errs by the amplitude itself).
        let k_max = std::f64::consts::TAU / band.0;
        let amplitudes = |h: &[Harmonic]| h.iter().map(|c| c.amplitude_m).sum::<f64>();
        let (sum_v, sum_l) = (amplitudes(&p.vertical), amplitudes(&p.lateral));
        for x in [0.0, 0.0013, 3.1, 19.99, 25.0].into_iter().chain(between_nodes) {
            let (a, b) = (p.at(x), t.at(x));
            let close = |u: f64, v: f64, bound: f64| (u - v).abs() < bound;
            assert!(close(a.height_m, b.height_m, 1.4e-6 * sum_v), "h at {x}");
            assert!(close(a.height_slope, b.height_slope, 1.4e-5 * k_max * sum_v), "h' at {x}");
            assert!(close(a.lateral_m, b.lateral_m, 1.4e-6 * sum_l), "l at {x}");
            assert!(close(a.lateral_slope, b.lateral_slope, 1.4e-5 * k_max * sum_l), "l' at {x}");
        }
    }
}

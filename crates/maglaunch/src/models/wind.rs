//! Wind fields, in the track frame T (x along the track, z down): the velocity of the air
//! relative to the ground at a time and place.
//!
//! - constant wind (a headwind blows against the launch: negative `x`);
//! - the paper's half-sine gust (Eq. 9): `V = A sin(pi (t - t_s) / d)` for `t_s <= t <= t_s + d`;
//! - the discrete 1-cosine gust (MIL-F-8785C 3.7.4 / CS-25.341): `V = A/2 (1 - cos(2 pi (t - t_s) / d))`;
//! - Dryden turbulence, MIL-F-8785C low altitude (below 1000 ft): scale lengths
//!   `L_w = h`, `L_u = L_v = h / (0.177 + 0.000823 h)^1.2` (h, L in ft) and intensities
//!   `sigma_w = 0.1 W20`, `sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4`, generated
//!   from a seeded random stream through first-order (u) and second-order (v, w) shaping
//!   filters in Tustin-free exact discretisation at a fixed rate, then interpolated: the same
//!   seed gives the same gusts, bit for bit, on any machine.
//!
//! The gust and turbulence directions are along the track (x), vertical (h up) and lateral.
//! WARNING: frozen-field effects are reduced to time series at the mean airspeed; Dryden is
//! a statistical model of turbulence, not a measured gust.

use nalgebra::Vector3;

/// A deterministic gust shape along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GustShape {
    /// The paper's Eq. 9.
    HalfSine,
    /// `A/2 (1 - cos(2 pi tau / d))`.
    OneMinusCosine,
}

/// A gust: amplitude (m/s) along `direction_t` (a unit vector in T), start and duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gust {
    pub shape: GustShape,
    pub amplitude_m_s: f64,
    pub start_s: f64,
    pub duration_s: f64,
    pub direction_t: Vector3<f64>,
}

impl Gust {
    pub fn speed_m_s(&self, t_s: f64) -> f64 {
        let tau = t_s - self.start_s;
        if tau < 0.0 || tau > self.duration_s {
            return 0.0;
        }
        let x = tau / self.duration_s;
        match self.shape {
            GustShape::HalfSine => self.amplitude_m_s * (std::f64::consts::PI * x).sin(),
            GustShape::OneMinusCosine => 0.5 * self.amplitude_m_s * (1.0 - (std::f64::consts::TAU * x).cos()),
        }
    }
}

/// Sampled turbulence velocities in T, at a fixed rate from t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Turbulence {
    pub dt_s: f64,
    pub samples_t: Vec<Vector3<f64>>,
}

impl Turbulence {
    /// Linear interpolation between samples (zero outside the generated span).
    pub fn at(&self, t_s: f64) -> Vector3<f64> {
        if t_s < 0.0 || self.samples_t.len() < 2 {
            return Vector3::zeros();
        }
        let r = t_s / self.dt_s;
        let i = r.floor() as usize;
        if i + 1 >= self.samples_t.len() {
            return Vector3::zeros();
        }
        let f = r - i as f64;
        self.samples_t[i] * (1.0 - f) + self.samples_t[i + 1] * f
    }
}

/// The wind of a run: a constant part, gusts and turbulence, summed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WindField {
    pub constant_t_m_s: Vector3<f64>,
    pub gusts: Vec<Gust>,
    pub turbulence: Option<Turbulence>,
}

impl WindField {
    pub fn calm() -> Self {
        Self::default()
    }

    #[inline]
    pub fn velocity_t_m_s(&self, t_s: f64) -> Vector3<f64> {
        let mut v = self.constant_t_m_s;
        for g in &self.gusts {
            v += g.direction_t * g.speed_m_s(t_s);
        }
        if let Some(turb) = &self.turbulence {
            v += turb.at(t_s);
        }
        v
    }
}

/// Dryden low-altitude intensities and scales: `((sigma_u, sigma_v, sigma_w), (L_u, L_v, L_w))`
/// in m/s and m, for height `h_m` above ground and wind speed `w20_m_s` at 20 ft.
pub fn dryden_low_altitude(h_m: f64, w20_m_s: f64) -> ((f64, f64, f64), (f64, f64, f64)) {
    const FT: f64 = 0.3048;
    let h_ft = (h_m / FT).clamp(10.0, 1000.0);
    let denom = 0.177 + 0.000823 * h_ft;
    let l_uv = h_ft / denom.powf(1.2) * FT;
    let l_w = h_ft * FT;
    let sigma_w = 0.1 * w20_m_s;
    let sigma_uv = sigma_w / denom.powf(0.4);
    ((sigma_uv, sigma_uv, sigma_w), (l_uv, l_uv, l_w))
}

/// The seeded standard-normal stream of a turbulence series: ChaCha8 keyed by the seed
/// (`rand_chacha`, the same stream on any machine) through `rand_distr`'s normal sampler.
struct NormalStream(rand_chacha::ChaCha8Rng);

impl NormalStream {
    fn new(seed: u64) -> Self {
        Self(rand::SeedableRng::seed_from_u64(seed))
    }

    fn normal(&mut self) -> f64 {
        rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut self.0)
    }
}

/// First-order Dryden filter for the longitudinal component: `sigma sqrt(2 L / (pi V)) /
/// (1 + L/V s)`, as the exact AR(1) discretisation of its Ornstein-Uhlenbeck process.
fn first_order(sigma: f64, l: f64, v: f64, dt: f64, n: usize, noise: &mut NormalStream) -> Vec<f64> {
    let a = (-v * dt / l).exp();
    let b = sigma * (1.0 - a * a).sqrt();
    let mut x = sigma * noise.normal();
    (0..n)
        .map(|_| {
            let out = x;
            x = a * x + b * noise.normal();
            out
        })
        .collect()
}

/// Second-order Dryden component (v, w): `(1 + sqrt(3) tau s) / (1 + tau s)^2`, tau = L/V,
/// realised as `y = sqrt(3) z + (1 - sqrt(3)) lag(z)` with `z = lag(w)` and each lag the exact
/// discretisation of `1 / (1 + tau s)` under a held input; scaled so that its stationary
/// variance (the sum of its squared impulse response) is `sigma^2`.
fn second_order(sigma: f64, l: f64, v: f64, dt: f64, n: usize, noise: &mut NormalStream) -> Vec<f64> {
    let a = (-dt * v / l).exp();
    let s3 = 3f64.sqrt();
    let step = |state: &mut (f64, f64), w: f64| {
        state.0 = a * state.0 + (1.0 - a) * w;
        state.1 = a * state.1 + (1.0 - a) * state.0;
        s3 * state.0 + (1.0 - s3) * state.1
    };
    let horizon = (40.0 * l / (v * dt)).ceil() as usize + 10;
    let mut imp = (0.0, 0.0);
    let var: f64 = (0..horizon).map(|k| step(&mut imp, if k == 0 { 1.0 } else { 0.0 }).powi(2)).sum();
    let scale = if var > 0.0 { sigma / var.sqrt() } else { 0.0 };
    let mut state = (0.0, 0.0);
    for _ in 0..horizon {
        step(&mut state, noise.normal()); // start in the stationary regime
    }
    (0..n).map(|_| scale * step(&mut state, noise.normal())).collect()
}

/// Dryden turbulence for `duration_s` at `rate_hz`, for an airspeed `v_m_s`, from `seed`.
pub fn dryden(h_m: f64, w20_m_s: f64, v_m_s: f64, duration_s: f64, rate_hz: f64, seed: u64) -> Turbulence {
    let ((su, sv, sw), (lu, lv, lw)) = dryden_low_altitude(h_m, w20_m_s);
    let dt = 1.0 / rate_hz;
    let n = (duration_s * rate_hz).ceil() as usize + 2;
    let v = v_m_s.max(1.0);
    let mut noise = NormalStream::new(seed);
    let u = first_order(su, lu, v, dt, n, &mut noise);
    let lateral = second_order(sv, lv, v, dt, n, &mut noise);
    let vertical = second_order(sw, lw, v, dt, n, &mut noise);
    // Components along the track (x), lateral (y) and vertical (up, so -z in T).
    let samples_t = (0..n).map(|k| Vector3::new(u[k], lateral[k], -vertical[k])).collect();
    Turbulence { dt_s: dt, samples_t }
}

/// A gust axis name as a track-frame unit vector (`h` is up, so -z).
pub fn gust_direction_t(axis: &str) -> Option<Vector3<f64>> {
    match axis {
        "x" => Some(Vector3::x()),
        "y" => Some(Vector3::y()),
        "h" => Some(-Vector3::z()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_paper_gust_is_eq_9() {
        let g = Gust {
            shape: GustShape::HalfSine,
            amplitude_m_s: 5.0,
            start_s: 2.3,
            duration_s: 1.0,
            direction_t: Vector3::x(),
        };
        assert_eq!(g.speed_m_s(2.2), 0.0);
        assert!((g.speed_m_s(2.8) - 5.0).abs() < 1e-12);
        assert!(g.speed_m_s(3.31).abs() < 1e-12);
        let c = Gust { shape: GustShape::OneMinusCosine, ..g };
        assert!((c.speed_m_s(2.8) - 5.0).abs() < 1e-12 && c.speed_m_s(2.3).abs() < 1e-12);
    }

    #[test]
    fn regress_same_seed_same_turbulence_bit_for_bit() {
        let a = dryden(10.0, 7.0, 20.0, 30.0, 100.0, 42);
        let b = dryden(10.0, 7.0, 20.0, 30.0, 100.0, 42);
        let c = dryden(10.0, 7.0, 20.0, 30.0, 100.0, 43);
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn xval_dryden_intensities_match_mil_f_8785c() {
        // At 10 m (32.8 ft) with W20 = 7 m/s: sigma_w = 0.7 m/s, sigma_u = 0.7 / (0.177 +
        // 0.000823 * 32.8)^0.4 = 1.322 m/s. The generated series over 600 s carries those
        // standard deviations within 15 % (sampling error of correlated noise).
        let ((su, _, sw), _) = dryden_low_altitude(10.0, 7.0);
        assert!((sw - 0.7).abs() < 1e-12 && (su - 1.3220).abs() < 1e-3, "{su}");
        let t = dryden(10.0, 7.0, 20.0, 600.0, 50.0, 7);
        let sd = |f: &dyn Fn(&Vector3<f64>) -> f64| {
            (t.samples_t.iter().map(|v| f(v).powi(2)).sum::<f64>() / t.samples_t.len() as f64).sqrt()
        };
        assert!((sd(&|v| v.x) / su - 1.0).abs() < 0.15, "sigma_u {}", sd(&|v| v.x));
        assert!((sd(&|v| v.z) / sw - 1.0).abs() < 0.15, "sigma_w {}", sd(&|v| v.z));
    }
}

//! Continuous turbulence, MIL-F-8785C low altitude (below 1000 ft), Dryden or von Karman
//! spectra, synthesised as a smooth function of time ([`super::spectral`]).
//!
//! Intensities and scales (h, L in ft; W20 the wind speed at 20 ft):
//! ```text
//!   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2
//!   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//! ```
//! One-sided PSDs in rad/s (MIL-F-8785C 3.7.2; MIL-HDBK-1797 the same with L_v = L_u / 2
//! written as 2 L_v), each integrating to sigma^2 over [0, inf), Omega = omega L / V:
//! ```text
//!   Dryden      u:    sigma^2 2L/(pi V) / (1 + Omega^2)
//!               v, w: sigma^2  L/(pi V) (1 + 3 Omega^2) / (1 + Omega^2)^2
//!   von Karman  u:    sigma^2 2L/(pi V) / (1 + (1.339 Omega)^2)^(5/6)
//!               v, w: sigma^2  L/(pi V) (1 + 8/3 (1.339 Omega)^2) / (1 + (1.339 Omega)^2)^(11/6)
//! ```
//! in Hz `S(f) = 2 pi Phi(2 pi f)`. Each axis is an independent realisation (zero coherence
//! between axes, as the model states), with its own components from one ChaCha8 stream of
//! the seed, drawn u, then v, then w. Frozen field (Taylor): the spatial spectra are turned into
//! time spectra at the fixed airspeed `V`.
//!
//! Axes: u along the track (x of T), v lateral (y), w vertical (up: -z of T). Units SI.
//! The gust at time t depends only on the seed, the spectrum's parameters and t: not on the
//! run's length, its output rate, its phases or the thread that runs it.
//!
//! Validity: heights 10-1000 ft (the scales are taken at 10 ft below it), a vehicle small
//! against the scales. WARNING: the spectra are band-limited at `max_frequency_hz` (the
//! variance above it is left out: at the 20 Hz default, 10 m and 20 m/s, 1.5 % of Dryden's
//! sigma_w^2 and 5 % of von Karman's, more lower down; see `retained_variance`); heights above
//! 1000 ft are taken at 1000 ft; one airspeed for the whole run although the UAV
//! accelerates from rest; no rotary gust components (p, q, r of the air).

use super::spectral::SpectralSum;
use nalgebra::Vector3;

/// The spectrum's form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpectrumForm {
    #[default]
    Dryden,
    VonKarman,
}

/// The direction of one turbulence component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Longitudinal (along the track).
    U,
    /// Lateral.
    V,
    /// Vertical.
    W,
}

/// What a turbulence realisation is made from (besides its seed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceSpec {
    pub form: SpectrumForm,
    /// Height the scales and intensities are taken at, m.
    pub height_m: f64,
    /// Wind speed at 20 ft, m/s.
    pub w20_m_s: f64,
    /// The airspeed that turns the spatial spectra into time spectra, m/s.
    pub airspeed_m_s: f64,
    /// The highest frequency synthesised, Hz.
    pub max_frequency_hz: f64,
    /// Cosines per axis.
    pub components: usize,
}

/// MIL-F-8785C low-altitude intensities and scales: `((sigma_u, sigma_v, sigma_w), (L_u,
/// L_v, L_w))` in m/s and m, for height `h_m` above ground and wind speed `w20_m_s` at 20 ft.
pub fn low_altitude(h_m: f64, w20_m_s: f64) -> ((f64, f64, f64), (f64, f64, f64)) {
    const FT: f64 = 0.3048;
    let h_ft = (h_m / FT).clamp(10.0, 1000.0);
    let denom = 0.177 + 0.000823 * h_ft;
    let l_uv = h_ft / denom.powf(1.2) * FT;
    let l_w = h_ft * FT;
    let sigma_w = 0.1 * w20_m_s;
    let sigma_uv = sigma_w / denom.powf(0.4);
    ((sigma_uv, sigma_uv, sigma_w), (l_uv, l_uv, l_w))
}

impl TurbulenceSpec {
    /// `(sigma, L)` of one axis.
    pub fn intensity_and_scale(&self, axis: Axis) -> (f64, f64) {
        let ((su, sv, sw), (lu, lv, lw)) = low_altitude(self.height_m, self.w20_m_s);
        match axis {
            Axis::U => (su, lu),
            Axis::V => (sv, lv),
            Axis::W => (sw, lw),
        }
    }

    /// The one-sided PSD of `axis` at `f_hz`, (m/s)^2 per Hz.
    pub fn psd_hz(&self, axis: Axis, f_hz: f64) -> f64 {
        let (sigma, l) = self.intensity_and_scale(axis);
        let v = self.airspeed_m_s;
        let omega = std::f64::consts::TAU * f_hz * l / v; // Omega = omega L / V
        let rad_s = match (self.form, axis) {
            (SpectrumForm::Dryden, Axis::U) => 2.0 * l / (std::f64::consts::PI * v) / (1.0 + omega * omega),
            (SpectrumForm::Dryden, _) => {
                l / (std::f64::consts::PI * v) * (1.0 + 3.0 * omega * omega) / (1.0 + omega * omega).powi(2)
            }
            (SpectrumForm::VonKarman, Axis::U) => {
                let a = 1.339 * omega;
                2.0 * l / (std::f64::consts::PI * v) / (1.0 + a * a).powf(5.0 / 6.0)
            }
            (SpectrumForm::VonKarman, _) => {
                let a = 1.339 * omega;
                l / (std::f64::consts::PI * v) * (1.0 + 8.0 / 3.0 * a * a) / (1.0 + a * a).powf(11.0 / 6.0)
            }
        };
        sigma * sigma * rad_s * std::f64::consts::TAU
    }

    /// The spectrum's corner `V / (2 pi L)`, Hz.
    fn corner_hz(&self, axis: Axis) -> f64 {
        self.airspeed_m_s / (std::f64::consts::TAU * self.intensity_and_scale(axis).1)
    }
}

/// A realisation: one spectral sum per axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Turbulence {
    pub spec: TurbulenceSpec,
    axes: [SpectralSum; 3],
}

/// The lowest bin edge sits this far below an axis' corner frequency (the power under it,
/// about 0.6 % of sigma^2, is one component).
const BELOW_CORNER: f64 = 100.0;

impl Turbulence {
    pub fn new(spec: TurbulenceSpec, seed: u64) -> Self {
        let mut rng: rand_chacha::ChaCha8Rng = rand::SeedableRng::seed_from_u64(seed);
        let axes = [Axis::U, Axis::V, Axis::W].map(|axis| {
            let ratio = (spec.max_frequency_hz * BELOW_CORNER / spec.corner_hz(axis)).max(2.0);
            SpectralSum::synthesise(
                |f| spec.psd_hz(axis, f),
                spec.max_frequency_hz,
                ratio,
                spec.components,
                &mut rng,
            )
        });
        Self { spec, axes }
    }

    /// The turbulence velocity at `t_s`, track axes (u along x, v along y, w up).
    #[inline]
    pub fn at(&self, t_s: f64) -> Vector3<f64> {
        let [u, v, w] = &self.axes;
        Vector3::new(u.at(t_s), v.at(t_s), -w.at(t_s))
    }

    /// One axis' sum (for spectra and variances).
    pub fn axis(&self, axis: Axis) -> &SpectralSum {
        &self.axes[axis as usize]
    }

    /// The share of the model's sigma^2 that the band `[0, max_frequency_hz]` carries.
    pub fn retained_variance(&self, axis: Axis) -> f64 {
        let (sigma, _) = self.spec.intensity_and_scale(axis);
        if sigma == 0.0 {
            return 1.0;
        }
        self.axis(axis).variance() / (sigma * sigma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(form: SpectrumForm) -> TurbulenceSpec {
        TurbulenceSpec {
            form,
            height_m: 10.0,
            w20_m_s: 7.0,
            airspeed_m_s: 20.0,
            max_frequency_hz: 1e4,
            components: 256,
        }
    }

    #[test]
    fn xval_intensities_match_mil_f_8785c() {
        // At 10 m (32.8 ft) with W20 = 7 m/s: sigma_w = 0.7 m/s, sigma_u = 0.7 / (0.177 +
        // 0.000823 * 32.8)^0.4 = 1.3220 m/s, L_u = 32.81 / 0.2040^1.2 ft = 221.0 ft = 67.37 m, L_w = 10 m.
        let ((su, sv, sw), (lu, _, lw)) = low_altitude(10.0, 7.0);
        assert!((sw - 0.7).abs() < 1e-12 && (su - 1.3220).abs() < 1e-3 && su == sv, "{su}");
        assert!((lu - 67.37).abs() < 0.01 && (lw - 10.0).abs() < 1e-9, "{lu} {lw}");
    }

    #[test]
    fn analytic_each_spectrum_integrates_to_sigma_squared() {
        // The formulas' own normalisation, by quadrature in ln f over 1e-7..1e7 Hz (the tails
        // beyond hold < 1e-4 of the variance even for von Karman's f^(-5/3)).
        for form in [SpectrumForm::Dryden, SpectrumForm::VonKarman] {
            let s = spec(form);
            for axis in [Axis::U, Axis::V, Axis::W] {
                let n = 200_000;
                let (a, b) = ((1e-7f64).ln(), (1e7f64).ln());
                let du = (b - a) / n as f64;
                let total: f64 = (0..n)
                    .map(|k| {
                        let f = (a + (k as f64 + 0.5) * du).exp();
                        s.psd_hz(axis, f) * f * du
                    })
                    .sum();
                let (sigma, _) = s.intensity_and_scale(axis);
                assert!((total / (sigma * sigma) - 1.0).abs() < 1e-3, "{form:?} {axis:?}: {total}");
            }
        }
    }

    #[test]
    fn regress_the_same_seed_gives_the_same_turbulence_bit_for_bit() {
        let s = spec(SpectrumForm::Dryden);
        let (a, b, c) = (Turbulence::new(s, 42), Turbulence::new(s, 42), Turbulence::new(s, 43));
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_eq!(a.at(1.234), b.at(1.234));
    }
}

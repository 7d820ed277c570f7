//! Continuous turbulence (`models::turbulence`): the synthesised wind's spectrum, variance and
//! cross-axis coherence measured from its samples (Welch periodograms, averaged over seeds),
//! against the MIL-F-8785C formulas written out here; and a seed that means one realisation
//! whatever the run's length or the batch's threads.

use maglaunch::models::turbulence::{low_altitude, Axis, SpectrumForm, Turbulence, TurbulenceSpec};
use maglaunch::scenario::load_simulation;
use std::f64::consts::PI;

const AXES: [Axis; 3] = [Axis::U, Axis::V, Axis::W];

fn spec(form: SpectrumForm, max_frequency_hz: f64) -> TurbulenceSpec {
    TurbulenceSpec {
        form,
        height_m: 10.0,
        w20_m_s: 7.0,
        airspeed_m_s: 20.0,
        max_frequency_hz,
        components: 64,
    }
}

/// MIL-F-8785C's one-sided PSDs in rad/s (3.7.2), turned into Hz: written here from the
/// specification, apart from the library's own.
fn psd_hz(form: SpectrumForm, axis: Axis, f_hz: f64) -> f64 {
    let ((su, sv, sw), (lu, lv, lw)) = low_altitude(10.0, 7.0);
    let (sigma, l) = match axis {
        Axis::U => (su, lu),
        Axis::V => (sv, lv),
        Axis::W => (sw, lw),
    };
    let v = 20.0;
    let w = 2.0 * PI * f_hz;
    let phi = match (form, axis) {
        (SpectrumForm::Dryden, Axis::U) => sigma.powi(2) * 2.0 * l / (PI * v) / (1.0 + (l * w / v).powi(2)),
        (SpectrumForm::Dryden, _) => {
            sigma.powi(2) * l / (PI * v) * (1.0 + 3.0 * (l * w / v).powi(2))
                / (1.0 + (l * w / v).powi(2)).powi(2)
        }
        (SpectrumForm::VonKarman, Axis::U) => {
            sigma.powi(2) * 2.0 * l / (PI * v) / (1.0 + (1.339 * l * w / v).powi(2)).powf(5.0 / 6.0)
        }
        (SpectrumForm::VonKarman, _) => {
            let a = (1.339 * l * w / v).powi(2);
            sigma.powi(2) * l / (PI * v) * (1.0 + 8.0 / 3.0 * a) / (1.0 + a).powf(11.0 / 6.0)
        }
    };
    2.0 * PI * phi
}

/// In-place radix-2 FFT of `(re, im)` (length a power of two).
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

const FS_HZ: f64 = 64.0;
const N: usize = 8192; // 128 s per periodogram: 0.0078 Hz bins, 13 in the 0.1-0.2 Hz octave
const SEEDS: u64 = 32;

/// Hann-windowed spectra of each axis for `SEEDS` seeds: `[seed][axis] = (re, im)`.
fn spectra(s: TurbulenceSpec) -> Vec<[(Vec<f64>, Vec<f64>); 3]> {
    let window: Vec<f64> = (0..N).map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / N as f64).cos()).collect();
    (0..SEEDS)
        .map(|seed| {
            let t = Turbulence::new(s, 1000 + seed);
            AXES.map(|axis| {
                let sum = t.axis(axis);
                let mut re: Vec<f64> = (0..N).map(|n| window[n] * sum.at(n as f64 / FS_HZ)).collect();
                let mut im = vec![0.0; N];
                fft(&mut re, &mut im);
                (re, im)
            })
        })
        .collect()
}

/// Octave bands over 0.1-20 Hz.
fn octaves() -> Vec<(f64, f64)> {
    let mut bands = Vec::new();
    let mut lo: f64 = 0.1;
    while lo < 20.0 {
        bands.push((lo, (2.0 * lo).min(20.0)));
        lo *= 2.0;
    }
    bands
}

fn bins_in(band: (f64, f64)) -> std::ops::Range<usize> {
    let df = FS_HZ / N as f64;
    ((band.0 / df).ceil() as usize)..((band.1 / df).ceil() as usize)
}

#[test]
fn xval_the_fft_is_the_dft() {
    let x: Vec<f64> = (0..16).map(|n| (0.3 * n as f64).sin() + 0.1 * n as f64).collect();
    let (mut re, mut im) = (x.clone(), vec![0.0; 16]);
    fft(&mut re, &mut im);
    for k in 0..16 {
        let (mut dr, mut di) = (0.0, 0.0);
        for (n, xn) in x.iter().enumerate() {
            let a = -2.0 * PI * (k * n) as f64 / 16.0;
            dr += xn * a.cos();
            di += xn * a.sin();
        }
        assert!((re[k] - dr).abs() < 1e-12 && (im[k] - di).abs() < 1e-12, "bin {k}");
    }
}

#[test]
fn xval_the_synthesised_psd_follows_dryden_and_von_karman_per_octave() {
    // The one-sided PSD estimate 2 |X_k|^2 / (fs sum w^2), averaged over 32 seeds, integrated
    // over each octave band of 0.1-20 Hz, against the formula's integral over the same bins.
    let w2: f64 = (0..N).map(|n| (0.5 - 0.5 * (2.0 * PI * n as f64 / N as f64).cos()).powi(2)).sum();
    let df = FS_HZ / N as f64;
    for form in [SpectrumForm::Dryden, SpectrumForm::VonKarman] {
        let all = spectra(spec(form, 20.0));
        for (a, axis) in AXES.iter().enumerate() {
            for band in octaves() {
                let bins = bins_in(band);
                let measured: f64 = all
                    .iter()
                    .map(|s| {
                        bins.clone()
                            .map(|k| 2.0 * (s[a].0[k].powi(2) + s[a].1[k].powi(2)) / (FS_HZ * w2) * df)
                            .sum::<f64>()
                    })
                    .sum::<f64>()
                    / SEEDS as f64;
                let model: f64 = bins.clone().map(|k| psd_hz(form, *axis, k as f64 * df) * df).sum();
                let ratio = measured / model;
                eprintln!("psd {form:?} {axis:?} {:.1}-{:.1} Hz: {ratio:.3}", band.0, band.1);
                assert!((ratio - 1.0).abs() < 0.10, "{form:?} {axis:?} {band:?}: measured/model {ratio:.3}");
            }
        }
    }
}

#[test]
fn xval_the_variance_of_long_records_is_sigma_squared() {
    // Mean square (about the true mean, zero) over 600 s at 40 Hz, averaged over 16 seeds, with
    // the band wide enough (500 Hz) that the model's variance lies in it: within 5 % of sigma^2.
    // At the default 20 Hz band the share left out is reported (`retained_variance`).
    for form in [SpectrumForm::Dryden, SpectrumForm::VonKarman] {
        let s = spec(form, 500.0);
        for axis in AXES {
            let (sigma, _) = s.intensity_and_scale(axis);
            let samples = 24_000;
            let mean_square = (0..16)
                .map(|seed| {
                    let t = Turbulence::new(s, 77 + seed);
                    let sum = t.axis(axis);
                    (0..samples).map(|n| sum.at(n as f64 / 40.0).powi(2)).sum::<f64>() / samples as f64
                })
                .sum::<f64>()
                / 16.0;
            let ratio = mean_square / sigma.powi(2);
            eprintln!("variance {form:?} {axis:?}: {ratio:.4}");
            assert!((ratio - 1.0).abs() < 0.05, "{form:?} {axis:?}: variance / sigma^2 = {ratio:.4}");
        }
        let default_band = Turbulence::new(spec(form, 20.0), 1);
        let kept = default_band.retained_variance(Axis::W);
        eprintln!("{form:?}: the 20 Hz band keeps {kept:.4} of sigma_w^2");
        let floor = if form == SpectrumForm::Dryden { 0.97 } else { 0.85 };
        assert!(kept > floor && kept < 1.0, "{form:?}: the 20 Hz band keeps {kept:.3} of sigma_w^2");
    }
}

#[test]
fn xval_the_axes_are_incoherent_as_the_model_states() {
    // MIL-F-8785C's u, v, w are independent: the magnitude-squared coherence of each pair,
    // pooled over the seeds and the bins of each octave, stays near its bias (~1/(pooled
    // terms)), far from the 1 of axes drawn from one stream position.
    let all = spectra(spec(SpectrumForm::Dryden, 20.0));
    for (a, b) in [(0, 1), (1, 2), (0, 2)] {
        for band in octaves() {
            let (mut cr, mut ci, mut pa, mut pb) = (0.0, 0.0, 0.0, 0.0);
            for s in &all {
                for k in bins_in(band) {
                    let (xr, xi, yr, yi) = (s[a].0[k], s[a].1[k], s[b].0[k], s[b].1[k]);
                    cr += xr * yr + xi * yi;
                    ci += xi * yr - xr * yi;
                    pa += xr * xr + xi * xi;
                    pb += yr * yr + yi * yi;
                }
            }
            let coherence = (cr * cr + ci * ci) / (pa * pb);
            eprintln!("coherence {a}-{b} {:.1}-{:.1} Hz: {coherence:.4}", band.0, band.1);
            assert!(coherence < 0.1, "axes {a} and {b}, {band:?}: coherence {coherence:.3}");
        }
    }
}

#[test]
fn regress_a_seed_is_one_realisation_whatever_the_run_length() {
    // The same seed with t_end_s = 2.1, 6 and 20: the wind on every common row is the same to
    // the bit, and the 6 s and 20 s runs separate at the same instant (with the sampled
    // generator, 2.230 s at 6 s and 1.811 s at 2.1 s).
    let run = |t_end: &str| {
        let set = [format!("simulation.t_end_s={t_end}"), "simulation.output_rate_hz=100".into()];
        load_simulation("mc-takeoff-dispersions", &set).unwrap().run().unwrap()
    };
    let (short, mid, long) = (run("2.1"), run("6.0"), run("20.0"));
    for (a, b) in [(&short, &mid), (&mid, &long)] {
        let common = a.uav.len().min(b.uav.len()) - 1; // the last row of the shorter is its end time
        assert!(common > 200);
        for (ra, rb) in a.uav[..common].iter().zip(&b.uav[..common]) {
            assert_eq!(ra.obs.t_s, rb.obs.t_s);
            assert_eq!(ra.obs.wind_t_m_s, rb.obs.wind_t_m_s, "t = {}", ra.obs.t_s);
        }
    }
    let turbulent = mid.uav.iter().any(|r| r.obs.wind_t_m_s.z.abs() > 0.05);
    assert!(turbulent, "the preset's turbulence moves the air");
    assert_eq!(mid.separation.as_ref().unwrap().t_s, long.separation.as_ref().unwrap().t_s);
}

//! Spectral synthesis: a stationary Gaussian-like random process of a given one-sided PSD as
//! a finite sum of cosines, a smooth (C-infinity) function evaluated directly, with no table.
//!
//! ```text
//!   x(t) = sum_i a_i cos(2 pi (f_i t + phi_i))        f in cycles per unit of t, phi in turns
//!   bins: [0, e_1], [e_1, e_2], ..., [e_{n-1}, f_max], e_i log-spaced from f_max / ratio
//!   a_i = sqrt(2 P_i),  P_i = integral of S over bin i   (the bin's variance)
//!   f_i drawn in bin i with density S(f) / P_i,  phi_i uniform in [0, 1)
//! ```
//!
//! Drawing each frequency from its bin's own spectrum (importance sampling) makes the expected
//! power in *any* band, over seeds, the integral of `S` over that band, whatever the number of
//! components; the frequencies are not on a grid, so a realisation does not repeat. The
//! variance of one realisation over a long record is `sum a_i^2 / 2`, the integral of `S` over
//! `[0, f_max]`: whatever lies above `f_max` is left out (band-limited, not folded in).
//! Within a bin the spectrum is taken as a power law between its edges to draw `f_i`; `P_i` is
//! integrated by Gauss-Legendre in `ln f` (bin 0 in `f`).
//!
//! The same seed gives the same draws on any machine (`rand_chacha`); the components are made
//! from them with `exp`, `ln` and `powf` (the same bits wherever the maths library is the
//! same), and the sum is evaluated with IEEE additions and multiplications only
//! ([`cos_turns`]), the same bits on every CPU path; its value at `t` does not depend on when
//! or how often it is asked.
//!
//! Units: whatever `t` and `f` are in (s and Hz for the wind, m and cycles/m for a track);
//! `S` in (unit of x)^2 per (unit of f). WARNING: a sum of finitely many cosines is Gaussian
//! only in the limit; with 64 components its one-point distribution is close to Gaussian but
//! its extremes over very long records are bounded by `sum a_i`.

use rand::Rng;

/// `cos(2 pi x)` to 5e-14 absolute for |x| < 2^50, by reduction to a quarter turn and the
/// Taylor series of `sin` to z^17 (its remainder at pi/2, where x is whole: 4.4e-14).
/// Additions and multiplications only: the same bits on every IEEE machine and in every lane,
/// so the loops over components vectorise.
#[inline(always)]
pub fn cos_turns(x: f64) -> f64 {
    // x + 1.5 * 2^52 - 1.5 * 2^52 rounds x to the nearest integer in round-to-nearest mode.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let r = x - ((x + ROUND) - ROUND); // in [-1/2, 1/2]
                                       // cos(2 pi r) = -sin(2 pi (|r| - 1/4)), |r| - 1/4 in [-1/4, 1/4].
    let z = std::f64::consts::TAU * (r.abs() - 0.25);
    -z * sin_series(z * z)
}

/// The Taylor coefficients of `(sin(z) / z - 1) / z^2` in `z^2`: -1/3!, 1/5!, ..., 1/17!.
const SIN_SERIES: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];

/// `sin(z) / z` as a polynomial in `z^2`, for |z| <= pi/2.
#[inline(always)]
fn sin_series(z2: f64) -> f64 {
    const C: [f64; 8] = SIN_SERIES;
    let mut p = C[7];
    for c in C[..7].iter().rev() {
        p = p * z2 + c;
    }
    1.0 + z2 * p
}

/// A sum of cosines, stored in blocks of eight (frequency, amplitude, phase: lane by lane), so
/// that evaluation is one loop over lanes without reassociating any sum: two SSE2 lanes per
/// instruction on the portable x86-64 build (the compiler's vectorisation), four with AVX2 and
/// eight with AVX-512F (explicit intrinsics, `wide_sum!`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpectralSum {
    blocks: Vec<Block>,
    len: usize,
}

const LANES: usize = 8;

/// Eight components; a last block's unused lanes have amplitude zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Block {
    frequency: [f64; LANES],
    amplitude: [f64; LANES],
    phase_turns: [f64; LANES],
}

impl SpectralSum {
    /// A realisation of the one-sided PSD `psd` (per unit of frequency) over `[0, f_max]` with
    /// `components` cosines, the log-spaced bins spanning `ratio` (f_max / e_1), drawing from
    /// `rng`.
    pub fn synthesise(
        psd: impl Fn(f64) -> f64,
        f_max: f64,
        ratio: f64,
        components: usize,
        rng: &mut rand_chacha::ChaCha8Rng,
    ) -> Self {
        let mut sum = Self::default();
        if components == 0 || !(f_max > 0.0 && ratio > 1.0) {
            return sum;
        }
        let edges = bin_edges(f_max, ratio, components);
        for (i, w) in edges.windows(2).enumerate() {
            let (lo, hi) = (w[0], w[1]);
            let power = if i == 0 { linear_integral(&psd, lo, hi) } else { log_integral(&psd, lo, hi) };
            let u: f64 = rng.random();
            let phase: f64 = rng.random();
            let f = if i == 0 { lo + u * (hi - lo) } else { power_law_quantile(psd(lo), psd(hi), lo, hi, u) };
            sum.push(f, (2.0 * power.max(0.0)).sqrt(), phase);
        }
        sum
    }

    fn push(&mut self, frequency: f64, amplitude: f64, phase_turns: f64) {
        let lane = self.len % LANES;
        if lane == 0 {
            self.blocks.push(Block::default());
        }
        if let Some(b) = self.blocks.last_mut() {
            b.frequency[lane] = frequency;
            b.amplitude[lane] = amplitude;
            b.phase_turns[lane] = phase_turns;
        }
        self.len += 1;
    }

    /// The components as `(frequency, amplitude, phase in turns)`.
    pub fn components(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let lanes = self
            .blocks
            .iter()
            .flat_map(|b| (0..LANES).map(|l| (b.frequency[l], b.amplitude[l], b.phase_turns[l])));
        lanes.take(self.len)
    }

    /// The variance of a long record: `sum a_i^2 / 2`.
    pub fn variance(&self) -> f64 {
        self.components().map(|(_, a, _)| 0.5 * a * a).sum()
    }

    /// `x(t)`. On an x86-64 with AVX2 or AVX-512 the same additions and multiplications run
    /// four or eight lanes wide (no FMA: the bits are those of the portable two-lane build).
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: AVX-512F is present on this CPU (checked just above).
                return unsafe { sum_avx512(&self.blocks, t) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 is present on this CPU (checked just above).
                return unsafe { sum_avx2(&self.blocks, t) };
            }
        }
        sum_blocks(&self.blocks, t)
    }

    /// `x(t)` by the portable path, whatever the CPU (to compare the two).
    pub fn at_portable(&self, t: f64) -> f64 {
        sum_blocks(&self.blocks, t)
    }
}

#[inline(always)]
fn sum_blocks(blocks: &[Block], t: f64) -> f64 {
    let mut lanes = [0.0; LANES];
    for b in blocks {
        for (l, lane) in lanes.iter_mut().enumerate() {
            *lane += b.amplitude[l] * cos_turns(b.frequency[l] * t + b.phase_turns[l]);
        }
    }
    reduce(&lanes)
}

/// The lanes' sum in one fixed order (a tree), the same on every path.
#[inline(always)]
fn reduce(lanes: &[f64; LANES]) -> f64 {
    ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]))
}

/// One wide path of [`sum_blocks`] in explicit intrinsics: `$width` lanes per register, the
/// same operations lane by lane in the same order (multiply, add, subtract, absolute value; no
/// FMA, which would round differently), so each lane's bits are the portable lane's. The
/// portable `-z * s` becomes a subtraction of `z * s` from the lane: IEEE defines `x - y` as
/// `x + (-y)` and rounds symmetrically, so the bits (signed zeros included) are the same.
/// (Left to the autovectoriser, the compiler kept these loops two lanes wide.)
macro_rules! wide_sum {
    ($(#[$doc:meta])* $name:ident, $feature:literal, $width:literal, $set1:ident, $load:ident,
     $store:ident, $add:ident, $sub:ident, $mul:ident, $abs:expr) => {
        $(#[$doc])*
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        unsafe fn $name(blocks: &[Block], t: f64) -> f64 {
            use std::arch::x86_64::*;
            const ROUND: f64 = 6_755_399_441_055_744.0;
            const C: [f64; 8] = SIN_SERIES;
            let (tv, round, quarter, tau, one) =
                ($set1(t), $set1(ROUND), $set1(0.25), $set1(std::f64::consts::TAU), $set1(1.0));
            let mut acc = [$set1(0.0); LANES / $width];
            for b in blocks {
                for (h, lane) in acc.iter_mut().enumerate() {
                    let at = h * $width;
                    // SAFETY: `at + $width <= LANES`: each load reads inside the block's array.
                    let (f, a, phi) = unsafe {
                        (
                            $load(b.frequency.as_ptr().add(at)),
                            $load(b.amplitude.as_ptr().add(at)),
                            $load(b.phase_turns.as_ptr().add(at)),
                        )
                    };
                    let x = $add($mul(f, tv), phi);
                    let r = $sub(x, $sub($add(x, round), round));
                    let z = $mul(tau, $sub($abs(r), quarter));
                    let z2 = $mul(z, z);
                    let mut p = $set1(C[7]);
                    for &c in C[..7].iter().rev() {
                        p = $add($mul(p, z2), $set1(c));
                    }
                    let s = $add(one, $mul(z2, p));
                    *lane = $sub(*lane, $mul(a, $mul(z, s)));
                }
            }
            let mut lanes = [0.0; LANES];
            for (h, lane) in acc.iter().enumerate() {
                // SAFETY: the store writes `$width` values inside `lanes`.
                unsafe { $store(lanes.as_mut_ptr().add(h * $width), *lane) };
            }
            reduce(&lanes)
        }
    };
}

wide_sum!(
    /// [`sum_blocks`] for AVX2: two registers of four lanes per block.
    sum_avx2, "avx2", 4, _mm256_set1_pd, _mm256_loadu_pd, _mm256_storeu_pd, _mm256_add_pd,
    _mm256_sub_pd, _mm256_mul_pd,
    |v| _mm256_and_pd(v, _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)))
);

wide_sum!(
    /// [`sum_blocks`] for AVX-512F: one register of eight lanes per block.
    sum_avx512, "avx512f", 8, _mm512_set1_pd, _mm512_loadu_pd, _mm512_storeu_pd, _mm512_add_pd,
    _mm512_sub_pd, _mm512_mul_pd, _mm512_abs_pd
);

/// `components + 1` edges: 0, then log-spaced from `f_max / ratio` to `f_max`.
fn bin_edges(f_max: f64, ratio: f64, components: usize) -> Vec<f64> {
    let (lo, steps) = (f_max / ratio, (components - 1) as f64);
    let log_edges = (0..components - 1).map(|k| lo * ratio.powf(k as f64 / steps));
    std::iter::once(0.0).chain(log_edges).chain(std::iter::once(f_max)).collect()
}

/// Gauss-Legendre nodes and weights on [-1, 1], 8 points.
const GAUSS_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_48),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_48),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

fn linear_integral(psd: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (m, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    GAUSS_8.iter().map(|(x, w)| w * h * psd(m + h * x)).sum()
}

/// `integral S df` as `integral S(e^u) e^u du` over `u = ln f`.
fn log_integral(psd: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (a, b) = (lo.ln(), hi.ln());
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    GAUSS_8
        .iter()
        .map(|(x, w)| {
            let f = (m + h * x).exp();
            w * h * psd(f) * f
        })
        .sum()
}

/// The `u`-quantile of the density proportional to `s_lo (f / lo)^alpha` on `[lo, hi]`, the
/// power law through the spectrum's values at the bin's edges.
fn power_law_quantile(s_lo: f64, s_hi: f64, lo: f64, hi: f64, u: f64) -> f64 {
    let ratio = hi / lo;
    let alpha = if s_lo > 0.0 && s_hi > 0.0 { (s_hi / s_lo).ln() / ratio.ln() } else { 0.0 };
    let beta = alpha + 1.0;
    if beta.abs() < 1e-9 {
        return lo * ratio.powf(u);
    }
    lo * (1.0 + u * (ratio.powf(beta) - 1.0)).powf(1.0 / beta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn analytic_cos_turns_is_cos_to_5e_14() {
        let mut worst: f64 = 0.0;
        for k in 0..200_001 {
            let x = -50.0 + 5e-4 * f64::from(k) + 1e-7;
            worst = worst.max((cos_turns(x) - (std::f64::consts::TAU * x).cos()).abs());
        }
        // Includes the rounding of 2 pi x in the reference itself (|x| <= 50: 3e-14).
        assert!(worst < 5e-14, "{worst:e}");
        for x in [0.0, 0.25, 0.5, -0.5, 1.0, 0.125, 1e6 + 0.25] {
            assert!((cos_turns(x) - (std::f64::consts::TAU * x).cos()).abs() < 1e-9, "{x}");
        }
    }

    #[test]
    fn regress_the_wide_path_gives_the_portable_bits() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let s = SpectralSum::synthesise(|f| 1.0 / (1.0 + f * f), 20.0, 1e4, 61, &mut rng);
        // Each wide path this CPU has, against the portable one, bit for bit.
        #[cfg(target_arch = "x86_64")]
        {
            type Path = unsafe fn(&[Block], f64) -> f64;
            let paths: [(&str, bool, Path); 2] = [
                ("avx2", std::arch::is_x86_feature_detected!("avx2"), sum_avx2),
                ("avx512f", std::arch::is_x86_feature_detected!("avx512f"), sum_avx512),
            ];
            for (name, present, wide) in paths {
                if !present {
                    eprintln!("SKIPPED: no {name} on this CPU");
                    continue;
                }
                for k in 0..10_000 {
                    let t = 0.0137 * f64::from(k) - 3.0;
                    // SAFETY: the feature is present (checked above).
                    let w = unsafe { wide(&s.blocks, t) };
                    assert_eq!(w.to_bits(), s.at_portable(t).to_bits(), "{name}, t = {t}");
                }
            }
        }
        assert_eq!(s.at(0.7).to_bits(), s.at_portable(0.7).to_bits());
    }

    #[test]
    fn analytic_a_flat_spectrum_puts_its_power_where_it_belongs() {
        // S = 2 on [0, 10]: the bins' powers add up to 20, and every frequency lies in its bin.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let s = SpectralSum::synthesise(|_| 2.0, 10.0, 1000.0, 40, &mut rng);
        assert!((s.variance() - 20.0).abs() < 1e-9, "{}", s.variance());
        let edges = bin_edges(10.0, 1000.0, 40);
        for ((f, _, p), w) in s.components().zip(edges.windows(2)) {
            assert!(f >= w[0] && f <= w[1] && (0.0..1.0).contains(&p), "{f} in {w:?}");
        }
        // A power law is drawn exactly: the median of S ~ f^-2 on [1, 4] is 1.6.
        assert!((power_law_quantile(1.0, 1.0 / 16.0, 1.0, 4.0, 0.5) - 1.6).abs() < 1e-12);
    }
}

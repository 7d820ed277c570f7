//! International Standard Atmosphere, troposphere (ISO 2533 / ICAO Doc 7488, 0-11 km):
//!
//! ```text
//!   T = T0 - L h,   rho = rho0 (T / T0)^(g0 / (R L) - 1)
//! ```
//!
//! with `T0 = 288.15 K`, `L = 0.0065 K/m`, `rho0 = 1.225 kg/m^3`, `R = 287.053 J/(kg K)`,
//! `g0 = 9.80665 m/s^2`; `h` geopotential altitude above mean sea level (the launcher's site
//! altitude plus the height above the track). Valid to 11 km.

const T0_K: f64 = 288.15;
const LAPSE_K_M: f64 = 0.0065;
const RHO0_KG_M3: f64 = 1.225;
const R_J_KG_K: f64 = 287.053;
const G0_M_S2: f64 = 9.80665;

/// The density exponent `g0 / (R L) - 1` (4.2559).
const DENSITY_EXPONENT: f64 = G0_M_S2 / (R_J_KG_K * LAPSE_K_M) - 1.0;

/// Air density at altitude `h_m` (clamped to the troposphere, 0-11 km).
///
/// `(T / T0)^n` as `exp(n ln_1p(-L h / T0))`: the same power to a few ulp (`ln_1p` keeps the
/// small `L h / T0` of a launch site exact), in about half of `powf`'s instructions; every
/// UAV aerodynamics evaluation takes one.
pub fn isa_density_kg_m3(h_m: f64) -> f64 {
    let h = h_m.clamp(0.0, 11_000.0);
    RHO0_KG_M3 * (DENSITY_EXPONENT * (-LAPSE_K_M * h / T0_K).ln_1p()).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xval_isa_density_table() {
        // ICAO standard atmosphere table: 1.2250 (0 m), 1.1117 (1000 m), 0.7364 (5000 m).
        for (h, rho) in [(0.0, 1.2250), (1000.0, 1.1117), (5000.0, 0.7364)] {
            assert!((isa_density_kg_m3(h) - rho).abs() < 5e-4, "{h} m: {}", isa_density_kg_m3(h));
        }
    }

    #[test]
    fn analytic_isa_density_is_the_power_law_to_rounding() {
        // The exp / ln_1p form against the power law as written, over the troposphere.
        for k in 0..=1100 {
            let h = 10.0 * k as f64;
            let power = RHO0_KG_M3 * (1.0 - LAPSE_K_M * h / T0_K).powf(DENSITY_EXPONENT);
            let rel = (isa_density_kg_m3(h) - power).abs() / power;
            assert!(rel < 4e-15, "{h} m: {rel:e}");
        }
    }
}

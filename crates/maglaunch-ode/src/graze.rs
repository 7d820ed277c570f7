//! Grazes: an event function that crosses zero and comes back inside one step, so that its
//! values at the step's ends show no sign change (a ground contact grazed by a long step).
//!
//! Over a step `[t0, t0 + h]`, `x = (t - t0) / h`, the event function is modelled by the cubic
//! Hermite polynomial through its values `g0, g1` and rates `r0, r1` (per unit of `x`, so
//! `h dg/dt`) at the ends:
//! ```text
//!   p(x) = g0 + r0 x + (3 (g1 - g0) - 2 r0 - r1) x^2 + (2 (g0 - g1) + r0 + r1) x^3
//! ```
//! A stationary point of `p` inside the step where `p` reaches zero, or comes within
//! [`NEAR`] of it relative to the smaller end value, is a suspected graze: the integrator
//! then evaluates the event function on its dense output there (and refines the extremum) to
//! decide. A confirmed graze holds two roots, one each way: a dip below zero falls before the
//! extremum and rises after it, a bump above zero the reverse. Each is located by Brent's
//! method as any crossing is, and the event's direction picks which it reports (`Either`: the
//! first).

/// A suspicion threshold: the cubic model's extremum within this share of the smaller end
/// value of zero (the model is only third order; the dense output decides).
const NEAR: f64 = 0.2;

/// Where inside the step (`x` in (0, 1)) the cubic model of `g` may graze zero, the ends
/// showing no crossing (both positive: a dip; both negative: a bump).
pub(crate) fn suspected((g0, g1): (f64, f64), (r0, r1): (f64, f64)) -> Option<f64> {
    let falling = g0 > 0.0 && g1 > 0.0;
    let rising = g0 < 0.0 && g1 < 0.0;
    if !(falling || rising) {
        return None;
    }
    let (b, a) = (3.0 * (g1 - g0) - 2.0 * r0 - r1, 2.0 * (g0 - g1) + r0 + r1);
    let p = |x: f64| g0 + x * (r0 + x * (b + x * a));
    let threshold = NEAR * g0.abs().min(g1.abs());
    // p'(x) = 3a x^2 + 2b x + r0 = 0.
    stationary_points(3.0 * a, 2.0 * b, r0)
        .into_iter()
        .flatten()
        .filter(|x| *x > 0.0 && *x < 1.0)
        .find(|&x| if falling { p(x) < threshold } else { p(x) > -threshold })
}

/// The real roots of `a x^2 + b x + c` (a linear one if `a` is zero).
fn stationary_points(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    if a == 0.0 {
        return [(b != 0.0).then(|| -c / b), None];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [None, None];
    }
    // The numerically stable pair.
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    [Some(q / a), (q != 0.0).then(|| c / q)]
}

/// Golden-section search for the extremum of `g` on `[a, b]` in the sense of a graze that is
/// `falling` (a minimum) or rising (a maximum), from a first guess: `(t, g(t))`.
pub(crate) fn extremum(
    mut g: impl FnMut(f64) -> f64,
    (mut a, mut b): (f64, f64),
    falling: bool,
) -> (f64, f64) {
    let sense = if falling { 1.0 } else { -1.0 };
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut f1, mut f2) = (sense * g(x1), sense * g(x2));
    for _ in 0..40 {
        if f1 < f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - ratio * (b - a);
            f1 = sense * g(x1);
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + ratio * (b - a);
            f2 = sense * g(x2);
        }
    }
    if f1 < f2 {
        (x1, sense * f1)
    } else {
        (x2, sense * f2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_a_parabola_dipping_below_zero_is_suspected_at_its_vertex() {
        // g = (x - 0.5)^2 - 0.01 on the step: ends 0.24, rates -1 and 1 (per unit x).
        let x = suspected((0.24, 0.24), (-1.0, 1.0)).unwrap();
        assert!((x - 0.5).abs() < 1e-12, "{x}");
        // The bump of -g likewise; a parabola staying well above zero is no suspect.
        assert!((suspected((-0.24, -0.24), (1.0, -1.0)).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(suspected((1.0, 1.0), (-0.1, 0.1)), None);
        // A crossing the ends already show is not a graze.
        assert_eq!(suspected((0.24, -0.1), (-1.0, 1.0)), None);
    }

    #[test]
    fn analytic_the_golden_section_finds_the_vertex() {
        let (t, g) = extremum(|t| (t - 0.3).powi(2) - 0.01, (0.0, 1.0), true);
        assert!((t - 0.3).abs() < 1e-7 && (g + 0.01).abs() < 1e-12, "{t} {g}");
    }
}

//! Brent's root finder (Brent 1973, *Algorithms for Minimization without Derivatives*, ch. 4;
//! the zeroin form used by SciPy's `brentq`). It keeps its bracket at every iteration, which
//! is what event location needs: the root it returns lies in the step where the sign changed.

/// Finds a root of `g` in `[a, b]`, given `g(a) = fa` and `g(b) = fb` of opposite signs (or one
/// of them zero), to an absolute tolerance `xtol` (plus 4 ulp relative).
pub(crate) fn brent(mut g: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64, xtol: f64) -> f64 {
    let (mut xpre, mut xcur, mut fpre, mut fcur) = (a, b, fa, fb);
    if fpre == 0.0 {
        return xpre;
    }
    if fcur == 0.0 {
        return xcur;
    }
    let (mut xblk, mut fblk, mut spre, mut scur) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..200 {
        if fpre * fcur < 0.0 {
            xblk = xpre;
            fblk = fpre;
            spre = xcur - xpre;
            scur = spre;
        }
        if fblk.abs() < fcur.abs() {
            xpre = xcur;
            xcur = xblk;
            xblk = xpre;
            fpre = fcur;
            fcur = fblk;
            fblk = fpre;
        }
        let delta = 0.5 * (xtol + 4.0 * f64::EPSILON * xcur.abs());
        let sbis = 0.5 * (xblk - xcur);
        if fcur == 0.0 || sbis.abs() < delta {
            return xcur;
        }
        if spre.abs() > delta && fcur.abs() < fpre.abs() {
            let stry = if xpre == xblk {
                -fcur * (xcur - xpre) / (fcur - fpre)
            } else {
                let dpre = (fpre - fcur) / (xpre - xcur);
                let dblk = (fblk - fcur) / (xblk - xcur);
                -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            };
            if 2.0 * stry.abs() < spre.abs().min(3.0 * sbis.abs() - delta) {
                spre = scur;
                scur = stry;
            } else {
                spre = sbis;
                scur = sbis;
            }
        } else {
            spre = sbis;
            scur = sbis;
        }
        xpre = xcur;
        fpre = fcur;
        xcur += if scur.abs() > delta { scur } else { delta.copysign(sbis) };
        fcur = g(xcur);
    }
    xcur
}

#[cfg(test)]
mod tests {
    use super::brent;

    #[test]
    fn analytic_brent_finds_cubic_root_to_tolerance() {
        let g = |x: f64| x * x * x - 2.0;
        let r = brent(g, 0.0, 2.0, g(0.0), g(2.0), 1e-14);
        assert!((r - 2f64.cbrt()).abs() < 1e-13, "{r}");
    }

    #[test]
    fn analytic_brent_stays_in_bracket_on_a_step_function() {
        let g = |x: f64| if x < 0.3 { -1.0 } else { 1.0 };
        let r = brent(g, 0.0, 1.0, -1.0, 1.0, 1e-12);
        assert!((r - 0.3).abs() < 1e-11, "{r}");
    }
}

//! Problems of an input: each at its field path, with its value and the allowed range, all
//! of them collected before any is reported. Sits at the bottom of the crate so that a
//! model's file can check its own scenario section (`models::registry`).

use std::fmt;

/// One invalid field.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub path: String,
    pub value: String,
    pub allowed: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: must be {}", self.path, self.value, self.allowed)
    }
}

/// All problems of one scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ValidationError {
    pub problems: Vec<Problem>,
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for p in &self.problems {
            writeln!(f, "  - {p}")?;
        }
        Ok(())
    }
}

/// The problems found so far, each at its field path: validation's collector. A model's own
/// section is checked under its name ([`under`](Self::under)), its paths relative to it.
#[derive(Debug, Default)]
pub struct Problems {
    problems: Vec<Problem>,
    prefix: String,
    /// Every check's `(path, allowed)`, passed or not, when recording: the ranges the
    /// scenario reference prints are the validator's own ([`recording`](Self::recording)).
    checked: Option<Vec<(String, String)>>,
}

impl Problems {
    /// A collector that also records every check it is given (see [`checked`](Self::checked)).
    pub fn recording() -> Self {
        Self { checked: Some(Vec::new()), ..Self::default() }
    }

    /// The `(path, allowed)` of every check made, in order (empty unless [`recording`]).
    ///
    /// [`recording`]: Self::recording
    pub fn checked(&self) -> &[(String, String)] {
        self.checked.as_deref().unwrap_or_default()
    }

    pub fn check(&mut self, path: &str, value: impl fmt::Display, ok: bool, allowed: &str) {
        if let Some(checked) = &mut self.checked {
            checked.push((format!("{}{path}", self.prefix), allowed.to_owned()));
        }
        if !ok {
            // Numbers in their shortest form: 1e300, not three hundred digits.
            let text = value.to_string();
            let value = match text.parse::<f64>() {
                Ok(v) if format!("{v:?}").len() < text.len() => format!("{v:?}"),
                _ => text,
            };
            let path = format!("{}{path}", self.prefix);
            self.problems.push(Problem { path, value, allowed: allowed.to_owned() });
        }
    }

    pub fn positive(&mut self, path: &str, v: f64) {
        self.check(path, v, v.is_finite() && v > 0.0, "finite and > 0");
    }

    pub fn non_negative(&mut self, path: &str, v: f64) {
        self.check(path, v, v.is_finite() && v >= 0.0, "finite and >= 0");
    }

    pub fn within(&mut self, path: &str, v: f64, lo: f64, hi: f64, allowed: &str) {
        self.check(path, v, v.is_finite() && (lo..=hi).contains(&v), allowed);
    }

    /// `0 <= v <= hi` (a physically meaningful bound, so that a typo of exponent is refused
    /// rather than run for hours as an extremely stiff system).
    pub fn up_to(&mut self, path: &str, v: f64, hi: f64, unit: &str) {
        self.within(path, v, 0.0, hi, &format!("finite and in [0, {hi:e}] {unit}"));
    }

    /// `0 < v <= hi`.
    pub fn positive_up_to(&mut self, path: &str, v: f64, hi: f64, unit: &str) {
        self.check(
            path,
            v,
            v.is_finite() && v > 0.0 && v <= hi,
            &format!("finite, > 0 and <= {hi:e} {unit}"),
        );
    }

    /// At most `max` entries in a list; how many of its entries to check one by one (none of
    /// an over-long list: one problem for it, not one per entry).
    pub fn count(&mut self, path: &str, n: usize, max: usize) -> usize {
        self.check(path, format!("{n} entries"), n <= max, &format!("at most {max} entries"));
        if n <= max {
            n
        } else {
            0
        }
    }

    /// Checks with `check` the section `name`: the paths it gives are under `name.`.
    pub fn under(&mut self, name: &str, check: impl FnOnce(&mut Self)) {
        let inner = format!("{}{name}.", self.prefix);
        let outer = std::mem::replace(&mut self.prefix, inner);
        check(self);
        self.prefix = outer;
    }

    pub fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// All problems found, or none.
    pub fn into_result(self) -> Result<(), ValidationError> {
        if self.problems.is_empty() {
            Ok(())
        } else {
            Err(ValidationError { problems: self.problems })
        }
    }
}

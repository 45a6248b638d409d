//! The checks that every plugin makes of its parameters, in one wording. Each names the
//! full key and the value it got; none lets a NaN or an infinity through unless it says so.

use std::fmt;

use crate::InputError;

/// A positive, finite number.
pub fn positive(key: &str, value: f64) -> Result<f64, InputError> {
    match value > 0.0 && value.is_finite() {
        true => Ok(value),
        false => Err(InputError::at(
            key,
            format!("must be positive and finite, got {value}"),
        )),
    }
}

/// A finite number ≥ 0.
pub fn non_negative(key: &str, value: f64) -> Result<f64, InputError> {
    match value >= 0.0 && value.is_finite() {
        true => Ok(value),
        false => Err(InputError::at(
            key,
            format!("must be finite and non-negative, got {value}"),
        )),
    }
}

/// A finite number.
pub fn finite(key: &str, value: f64) -> Result<f64, InputError> {
    match value.is_finite() {
        true => Ok(value),
        false => Err(InputError::at(key, format!("must be finite, got {value}"))),
    }
}

/// A count (or any ordered value) of at least `least`.
pub fn at_least<T: PartialOrd + fmt::Display>(
    key: &str,
    value: T,
    least: T,
) -> Result<T, InputError> {
    match value >= least {
        true => Ok(value),
        false => Err(InputError::at(
            key,
            format!("must be at least {least}, got {value}"),
        )),
    }
}

/// A number in `interval`.
pub fn within(key: &str, value: f64, interval: Interval) -> Result<f64, InputError> {
    match interval.contains(value) {
        true => Ok(value),
        false => Err(InputError::at(
            key,
            format!("must be in {interval}, got {value}"),
        )),
    }
}

/// An interval of the real line, each end open or closed; written as "(0, 1]".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub low: f64,
    pub high: f64,
    pub low_closed: bool,
    pub high_closed: bool,
}

impl Interval {
    /// [low, high]
    pub fn closed(low: f64, high: f64) -> Self {
        Self::new(low, true, high, true)
    }

    /// (low, high)
    pub fn open(low: f64, high: f64) -> Self {
        Self::new(low, false, high, false)
    }

    /// [low, high)
    pub fn closed_open(low: f64, high: f64) -> Self {
        Self::new(low, true, high, false)
    }

    /// (low, high]
    pub fn open_closed(low: f64, high: f64) -> Self {
        Self::new(low, false, high, true)
    }

    fn new(low: f64, low_closed: bool, high: f64, high_closed: bool) -> Self {
        Self {
            low,
            high,
            low_closed,
            high_closed,
        }
    }

    /// False for NaN.
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.low_closed {
            value >= self.low
        } else {
            value > self.low
        };
        let below = if self.high_closed {
            value <= self.high
        } else {
            value < self.high
        };
        above && below
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.low_closed { '[' } else { '(' };
        let close = if self.high_closed { ']' } else { ')' };
        write!(f, "{open}{}, {}{close}", self.low, self.high)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_refuses_nan_and_the_bound_it_excludes() {
        assert!(positive("k", 0.0).is_err() && positive("k", f64::INFINITY).is_err());
        assert!(positive("k", f64::NAN).is_err() && positive("k", 1e-300).is_ok());
        assert!(non_negative("k", 0.0).is_ok() && non_negative("k", -0.0).is_ok());
        assert!(non_negative("k", f64::NAN).is_err() && non_negative("k", -1e-300).is_err());
        assert!(finite("k", f64::NEG_INFINITY).is_err() && finite("k", -1.0).is_ok());
        assert!(at_least("k", 0, 1).is_err() && at_least("k", 1, 1).is_ok());
        let unit = Interval::open_closed(0.0, 1.0);
        assert!(!unit.contains(0.0) && unit.contains(1.0) && !unit.contains(f64::NAN));
        assert!(Interval::closed_open(0.0, 1.0).contains(0.0));
        assert!(!Interval::closed_open(0.0, 1.0).contains(1.0));
        assert!(
            !Interval::open(0.0, 1.0).contains(0.0) && Interval::closed(0.0, 1.0).contains(0.0)
        );
    }

    #[test]
    fn the_message_names_the_key_the_rule_and_the_value() {
        let e = within(
            "contact.nscd.relaxation",
            1.5,
            Interval::open_closed(0.0, 1.0),
        );
        let text = e.unwrap_err().to_string();
        assert!(text.contains("contact.nscd.relaxation"), "{text}");
        assert!(text.contains("must be in (0, 1], got 1.5"), "{text}");
        let text = positive("fluid.viscosity", -2.0).unwrap_err().to_string();
        assert!(
            text.contains("fluid.viscosity") && text.contains("got -2"),
            "{text}"
        );
    }
}

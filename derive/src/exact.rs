//! Exact coefficients: a rational number times an integer power of pi.

use num_rational::Ratio;
use num_traits::{CheckedMul, ToPrimitive, Zero};
use std::f64::consts::PI;
use std::fmt;

/// An exact coefficient $\frac{p}{q}\,\pi^{k}$ with $q > 0$ and $p/q$ in lowest terms.
///
/// Zero is always stored as $0/1 \cdot \pi^0$, so equal values compare equal.
///
/// ```
/// use fluttering_derive::Exact;
/// let two_over_pi = Exact::new(2, 1, -1).unwrap();
/// assert_eq!(two_over_pi.to_string(), "2/π");
/// assert_eq!(two_over_pi.to_f64(), std::f64::consts::FRAC_2_PI);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Exact {
    ratio: Ratio<i128>,
    pi_power: i32,
}

impl Exact {
    /// Zero.
    pub const ZERO: Exact = Exact {
        ratio: Ratio::new_raw(0, 1),
        pi_power: 0,
    };

    /// `num / den * pi^pi_power`; `None` when `den == 0`.
    pub fn new(num: i128, den: i128, pi_power: i32) -> Option<Exact> {
        if den == 0 {
            return None;
        }
        Some(Exact::from_ratio(Ratio::new(num, den), pi_power))
    }

    /// An exact rational (no factor of pi).
    pub fn rational(num: i128, den: i128) -> Option<Exact> {
        Exact::new(num, den, 0)
    }

    pub(crate) fn from_ratio(ratio: Ratio<i128>, pi_power: i32) -> Exact {
        if ratio.is_zero() {
            Exact::ZERO
        } else {
            Exact { ratio, pi_power }
        }
    }

    /// Numerator (carries the sign).
    pub fn num(&self) -> i128 {
        *self.ratio.numer()
    }

    /// Denominator (always positive).
    pub fn den(&self) -> i128 {
        *self.ratio.denom()
    }

    /// The power of pi.
    pub fn pi_power(&self) -> i32 {
        self.pi_power
    }

    /// Whether the value is zero.
    pub fn is_zero(&self) -> bool {
        self.ratio.is_zero()
    }

    /// Product of two exact values; `None` on `i128` overflow (not reachable within the
    /// truncation bounds of [`crate::Truncation`]).
    pub fn checked_mul(&self, other: &Exact) -> Option<Exact> {
        let ratio = self.ratio.checked_mul(&other.ratio)?;
        Some(Exact::from_ratio(ratio, self.pi_power + other.pi_power))
    }

    /// Sum of two exact values with the same power of pi (or where one is zero);
    /// `None` when the powers differ or on overflow.
    pub fn checked_add(&self, other: &Exact) -> Option<Exact> {
        if self.is_zero() {
            return Some(*other);
        }
        if other.is_zero() {
            return Some(*self);
        }
        if self.pi_power != other.pi_power {
            return None;
        }
        let ratio = num_traits::CheckedAdd::checked_add(&self.ratio, &other.ratio)?;
        Some(Exact::from_ratio(ratio, self.pi_power))
    }

    /// The nearest `f64` to the rational part, times `pi^pi_power` in `f64`.
    ///
    /// This is the one conversion used everywhere (emitted literals and run-time tables), so
    /// the generated constants and the run-time values are bit-identical. The power of pi is a
    /// plain product loop, not `powi`: `powi` may be constant-folded differently from its
    /// run-time library call, which would break that identity between profiles.
    pub fn to_f64(&self) -> f64 {
        let r = self.ratio.to_f64().unwrap_or(f64::NAN);
        let mut pi_k = 1.0;
        for _ in 0..self.pi_power.unsigned_abs() {
            pi_k *= PI;
        }
        if self.pi_power >= 0 {
            r * pi_k
        } else {
            r / pi_k
        }
    }

    /// Sign, numerator and denominator texts, with the power of pi written by `pi` and a
    /// denominator that carries pi passed through `wrap` (parentheses in plain text).
    fn parts(
        &self,
        pi: impl Fn(i32) -> String,
        wrap: impl Fn(String) -> String,
    ) -> (&'static str, String, String) {
        let sign = if self.num() < 0 { "-" } else { "" };
        let num = self.num().unsigned_abs();
        let den = self.den();
        let (top, bottom) = match self.pi_power {
            0 => (num.to_string(), den.to_string()),
            k if k > 0 => (
                if num == 1 {
                    pi(k)
                } else {
                    format!("{num}{}", pi(k))
                },
                den.to_string(),
            ),
            k => (
                num.to_string(),
                if den == 1 {
                    pi(-k)
                } else {
                    wrap(format!("{den}{}", pi(-k)))
                },
            ),
        };
        (sign, top, bottom)
    }

    /// LaTeX form, e.g. `\frac{2}{3\pi}` or `-\frac{8}{105\pi^{3}}`.
    pub fn to_latex(&self) -> String {
        if self.is_zero() {
            return "0".to_string();
        }
        let pi = |k: i32| {
            if k == 1 {
                "\\pi".to_string()
            } else {
                format!("\\pi^{{{k}}}")
            }
        };
        let (sign, top, bottom) = self.parts(pi, |d| d);
        if bottom == "1" {
            format!("{sign}{top}")
        } else {
            format!("{sign}\\frac{{{top}}}{{{bottom}}}")
        }
    }
}

impl fmt::Display for Exact {
    /// Plain text form, e.g. `2/(3π)`, `-8/(105π^3)`, `π^4/4`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        let pi = |k: i32| {
            if k == 1 {
                "π".to_string()
            } else {
                format!("π^{k}")
            }
        };
        let (sign, top, bottom) = self.parts(pi, |d| format!("({d})"));
        if bottom == "1" {
            write!(f, "{sign}{top}")
        } else {
            write!(f, "{sign}{top}/{bottom}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lowest_terms_and_zero() {
        let a = Exact::new(4, -6, -1).unwrap();
        assert_eq!((a.num(), a.den(), a.pi_power()), (-2, 3, -1));
        assert_eq!(Exact::new(0, 5, 3).unwrap(), Exact::ZERO);
        assert!(Exact::new(1, 0, 0).is_none());
    }

    #[test]
    fn formatting() {
        assert_eq!(Exact::new(2, 3, -1).unwrap().to_string(), "2/(3π)");
        assert_eq!(Exact::new(1, 4, 4).unwrap().to_string(), "π^4/4");
        assert_eq!(
            Exact::new(-8, 105, -3).unwrap().to_latex(),
            "-\\frac{8}{105\\pi^{3}}"
        );
        assert_eq!(Exact::new(2, 1, -1).unwrap().to_latex(), "\\frac{2}{\\pi}");
        assert_eq!(
            Exact::new(9, 4, 2).unwrap().to_latex(),
            "\\frac{9\\pi^{2}}{4}"
        );
    }

    #[test]
    fn arithmetic() {
        let a = Exact::new(1, 3, -1).unwrap();
        let b = Exact::new(1, 5, -1).unwrap();
        assert_eq!(a.checked_add(&b).unwrap(), Exact::new(8, 15, -1).unwrap());
        assert_eq!(a.checked_mul(&b).unwrap(), Exact::new(1, 15, -2).unwrap());
        assert!(a.checked_add(&Exact::new(1, 1, 0).unwrap()).is_none());
        let pi4 = Exact::new(1, 4, 4).unwrap().to_f64();
        assert!((pi4 - PI.powi(4) / 4.0).abs() <= 4.0 * f64::EPSILON * pi4);
    }
}

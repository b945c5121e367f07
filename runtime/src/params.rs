//! Validated parameters: checked once at the edge, then carried as typed values.

use crate::Error;

/// A strictly positive, finite number, validated under a parameter name.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::parameter(name, value, "finite and > 0"))
    }
}

/// The chamber and mass-ratio parameters the matrices depend on: $\lambda$ (structure-to-fluid
/// mass ratio) and $L_y$ (chamber height over sheet length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chamber {
    lambda: f64,
    ly: f64,
}

impl Chamber {
    /// `lambda > 0` and `ly > 0`, both finite.
    pub fn new(lambda: f64, ly: f64) -> Result<Chamber, Error> {
        Ok(Chamber {
            lambda: positive("lambda", lambda)?,
            ly: positive("L_y", ly)?,
        })
    }

    /// $\lambda = \rho_{sh} h / (\rho_\ell L)$.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// $L_y$, the chamber height in sheet lengths.
    pub fn ly(&self) -> f64 {
        self.ly
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_each_bad_value_by_name() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = Chamber::new(bad, 2.0).unwrap_err();
            assert!(e.to_string().starts_with("lambda = "), "{e}");
            let e = Chamber::new(1.0, bad).unwrap_err();
            assert!(e.to_string().starts_with("L_y = "), "{e}");
        }
        assert!(Chamber::new(1e-12, 1e6).is_ok());
    }
}

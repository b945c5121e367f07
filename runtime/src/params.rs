//! Validated parameters: checked once at the edge, then carried as typed values.

use crate::Error;
use std::f64::consts::PI;

/// $v_{du}^{cr} = \frac{2(3+\pi^2)}{\pi\sqrt{3(15+2\pi^2)}}\Delta^{1/2}$, where the asymmetric
/// static branch ends (sec. recap-static; claim STA-3). It lives with the parameters because it
/// is the unit of the initial volume ratio `v0_ratio` of both models; the small-amplitude
/// statics re-export it.
pub fn v_critical(delta: f64) -> f64 {
    let v = 2.0 * (3.0 + PI * PI) / (PI * (3.0 * (15.0 + 2.0 * PI * PI)).sqrt()) * delta.sqrt();
    crate::closed_form::claimed(crate::closed_form::ids::V_CRITICAL, v)
}

/// A strictly positive, finite number, validated under a parameter name.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::out_of_range(name, value, "finite and > 0"))
    }
}

/// A typed error naming `name` unless the resolution `v` is in `lo..=hi`.
pub(crate) fn within(name: &'static str, v: usize, lo: usize, hi: usize) -> Result<(), Error> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::out_of_range(
            name,
            v as f64,
            format!("in {lo}..={hi}"),
        ))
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

/// The base state of the linearization.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum About {
    /// The first buckling mode $A^0 = (2\sqrt\Delta/\pi)e_1$, $F^0 = \pi^2$ (stable: report $\omega$).
    First,
    /// The second buckling mode $A^0 = (\sqrt\Delta/\pi)e_2$, $F^0 = 4\pi^2$ (unstable: report $\sigma$).
    Second,
}

impl About {
    /// The mode number $j$ of the base state.
    pub fn mode(self) -> usize {
        match self {
            About::First => 1,
            About::Second => 2,
        }
    }

    /// $F^0 = \pi^2 j^2$.
    pub fn fx(self) -> f64 {
        let j = self.mode() as f64;
        crate::closed_form::claimed(crate::closed_form::ids::BUCKLING_LOAD, PI * PI * j * j)
    }

    /// The point where eigenfunctions are normalized: $\hat y(1/2) = 1$ about the second
    /// mode, $\hat y(1/4) = 1$ about the first (figures eigenfunctions-2nd-mode, sigma-1st-mode).
    pub fn normalization_point(self) -> f64 {
        match self {
            About::First => 0.25,
            About::Second => 0.5,
        }
    }
}

/// Above this excess length the small-amplitude model is outside its range (results carry a
/// warning).
pub const SMALL_AMPLITUDE_DELTA_LIMIT: f64 = 0.1;

/// The normalized excess length $\Delta = 1 - L_x$, in $(0, 1)$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excess(f64);

impl Excess {
    /// `0 < delta < 1`.
    pub fn new(delta: f64) -> Result<Excess, Error> {
        if delta.is_finite() && delta > 0.0 && delta < 1.0 {
            Ok(Excess(delta))
        } else {
            Err(Error::out_of_range("Delta", delta, "in (0, 1)"))
        }
    }

    /// $\Delta$.
    pub fn get(&self) -> f64 {
        self.0
    }

    /// A warning when $\Delta$ exceeds [`SMALL_AMPLITUDE_DELTA_LIMIT`].
    pub fn warning(&self) -> Option<String> {
        (self.0 > SMALL_AMPLITUDE_DELTA_LIMIT).then(|| {
            format!(
                "Delta = {} is above {SMALL_AMPLITUDE_DELTA_LIMIT}: the small-amplitude model is outside its range",
                self.0
            )
        })
    }
}

/// The initial volume difference $v_{du}(0)$, in $[0, \sqrt{2\Delta/3})$ (the hinged sheet's
/// largest enclosed volume).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialVolume {
    delta: Excess,
    v0: f64,
}

impl InitialVolume {
    /// $v_{du}(0)$ itself.
    pub fn new(delta: Excess, v0: f64) -> Result<InitialVolume, Error> {
        let limit = (2.0 * delta.get() / 3.0).sqrt();
        if v0.is_finite() && (0.0..limit).contains(&v0) {
            Ok(InitialVolume { delta, v0 })
        } else {
            Err(Error::out_of_range(
                "v_du(0)",
                v0,
                format!("in [0, sqrt(2 Delta/3)) = [0, {limit})"),
            ))
        }
    }

    /// $v_{du}(0) = r\,v_{du}^{cr}$, with $0 \le r < \sqrt{2\Delta/3}/v_{du}^{cr} = 1.0174$.
    pub fn from_ratio(delta: Excess, ratio: f64) -> Result<InitialVolume, Error> {
        let vcr = v_critical(delta.get());
        let limit = (2.0 * delta.get() / 3.0).sqrt() / vcr;
        if ratio.is_finite() && (0.0..limit).contains(&ratio) {
            InitialVolume::new(delta, ratio * vcr)
        } else {
            Err(Error::out_of_range(
                "v0_ratio",
                ratio,
                format!("in [0, sqrt(2 Delta/3)/v_du^cr) = [0, {limit})"),
            ))
        }
    }

    /// $v_{du}(0)$.
    pub fn get(&self) -> f64 {
        self.v0
    }

    /// The excess length it was validated against.
    pub fn delta(&self) -> Excess {
        self.delta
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

    #[test]
    fn excess_and_volume_ranges() {
        for bad in [0.0, 1.0, -0.1, f64::NAN] {
            assert!(Excess::new(bad)
                .unwrap_err()
                .to_string()
                .starts_with("Delta = "));
        }
        let d = Excess::new(0.01).unwrap();
        assert!(d.warning().is_none());
        assert!(Excess::new(0.2).unwrap().warning().is_some());
        let limit = (2.0f64 * 0.01 / 3.0).sqrt();
        assert!(InitialVolume::new(d, limit).is_err());
        assert!(InitialVolume::new(d, -1e-300).is_err());
        assert!(InitialVolume::new(d, 0.0).is_ok());
        let r_max = limit / v_critical(0.01);
        assert!((r_max - 1.0174).abs() < 1e-4);
        assert!(InitialVolume::from_ratio(d, r_max).is_err());
        assert!(InitialVolume::from_ratio(d, 1.0).is_ok());
    }
}

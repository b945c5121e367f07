//! SI units (sec. discussion): from a physical chamber and sheet to the nondimensional
//! parameters, and results back to SI.
//!
//! $B = Eh^3/(12(1-\nu^2))$ (per unit width), $t_\star = L^2(\rho_{sh}h/B)^{1/2}$,
//! $\lambda = \rho_{sh}h/(\rho_\ell L)$, $\Delta = (L - L_x)/L$, $L_y = \tilde L_y/L$;
//! times scale by $t_\star$, pressures by $B/L^3$, volumes by $L^2 W$.
//!
//! ```
//! let s = fluttering_runtime::units::pet_in_water().scales()?;
//! assert!((s.bending_modulus - 9.16e-5).abs() < 1e-7); // the paper's B ~ 9e-5 J
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::closed_form::{claimed, ids};
use crate::params::positive;
use crate::Error;
use std::f64::consts::PI;

/// A physical configuration, SI units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Physical {
    /// Sheet length $L$ (m).
    pub sheet_length: f64,
    /// Chamber length $L_x$ (m) (< L).
    pub chamber_length: f64,
    /// Chamber height $\tilde L_y$ (m).
    pub chamber_height: f64,
    /// Chamber width $W$ (m).
    pub chamber_width: f64,
    /// Sheet thickness $h$ (m).
    pub thickness: f64,
    /// Young's modulus $E$ (Pa).
    pub youngs_modulus: f64,
    /// Poisson ratio $\nu$ in $[0, 1/2]$.
    pub poisson_ratio: f64,
    /// Sheet density $\rho_{sh}$ (kg/m^3).
    pub sheet_density: f64,
    /// Fluid density $\rho_\ell$ (kg/m^3).
    pub fluid_density: f64,
}

/// The derived scales and nondimensional parameters.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Scales {
    /// $B$ (J) (N m, per unit width).
    pub bending_modulus: f64,
    /// $t_\star$ (s).
    pub t_star: f64,
    /// $\lambda$.
    pub lambda: f64,
    /// $L_y$.
    pub ly: f64,
    /// $\Delta$.
    pub delta: f64,
    /// $B/L^3$ (Pa): the pressure scale.
    pub pressure: f64,
    /// $L^2 W$ (m^3): the volume scale.
    pub volume: f64,
    /// $L/t_\star$ (m/s): the velocity scale.
    pub velocity: f64,
}

impl Physical {
    /// Validate every field and derive the scales.
    pub fn scales(&self) -> Result<Scales, Error> {
        let l = positive("sheet_length", self.sheet_length)?;
        let lx = positive("chamber_length", self.chamber_length)?;
        let ly = positive("chamber_height", self.chamber_height)?;
        let w = positive("chamber_width", self.chamber_width)?;
        let h = positive("thickness", self.thickness)?;
        let e = positive("youngs_modulus", self.youngs_modulus)?;
        let rs = positive("sheet_density", self.sheet_density)?;
        let rl = positive("fluid_density", self.fluid_density)?;
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && (0.0..=0.5).contains(&nu)) {
            return Err(Error::out_of_range("poisson_ratio", nu, "in [0, 0.5]"));
        }
        if lx >= l {
            return Err(Error::out_of_range(
                "chamber_length",
                lx,
                format!("< sheet_length = {l} (the sheet must be longer than the chamber)"),
            ));
        }
        let b = e * h.powi(3) / (12.0 * (1.0 - nu * nu));
        let t_star = l * l * (rs * h / b).sqrt();
        let scales = Scales {
            bending_modulus: b,
            t_star,
            lambda: rs * h / (rl * l),
            ly: ly / l,
            delta: (l - lx) / l,
            pressure: b / l.powi(3),
            volume: l * l * w,
            velocity: l / t_star,
        };
        let all = [
            scales.bending_modulus,
            scales.t_star,
            scales.lambda,
            scales.ly,
            scales.delta,
            scales.pressure,
            scales.volume,
            scales.velocity,
        ];
        if all.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(Error::NonFinite {
                what: "SI scales",
                quantity:
                    "derived scale (B, t_star, lambda, ...): the inputs over- or underflow f64",
                t: None,
            });
        }
        Ok(scales)
    }

    /// $\tilde\sigma = \frac{\sqrt3\pi^2}{\sqrt{1 + \frac{8}{\pi^2}\frac{\rho_\ell\tilde L_y}{\rho_{sh}h}}}
    /// \left(\frac{B}{\rho_{sh}hL^4}\right)^{1/2}$ (1/s) (eq. exp-sigma-tp-1).
    pub fn growth_rate_si(&self) -> Result<f64, Error> {
        let s = self.scales()?;
        let ratio =
            self.fluid_density * self.chamber_height / (self.sheet_density * self.thickness);
        let sigma = 3f64.sqrt() * PI * PI / (1.0 + 8.0 / (PI * PI) * ratio).sqrt()
            * (s.bending_modulus
                / (self.sheet_density * self.thickness * self.sheet_length.powi(4)))
            .sqrt();
        Ok(claimed(ids::SIGMA_SI, sigma))
    }

    /// $\tilde\omega = \frac{2\sqrt3\pi^2}{\sqrt{1 + \frac{128}{9\pi^3}\tanh(\frac{\pi\tilde L_y}{2L})\frac{\rho_\ell L}{\rho_{sh}h}}}
    /// \left(\frac{B}{\rho_{sh}hL^4}\right)^{1/2}$ (1/s) (eq. dimensional-omega).
    pub fn frequency_si(&self) -> Result<f64, Error> {
        let s = self.scales()?;
        let th = (PI * self.chamber_height / (2.0 * self.sheet_length)).tanh();
        let ratio = self.fluid_density * self.sheet_length / (self.sheet_density * self.thickness);
        let omega = 2.0 * 3f64.sqrt() * PI * PI
            / (1.0 + 128.0 / (9.0 * PI.powi(3)) * th * ratio).sqrt()
            * (s.bending_modulus
                / (self.sheet_density * self.thickness * self.sheet_length.powi(4)))
            .sqrt();
        Ok(claimed(ids::OMEGA_SI, omega))
    }

    /// $\tilde v_{du}^{cr} = \frac{2(3+\pi^2)}{\pi\sqrt{3(15+2\pi^2)}}\tilde\Delta^{1/2}L^{3/2}W$ (m^3)
    /// (sec. discussion).
    pub fn v_critical_si(&self) -> f64 {
        let dt = self.sheet_length - self.chamber_length;
        let v = crate::params::v_critical(1.0)
            * dt.sqrt()
            * self.sheet_length.powf(1.5)
            * self.chamber_width;
        claimed(ids::VCR_SI, v)
    }

    /// The first-mode volume difference $\frac{8}{\pi^2}\tilde\Delta^{1/2}L^{3/2}W$ (m^3)
    /// (sec. discussion).
    pub fn first_mode_volume_si(&self) -> f64 {
        let dt = self.sheet_length - self.chamber_length;
        let v = 8.0 / (PI * PI) * dt.sqrt() * self.sheet_length.powf(1.5) * self.chamber_width;
        claimed(ids::FIRST_MODE_VOLUME_SI, v)
    }
}

/// $\tilde\sigma\tilde t_p \simeq \ln\left(\frac{\pi\sqrt{3(15+2\pi^2)}}{3+\pi^2}\frac{\tilde v_{du}^{cr}}{\tilde v_{du}(0)}\right)$
/// (eq. exp-sigma-tp-2), for the ratio $\tilde v_{du}(0)/\tilde v_{du}^{cr}$.
pub fn peak_time_law_si(v0_ratio: f64) -> f64 {
    (PI * (3.0 * (15.0 + 2.0 * PI * PI)).sqrt() / (3.0 + PI * PI) / v0_ratio).ln()
}

/// The Reynolds number as the paper estimates it: $Re \sim \rho_\ell\bar v L/\mu$ with
/// $\bar v \sim (\lambda\Delta/L_y)^{1/2}(L/t_\star)$ (sec. discussion).
pub fn reynolds(p: &Physical, s: &Scales, viscosity: f64) -> Result<f64, Error> {
    let mu = positive("viscosity", viscosity)?;
    let v = (s.lambda * s.delta / s.ly).sqrt() * s.velocity;
    Ok(p.fluid_density * v * p.sheet_length / mu)
}

/// The paper's PET-in-water example (sec. discussion).
pub fn pet_in_water() -> Physical {
    Physical {
        sheet_length: 5.5e-3,
        chamber_length: 5e-3,
        chamber_height: 5e-3,
        chamber_width: 5e-3,
        thickness: 1e-4,
        youngs_modulus: 1e9,
        poisson_ratio: 0.3,
        sheet_density: 1500.0,
        fluid_density: 1000.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_closed_forms_equal_the_nondimensional_ones() {
        let p = pet_in_water();
        let s = p.scales().unwrap();
        let sigma = crate::small::stability::growth_rate_n2(s.lambda, s.ly) / s.t_star;
        assert!((p.growth_rate_si().unwrap() - sigma).abs() < 1e-12 * sigma);
        let omega = crate::small::stability::frequency_n2(s.lambda, s.ly) / s.t_star;
        assert!((p.frequency_si().unwrap() - omega).abs() < 1e-12 * omega);
        let vcr = crate::small::statics::v_critical(s.delta) * s.volume;
        assert!((p.v_critical_si() - vcr).abs() < 1e-12 * vcr);
    }

    #[test]
    fn bad_physical_input_names_the_field() {
        let mut p = pet_in_water();
        p.chamber_length = 6e-3;
        assert!(p
            .scales()
            .unwrap_err()
            .to_string()
            .starts_with("chamber_length"));
        let mut p = pet_in_water();
        p.poisson_ratio = 0.7;
        assert!(p
            .scales()
            .unwrap_err()
            .to_string()
            .starts_with("poisson_ratio"));
    }
}

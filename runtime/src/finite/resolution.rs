//! The resolution of the finite-Δ model: one set of names for every solver (Rayleigh–Ritz,
//! strong form, nonlinear stepper) and for the CLI flags `--modes`, `--panels`, `--grid`.

use crate::params::within;
use crate::Error;

/// How finely a finite-Δ solve resolves the sheet and the fluid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Resolution {
    /// Cosine modes $k = 0..N_b - 1$ of $\theta$ (the Galerkin basis).
    pub modes: usize,
    /// Fluid panels $n$ of the boundary-integral operator ($n - 1$ graded nodes).
    pub panels: usize,
    /// Chebyshev degree of the sheet: of the static base state for the stability solves, of the
    /// sheet's grid for the nonlinear stepper.
    pub grid: usize,
}

impl Resolution {
    /// The stability solves' default: 32 modes, 160 panels, degree 64 (Rayleigh–Ritz and the
    /// strong form agree there to 2e-11..5e-9, `docs/method/finite-amplitude.md#resolution`).
    pub const STABILITY: Resolution = Resolution {
        modes: 32,
        panels: 160,
        grid: 64,
    };

    /// The nonlinear stepper's default: 12 modes, 64 panels, degree 64.
    pub const DYNAMICS: Resolution = Resolution {
        modes: 12,
        panels: 64,
        grid: 64,
    };

    /// 8 modes, 48 panels, degree 48: the claims registry's and the figures' nonlinear runs.
    /// Measured at Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr: sigma t_p within 8e-6 (lambda =
    /// 100) and 2.3e-4 (lambda = 0.1) of [`Resolution::DYNAMICS`] (which is within 1e-6 and 4e-5
    /// of 16 modes); 0.2 to 0.6 s per run to t_p for lambda in [1e-3, 1e3].
    pub const COARSE: Resolution = Resolution {
        modes: 8,
        panels: 48,
        grid: 48,
    };

    /// For a stability solve: a typed error unless `modes` is in 4..=128, `panels` in
    /// max(16, 4 modes)..=2048 (the dense BIE is O(n^2) in memory; below 4 panels per mode the
    /// discrete added mass loses definiteness, `docs/method/finite-amplitude.md#pitfalls`, item 6) and `grid` in 8..=256.
    pub fn check_stability(self) -> Result<Resolution, Error> {
        within("modes", self.modes, 4, 128)?;
        within("fluid panels", self.panels, 16.max(4 * self.modes), 2048)?;
        within("grid degree", self.grid, 8, 256)?;
        Ok(self)
    }

    /// For the nonlinear stepper: a typed error unless `modes` is in 4..=48, `panels` in
    /// max(16, 4 modes)..=512 and `grid` in max(16, 2 modes)..=256.
    pub fn check_dynamics(self) -> Result<Resolution, Error> {
        within("modes", self.modes, 4, 48)?;
        within("fluid panels", self.panels, 16.max(4 * self.modes), 512)?;
        within("grid degree", self.grid, 16.max(2 * self.modes), 256)?;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_pass_and_bounds_are_typed_errors() {
        for r in [Resolution::STABILITY, Resolution::COARSE] {
            assert_eq!(r.check_stability(), Ok(r));
        }
        for r in [Resolution::DYNAMICS, Resolution::COARSE] {
            assert_eq!(r.check_dynamics(), Ok(r));
        }
        let e = Resolution {
            panels: 20,
            ..Resolution::STABILITY
        }
        .check_stability();
        assert!(matches!(
            e,
            Err(Error::OutOfRange {
                name: "fluid panels",
                ..
            })
        ));
        let e = Resolution {
            modes: 64,
            ..Resolution::DYNAMICS
        }
        .check_dynamics();
        assert!(matches!(e, Err(Error::OutOfRange { name: "modes", value, .. }) if value == 64.0));
    }
}

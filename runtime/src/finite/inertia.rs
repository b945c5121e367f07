//! The inertia of the finite-Δ model, $M_s + M_f/\lambda$, in units that cannot overflow, and
//! the symmetric pencil it makes with the bending stiffness (used by the Rayleigh–Ritz
//! stability, the strong form and the nonlinear stepper's linearized spectrum).

use crate::linalg::symmetric_pencil;
use crate::Error;
use nalgebra::{DMatrix, DVector};

/// The inertia $M_s + M_f/\lambda$ in units of $1/s$, $s = \min(1, \lambda)$: the factors `sheet`
/// $= s$ of $M_s$ and `fluid` $= s/\lambda$ of $M_f$, both at most 1. The scaled inertia is $O(1)$
/// for every $\lambda > 0$, so $M_f/\lambda$ cannot overflow, and eigenvalues of order $\lambda$
/// come out as $O(1)$ multiples of $s$ (measured unscaled: the rate was 0 at $\lambda = 10^{-200}$,
/// NaN at $10^{-300}$, and the nonlinear step inf at subnormal $\lambda$). Every finite-Delta solve
/// with the fluid's inertia uses it: [`Pencil`], the strong form, the nonlinear KKT system.
#[derive(Clone, Copy, Debug)]
pub(crate) struct InertiaScale {
    /// $s$.
    pub sheet: f64,
    /// $s/\lambda$.
    pub fluid: f64,
}

impl InertiaScale {
    pub fn new(lambda: f64) -> InertiaScale {
        let sheet = lambda.min(1.0);
        InertiaScale {
            sheet,
            fluid: sheet / lambda,
        }
    }

    /// $\sqrt{|\mu|} = \sqrt{|\nu|}\sqrt s$ for an eigenvalue $\nu = \mu/s$ (no underflow of
    /// $\nu s$).
    pub fn rate(self, nu: f64) -> f64 {
        nu.abs().sqrt() * self.sheet.sqrt()
    }
}

/// The symmetric pencil $K c = \mu\,(M_s + M_f/\lambda)\,c$ (mass positive definite), solved as
/// $K c = \nu\,(sM_s + (s/\lambda)M_f)\,c$, $\mu = s\nu$ ([`InertiaScale`]) by
/// [`symmetric_pencil`].
pub(crate) struct Pencil {
    /// $\nu$, ascending.
    pub nu: DVector<f64>,
    /// The units of the mass.
    pub scale: InertiaScale,
    /// The eigenvectors $c$, orthonormal in the scaled mass, one column per $\nu$.
    pub vectors: DMatrix<f64>,
}

impl Pencil {
    pub fn new(
        k: &DMatrix<f64>,
        ms: &DMatrix<f64>,
        mf: &DMatrix<f64>,
        lambda: f64,
        what: &'static str,
    ) -> Result<Pencil, Error> {
        let scale = InertiaScale::new(lambda);
        let mass = ms * scale.sheet + mf * scale.fluid;
        let eig = symmetric_pencil(k, &mass, what)?;
        Ok(Pencil {
            nu: eig.values,
            scale,
            vectors: eig.vectors,
        })
    }
}

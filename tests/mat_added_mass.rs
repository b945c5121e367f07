//! Claim MAT-2 for the added mass: with the minimizing coefficients of eq. am-sol, the fluid
//! kinetic energy of the modal potentials (eq. phi-exp), integrated over both halves of the
//! chamber by 2-D quadrature, equals $\dot A^T (T - \frac14 I)\dot A$ from the assembled T.

use fluttering_runtime::small::fields::{Flow, Side};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::{Chamber, Coefficients, Truncation};

/// Relative tolerance: the quadrature is run at 1e-13 of the energy scale; 1e-10 leaves room
/// for the summation of the pieces.
const REL_TOL: f64 = 1e-10;

/// $\frac{1}{2\lambda}\sum_{i=u,d}\iint |\nabla\phi_i|^2$ by nested double-exponential
/// quadrature: x split into one piece per fluid mode (the integrand's fastest oscillation has
/// M cycles), y over each half as a whole (the rule clusters nodes at the sheet, where the
/// high modes' boundary layer sits). Returns the energy and the summed error estimates.
fn fluid_energy_by_quadrature(
    flow: &Flow,
    m: usize,
    lambda: f64,
    ly: f64,
    scale: f64,
) -> (f64, f64) {
    let pieces = m.max(1);
    let target = 1e-13 * scale;
    let err = std::cell::Cell::new(0.0);
    let inner = |y: f64, side: Side| -> f64 {
        let mut sum = 0.0;
        for p in 0..pieces {
            let (a, b) = (p as f64 / pieces as f64, (p + 1) as f64 / pieces as f64);
            let out = quadrature::double_exponential::integrate(
                |x| {
                    let [u, v] = flow.velocity(x, y, side);
                    u * u + v * v
                },
                a,
                b,
                target / (ly * pieces as f64),
            );
            assert!(out.integral.is_finite());
            sum += out.integral;
            err.set(err.get() + out.error_estimate);
        }
        sum
    };
    let mut total = 0.0;
    for (side, a, b) in [(Side::Lower, -ly / 2.0, 0.0), (Side::Upper, 0.0, ly / 2.0)] {
        let out = quadrature::double_exponential::integrate(|y| inner(y, side), a, b, target);
        assert!(out.integral.is_finite());
        assert!(
            out.error_estimate <= 10.0 * target,
            "outer error {:e}",
            out.error_estimate
        );
        total += out.integral;
    }
    (total / (2.0 * lambda), err.get())
}

#[test]
fn fluid_kinetic_energy_equals_the_added_mass_quadratic_form() {
    let cases = [
        (2, 0.1, 2.0),
        (3, 1.0, 0.5),
        (8, 10.0, 5.0),
        (8, 0.01, 2.0),
        (12, 0.5, 1.0),
    ];
    for (n, lambda, ly) in cases {
        let tr = Truncation::new(n).unwrap();
        let coefficients = Coefficients::new(tr);
        let matrices = ModalMatrices::new(tr, Chamber::new(lambda, ly).unwrap());
        let velocities: Vec<Vec<f64>> = vec![
            (0..n).map(|i| if i == 0 { 1.0 } else { 0.0 }).collect(),
            (0..n).map(|i| if i == 1 { 1.0 } else { 0.0 }).collect(),
            (0..n)
                .map(|i| (1.0 + i as f64).recip() * if i % 3 == 1 { -1.0 } else { 1.0 })
                .collect(),
        ];
        for adot in velocities {
            let a = fluttering_runtime::nalgebra::DVector::from_column_slice(&adot);
            let sheet = 0.25 * a.dot(&a);
            let modal = (a.transpose() * matrices.t() * &a)[(0, 0)] - sheet;
            let flow = Flow::new(&coefficients, ly, &adot);
            let (quad, _) = fluid_energy_by_quadrature(
                &flow,
                tr.fluid_modes(),
                lambda,
                ly,
                modal.abs().max(1e-300),
            );
            let rel = (quad - modal).abs() / modal.abs();
            assert!(
                rel <= REL_TOL,
                "N={n} lambda={lambda} L_y={ly}: quadrature {quad:e}, modal {modal:e}, rel {rel:e}"
            );
        }
    }
}

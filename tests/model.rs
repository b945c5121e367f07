//! The small-amplitude model against independent routes: properties over random valid
//! parameters (proptest), eigenvalues against a perturbation grown by the ODE, the integrator
//! against `ode_solvers`' Dop853, fields against the kinematic condition and Bernoulli.

use fluttering_runtime::integrator::System;
use fluttering_runtime::nalgebra::DVector;
use fluttering_runtime::small::dynamics::{simulate, ModalSystem, Options, Until};
use fluttering_runtime::small::fields::{mean_pressure_difference, Flow, Side};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::small::stability::{About, Spectrum};
use fluttering_runtime::small::statics::{v_critical, Branch, StaticState};
use fluttering_runtime::{Chamber, Coefficients, Excess, InitialVolume, Truncation};
use proptest::prelude::*;
use std::f64::consts::PI;

fn matrices(n: usize, lambda: f64, ly: f64) -> ModalMatrices {
    ModalMatrices::new(
        Truncation::new(n).unwrap(),
        Chamber::new(lambda, ly).unwrap(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn mass_matrix_is_spd_and_eigenpairs_are_accurate(
        n in 2usize..24,
        log_lambda in -4.0f64..4.0,
        ly in 0.2f64..8.0,
    ) {
        let lambda = 10f64.powf(log_lambda);
        let m = matrices(n, lambda, ly);
        let t = m.t();
        prop_assert!(t.clone().cholesky().is_some());
        prop_assert!(t.clone().symmetric_eigen().eigenvalues.min() > 0.0);
        let kmax = m.v()[n - 1];
        for about in [About::First, About::Second] {
            let s = Spectrum::new(&m, about, Excess::new(0.01).unwrap()).unwrap();
            prop_assert_eq!(s.modes().len(), n - 1);
            let a0 = about.base_amplitudes(n, 0.01);
            let xs: Vec<DVector<f64>> = s.modes().iter().map(|e| DVector::from_column_slice(&e.amplitudes)).collect();
            for (e, x) in s.modes().iter().zip(&xs) {
                prop_assert!(e.mu.is_finite() && e.sigma.re.is_finite() && e.sigma.im.is_finite());
                let mut r = -(t * x) * e.mu;
                for i in 0..n {
                    r[i] += (m.v()[i] - about.fx() * m.c()[i]) * x[i] - m.c()[i] * a0[i] * e.fx_bar;
                }
                prop_assert!(r.amax() <= 1e-10 * kmax * x.amax(), "residual {:e}", r.amax());
            }
            // T-orthogonality of distinct eigenvectors.
            for i in 0..xs.len() {
                for j in 0..i {
                    let tij = xs[i].dot(&(t * &xs[j]));
                    let scale = (xs[i].dot(&(t * &xs[i])) * xs[j].dot(&(t * &xs[j]))).sqrt();
                    prop_assert!(tij.abs() <= 1e-9 * scale, "T-orthogonality {:e}", tij / scale);
                }
            }
        }
    }

    #[test]
    fn static_projections_satisfy_the_constraint(
        n in 2usize..16,
        log_delta in -4.0f64..-1.0,
        // Valid volumes only: the limit is sqrt(2 Delta/3)/v_cr = 1.0173716677... of v_cr.
        ratio in 0.0f64..1.01737,
    ) {
        let delta = 10f64.powf(log_delta);
        let v = InitialVolume::from_ratio(Excess::new(delta).unwrap(), ratio).unwrap();
        let s = StaticState::solve(v).unwrap();
        let a = s.amplitudes(Truncation::new(n).unwrap()).unwrap();
        let caa: f64 = a.iter().enumerate().map(|(i, x)| PI * PI * ((i + 1) * (i + 1)) as f64 / 4.0 * x * x).sum();
        prop_assert!((caa - delta).abs() <= 1e-13 * delta);
        prop_assert!(s.energy().is_finite() && s.p_ud().is_finite());
        if s.branch() == Branch::Symmetric {
            prop_assert!(a.iter().skip(1).step_by(2).all(|&x| x == 0.0));
        }
    }
}

#[test]
fn growth_rate_equals_the_growth_of_a_small_perturbation_in_time() {
    // A tiny asymmetric perturbation of the second mode grows like exp(sigma t); the log-slope of
    // the odd amplitude between sigma t = 4 and 8 measures sigma without the eigen-solver.
    for (n, lambda) in [(2, 100.0), (4, 0.1), (6, 1.0)] {
        let m = matrices(n, lambda, 2.0);
        let s = Spectrum::new(&m, About::Second, Excess::new(0.01).unwrap()).unwrap();
        let sigma = s.principal().unwrap().sigma.re;
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 1e-9).unwrap();
        let (_, samples) = simulate(
            &m,
            v0,
            Options {
                until: Until::Time(8.5 / sigma),
                record: true,
                ..Options::default()
            },
        )
        .unwrap();
        let at = |t: f64| {
            samples
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .unwrap()
        };
        let (a, b) = (at(4.0 / sigma), at(8.0 / sigma));
        let slope = (b.a[0] / a.a[0]).ln() / (b.t - a.t);
        // The slow, decaying partner (-sigma) is e^-8 below by then; its weight sets the tolerance.
        assert!(
            (slope - sigma).abs() < 2e-4 * sigma,
            "N={n} lambda={lambda}: slope {slope} vs sigma {sigma}"
        );
    }
}

#[test]
fn integrator_agrees_with_ode_solvers_on_the_model() {
    use ode_solvers::{DVector as RefVector, Dop853 as Reference, OutputType, System as RefSystem};
    struct Wrapped(std::cell::RefCell<ModalSystem>);
    impl RefSystem<f64, RefVector<f64>> for Wrapped {
        fn system(&self, _x: f64, y: &RefVector<f64>, dy: &mut RefVector<f64>) {
            let mut out = vec![0.0; y.len()];
            self.0.borrow_mut().rhs(y.as_slice(), &mut out);
            dy.copy_from_slice(&out);
        }
    }
    let m = matrices(4, 0.3, 1.5);
    let d = Excess::new(0.01).unwrap();
    let v0 = InitialVolume::from_ratio(d, 0.05).unwrap();
    let a0 = StaticState::solve(v0)
        .unwrap()
        .amplitudes(Truncation::new(4).unwrap())
        .unwrap();
    let mut y0 = a0.clone();
    y0.extend([0.0; 4]);
    let t_end = 1.0;
    let mut reference = Reference::new(
        Wrapped(std::cell::RefCell::new(ModalSystem::new(&m, d).unwrap())),
        0.0,
        t_end,
        t_end,
        RefVector::from_vec(y0.clone()),
        1e-12,
        1e-16,
    );
    reference.set_output(OutputType::Sparse);
    reference.integrate().unwrap();
    let r = reference.y_out().last().unwrap();
    let (_, samples) = simulate(
        &m,
        v0,
        Options {
            until: Until::Time(t_end),
            record: true,
            ..Options::default()
        },
    )
    .unwrap();
    let last = samples.last().unwrap();
    assert_eq!(last.t, t_end);
    for i in 0..4 {
        assert!(
            (last.a[i] - r[i]).abs() < 1e-9 * 0.1,
            "A_{}: {} vs {}",
            i + 1,
            last.a[i],
            r[i]
        );
        assert!(
            (last.da[i] - r[4 + i]).abs() < 1e-8,
            "dA_{}: {} vs {}",
            i + 1,
            last.da[i],
            r[4 + i]
        );
    }
}

#[test]
fn fields_satisfy_the_projected_kinematic_condition_and_bernoulli() {
    let n = 8;
    let (lambda, ly) = (0.2, 1.7);
    let tr = Truncation::new(n).unwrap();
    let c = Coefficients::new(tr);
    let adot: Vec<f64> = (0..n)
        .map(|i| 0.3 / (1.0 + i as f64) * if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let flow = Flow::new(&c, ly, &adot);
    // d(phi)/dy at the sheet minus dy/dt has no cos(pi m x) component for m <= M (eq. benuolli-kin-2
    // in the Galerkin sense of the truncation), on both sides.
    for side in [Side::Lower, Side::Upper] {
        for m in 0..n {
            let f = |x: f64| {
                let ydot: f64 = adot
                    .iter()
                    .enumerate()
                    .map(|(i, a)| a * (PI * (i + 1) as f64 * x).sin())
                    .sum();
                (flow.velocity(x, 0.0, side)[1] - ydot) * (PI * m as f64 * x).cos()
            };
            let s: f64 = (0..8)
                .map(|p| {
                    quadrature::double_exponential::integrate(
                        f,
                        p as f64 / 8.0,
                        (p + 1) as f64 / 8.0,
                        1e-15,
                    )
                    .integral
                })
                .sum();
            assert!(s.abs() < 1e-12, "m = {m}: {s:e}");
        }
    }
    // Bernoulli with c(t) = 0: pbar = (L_y/lambda) sum W(n,0) A''_n for any N.
    let closed: f64 = (0..n).map(|i| c.w(i + 1, 0) * adot[i]).sum::<f64>() * ly / lambda;
    let fields = mean_pressure_difference(&c, ly, lambda, &adot);
    assert!((closed - fields).abs() < 1e-12 * closed.abs());
}

#[test]
fn every_input_at_the_edges_is_an_error_or_finite() {
    let d = Excess::new(0.01).unwrap();
    assert!(InitialVolume::from_ratio(d, 1.0174).is_err());
    for lambda in [1e-12, 1e12] {
        for ly in [1e-6, 1e6] {
            let m = matrices(3, lambda, ly);
            let s = Spectrum::new(&m, About::Second, d).unwrap();
            assert!(s.modes().iter().all(|e| e.mu.is_finite()));
        }
    }
    // Just below the volume limit the symmetric branch still solves.
    let v = InitialVolume::new(d, (2.0f64 * 0.01 / 3.0).sqrt() * (1.0 - 1e-12)).unwrap();
    let s = StaticState::solve(v).unwrap();
    assert!(s.fx() < 0.0 && s.p_ud().is_finite());
    assert!(v_critical(0.01) < v.get());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    /// Energy drift below 1e-10 and constraint drift below 1e-12 up to t_p at rtol 1e-12, and
    /// two runs bit-identical, over random valid cases.
    #[test]
    fn simulations_conserve_and_repeat(n in 2usize..9, log_lambda in -3.0f64..3.0, ly in 0.5f64..5.0, log_ratio in -4.0f64..-0.3) {
        let m = matrices(n, 10f64.powf(log_lambda), ly);
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 10f64.powf(log_ratio)).unwrap();
        let (a, _) = simulate(&m, v0, Options::default()).unwrap();
        prop_assert!(a.t_peak.is_some());
        prop_assert!(a.energy_drift < 1e-10, "energy drift {:e}", a.energy_drift);
        prop_assert!(a.constraint_drift < 1e-12, "constraint drift {:e}", a.constraint_drift);
        let (b, _) = simulate(&m, v0, Options::default()).unwrap();
        prop_assert_eq!(a.t_peak.unwrap().to_bits(), b.t_peak.unwrap().to_bits());
        prop_assert_eq!(a.p_bar_peak.unwrap().to_bits(), b.p_bar_peak.unwrap().to_bits());
    }
}

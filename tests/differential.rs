//! Every route to the small-amplitude growth rate and frequency agrees with every other, across
//! the whole accepted range: N up to the CLI's 4096, lambda over 1e-6..1e6, L_y over
//! 1e-2..30, M from 1 to 2N.
//!
//! The routes: [`Spectrum`] (the stiffness-scaled dense pencil of every mode, certified), the
//! sweep's [`GrowthRates`] (the secular equation of the odd block, bracketed Newton with a
//! Cholesky factorization per step), and, written here and sharing nothing with either but the
//! matrices, shifted inverse iteration on the unscaled pencil (nalgebra's LU of K - s T, the
//! shift and start vector continued from the N = 16 solve of the same chamber). The old route
//! (the direct Cholesky reduction alone) failed silently from N = 1300: `the_old_route_fails`
//! keeps that failure reproduced, and shows the certificate refusing it.
//!
//! The property test draws `PROPTEST_CASES` cases (64 by default, CI's count); the closing
//! note of the change that wrote this file reports a run of 10^5.

use fluttering_runtime::linalg::{relative_error_bounds, symmetric_pencil};
use fluttering_runtime::nalgebra::{DMatrix, DVector};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::small::stability::{About, GrowthRates, Spectrum, ERROR_BOUND};
use fluttering_runtime::{Chamber, Excess, Truncation};
use proptest::prelude::*;

fn matrices(n: usize, m: usize, lambda: f64, ly: f64) -> ModalMatrices {
    ModalMatrices::new(
        Truncation::with_fluid_modes(n, m).unwrap(),
        Chamber::new(lambda, ly).unwrap(),
    )
}

/// A mu by shifted inverse iteration on the unscaled pencil restricted to the constraint's
/// tangent space (about mode b, the coordinate b is removed): start vector and fixed shift from
/// the `start`-th mode after the principal of the N = 16 spectrum (accurate there by either
/// route), one LU, Rayleigh quotients of the iterates. Shares with [`Spectrum`] at large N nothing but the matrices.
fn inverse_iteration(m: &ModalMatrices, about: About, start: usize) -> f64 {
    let n = m.truncation().sheet_modes();
    let b = about.mode() - 1;
    let fx = about.fx();
    let keep: Vec<usize> = (0..n).filter(|&i| i != b).collect();
    let t = m.t().select_rows(&keep).select_columns(&keep);
    let k: Vec<f64> = keep.iter().map(|&i| m.v()[i] - fx * m.c()[i]).collect();
    let small = {
        let ns = n.min(16);
        let ms = m.truncation().fluid_modes().min(2 * ns);
        let ch = m.chamber();
        let s = Spectrum::new(
            &matrices(ns, ms, ch.lambda(), ch.ly()),
            about,
            Excess::new(0.01).unwrap(),
        )
        .unwrap();
        // The `start`-th mode from the principal (about the first mode the lowest positive ones).
        let first = s
            .modes()
            .iter()
            .position(|e| e == s.principal().unwrap())
            .unwrap();
        match s.modes().get(first + start) {
            Some(mode) => mode.clone(),
            None => return f64::INFINITY, // no such mode (N = 2): the other start decides
        }
    };
    let mut x = DVector::zeros(keep.len());
    for (r, &i) in keep.iter().enumerate() {
        if i < small.amplitudes.len() {
            x[r] = small.amplitudes[i];
        }
    }
    let rayleigh = |x: &DVector<f64>| {
        let kxx: f64 = (0..x.len()).map(|i| k[i] * x[i] * x[i]).sum();
        kxx / x.dot(&(&t * x))
    };
    // One LU at the shift of the small solve (within about 1e-5 of the answer, the next
    // eigenvalue orders of magnitude farther: each iteration gains about five digits).
    let shift = small.mu;
    let mut a = -(&t * shift);
    for i in 0..k.len() {
        a[(i, i)] += k[i];
    }
    let lu = a.lu();
    let mut mu = rayleigh(&x);
    for _ in 0..30 {
        let Some(y) = lu.solve(&(&t * &x)) else {
            break; // the shift is an eigenvalue to working precision
        };
        x = &y / y.amax();
        let next = rayleigh(&x);
        let done = (next - mu).abs() <= 1e-15 * mu.abs();
        mu = next;
        if done {
            break;
        }
    }
    mu
}

/// sigma (about 2) or omega (about 1) of the principal mode.
fn rate(mu: f64) -> f64 {
    mu.abs().sqrt()
}

fn check_routes(
    n: usize,
    m: usize,
    lambda: f64,
    ly: f64,
    abouts: &[About],
) -> Result<(), TestCaseError> {
    let mm = matrices(n, m, lambda, ly);
    let delta = Excess::new(0.01).unwrap();
    for &about in abouts {
        let s = Spectrum::new(&mm, about, delta).map_err(|e| {
            TestCaseError::fail(format!("N={n} M={m} lambda={lambda:e} L_y={ly}: {e}"))
        })?;
        let p = s.principal().unwrap();
        // (Its certificate held: Spectrum::new refuses otherwise.)
        let spectrum = rate(p.mu);
        // About the first mode the two lowest frequencies can be an odd and an even mode within
        // 1e-5 of each other whose order changes with N (N = 32, lambda = 0.02, L_y = 31.5:
        // 6.66468 odd, 6.66477 even; at N = 16 the even one is lower): iterate from the two
        // lowest of N = 16 and take the lower.
        let inverse = match about {
            About::Second => rate(inverse_iteration(&mm, about, 0)),
            About::First => {
                rate(inverse_iteration(&mm, about, 0).min(inverse_iteration(&mm, about, 1)))
            }
        };
        prop_assert!(
            (spectrum - inverse).abs() <= 1e-10 * spectrum,
            "N={} M={} lambda={:e} L_y={} about {:?}: Spectrum {} vs inverse iteration {}",
            n,
            m,
            lambda,
            ly,
            about,
            spectrum,
            inverse
        );
        if about == About::Second {
            prop_assert!(p.mu < 0.0);
            let added = fluttering_runtime::small::matrices::AddedMass::new(
                fluttering_runtime::Coefficients::new(mm.truncation()),
                ly,
            )
            .unwrap();
            let sweep = GrowthRates::new(&added).unwrap().at(lambda).unwrap();
            prop_assert!(
                (spectrum - sweep).abs() <= 1e-10 * spectrum,
                "N={} M={} lambda={:e} L_y={}: Spectrum {} vs sweep {}",
                n,
                m,
                lambda,
                ly,
                spectrum,
                sweep
            );
        } else {
            prop_assert!(p.mu > 0.0);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64),
        ..ProptestConfig::default()
    })]

    /// Drawn cases: N mostly small (where most users are), up to 192; M from 1 to 2N.
    #[test]
    fn every_route_agrees(
        n in prop_oneof![2usize..12, 12usize..64, 64usize..=192],
        m_frac in 0.0f64..1.0,
        log_lambda in -6.0f64..6.0,
        log_ly in -2.0f64..1.5,
    ) {
        let m = 1 + ((2 * n - 1) as f64 * m_frac) as usize;
        check_routes(n, m, 10f64.powf(log_lambda), 10f64.powf(log_ly), &[About::Second, About::First])?;
    }
}

/// The CLI's largest truncations, where the old route returned sigma = 0 (N = 4096 about the
/// second mode only: each solve there takes about 15 s).
#[test]
fn every_route_agrees_at_the_largest_truncations() {
    let both = [About::Second, About::First];
    for (n, lambda, ly, abouts) in [
        (1024, 0.1, 2.0, &both[..]),
        (2048, 1e-4, 0.5, &both[..]),
        (2048, 1e4, 10.0, &both[..]),
        (4096, 0.1, 2.0, &both[..1]),
    ] {
        check_routes(n, n - 1, lambda, ly, abouts).unwrap();
    }
}

/// sigma at lambda = 0.1, L_y = 2 for N >= 1024: the value of an independent stiffness-scaled
/// solve of the same truncation (stable to 1e-13 from N = 1024 to 4096).
const SIGMA: f64 = 4.060711559090;

/// The failure as it was: the direct Cholesky reduction of the odd block at N = 2048 (lambda
/// = 0.1, L_y = 2) returns no negative eigenvalue, so sigma came out 0; its own residual bound
/// is of order one, so the certificate of [`Spectrum`] would have refused it.
#[test]
fn the_old_route_fails_and_its_certificate_says_so() {
    let n = 2048;
    let mm = matrices(n, n - 1, 0.1, 2.0);
    let idx: Vec<usize> = (0..n).step_by(2).collect();
    let t = mm.t().select_rows(&idx).select_columns(&idx);
    let k: Vec<f64> = idx
        .iter()
        .map(|&i| mm.v()[i] - About::Second.fx() * mm.c()[i])
        .collect();
    let old = symmetric_pencil(
        &DMatrix::from_diagonal(&DVector::from_column_slice(&k)),
        &t,
        "old route",
    )
    .unwrap();
    let values: Vec<f64> = old.values.iter().copied().collect();
    let bounds = relative_error_bounds(&k, &t, &values, &old.vectors, "old route").unwrap();
    let old_sigma = (-values[0]).max(0.0).sqrt();
    eprintln!(
        "old route: mu_min = {:e}, sigma = {old_sigma}, bound {:e}",
        values[0], bounds[0]
    );
    assert!(
        (old_sigma - SIGMA).abs() > 1e-6 * SIGMA,
        "the old route's sigma {old_sigma}"
    );
    assert!(
        bounds[0] > ERROR_BOUND,
        "the lowest pair's bound {:e}",
        bounds[0]
    );
    let s = Spectrum::new(&mm, About::Second, Excess::new(0.01).unwrap()).unwrap();
    let sigma = s.principal().unwrap().sigma.re;
    assert!((sigma - SIGMA).abs() < 1e-11, "{sigma}");
}

//! Claim MAT-1 (eq. TVC-matrices): every W(n, m) the library emits equals
//! $\int_0^1 \sin(\pi n x)\cos(\pi m x)\,dx$ computed by numerical quadrature, for N up to 256.
//!
//! The `quadrature` crate's double-exponential rule loses accuracy silently on oscillatory
//! integrands over the whole interval, and maps NaN to 0, so the interval is split into pieces
//! of at most one oscillation of the fastest component, sin(pi (n+m) x), every piece must be
//! finite, and the summed error estimates must stay within half of the tolerance.

use fluttering_derive::{Coefficients, Truncation};
use std::f64::consts::PI;

/// Absolute tolerance of the claim.
const TOL: f64 = 1e-13;

/// The integral and the summed error estimate.
fn w_by_quadrature(n: usize, m: usize) -> (f64, f64) {
    let pieces = (n + m).div_ceil(2).max(1);
    let (kn, km) = (PI * n as f64, PI * m as f64);
    let target = TOL / (4.0 * pieces as f64);
    let mut total = 0.0;
    let mut error = 0.0;
    for p in 0..pieces {
        let (a, b) = (p as f64 / pieces as f64, (p + 1) as f64 / pieces as f64);
        let out = quadrature::double_exponential::integrate(
            |x| (kn * x).sin() * (km * x).cos(),
            a,
            b,
            target,
        );
        assert!(out.integral.is_finite(), "NaN/inf piece for W({n},{m})");
        total += out.integral;
        error += out.error_estimate;
    }
    assert!(
        error <= TOL / 2.0,
        "W({n},{m}): summed error estimate {error:e} above {:e}",
        TOL / 2.0
    );
    (total, error)
}

fn check_all(n_max: usize) -> f64 {
    let coefficients = Coefficients::new(Truncation::new(n_max).unwrap());
    let rows: Vec<usize> = (1..=n_max).collect();
    let worst = std::sync::Mutex::new(0.0f64);
    std::thread::scope(|s| {
        for chunk in rows.chunks(n_max.div_ceil(2)) {
            let coefficients = &coefficients;
            let worst = &worst;
            s.spawn(move || {
                let mut local = 0.0f64;
                for &n in chunk {
                    for m in 0..n_max {
                        let (q, _) = w_by_quadrature(n, m);
                        let emitted = coefficients.w(n, m);
                        let err = (emitted - q).abs();
                        assert!(
                            err <= TOL,
                            "W({n},{m}) = {emitted:e}, quadrature {q:e}, |diff| = {err:e}"
                        );
                        local = local.max(err);
                    }
                }
                let mut w = worst.lock().unwrap();
                *w = w.max(local);
            });
        }
    });
    let w = *worst.lock().unwrap();
    w
}

#[test]
fn w_matches_quadrature_small_n() {
    for n in [1, 2, 3, 8, 33] {
        check_all(n);
    }
}

#[test]
fn w_matches_quadrature_n256() {
    let worst = check_all(256);
    eprintln!("N = 256: max |W - quadrature| = {worst:e}");
}

#[test]
fn whole_interval_quadrature_is_not_trustworthy() {
    // The reason for splitting: over [0, 1] at once the rule misses badly for high n + m.
    let (n, m) = (255, 254);
    let exact = Coefficients::new(Truncation::new(256).unwrap()).w(n, m);
    let whole = quadrature::double_exponential::integrate(
        |x| (PI * n as f64 * x).sin() * (PI * m as f64 * x).cos(),
        0.0,
        1.0,
        TOL,
    );
    let (split, _) = w_by_quadrature(n, m);
    assert!((split - exact).abs() <= TOL);
    assert!((whole.integral - exact).abs() > 1e3 * TOL);
}

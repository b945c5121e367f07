//! Complete elliptic integrals $K(k)$, $E(k)$ by the arithmetic–geometric mean (modulus $k$),
//! for the exact Euler elastica. Written here: a dozen lines, quadratically convergent, and no
//! well-kept crate offers them with the modulus convention and the accuracy needed (1e-15).
//!
//! ```
//! use fluttering_runtime::finite::elliptic::complete;
//! let (k, e) = complete(0.0);
//! assert!((k - std::f64::consts::FRAC_PI_2).abs() < 1e-15 && (e - k).abs() < 1e-15);
//! // Legendre's relation at k = k' = 1/sqrt(2): 2 K E - K^2 = pi/2.
//! let (k, e) = complete(0.5f64.sqrt());
//! assert!((2.0 * k * e - k * k - std::f64::consts::FRAC_PI_2).abs() < 1e-14);
//! ```

use std::f64::consts::PI;

/// $(K(k), E(k))$ for $0 \le k < 1$ (40 AGM steps).
pub fn complete(k: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    let mut sum = 0.5 * k * k; // sum over n of 2^(n-1) c_n^2, c_0 = k
    let mut pow = 0.5;
    // A fixed count: quadratic convergence reaches round-off in at most ~10 steps for
    // k < 1 - 1e-15, and later steps add exactly 0.
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
    }
    let kk = PI / (2.0 * a);
    (kk, kk * (1.0 - sum))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let (k0, e0) = complete(0.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
        // k = 1/sqrt(2): K = Gamma(1/4)^2/(4 sqrt(pi)) = 1.8540746773013719, E = 1.3506438810476755.
        let (k, e) = complete(std::f64::consts::FRAC_1_SQRT_2);
        assert!((k - 1.8540746773013719).abs() < 1e-15);
        assert!(
            (e - 1.3506438810476755).abs() < 1e-15,
            "{e:.17} {:e}",
            e - 1.3506438810476755
        );
    }
}

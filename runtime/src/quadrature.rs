//! Quadrature rules shared by both models: one copy of the Gauss-Legendre rule on [0, 1] that
//! the fields, the claims' numeric sides, the fluid operator's panels, the Stokes layers and
//! the implicit stepper all integrate with.

/// Gauss-Legendre rule on $[0, 1]$ exact for polynomials of degree $2q - 1$; `q` nodes (at
/// least one), as `(node, weight)` pairs. The nodes and weights are `gauss-quad`'s.
pub fn unit_rule(q: usize) -> Vec<(f64, f64)> {
    let q = std::num::NonZeroUsize::new(q.max(1)).unwrap_or(std::num::NonZeroUsize::MIN);
    gauss_quad::GaussLegendre::new(q)
        .as_node_weight_pairs()
        .iter()
        .map(|&(t, w)| (0.5 * (t + 1.0), 0.5 * w))
        .collect()
}

#[cfg(test)]
mod tests {
    /// Exact for x^(2q-1) on [0, 1], and for x^(2q) off by exactly the Gauss-Legendre
    /// remainder (q!)^4 / ((2q + 1) ((2q)!)^2) (the rule's degree, and its error term).
    #[test]
    fn the_rule_has_its_degree() {
        let factorial = |n: usize| (1..=n).map(|k| k as f64).product::<f64>();
        for q in [1usize, 2, 3, 5, 8, 40] {
            let rule = super::unit_rule(q);
            assert_eq!(rule.len(), q);
            let moment = |k: i32| rule.iter().map(|(x, w)| w * x.powi(k)).sum::<f64>();
            let k = 2 * q as i32 - 1;
            assert!(
                (moment(k) - 1.0 / (k as f64 + 1.0)).abs() < 1e-14,
                "q = {q}"
            );
            if q <= 5 {
                let remainder =
                    factorial(q).powi(4) / ((2 * q + 1) as f64 * factorial(2 * q).powi(2));
                let error = 1.0 / (k as f64 + 2.0) - moment(k + 1);
                assert!(
                    (error - remainder).abs() <= 1e-9 * remainder,
                    "q = {q}: {error:e} vs {remainder:e}"
                );
            }
        }
    }
}

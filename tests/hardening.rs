//! No panics and no hangs on any input: every public entry point of the runtime and the
//! generator, fed random and adversarial values (NaN, +-inf, 0, negatives, subnormals, huge and
//! tiny magnitudes, N = 0, 1, 10^6, volumes at and beyond their limits), returns `Ok` with finite
//! values or a specific error. Every iteration in the library is bounded (Brent <= 400, RQI <= 30,
//! DOP853 <= `Options::max_steps`, quadrature by its node count), so a hang would show up as a
//! timeout of this test.

use fluttering_runtime::small::dynamics::{simulate, Options, Until};
use fluttering_runtime::small::fields::{Flow, Side};
use fluttering_runtime::small::matrices::{AddedMass, ModalMatrices};
use fluttering_runtime::small::stability::{
    compressibility, growth_rate, About, GrowthRates, Spectrum,
};
use fluttering_runtime::small::statics::{
    symmetric_pressure, symmetric_shape, symmetric_volume, StaticState,
};
use fluttering_runtime::{
    claims, small::moderate, units, Chamber, Coefficients, Error, Excess, InitialVolume, Truncation,
};
use proptest::prelude::*;

fn adversarial() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE / 4.0),
        Just(-1.0),
        Just(1e-12),
        Just(1e12),
        Just(1e-6),
        Just(1e6),
        Just(f64::MAX),
        -1e3f64..1e3,
        1e-4f64..1e4,
    ]
}

fn sizes() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(1),
        Just(2),
        Just(3),
        Just(4097),
        Just(1_000_000),
        2usize..12
    ]
}

fn finite_or_err<T>(
    r: Result<T, Error>,
    values: impl Fn(&T) -> Vec<f64>,
) -> Result<(), TestCaseError> {
    if let Ok(v) = r {
        for x in values(&v) {
            prop_assert!(x.is_finite(), "non-finite output {x}");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn parameters_validate(lambda in adversarial(), ly in adversarial(), delta in adversarial(), v in adversarial(), n in sizes(), m in sizes()) {
        let ch = Chamber::new(lambda, ly);
        prop_assert_eq!(ch.is_ok(), lambda.is_finite() && lambda > 0.0 && ly.is_finite() && ly > 0.0);
        let d = Excess::new(delta);
        prop_assert_eq!(d.is_ok(), delta.is_finite() && delta > 0.0 && delta < 1.0);
        if let Ok(d) = d {
            let _ = InitialVolume::new(d, v);
            let _ = InitialVolume::from_ratio(d, v);
        }
        let t = Truncation::with_fluid_modes(n, m);
        prop_assert_eq!(t.is_ok(), (1..=4096).contains(&n) && m <= 4096);
        let g = fluttering_derive::Generator::new(n).fluid_modes(m).truncation();
        prop_assert!(g.is_err() || n * (m + 1) <= fluttering_derive::MAX_EMITTED_W_ENTRIES);
    }

    #[test]
    fn closed_forms_never_panic(z in adversarial(), x in adversarial(), a in adversarial(), b in adversarial(), c in adversarial()) {
        let _ = (symmetric_volume(z), symmetric_pressure(z), symmetric_shape(a, z, x));
        let _ = (moderate::peak_pressure(a, b, c), moderate::peak_kinetic_fraction(a, b), moderate::two_mode_energy(a, b, [c, x], [z, a]));
        let r = moderate::peak_time_integral(a, b, c, x);
        finite_or_err(r, |v| vec![*v])?;
        let _ = units::peak_time_law_si(a);
        let p = units::Physical { sheet_length: a, chamber_length: b, chamber_height: c, chamber_width: x, thickness: z, youngs_modulus: a, poisson_ratio: b, sheet_density: c, fluid_density: x };
        finite_or_err(p.scales(), |s| vec![s.t_star, s.lambda, s.delta])?;
    }

    #[test]
    fn flows_never_panic(ly in adversarial(), x in adversarial(), y in adversarial(), q in prop::collection::vec(adversarial(), 0..6), n in 1usize..8, m in 0usize..12) {
        let c = Coefficients::new(Truncation::new(n).unwrap());
        let f = Flow::new(&c, ly, &q);
        let _ = (f.potential(x, y, Side::Upper), f.velocity(x, y, Side::Lower), f.a(m), f.a0());
        let _ = fluttering_runtime::small::fields::volume_difference(&q);
        prop_assert!(AddedMass::new(c, ly).is_ok() == (ly.is_finite() && ly > 0.0));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn solvers_return_finite_values_or_errors(n in 1usize..10, log_lambda in -12.0f64..12.0, log_ly in -6.0f64..6.0, bad in adversarial()) {
        let (lambda, ly) = (10f64.powf(log_lambda), 10f64.powf(log_ly));
        let tr = Truncation::new(n).unwrap();
        let m = ModalMatrices::new(tr, Chamber::new(lambda, ly).unwrap());
        let d = Excess::new(0.01).unwrap();
        for about in [About::First, About::Second] {
            let s = Spectrum::new(&m, about, d);
            prop_assert_eq!(s.is_err(), n < 2);
            if let Ok(s) = s {
                for e in s.modes() {
                    prop_assert!(e.mu.is_finite() && e.amplitudes.iter().all(|a| a.is_finite()));
                    if let Some(b) = compressibility(&m, e) {
                        prop_assert!(b.is_finite());
                    }
                }
            }
        }
        finite_or_err(growth_rate(&m), |v| vec![*v])?;
        if n >= 2 {
            let added = AddedMass::new(Coefficients::new(tr), ly).unwrap();
            let mut rates = GrowthRates::new(&added).unwrap();
            match rates.at(bad) {
                Ok(v) => prop_assert!(v.is_finite() && bad.is_finite() && bad > 0.0),
                // A valid but extreme lambda may overflow T = I/4 + G/lambda: a numerical error.
                Err(Error::OutOfRange { name, .. }) => prop_assert!(name == "lambda" && !(bad.is_finite() && bad > 0.0)),
                Err(e) => prop_assert!(!e.is_input() && bad.is_finite() && bad > 0.0, "unexpected error {e}"),
            }
        }
    }

    #[test]
    fn statics_and_short_simulations_never_panic(ratio in prop_oneof![Just(0.0), Just(1.0174), Just(1.01739), Just(-1e-300), 0.0f64..1.02], log_delta in -6.0f64..-0.01, n in 1usize..6, t in adversarial()) {
        let d = Excess::new(10f64.powf(log_delta)).unwrap();
        let Ok(v0) = InitialVolume::from_ratio(d, ratio) else { return Ok(()); };
        let s = StaticState::solve(v0);
        if let Ok(s) = &s {
            prop_assert!(s.p_ud().is_finite() && s.fx().is_finite() && s.energy().is_finite());
            finite_or_err(s.amplitudes(Truncation::new(n).unwrap()), |a| a.clone())?;
        }
        let m = ModalMatrices::new(Truncation::new(n).unwrap(), Chamber::new(1.0, 2.0).unwrap());
        let until = Until::Time(if t.is_finite() { t.clamp(-1.0, 0.5) } else { t });
        let r = simulate(&m, v0, Options { until, max_steps: 20_000, ..Options::default() });
        finite_or_err(r, |(s, _)| vec![s.energy_drift, s.constraint_drift])?;
    }
}

#[test]
fn the_registry_reports_bad_cases_as_errors() {
    let bad = [
        claims::Case {
            n: 0,
            ..claims::Case::default()
        },
        claims::Case {
            lambda: f64::NAN,
            ..claims::Case::default()
        },
        claims::Case {
            ly: -1.0,
            ..claims::Case::default()
        },
        claims::Case {
            v0_ratio: 2.0,
            ..claims::Case::default()
        },
        claims::Case {
            delta: 1.0,
            ..claims::Case::default()
        },
    ];
    for case in bad {
        let report = claims::run(std::slice::from_ref(&case), Some("LIN-2"));
        assert!(!report.errors.is_empty(), "{case:?}");
        let report = claims::run(std::slice::from_ref(&case), Some("DYN-3"));
        assert!(!report.errors.is_empty(), "{case:?}");
    }
}

#[test]
fn results_are_bit_identical_across_runs() {
    let a = claims::run(&claims::default_cases(), Some("DYN"));
    let b = claims::run(&claims::default_cases(), Some("DYN"));
    assert_eq!(a.claims.len(), b.claims.len());
    for (x, y) in a.claims.iter().zip(&b.claims) {
        assert_eq!(x.numeric.to_bits(), y.numeric.to_bits(), "{}", x.id);
        assert_eq!(x.closed_form.to_bits(), y.closed_form.to_bits(), "{}", x.id);
    }
}

proptest! {
    // Each case assembles a boundary-integral operator: few, small cases.
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

    /// The finite-Delta model: adversarial Delta, lambda, L_y and resolutions (sizes 0, 1, 10^6
    /// included) give finite values or a typed error, never a panic or an unbounded allocation.
    #[test]
    fn finite_model_returns_finite_values_or_errors(
        delta in prop_oneof![adversarial(), Just(0.999), Just(0.5), 1e-4f64..0.3],
        lambda in adversarial(),
        ly in prop_oneof![adversarial(), Just(2.0)],
        basis in prop_oneof![sizes(), Just(16usize)],
        fluid in prop_oneof![sizes(), Just(80usize)],
        degree in prop_oneof![sizes(), Just(24usize)],
    ) {
        use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics, Resolution};
        use fluttering_runtime::finite::strong_form::strong_form;
        use fluttering_runtime::finite::statics::Elastica;
        let Ok(d) = Excess::new(delta) else { return Ok(()) };
        finite_or_err(Elastica::mode(d, 2, degree), |e| vec![e.fx0, e.energy()])?;
        let res = Resolution { modes: basis, panels: fluid, grid: 32 };
        if let Ok(p) = FiniteProblem::new(d, ly, About::Second, res, Kinematics::Consistent) {
            finite_or_err(p.at(lambda), |s| vec![s.rate])?;
        }
        if let Ok(ch) = Chamber::new(lambda, ly) {
            finite_or_err(strong_form(d, ch, About::First, degree, res), |s| vec![s.rate])?;
        }
    }
}

proptest! {
    // Each case runs the nonlinear stepper (a boundary-integral assembly per stage): few cases,
    // each bounded to a short time and 200 steps.
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]

    /// The nonlinear model: adversarial Delta, lambda, L_y, volume ratio, resolution and step
    /// give finite values or a typed error (a step that diverges, a sheet leaving the chamber,
    /// a step bound reached), never a panic or a hang.
    #[test]
    fn nonlinear_model_returns_finite_values_or_errors(
        delta in prop_oneof![1 => adversarial(), 1 => Just(0.999), 1 => Just(0.3), 4 => 1e-3f64..0.1],
        lambda in prop_oneof![1 => adversarial(), 3 => Just(1.0)],
        ly in prop_oneof![1 => adversarial(), 3 => Just(2.0), 1 => Just(0.05)],
        ratio in prop_oneof![1 => adversarial(), 1 => Just(1.0174), 3 => Just(0.01)],
        modes in prop_oneof![1 => sizes(), 3 => Just(6usize)],
        fluid in prop_oneof![1 => sizes(), 3 => Just(32usize)],
        dt in prop_oneof![1 => adversarial().prop_map(Some), 2 => Just(None)],
    ) {
        use fluttering_runtime::finite::dynamics::{simulate, Options, Resolution};
        let (Ok(d), Ok(ch)) = (Excess::new(delta), Chamber::new(lambda, ly)) else { return Ok(()) };
        let Ok(v0) = InitialVolume::from_ratio(d, ratio) else { return Ok(()) };
        let res = Resolution { modes, panels: fluid, grid: 32 };
        let options = Options { until: Until::Time(0.02), dt, record: false, max_steps: 200 };
        finite_or_err(simulate(ch, v0, res, options), |r| {
            vec![r.summary.energy_drift, r.summary.constraint_drift, r.dt]
        })?;
    }
}

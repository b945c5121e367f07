//! Extensions A (connecting channel) and B (Stokes layers) under random parameters: the energy
//! budget closes, nothing panics, bad values are typed input errors, and the limits iota, r,
//! k, eps -> 0 return the paper's model.

use fluttering_runtime::small::channel::Channel;
use fluttering_runtime::small::dynamics::{simulate, simulate_with_losses, Losses, Options};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::small::stokes::Viscous;
use fluttering_runtime::{About, Chamber, Excess, InitialVolume, Truncation};
use proptest::prelude::*;

fn matrices(n: usize, lambda: f64) -> ModalMatrices {
    ModalMatrices::new(
        Truncation::new(n).unwrap(),
        Chamber::new(lambda, 2.0).unwrap(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    /// Random channels and Stokes layers: the budget E + W_r + W_k + W_v = E(0) closes at the
    /// integrator's tolerance, the dissipated fraction is in [0, 1], the run is slower than the
    /// paper's and the growth rate lower.
    #[test]
    fn budget_closes_for_random_losses(
        n in 2usize..5,
        log_lambda in -2.0f64..2.0,
        iota in 0.0f64..5.0,
        log_r in -3.0f64..1.5,
        k in 0.0f64..20.0,
        log_eps in -5.0f64..-2.0,
    ) {
        let lambda = 10f64.powf(log_lambda);
        let m = matrices(n, lambda);
        let losses = Losses {
            channel: Channel::new(iota, 10f64.powf(log_r), k).unwrap(),
            viscous: Viscous::new(10f64.powf(log_eps), None).unwrap(),
        };
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.05).unwrap();
        let (s, _) = simulate_with_losses(&m, losses, v0, Options::default(), &mut |_, _| {}).unwrap();
        prop_assert!(s.energy_drift < 1e-8, "budget residual {:e}", s.energy_drift);
        let w = s.loss(|l| l.dissipated_fraction).unwrap();
        prop_assert!((0.0..1.0).contains(&w), "dissipated {w}");
        let (paper, _) = simulate(&m, v0, Options::default()).unwrap();
        prop_assert!(s.t_peak.unwrap() > paper.t_peak.unwrap());
        prop_assert!(s.sigma < paper.sigma);
    }

    /// The limits: a channel and Stokes layers of size 1e-12 move sigma and t_p by at most
    /// 1e-9 relative; every root of the damped problems is finite.
    #[test]
    fn vanishing_losses_are_the_paper(n in 2usize..7, log_lambda in -2.0f64..2.0) {
        let m = matrices(n, 10f64.powf(log_lambda));
        let tiny = Losses {
            channel: Channel::new(1e-12, 1e-12, 1e-12).unwrap(),
            viscous: Viscous::new(1e-12, Some(1.0)).unwrap(),
        };
        let d = Excess::new(0.01).unwrap();
        let sigma = tiny.growth_rate(&m).unwrap();
        let paper = fluttering_runtime::small::stability::growth_rate(&m).unwrap();
        prop_assert!((sigma / paper - 1.0).abs() < 1e-9, "{sigma} vs {paper}");
        for about in [About::First, About::Second] {
            let (s, ..) = tiny.spectrum(&m, about, d).unwrap();
            prop_assert!(s.modes().iter().all(|r| r.s.re.is_finite() && r.s.im.is_finite()));
        }
        let v0 = InitialVolume::from_ratio(d, 0.05).unwrap();
        let (a, _) = simulate_with_losses(&m, tiny, v0, Options::default(), &mut |_, _| {}).unwrap();
        let (b, _) = simulate(&m, v0, Options::default()).unwrap();
        prop_assert!((a.t_peak.unwrap() / b.t_peak.unwrap() - 1.0).abs() < 1e-9);
    }

    /// Bad values are typed input errors naming their parameter, never panics.
    #[test]
    fn bad_losses_are_input_errors(bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0), -1e6f64..-1e-12]) {
        for e in [
            Channel::new(bad, 0.0, 0.0).unwrap_err(),
            Channel::new(0.0, bad, 0.0).unwrap_err(),
            Channel::new(0.0, 0.0, bad).unwrap_err(),
            Viscous::new(bad, None).unwrap_err(),
            Viscous::new(1e-3, Some(bad)).unwrap_err(),
        ] {
            prop_assert!(e.is_input(), "{e}");
        }
    }
}

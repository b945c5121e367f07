//! The two integrators of the small-amplitude dynamics against each other: the
//! 8th-order Gauss-Legendre collocation against DOP853 at rtol 1e-12, the automatic choice,
//! and the implicit method's refusal of losses.
//!
//! The bounds are the measured differences with a margin of about 2 (measured, rtol 1e-12,
//! N = 16..64, lambda = 0.01..100: t_p up to 2.1e-8, pbar(t_p) up to 1.1e-5, E_f(t_p) up to
//! 6.6e-8 relative; at N = 4 all three 1e-13): they
//! are set by the phases of the high modes' free oscillations, which the implicit method does
//! not follow at h omega_N >> 1 (module docs of `small::stepper`), not by its order.

use fluttering_runtime::small::channel::Channel;
use fluttering_runtime::small::dynamics::{
    simulate, simulate_with_losses, Losses, Options, Summary,
};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::small::stepper::Method;
use fluttering_runtime::{Chamber, Excess, InitialVolume, Truncation};

fn run(n: usize, lambda: f64, method: Method) -> Summary {
    let m = ModalMatrices::new(
        Truncation::new(n).unwrap(),
        Chamber::new(lambda, 2.0).unwrap(),
    );
    let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
    let options = Options {
        method,
        ..Options::default()
    };
    simulate(&m, v0, options).unwrap().0
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn gauss_legendre_matches_dop853() {
    for (n, lambda) in [(4, 0.1), (16, 0.01), (16, 100.0), (32, 0.1), (32, 0.01)] {
        let e = run(n, lambda, Method::Explicit);
        let i = run(n, lambda, Method::Implicit);
        assert_eq!((e.integrator, i.integrator), ("dop853", "gauss-legendre-8"));
        let what = format!("N = {n}, lambda = {lambda}");
        let dt = rel(i.t_peak.unwrap(), e.t_peak.unwrap());
        let dp = rel(i.p_bar_peak.unwrap(), e.p_bar_peak.unwrap());
        let de = rel(i.e_fluid_peak.unwrap(), e.e_fluid_peak.unwrap());
        assert!(dt < 5e-8, "{what}: t_p differs by {dt:e}");
        assert!(dp < 2.5e-5, "{what}: pbar(t_p) differs by {dp:e}");
        assert!(de < 2e-7, "{what}: E_f(t_p) differs by {de:e}");
        // The invariants: the energy and the constraint (before projection) at round-off.
        assert!(
            i.energy_drift < 1e-12,
            "{what}: energy drift {:e}",
            i.energy_drift
        );
        assert!(
            i.constraint_drift < 1e-13,
            "{what}: constraint drift {:e}",
            i.constraint_drift
        );
        // The step is set by the growth, not by the stiffest mode: far fewer steps.
        if n >= 16 {
            assert!(
                i.steps * 2 < e.steps,
                "{what}: {} vs {} steps",
                i.steps,
                e.steps
            );
        }
    }
}

/// At N = 2 the two methods agree to the tolerance (no stiff modes to mis-phase).
#[test]
fn at_n2_both_methods_agree_to_the_tolerance() {
    for lambda in [0.01, 1.0, 100.0] {
        let e = run(2, lambda, Method::Explicit);
        let i = run(2, lambda, Method::Implicit);
        let dt = rel(i.t_peak.unwrap(), e.t_peak.unwrap());
        let dp = rel(i.p_bar_peak.unwrap(), e.p_bar_peak.unwrap());
        assert!(dt < 1e-11 && dp < 1e-10, "lambda = {lambda}: {dt:e} {dp:e}");
    }
}

/// Auto keeps DOP853 at the paper's N (bit for bit) and takes the implicit method at N = 64.
#[test]
fn auto_keeps_dop853_at_small_n_and_switches_at_large_n() {
    let auto = run(8, 0.1, Method::Auto);
    let explicit = run(8, 0.1, Method::Explicit);
    assert_eq!(auto, explicit);
    let m = ModalMatrices::new(
        Truncation::new(64).unwrap(),
        Chamber::new(0.1, 2.0).unwrap(),
    );
    let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
    let options = Options {
        until: fluttering_runtime::small::dynamics::Until::Time(0.01),
        ..Options::default()
    };
    let (s, _) = simulate(&m, v0, options).unwrap();
    assert_eq!(s.integrator, "gauss-legendre-8");
}

/// With a dissipating channel the state carries the works: the implicit method is refused with
/// a typed error naming the integrator, and Auto runs DOP853.
#[test]
fn losses_need_the_explicit_method() {
    let m = ModalMatrices::new(Truncation::new(4).unwrap(), Chamber::new(0.1, 2.0).unwrap());
    let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
    let losses = Losses {
        channel: Channel::new(1.0, 1.0, 0.0).unwrap(),
        ..Losses::none()
    };
    let options = |method| Options {
        method,
        ..Options::default()
    };
    let err = simulate_with_losses(&m, losses, v0, options(Method::Implicit), &mut |_, _| {})
        .unwrap_err();
    assert!(
        matches!(
            err,
            fluttering_runtime::Error::OutOfRange {
                name: "integrator",
                ..
            }
        ),
        "{err}"
    );
    let (s, _) =
        simulate_with_losses(&m, losses, v0, options(Method::Auto), &mut |_, _| {}).unwrap();
    assert_eq!(s.integrator, "dop853");
}

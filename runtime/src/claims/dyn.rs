//! DYN: moderate times (sec. moderate-time).

use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::{claimed, ids};
use crate::small::dynamics::{simulate, Options, Sample, Summary, Until};
use crate::small::matrices::ModalMatrices;
use crate::small::moderate as closed;
use crate::small::statics::{self, StaticState};
use crate::small::{fields, stability};
use crate::{Chamber, Coefficients, Error, Excess, InitialVolume, Truncation};
use std::f64::consts::PI;

const EXACT: Rule = Rule::Identity {
    rtol: 1e-10,
    why: "exact identity",
};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "DYN-1", labels: "two-modes-approx", statement: "the N = 2 energy expression", scope: Scope::PerCase, run: std::sync::Arc::new(dyn1) },
        Claim { id: "DYN-2", labels: "energies-Ek-Ef-1, energies-Ek-Ef-2", statement: "E_sh^k(t_p), E_f(t_p) as fractions of 3 pi^2 Delta", scope: Scope::PerCase, run: std::sync::Arc::new(dyn2) },
        Claim { id: "DYN-12", labels: "energies-Ek-Ef", statement: "the mean fluid speed at t_p is independent of lambda for lambda >> 1 and ~ lambda^(1/2) for lambda << 1, so it is smaller in the fluid-dominated region", scope: Scope::Global, run: std::sync::Arc::new(dyn12) },
        Claim { id: "DYN-11", labels: "energies-Ek-Ef", statement: "E_f(t_p) ~ delta_1 as lambda -> inf and E_sh^k(t_p) ~ delta_2 as lambda -> 0", scope: Scope::Global, run: std::sync::Arc::new(dyn11) },
        Claim { id: "DYN-3", labels: "sigma-tp-analytic", statement: "the integral for sigma t_p against the simulated first minimum of the sheet's potential energy", scope: Scope::PerCase, run: std::sync::Arc::new(dyn3) },
        Claim { id: "DYN-4", labels: "scaling-sigma-tp, exp-sigma-tp-2", statement: "sigma t_p ~ ln(c Delta^(1/2)/v_du(0)) with c ~ 2.9 from the N = 2 model, solid-dominated", scope: Scope::Global, run: std::sync::Arc::new(dyn4) },
        Claim { id: "DYN-5", labels: "tp-vs-lambda", statement: "sigma t_p changes by less than 5% over lambda in [1e-3, 1e3]; sigma spans [0.4, sqrt(3) pi^2]", scope: Scope::Global, run: std::sync::Arc::new(dyn5) },
        Claim { id: "DYN-6", labels: "pud-vs-vdu-moderate", statement: "pbar_ud = (2 L_y/(pi lambda)) A_1'' and v_du = 4 A_1/pi at N = 2", scope: Scope::PerCase, run: std::sync::Arc::new(dyn6) },
        Claim { id: "DYN-7", labels: "maximum-ave-pud", statement: "pbar_ud(t_p) = -432 pi^5 L_y Delta^(1/2)/(9 pi^3 lambda + 128 tanh(pi L_y/2)); figure values ~ -200 and ~ -1; limits", scope: Scope::PerCase, run: std::sync::Arc::new(dyn7) },
        Claim { id: "DYN-8", labels: "pud-vs-vdu-moderate", statement: "fluid-dominated: the dynamic pbar-v relation follows the static one except near the transition", scope: Scope::Global, run: std::sync::Arc::new(dyn8) },
        Claim { id: "DYN-9", labels: "ysh-half-two-lambda", statement: "the two-mode solution and N = 3 agree up to the first maximum of y(1/2, t)", scope: Scope::Global, run: std::sync::Arc::new(dyn9) },
        Claim { id: "DYN-10", labels: "pud-vs-vdu-moderate", statement: "pbar_ud starts positive (negative feedback), vanishes once, and is negative at t_p (positive feedback)", scope: Scope::Global, run: std::sync::Arc::new(dyn10) },
    ]
}

pub(super) fn sim(
    n: usize,
    lambda: f64,
    ly: f64,
    delta: f64,
    ratio: f64,
    until: Until,
    record: bool,
) -> Result<(Summary, Vec<Sample>), Error> {
    let m = ModalMatrices::new(Truncation::new(n)?, Chamber::new(lambda, ly)?);
    simulate(
        &m,
        InitialVolume::from_ratio(Excess::new(delta)?, ratio)?,
        Options {
            until,
            record,
            ..Options::default()
        },
    )
}

/// The N = 2 run of `case` to its peak time t_p.
fn peak(case: &Case) -> Result<Summary, Error> {
    Ok(sim(
        2,
        case.lambda,
        case.ly,
        case.delta,
        case.v0_ratio,
        Until::Peak,
        false,
    )?
    .0)
}

/// The value of an event a run must have reached, or an error naming it.
pub(super) fn need(x: Option<f64>, what: &'static str) -> Result<f64, Error> {
    x.ok_or(Error::NotReached {
        what: "simulation",
        event: what,
    })
}

fn dyn1(case: &Case) -> Result<Vec<Entry>, Error> {
    let m = ModalMatrices::new(Truncation::new(2)?, case.chamber()?);
    let (a, q) = ([0.02, -0.031], [0.7, 0.45]);
    let mut e = 0.0;
    for i in 0..2 {
        e += m.v()[i] * a[i] * a[i];
        for k in 0..2 {
            e += q[i] * m.t()[(i, k)] * q[k];
        }
    }
    Ok(vec![entry(
        "DYN-1",
        "two-modes-approx",
        &case.label(),
        "eq. two-modes-approx vs A'TA' + AVA from the assembled N = 2 matrices",
        EXACT,
        closed::two_mode_energy(case.lambda, case.ly, a, q),
        e,
    )
        .route("A'TA' + AVA from the generator's assembled N = 2 matrices (exact tables; rounds like the closed form)")
        .cites(&[ids::TWO_MODE_ENERGY])])
}

fn dyn2(case: &Case) -> Result<Vec<Entry>, Error> {
    let label = case.label();
    let s = peak(case)?;
    let scale = 3.0 * PI * PI * case.delta;
    Ok(vec![
        entry(
            "DYN-2a",
            "energies-Ek-Ef-1",
            &label,
            "E_sh^k(t_p)/(3 pi^2 Delta): closed form vs N = 2 simulation",
            Rule::Qualitative,
            closed::peak_kinetic_fraction(case.lambda, case.ly),
            need(s.e_sheet_kinetic_peak, "t_p")? / scale,
        )
            .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output")
            .cites(&[ids::PEAK_KINETIC]),
        entry(
            "DYN-2b",
            "energies-Ek-Ef-2",
            &label,
            "E_f(t_p)/(3 pi^2 Delta): closed form vs N = 2 simulation",
            Rule::Qualitative,
            closed::peak_fluid_fraction(case.lambda, case.ly),
            need(s.e_fluid_peak, "t_p")? / scale,
        )
            .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output")
            .cites(&[ids::PEAK_FLUID]),
    ])
}

/// DYN-11: the limits $\delta_1$ and $\delta_2$ of eq. energies-Ek-Ef, each along a sequence of
/// $\lambda$ approaching its limit (an asymptotic claim is tested in its limit, at
/// the N = 2 the formula is written for, with the paper's L_y = 2 and Delta = 0.01). The
/// runs start at v_du(0) = 10^-3 v_cr so that the O(v_du(0)^2) departure of the
/// simulation from the t_p approximations (10^-4 at 10^-2 v_cr, see DYN-2) stays below the
/// O(lambda^-+1) terms being measured.
fn dyn11(_: &Case) -> Result<Vec<Entry>, Error> {
    let (ly, delta, ratio) = (2.0, 0.01, 1e-3);
    let run = |lambda: f64| -> Result<Summary, Error> {
        Ok(sim(2, lambda, ly, delta, ratio, Until::Peak, false)?.0)
    };
    let route = "DOP853 integration of eq. eom-An (N = 2, rtol 1e-12, v_du(0) = 1e-3 v_cr) to t_p, located on the dense output";
    let mut out = super::in_the_limit(
        "L_y = 2, Delta = 0.01, N = 2",
        "DYN-11a",
        "DYN-11c",
        "energies-Ek-Ef",
        "solid-dominated: E_f(t_p) ~ delta_1 = 128 Delta tanh(pi L_y/2)/(3 pi lambda), x = lambda -> inf",
        ids::DELTA_1,
        route,
        &[1e2, 1e3, 1e4],
        |x| closed::peak_energy_limits(delta, x, ly).0,
        |x| need(run(x)?.e_fluid_peak, "t_p"),
    )?;
    out.extend(super::in_the_limit(
        "L_y = 2, Delta = 0.01, N = 2",
        "DYN-11b",
        "DYN-11d",
        "energies-Ek-Ef",
        "fluid-dominated: E_sh^k(t_p) ~ delta_2 = 27 pi^5 Delta lambda/(128 tanh(pi L_y/2)), x = lambda -> 0",
        ids::DELTA_2,
        route,
        &[1e-2, 1e-3, 1e-4],
        |x| closed::peak_energy_limits(delta, x, ly).1,
        |x| need(run(x)?.e_sheet_kinetic_peak, "t_p"),
    )?);
    Ok(out)
}

/// The mean fluid speed over the chamber, $\frac{1}{L_y}\iint|\nabla\phi|\,dx\,dy$, at the
/// peak time of the N = 2 run (L_y = 2, Delta = 0.01, v_du(0) = 0.01 v_cr): Gauss-Legendre
/// quadrature (48 x 48 per half) of the pointwise velocity of eq. phi-i-after-min.
fn mean_speed_at_peak(lambda: f64) -> Result<f64, Error> {
    let ly = 2.0;
    let (summary, samples) = sim(2, lambda, ly, 0.01, 0.01, Until::Peak, true)?;
    need(summary.t_peak, "t_p")?;
    let at = summary.sample_at_peak(&samples).ok_or(Error::NotReached {
        what: "simulation",
        event: "a sample at t_p",
    })?;
    let flow = fields::Flow::new(&Coefficients::new(Truncation::new(2)?), ly, &at.da);
    let rule = crate::quadrature::unit_rule(48);
    let mut total = 0.0;
    for (side, sign) in [(fields::Side::Upper, 1.0), (fields::Side::Lower, -1.0)] {
        for &(x, wx) in &rule {
            for &(s, wy) in &rule {
                let [u, v] = flow.velocity(x, sign * s * ly / 2.0, side);
                total += wx * wy * (ly / 2.0) * u.hypot(v);
            }
        }
    }
    Ok(total / ly)
}

/// DYN-12: the paper's scaling of the mean fluid speed at t_p (sec. moderate-time, after eq.
/// energies-Ek-Ef): "v(t_p) ~ (Delta/l)^(1/2)" (no lambda) for lambda >> 1, "~ (lambda
/// Delta/l)^(1/2)" for lambda << 1, and so v(lambda << 1) << v(lambda >> 1). The mean speed is
/// computed from the flow itself, not from E_f (the paper's estimate).
fn dyn12(_: &Case) -> Result<Vec<Entry>, Error> {
    let v = |l| mean_speed_at_peak(l);
    let (s3, s4) = (v(1e3)?, v(1e4)?);
    let (f3, f4) = (v(1e-3)?, v(1e-4)?);
    let exponent = (f3 / f4).ln() / 10f64.ln();
    let label = "L_y=2, Delta=0.01, v0/vcr=0.01, N=2";
    let route = "DOP853 integration of eq. eom-An to t_p; Gauss-Legendre quadrature of |grad phi| over the chamber at t_p";
    Ok(vec![
        entry("DYN-12a", "energies-Ek-Ef", &format!("lambda = 1e3, 1e4, {label}"), &format!("solid-dominated: mean speed independent of lambda: v(1e4)/v(1e3) (v = {s3:.5}, {s4:.5})"), Rule::Qualitative, 1.0, s4 / s3)
            .route(route)
            .statement(),
        entry("DYN-12b", "energies-Ek-Ef", &format!("lambda = 1e-4, 1e-3, {label}"), &format!("fluid-dominated: mean speed ~ lambda^p, p from lambda = 1e-4 to 1e-3 (v = {f4:.5}, {f3:.5})"), Rule::Qualitative, 0.5, exponent)
            .route(route)
            .statement(),
        entry("DYN-12c", "energies-Ek-Ef", label, "v(lambda = 1e-3)/v(lambda = 1e3) <= 1 ('the opposite relationship')", Rule::Bound, 1.0, f3 / s3)
            .route(route)
            .statement(),
    ])
}

fn dyn3(case: &Case) -> Result<Vec<Entry>, Error> {
    let v0 = case.v0_ratio * statics::v_critical(case.delta);
    let sigma = stability::growth_rate_n2(case.lambda, case.ly);
    let integral = closed::peak_time_integral(case.delta, case.ly, sigma, v0)?;
    let s = peak(case)?;
    Ok(vec![entry("DYN-3", "sigma-tp-analytic", &case.label(), "sigma t_p: eq. sigma-tp-analytic (tanh-sinh) vs the N = 2 simulation's first minimum of E_sh^p", Rule::Qualitative, integral, need(s.sigma_t_peak, "t_p")?)
        .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output: sigma times the first minimum of E_sh^p")
        .cites(&[ids::PEAK_TIME_INTEGRAL])])
}

/// $c$ from $N = 2$ simulations: $\exp(\sigma t_p - \ln(\Delta^{1/2}/v_{du}(0)))$ at
/// $v_{du}(0) = 10^{-5}v_{du}^{cr}$, where the $O(v_{du}(0)^2/\Delta)$ remainder is ~1e-12 and
/// the integration's error (rtol 1e-12 over sigma t_p ~ 15) ~1e-10.
fn simulated_constant(lambda: f64, delta: f64) -> Result<f64, Error> {
    let ratio = 1e-5;
    let (s, _) = sim(2, lambda, 2.0, delta, ratio, Until::Peak, false)?;
    let v0 = ratio * statics::v_critical(delta);
    Ok((need(s.sigma_t_peak, "t_p")? - (delta.sqrt() / v0).ln()).exp())
}

fn dyn4(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let solid = 3f64.sqrt() * PI * PI;
    // c from the paper's integral as v0 -> 0: sigma t_p - ln(Delta^(1/2)/v0) at v0 = 1e-9 v_cr.
    let v0 = 1e-9 * statics::v_critical(delta);
    let st = closed::peak_time_integral(delta, 2.0, solid, v0)?;
    let c_integral = (st - (delta.sqrt() / v0).ln()).exp();
    // The solid-dominated limit of the N = 2 dynamics, by simulation at lambda = 1e6.
    let c_solid = simulated_constant(1e6, delta)?;
    let solid_label = "lambda=1e6, L_y=2, Delta=0.01, N=2, v0 = 1e-5 v_cr";
    let sim_route = "DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p at v0 = 1e-5 v_cr: c = exp(sigma t_p - ln(Delta^(1/2)/v0))";
    let mut out = vec![
        entry("DYN-4a", "scaling-sigma-tp", solid_label, "the paper's c ~ 2.9 vs the N = 2 dynamics' constant in the solid-dominated limit", Rule::Qualitative, claimed(ids::PRINTED_PEAK_CONSTANT, closed::PAPER_PEAK_CONSTANT), c_solid)
            .route(sim_route)
            .cites(&[ids::PRINTED_PEAK_CONSTANT]),
        entry("DYN-4c", "sigma-tp-analytic", "Delta=0.01, sigma = sqrt(3) pi^2, v0 = 1e-9 v_cr", "the constant of the printed integral (tanh-sinh at v0 = 1e-9 v_cr) vs the N = 2 dynamics' constant", Rule::Qualitative, c_integral, c_solid)
            .route(sim_route)
            .statement(),
        entry("DYN-4d", "exp-sigma-tp-2", solid_label, "the Discussion's constant pi sqrt(3(15+2 pi^2))/(3+pi^2) v_cr/Delta^(1/2) = 2 vs the N = 2 dynamics' constant", Rule::Qualitative, closed::discussion_peak_constant(), c_solid)
            .route(sim_route)
            .cites(&[ids::DISCUSSION_PEAK_CONSTANT]),
        entry("DYN-4e", "scaling-sigma-tp", solid_label, "the slip that reproduces the printed 2.9: sqrt(2) times the exact constant", Rule::Decimal { unit: 0.1 }, claimed(ids::PRINTED_PEAK_CONSTANT, closed::PAPER_PEAK_CONSTANT), 2f64.sqrt() * c_solid)
            .route(sim_route)
            .beyond_the_paper(),
        entry("DYN-4f", "sigma-tp-analytic", "Delta=0.01, sigma = sqrt(3) pi^2, v0 = 1e-9 v_cr", "derived closed form of the printed integral's constant (4/pi) sqrt((3+pi^2)/8) 4 (2-sqrt3)^(sqrt3/2) exp(-acosh(32/(pi sqrt(8(3+pi^2))))) vs the integral", Rule::Identity { rtol: 1e-6, why: "the integral at v0 = 1e-9 v_cr carries an O(v0) remainder" }, closed::derived_peak_constant(), c_integral)
            .route("tanh-sinh quadrature of eq. sigma-tp-analytic at v0 = 1e-9 v_cr")
            .cites(&[ids::INTEGRAL_PEAK_CONSTANT])
            .beyond_the_paper(),
    ];
    for lambda in [1e-3, 1e-1, 1.0, 10.0, 1e3] {
        out.push(
            entry("DYN-4b", "scaling-sigma-tp", &format!("lambda={lambda}, L_y=2, Delta=0.01, N=2, v0 = 1e-5 v_cr"), "the exact constant c(lambda, L_y) derived here (docs/derivations.md 1) vs N = 2 simulations", Rule::Identity { rtol: 1e-8, why: "the O(v0^2/Delta) remainder ~1e-12 and the integration's ~1e-10" }, closed::peak_constant(lambda, 2.0), simulated_constant(lambda, delta)?)
                .route(sim_route)
                .cites(&[ids::EXACT_PEAK_CONSTANT])
                .beyond_the_paper(),
        );
    }
    Ok(out)
}

fn dyn5(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for ratio in [1e-2, 1e-4] {
        let mut values = Vec::new();
        for lambda in crate::sampling::logspace(1e-3, 1e3, 13) {
            let (s, _) = sim(2, lambda, 2.0, 0.01, ratio, Until::Peak, false)?;
            values.push(need(s.sigma_t_peak, "t_p")?);
        }
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        out.push(entry(
            "DYN-5a",
            "tp-vs-lambda",
            &format!("Delta=0.01, L_y=2, v0={ratio} v_cr, N=2, 13 lambdas in [1e-3, 1e3]"),
            "'less than 5%': (max - min)/min of sigma t_p",
            Rule::Bound,
            claimed(ids::PRINTED_TP_SPREAD, 0.05),
            (hi - lo) / lo,
        )
            .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output at 13 lambdas")
            .cites(&[ids::PRINTED_TP_SPREAD]));
    }
    out.push(
        entry(
            "DYN-5b",
            "tp-vs-lambda",
            "lambda=1e-3, L_y=2",
            "sigma at the lower end against the printed 0.4",
            Rule::Decimal { unit: 0.1 },
            claimed(ids::PRINTED_SIGMA_LOW, 0.4),
            stability::growth_rate_n2(1e-3, 2.0),
        )
        .route("eq. growth-rate-2nd-app evaluated at lambda = 1e-3")
        .cites(&[ids::PRINTED_SIGMA_LOW]),
    );
    out.push(
        entry(
            "DYN-5c",
            "tp-vs-lambda",
            "lambda=1e3, L_y=2",
            "sigma at the upper end against sqrt(3) pi^2",
            Rule::Qualitative,
            stability::growth_rate_limits(1e3, 2.0).0,
            stability::growth_rate_n2(1e3, 2.0),
        )
        .route("eq. growth-rate-2nd-app evaluated at lambda = 1e3")
        .cites(&[ids::GROWTH_RATE_SOLID]),
    );
    Ok(out)
}

fn dyn6(case: &Case) -> Result<Vec<Entry>, Error> {
    let tr = Truncation::new(2)?;
    let c = Coefficients::new(tr);
    let (a, acc) = ([0.021, 0.028], [-3.1, 1.7]);
    let label = case.label();
    Ok(vec![
        entry(
            "DYN-6a",
            "pud-vs-vdu-moderate",
            &label,
            "pbar_ud = (2 L_y/(pi lambda)) A_1'' vs the pressure field integrated along the sheet",
            EXACT,
            closed::mean_pressure_n2(case.lambda, case.ly, acc[0]),
            fields::mean_pressure_difference(&c, case.ly, case.lambda, &acc),
        )
            .route("Gauss-Legendre integral along the sheet of the pressure jump of the potentials of eq. phi-i-after-min (rounds like the closed form at N = 2)")
            .cites(&[ids::PBAR_N2]),
        entry(
            "DYN-6b",
            "pud-vs-vdu-moderate",
            &label,
            "v_du = 4 A_1/pi vs 2 int y (quadrature)",
            EXACT,
            closed::volume_n2(a[0]),
            fields::volume_difference(&a),
        )
            .route("Gauss-Legendre quadrature 2 int y of eq. ysh-exp (rounds like the closed form)")
            .cites(&[ids::VDU_N2]),
    ])
}

fn dyn7(case: &Case) -> Result<Vec<Entry>, Error> {
    let label = case.label();
    let s = peak(case)?;
    let p = need(s.p_bar_peak, "t_p")?;
    let mut out = vec![entry(
        "DYN-7a",
        "maximum-ave-pud",
        &label,
        "pbar_ud(t_p): closed form vs N = 2 simulation",
        Rule::Qualitative,
        closed::peak_pressure(case.delta, case.lambda, case.ly),
        p,
    )
    .route(
        "DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output",
    )
    .cites(&[ids::PEAK_PRESSURE])];
    if case.ly == 2.0 && case.delta == 0.01 {
        if case.lambda == 0.01 {
            out.push(entry(
                "DYN-7b",
                "pud-vs-vdu-moderate",
                &label,
                "figure value 'about -200' vs the N = 2 simulation",
                Rule::Decimal { unit: 100.0 },
                claimed(ids::PRINTED_PEAK_PRESSURE, -200.0),
                p,
            )
                .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output")
                .cites(&[ids::PRINTED_PEAK_PRESSURE]));
        }
        if case.lambda == 100.0 {
            out.push(entry(
                "DYN-7c",
                "pud-vs-vdu-moderate",
                &label,
                "figure value 'about -1' vs the N = 2 simulation",
                Rule::Decimal { unit: 1.0 },
                claimed(ids::PRINTED_PEAK_PRESSURE, -1.0),
                p,
            )
                .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output")
                .cites(&[ids::PRINTED_PEAK_PRESSURE]));
            // The limits against N = 2 simulations far into each regime.
            let far = |lambda: f64| -> Result<f64, Error> {
                let (s, _) = sim(
                    2,
                    lambda,
                    case.ly,
                    case.delta,
                    case.v0_ratio,
                    Until::Peak,
                    false,
                )?;
                need(s.p_bar_peak, "t_p")
            };
            let (solid, _) = closed::peak_pressure_limits(case.delta, 1e4, case.ly);
            out.push(entry(
                "DYN-7d",
                "maximum-ave-pud",
                "lambda=1e4, L_y=2, N=2",
                "solid-dominated limit -48 pi^2 L_y Delta^(1/2)/lambda vs the N = 2 simulation",
                Rule::Qualitative,
                solid,
                far(1e4)?,
            )
                .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output at lambda = 1e4")
                .cites(&[ids::PEAK_PRESSURE_SOLID]));
            let (_, fluid) = closed::peak_pressure_limits(case.delta, 1e-4, case.ly);
            out.push(entry("DYN-7e", "maximum-ave-pud", "lambda=1e-4, L_y=2, N=2", "fluid-dominated limit -(27 pi^5/8) L_y Delta^(1/2)/tanh(pi L_y/2) vs the N = 2 simulation", Rule::Qualitative, fluid, far(1e-4)?)
                .route("DOP853 integration of eq. eom-An (N = 2, rtol 1e-12) to t_p, located on the dense output at lambda = 1e-4")
                .cites(&[ids::PEAK_PRESSURE_FLUID]));
        }
    }
    Ok(out)
}

/// Where the paper's "close to the asymmetric-to-symmetric transition" begins: within 10% of
/// $v_{du}^{cr}$ (the qualitative rule's 10% applied to the distance from the transition; the
/// paper gives no number).
pub const NEAR_TRANSITION: f64 = 0.9;

/// The departure of the dynamic $\bar p_{ud}$-$v_{du}$ relation from the static one in the
/// fluid-dominated case (N = 2, $\lambda = 0.01$, $\Delta = 0.01$, $L_y = 2$,
/// $v_{du}(0) = 0.01v_{du}^{cr}$), on the dense output every $10^{-3}$ in time up to $t_p$:
/// $(v_{du}/v_{du}^{cr}, |\bar p_{dyn} - p_{static}(v_{du})|/p_{static}(v_{du}^{cr}))$ for
/// $v_{du} > 0.1v_{du}^{cr}$, in time order.
pub fn static_departure() -> Result<Vec<(f64, f64)>, Error> {
    let delta = 0.01;
    let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(0.01, 2.0)?);
    let (_, samples) = simulate(
        &m,
        InitialVolume::from_ratio(Excess::new(delta)?, 0.01)?,
        Options {
            record: true,
            sample_dt: Some(1e-3),
            ..Options::default()
        },
    )?;
    let vcr = statics::v_critical(delta);
    let d = Excess::new(delta)?;
    let scale = statics::asymmetric_pressure(vcr);
    let mut out = Vec::new();
    for s in samples
        .iter()
        .filter(|s| s.v_du > 0.1 * vcr && s.v_du < statics::v_limit(delta))
    {
        let stat = StaticState::solve(InitialVolume::new(d, s.v_du)?)?.p_ud();
        out.push((s.v_du / vcr, (s.p_bar - stat).abs() / scale));
    }
    Ok(out)
}

fn dyn8(_: &Case) -> Result<Vec<Entry>, Error> {
    let curve = static_departure()?;
    let worst = |keep: &dyn Fn(f64) -> bool| {
        curve
            .iter()
            .filter(|(v, _)| keep(*v))
            .map(|&(_, d)| d)
            .fold(0.0f64, f64::max)
    };
    let far = worst(&|v| v < NEAR_TRANSITION);
    let near = worst(&|v| v >= NEAR_TRANSITION);
    let route = "DOP853 integration of eq. eom-An (N = 2) sampled every 1e-3 on its dense output up to t_p, each sample against the static branch solved at its v_du";
    let label = |range: &str| format!("lambda=0.01, L_y=2, N=2, {range}, {} samples", curve.len());
    Ok(vec![
        entry("DYN-8a", "pud-vs-vdu-moderate", &label(&format!("0.1 v_cr < v < {NEAR_TRANSITION} v_cr")), "'approximately follows the static solution' away from the transition: 1 + max |pbar_dyn - p_static|/p_static(v_cr)", Rule::Qualitative, 1.0, 1.0 + far)
            .route(route)
            .statement(),
        entry("DYN-8b", "pud-vs-vdu-moderate", &label(&format!("v > {NEAR_TRANSITION} v_cr")), "'deviations close to the transition': the deviation there exceeds the one away from it", Rule::Bound, near, far)
            .route(route)
            .statement(),
    ])
}

fn dyn9(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for lambda in [100.0, 0.1] {
        let (a, _) = sim(2, lambda, 2.0, 0.01, 0.01, Until::FirstMax, false)?;
        let (b, _) = sim(3, lambda, 2.0, 0.01, 0.01, Until::FirstMax, false)?;
        let label = format!("lambda={lambda}, L_y=2, Delta=0.01, v0=0.01 v_cr");
        out.extend(first_maxima(
            ["DYN-9a", "DYN-9b"],
            &label,
            "N = 2 vs N = 3",
            &a,
            &b,
        )?);
    }
    Ok(out)
}

/// The first maximum of y(1/2, t) of two runs `a` and `b` (figure ysh-half-two-lambda),
/// height and time, compared as `versus`.
pub(super) fn first_maxima(
    ids: [&str; 2],
    label: &str,
    versus: &str,
    a: &Summary,
    b: &Summary,
) -> Result<[Entry; 2], Error> {
    Ok([
        entry(
            ids[0],
            "ysh-half-two-lambda",
            label,
            &format!("first maximum of y(1/2, t): {versus}"),
            Rule::Qualitative,
            need(a.midpoint_max, "first maximum")?,
            need(b.midpoint_max, "first maximum")?,
        )
        .route(format!("both runs integrated ({versus}), the first maximum of y(1/2, t) located on each run's interpolant"))
        .statement(),
        entry(
            ids[1],
            "ysh-half-two-lambda",
            label,
            &format!("time of that maximum: {versus}"),
            Rule::Qualitative,
            need(a.midpoint_max_t, "first maximum")?,
            need(b.midpoint_max_t, "first maximum")?,
        )
        .route(format!("both runs integrated ({versus}), the time of the first maximum located on each run's interpolant"))
        .statement(),
    ])
}

/// The sign history of $\bar p_{ud}(t)$ up to $t_p$ on the dense output (N = 2, $\Delta = 0.01$,
/// $L_y = 2$, $v_{du}(0) = 0.01v_{du}^{cr}$), in both regions.
fn dyn10(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for lambda in [0.01, 100.0] {
        let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(lambda, 2.0)?);
        let (s, samples) = simulate(
            &m,
            InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)?,
            Options {
                record: true,
                sample_dt: Some(1e-3 / stability::growth_rate_n2(lambda, 2.0)),
                ..Options::default()
            },
        )?;
        let tp = need(s.t_peak, "t_p")?;
        let p: Vec<f64> = samples
            .iter()
            .filter(|x| x.t > 0.0 && x.t <= tp)
            .map(|x| x.p_bar)
            .collect();
        let changes = p
            .windows(2)
            .filter(|w| w[0] > 0.0 && w[1] <= 0.0 || w[0] < 0.0 && w[1] >= 0.0)
            .count();
        let label = format!(
            "lambda={lambda}, L_y=2, Delta=0.01, N=2, {} dense samples to t_p",
            p.len()
        );
        let route = "DOP853 integration of eq. eom-An (N = 2) sampled every 1e-3/sigma on its dense output up to t_p";
        out.push(
            entry(
                "DYN-10a",
                "pud-vs-vdu-moderate",
                &label,
                "starts positive: -pbar_ud at the first sample <= 0",
                Rule::Bound,
                0.0,
                -p[0],
            )
            .route(route)
            .statement(),
        );
        out.push(
            entry(
                "DYN-10b",
                "pud-vs-vdu-moderate",
                &label,
                "one sign change before t_p: |changes - 1| <= 0",
                Rule::Bound,
                0.0,
                (changes as f64 - 1.0).abs(),
            )
            .route(route)
            .statement(),
        );
        out.push(
            entry(
                "DYN-10c",
                "pud-vs-vdu-moderate",
                &label,
                "negative at t_p: pbar_ud(t_p) <= 0",
                Rule::Bound,
                0.0,
                need(s.p_bar_peak, "t_p")?,
            )
            .route(route)
            .statement(),
        );
    }
    Ok(out)
}

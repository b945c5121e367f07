//! DIS: the Discussion's caveats (sec. discussion) as computed statements, with the extension
//! models of `small/channel.rs` and `small/damped.rs` (issue 17, part C).
//!
//! The paper anticipates, without computing it, that "a narrow transition channel will slow
//! down the dynamics and decrease the growth rate" and that "if the pressure drop in the
//! channel is much smaller than pbar(t_p), it will have a negligible effect on the dynamics".
//! Both are tested here at N = 8 (L_y = 2, Delta = 0.01, v_du(0) = 0.01 v_cr) for a channel's
//! inertance and its resistance apart, because the two act differently (method A5: an inertance
//! loads the sheet through the pressure drop itself, a resistance through the energy it takes
//! during the growth, when the pressures are small).

use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::ids;
use crate::small::channel::{flux_weights, growth_rate_n2, pressure_drop_ratio, Channel};
use crate::small::damped::DampedSpectrum;
use crate::small::dynamics::{growth_rate_with_channel, simulate_with_channel, Options, Until};
use crate::small::matrices::ModalMatrices;
use crate::{About, Chamber, Error, Excess, InitialVolume, Truncation};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "DIS-1", labels: "discussion", statement: "a narrow transition channel slows down the dynamics and decreases the growth rate", scope: Scope::Global, run: std::sync::Arc::new(dis1) },
        Claim { id: "DIS-2", labels: "discussion", statement: "a channel whose pressure drop is much smaller than |pbar(t_p)| has a negligible effect on the dynamics (inertance and resistance apart)", scope: Scope::Global, run: std::sync::Arc::new(dis2) },
    ]
}

const LY: f64 = 2.0;
const N: usize = 8;

fn matrices(n: usize, lambda: f64) -> Result<ModalMatrices, Error> {
    Ok(ModalMatrices::new(
        Truncation::new(n)?,
        Chamber::new(lambda, LY)?,
    ))
}

/// A run to t_p with the channel, recorded every `dt` (for the largest channel pressure drop).
struct Run {
    t_peak: f64,
    p_peak: f64,
    largest_drop: f64,
    largest_flux: f64,
}

fn run(m: &ModalMatrices, channel: Channel) -> Result<Run, Error> {
    let v0 = InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)?;
    let options = Options {
        record: true,
        sample_dt: Some(5e-3),
        ..Options::default()
    };
    let (s, samples) = simulate_with_channel(m, channel, v0, options, &mut |_, _| {})?;
    let w0 = flux_weights(m);
    let mut model =
        crate::small::dynamics::ModalSystem::with_channel(m, Excess::new(0.01)?, channel)?;
    let (mut largest, mut flux) = (0.0f64, 0.0f64);
    let mut acc = vec![0.0; w0.len()];
    for x in &samples {
        model.acceleration(&x.a, &x.da, &mut acc);
        largest = largest.max(model.channel_pressure_drop(&x.da, &acc).abs());
        flux = flux.max(model.flux(&x.da).abs());
    }
    let need = |v: Option<f64>| super::dyn_claims::need(v, "t_p");
    Ok(Run {
        t_peak: need(s.t_peak)?,
        p_peak: need(s.p_bar_peak)?,
        largest_drop: largest,
        largest_flux: flux,
    })
}

/// DIS-1: the growth rate (damped eigen-solve) and t_p (simulation) with a narrow channel
/// (iota = 2, r = 2: a channel as long as the chamber is high, with a resistance) against
/// the paper's chamber, over the regimes.
fn dis1(_: &Case) -> Result<Vec<Entry>, Error> {
    let channel = Channel::new(2.0, 2.0, 0.0)?;
    let mut out = Vec::new();
    for lambda in [0.01, 0.1, 10.0] {
        let m = matrices(N, lambda)?;
        let label = format!("lambda={lambda}, L_y=2, N=8, iota = 2, r = 2");
        let (s0, s1) = (
            growth_rate_with_channel(&m, Channel::none())?,
            growth_rate_with_channel(&m, channel)?,
        );
        out.push(
            entry("DIS-1a", "discussion", &label, &format!("decreases the growth rate: sigma with / without the channel <= 1 ({s1:.5} / {s0:.5})"), Rule::Bound, 1.0, s1 / s0)
                .route("quadratic eigenproblem on the constraint's tangent space (companion linearization, faer's eigen-solve) against the undamped symmetric pencil")
                .statement(),
        );
        let (r0, r1) = (run(&m, Channel::none())?, run(&m, channel)?);
        out.push(
            entry("DIS-1b", "discussion", &label, &format!("slows down the dynamics: t_p without / with the channel <= 1 ({:.5} / {:.5})", r0.t_peak, r1.t_peak), Rule::Bound, 1.0, r0.t_peak / r1.t_peak)
                .route("DOP853 integration of eq. eom-An with the channel's inertia and Rayleigh force, to t_p")
                .statement(),
        );
    }
    // The project's N = 2 closed form (A.5) against the growth measured in a simulation's
    // linear phase (v_du(0) = 1e-6 v_cr; sigma from v_du at sigma t = 6 and 8, where the
    // decaying root's share is below e^-12).
    let lambda = 0.1;
    let m2 = matrices(2, lambda)?;
    let closed = growth_rate_n2(lambda, LY, channel);
    let v0 = InitialVolume::from_ratio(Excess::new(0.01)?, 1e-6)?;
    let (t1, t2) = (6.0 / closed, 8.0 / closed);
    let options = Options {
        until: Until::Time(t2 * 1.01),
        record: true,
        sample_dt: Some(t2 - t1),
        ..Options::default()
    };
    let (_, samples) = simulate_with_channel(&m2, channel, v0, options, &mut |_, _| {})?;
    let at = |t: f64| -> Result<f64, Error> {
        samples
            .iter()
            .find(|s| (s.t - t).abs() < 1e-9 * t)
            .map(|s| s.v_du)
            .ok_or_else(|| Error::Numerical {
                what: "simulation",
                why: format!("no sample at t = {t}"),
            })
    };
    // About the second mode (v_du = 0) the run from rest at v0 is
    // v_du = v0 (s2 e^{s1 t} - s1 e^{s2 t})/(s2 - s1): the growing root alone by sigma t = 6.
    let measured = (at(t2)? / at(t1)?).ln() / (t2 - t1);
    out.push(
        entry("DIS-1c", "discussion", "lambda=0.1, L_y=2, N=2, iota = 2, r = 2", "eq. (A.5) of the method, sigma(lambda, L_y, iota, r), vs the growth of v_du between sigma t = 6 and 8 of a simulation", Rule::Identity { rtol: 1e-4, why: "the decaying root's share e^-12 and the O(v0^2) nonlinearity at v0 = 1e-6 v_cr" }, closed, measured)
            .route("DOP853 integration of eq. eom-An with the channel (N = 2, v_du(0) = 1e-6 v_cr), dense output at two times of the linear phase")
            .cites(&[ids::CHANNEL_GROWTH_N2])
            .beyond_the_paper(),
    );
    // And the same closed form against the quadratic eigenproblem at N = 2 (the general-N code).
    let ds = DampedSpectrum::new(
        &channel.matrices(&m2),
        &channel.rayleigh(&channel.matrices(&m2)),
        About::Second,
        Excess::new(0.01)?,
    )?;
    out.push(
        entry("DIS-1d", "discussion", "lambda=0.1, L_y=2, N=2, iota = 2, r = 2", "eq. (A.5) vs the quadratic eigenproblem's largest real root (general-N code at N = 2)", Rule::Identity { rtol: 1e-10, why: "companion eigen-solve at round-off" }, closed, ds.growth_rate())
            .route("quadratic eigenproblem on the constraint's tangent space (companion linearization, faer's eigen-solve)")
            .cites(&[ids::CHANNEL_GROWTH_N2])
            .beyond_the_paper(),
    );
    Ok(out)
}

/// The resistance whose largest pressure drop over the run to t_p is `share` of the paper's
/// |pbar(t_p)|: bisection in ln r (the largest drop r max|Q| grows with r) from the bracket
/// [r0/2, 100 r0] around the estimate r0 = share |pbar| / max|Q| of the paper's run, 16 halvings
/// (r to 1e-4 relative).
fn resistance_for(
    m: &ModalMatrices,
    share: f64,
    target: f64,
    largest_flux: f64,
) -> Result<(f64, Run), Error> {
    let r0 = share * target / largest_flux;
    let (mut lo, mut hi) = ((0.5 * r0).ln(), (100.0 * r0).ln());
    for _ in 0..16 {
        let mid = 0.5 * (lo + hi);
        let r = run(m, Channel::new(0.0, mid.exp(), 0.0)?)?;
        if r.largest_drop < share * target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let r = (0.5 * (lo + hi)).exp();
    Ok((r, run(m, Channel::new(0.0, r, 0.0)?)?))
}

/// DIS-2: "much smaller" read as a channel whose largest pressure drop over the run is 5% of
/// the paper's |pbar(t_p)| (one twentieth); "negligible" as a relative change of t_p no larger
/// than that 5%. For a pure inertance the ratio of the drop to the load is iota/(L_y + iota) at
/// all times (method A5.3), so iota = 0.05 L_y/0.95; a resistance is found by bisection.
fn dis2(_: &Case) -> Result<Vec<Entry>, Error> {
    const SHARE: f64 = 0.05;
    let mut out = Vec::new();
    for lambda in [0.01, 0.1, 10.0] {
        let m = matrices(N, lambda)?;
        let paper = run(&m, Channel::none())?;
        let target = paper.p_peak.abs();
        let iota = SHARE * LY / (1.0 - SHARE);
        let inertance = Channel::new(iota, 0.0, 0.0)?;
        let ri = run(&m, inertance)?;
        let label = format!(
            "lambda={lambda}, L_y=2, N=8, iota = {iota:.4}: drop/load = {:.4}",
            ri.largest_drop / ri.p_peak.abs()
        );
        out.push(
            entry(
                "DIS-2a",
                "discussion",
                &label,
                &format!(
                    "inertance: |t_p(iota)/t_p - 1| <= 5% (t_p = {:.5} -> {:.5})",
                    paper.t_peak, ri.t_peak
                ),
                Rule::Bound,
                SHARE,
                (ri.t_peak / paper.t_peak - 1.0).abs(),
            )
            .route(
                "DOP853 integration of eq. eom-An with and without the channel's inertance, to t_p",
            )
            .statement(),
        );
        // Not anticipated by the paper: the load on the sheet grows, |pbar| ~ L_y + iota; at
        // N = 2 exactly 1 - pbar(t_p; 0)/pbar(t_p; iota) = R = iota/(L_y + iota) (method A.7),
        // checked there; the N = 8 ratio is printed beside it.
        let m2 = matrices(2, lambda)?;
        let (p2, p2i) = (
            run(&m2, Channel::none())?.p_peak,
            run(&m2, inertance)?.p_peak,
        );
        out.push(
            entry("DIS-2c", "discussion", &format!("lambda={lambda}, L_y=2, N=2, iota = {iota:.4}"), &format!("the load on the sheet grows with the inertance: 1 - pbar(t_p; 0)/pbar(t_p; iota) vs R = iota/(L_y + iota) (at N = 8: {:.4})", 1.0 - paper.p_peak / ri.p_peak), Rule::Identity { rtol: 1e-9, why: "exact at N = 2 (the O(v0^2) defect cancels in the ratio); the integrator's tolerance" }, pressure_drop_ratio(LY, inertance), 1.0 - p2 / p2i)
                .route("DOP853 integration of eq. eom-An at N = 2 with and without the channel's inertance, to t_p")
                .cites(&[ids::CHANNEL_PRESSURE_RATIO])
                .beyond_the_paper(),
        );
        let (r, rr) = resistance_for(&m, SHARE, target, paper.largest_flux)?;
        let label = format!(
            "lambda={lambda}, L_y=2, N=8, r = {r:.4}: max|r Q| = {:.4} |pbar_paper(t_p)|",
            rr.largest_drop / target
        );
        out.push(
            entry("DIS-2b", "discussion", &label, &format!("resistance: |t_p(r)/t_p - 1| <= 5% (t_p = {:.5} -> {:.5}; |pbar(t_p)| {:.2} -> {:.2})", paper.t_peak, rr.t_peak, target, rr.p_peak.abs()), Rule::Bound, SHARE, (rr.t_peak / paper.t_peak - 1.0).abs())
                .route("DOP853 integration of eq. eom-An with and without the channel's Rayleigh force, to t_p; r by bisection on the largest pressure drop")
                .statement(),
        );
    }
    Ok(out)
}

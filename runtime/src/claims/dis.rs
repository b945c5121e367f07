//! DIS: the Discussion's caveats (sec. discussion) as computed statements, with the extension
//! models of `small/channel.rs` and `small/damped.rs`.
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
        Claim { id: "DIS-3", labels: "discussion", statement: "the theory agrees with the viscous equations at high Reynolds numbers, where energy dissipation is rather small (the PET example, Re ~ 1e3)", scope: Scope::Global, run: std::sync::Arc::new(dis3) },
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
            .ok_or(Error::NotReached {
                what: "simulation",
                event: "a sample at the requested time",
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
/// |pbar(t_p)|: the secant method on ln(largest drop) against ln r (a smooth, increasing,
/// nearly linear relation) from the estimate r0 = share |pbar| / max|Q| of the paper's run and
/// 2 r0, to 1e-6 relative in the drop (at most 20 iterations, else an error).
fn resistance_for(
    m: &ModalMatrices,
    share: f64,
    target: f64,
    largest_flux: f64,
) -> Result<(f64, Run), Error> {
    let goal = (share * target).ln();
    let f = |ln_r: f64| -> Result<(f64, Run), Error> {
        let run = run(m, Channel::new(0.0, ln_r.exp(), 0.0)?)?;
        Ok((run.largest_drop.ln() - goal, run))
    };
    let r0 = (share * target / largest_flux).ln();
    let (mut x0, mut x1) = (r0, r0 + 2f64.ln());
    let (mut f0, _) = f(x0)?;
    let (mut f1, mut last) = f(x1)?;
    for _ in 0..20 {
        if f1.abs() < 1e-6 {
            return Ok((x1.exp(), last));
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        (x0, f0) = (x1, f1);
        x1 = x2;
        (f1, last) = f(x1)?;
    }
    Err(Error::NotConverged {
        what: "DIS-2 resistance for a 5% pressure drop",
        iterations: 20,
    })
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

/// The PET-in-water example of the Discussion with water's viscosity (1.0e-3 Pa s at 20 C):
/// its nondimensional chamber and eps = (nu t*)^(1/2)/L.
fn pet_example() -> Result<(ModalMatrices, Excess, f64), Error> {
    let p = crate::units::pet_in_water();
    let s = p.scales()?;
    let nu = 1.0e-3 / p.fluid_density;
    let eps = (nu * s.t_star).sqrt() / p.sheet_length;
    let m = ModalMatrices::new(Truncation::new(N)?, Chamber::new(s.lambda, s.ly)?);
    Ok((m, Excess::new(s.delta)?, eps))
}

/// DIS-3: the inviscid theory as the limit of the viscous one (method part B), and the size
/// of the losses at the paper's example. "Rather small" is read as less than 5% of the released
/// energy dissipated by t_p; "agrees" as sigma and t_p changed by less than 1%.
fn dis3(_: &Case) -> Result<Vec<Entry>, Error> {
    use crate::small::damped::{first_order_shift, Losses};
    use crate::small::dynamics::simulate_with_losses;
    use crate::small::stokes::{decay_rate_n2, growth_shift_n2, Viscous};
    let viscous = |eps: f64, span: Option<f64>| -> Result<Losses, Error> {
        Ok(Losses {
            viscous: Viscous::new(eps, span)?,
            ..Losses::none()
        })
    };
    let mut out = Vec::new();
    // The limit: (sigma(eps)/sigma_0 - 1)/eps converges as eps -> 0 (N = 8, lambda = 0.1).
    let m = matrices(N, 0.1)?;
    let s0 = growth_rate_with_channel(&m, Channel::none())?;
    let slope = |eps: f64| -> Result<f64, Error> {
        Ok((viscous(eps, None)?.growth_rate(&m)? / s0 - 1.0) / eps)
    };
    let (k3, k4, k5) = (slope(1e-3)?, slope(1e-4)?, slope(1e-5)?);
    out.push(
        entry("DIS-3a", "discussion", "lambda=0.1, L_y=2, N=8, eps = 1e-3, 1e-4, 1e-5", &format!("agrees in the limit: (sigma(eps)/sigma - 1)/eps converges (-> {k5:.5}); ratio of the slopes at eps = 1e-4 and 1e-3"), Rule::Qualitative, 1.0, k4 / k3)
            .route("the quartic eigenproblem in s^(1/2) (exact for the fractional term) against the undamped pencil, along eps")
            .statement(),
    );
    // The paper's example.
    let (pm, d, eps) = pet_example()?;
    let v0 = InitialVolume::from_ratio(d, 0.01)?;
    let (inviscid, _) =
        simulate_with_losses(&pm, Losses::none(), v0, Options::default(), &mut |_, _| {})?;
    let (wet, _) = simulate_with_losses(
        &pm,
        viscous(eps, None)?,
        v0,
        Options::default(),
        &mut |_, _| {},
    )?;
    let need = |v: Option<f64>| super::dyn_claims::need(v, "t_p");
    let label = format!("PET in water, mu = 1e-3 Pa s: eps = {eps:.5}, N = 8, v0 = 0.01 v_cr");
    let lost = need(wet.loss(|l| l.dissipated_fraction))?;
    out.push(
        entry("DIS-3b", "discussion", &label, &format!("energy dissipation is rather small: (W_v/(3 pi^2 Delta))(t_p) <= 5% (of it {:.4} still in the layers' kinetic energy)", need(wet.loss(|l| l.layer_energy_fraction))?), Rule::Bound, 0.05, lost)
            .route("DOP853 integration of eq. eom-An with the Stokes layers' fractional term (sum of exponentials, 93 nodes), to t_p")
            .statement(),
    );
    let sp = growth_rate_with_channel(&pm, Channel::none())?;
    let sv = viscous(eps, None)?.growth_rate(&pm)?;
    out.push(
        entry(
            "DIS-3c",
            "discussion",
            &label,
            &format!(
                "the theory is accurate there: |t_p(eps)/t_p - 1| <= 1% (sigma changes by {:.3e})",
                sv / sp - 1.0
            ),
            Rule::Bound,
            0.01,
            (need(wet.t_peak)? / need(inviscid.t_peak)? - 1.0).abs(),
        )
        .route("DOP853 integration of eq. eom-An with and without the Stokes layers, to t_p")
        .statement(),
    );
    // Beyond the paper: the front and back walls of the example's 5 mm span.
    let span =
        crate::units::pet_in_water().chamber_width / crate::units::pet_in_water().sheet_length;
    let (walls, _) = simulate_with_losses(
        &pm,
        viscous(eps, Some(span))?,
        v0,
        Options::default(),
        &mut |_, _| {},
    )?;
    out.push(
        entry("DIS-3d", "discussion", &format!("{label}, span W = {span:.4} L"), &format!("with the front and back walls (not in the paper's 2-D model) the dissipation is still rather small: <= 5% ({:.2}x the 2-D model's {lost:.4})", need(walls.loss(|l| l.dissipated_fraction))? / lost), Rule::Bound, 0.05, need(walls.loss(|l| l.dissipated_fraction))?)
            .route("DOP853 integration with the Stokes layers of the sheet, the side walls and the front and back walls")
            .statement()
            .beyond_the_paper(),
    );
    // The first-mode quality factor at the example (exact root) and its first-order value.
    let (spectrum, mi, rayleigh, cd) = viscous(eps, None)?.spectrum(&pm, crate::About::First, d)?;
    let exact = spectrum
        .principal()
        .ok_or(Error::NoPrincipalMode {
            what: "linear stability",
            about: crate::About::First,
        })?
        .clone();
    let plain = DampedSpectrum::new(&mi, &rayleigh, crate::About::First, d)?;
    let p0 = plain.principal().ok_or(Error::NoPrincipalMode {
        what: "linear stability",
        about: crate::About::First,
    })?;
    let first = p0.s + first_order_shift(&mi, &rayleigh, &cd, p0);
    let q_exact = exact.s.im / (-2.0 * exact.s.re);
    out.push(
        entry("DIS-3e", "discussion", &label, &format!("the first mode's quality factor omega/(2 gamma) = {q_exact:.2} (exact root): first-order gamma vs the exact root's"), Rule::Qualitative, -first.re, -exact.s.re)
            .route("the quartic eigenproblem in s^(1/2) about the first mode against the first-order shift of the undamped mode (method B6)")
            .statement()
            .beyond_the_paper(),
    );
    // The N = 2 (M = 1) closed forms of the method against the quartic at small eps.
    let m2 = ModalMatrices::new(Truncation::with_fluid_modes(2, 1)?, Chamber::new(0.1, LY)?);
    let e = 1e-4;
    let cd2 = crate::small::stokes::slip_gram(2, 1, LY)? * (e / 0.2);
    let zero = nalgebra::DMatrix::zeros(2, 2);
    let d01 = Excess::new(0.01)?;
    let up = DampedSpectrum::with_stokes(&m2, &zero, Some(&cd2), crate::About::Second, d01)?
        .growth_rate();
    let s2 = DampedSpectrum::new(&m2, &zero, crate::About::Second, d01)?.growth_rate();
    out.push(
        entry("DIS-3f", "discussion", "lambda=0.1, L_y=2, N=2, M=1, eps = 1e-4", "the method's N = 2 delta sigma/sigma = -eps sigma^(-1/2) a_1/(1 + a_1) vs the quartic's exact root", Rule::Qualitative, growth_shift_n2(0.1, LY, 0.0, e, s2), up / s2 - 1.0)
            .route("the quartic eigenproblem in s^(1/2) at N = 2, M = 1 (general-N code)")
            .cites(&[ids::VISCOUS_GROWTH_N2])
            .beyond_the_paper(),
    );
    let one = DampedSpectrum::with_stokes(&m2, &zero, Some(&cd2), crate::About::First, d01)?;
    let g = -one.principal().map_or(f64::NAN, |p| p.s.re);
    out.push(
        entry("DIS-3g", "discussion", "lambda=0.1, L_y=2, N=2, M=1, eps = 1e-4", "the method's N = 2 first-mode decay rate gamma vs the quartic's exact root", Rule::Qualitative, decay_rate_n2(0.1, LY, e), g)
            .route("the quartic eigenproblem in s^(1/2) at N = 2, M = 1 about the first mode (general-N code)")
            .cites(&[ids::VISCOUS_DECAY_N2])
            .beyond_the_paper(),
    );
    Ok(out)
}

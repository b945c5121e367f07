//! `fluttering stability` and `fluttering sweep stability` (sec. early-time).

use super::ModelFlags;
use crate::output::{num, Format, Table};
use fluttering_runtime::small::matrices::{AddedMass, ModalMatrices, Parity};
use fluttering_runtime::small::stability::{compressibility, About, GrowthRates, Spectrum};
use fluttering_runtime::{Coefficients, Error, Excess};
use serde::Serialize;
use std::io::IsTerminal;

/// `--about 2|1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum AboutArg {
    /// The first buckling mode (frequency omega).
    #[value(name = "1")]
    First,
    /// The second buckling mode (growth rate sigma).
    #[value(name = "2")]
    Second,
}

impl AboutArg {
    fn about(self) -> About {
        match self {
            AboutArg::First => About::First,
            AboutArg::Second => About::Second,
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which buckling mode to linearize about.
    #[arg(long, value_enum)]
    pub about: AboutArg,
    /// Mass ratio lambda.
    #[arg(long)]
    pub lambda: f64,
    #[command(flatten)]
    pub model: ModelFlags,
    #[command(flatten)]
    pub choice: super::ModelChoice,
    /// Cosine modes of the finite model's basis, 4 to 128 (fluid panels: 5 per mode; default
    /// 32); the same name as `simulate --model finite --modes` (`--basis` is accepted as an
    /// alias). Finite model only: the small one ignores it with a warning, as it does `--delta`.
    #[arg(long, alias = "basis")]
    pub modes: Option<usize>,
    /// Excess length Delta (finite model only; default 0.01; the small-amplitude eigenvalues
    /// do not depend on it).
    #[arg(long)]
    pub delta: Option<f64>,
    #[command(flatten)]
    pub channel: super::ChannelFlags,
    #[command(flatten)]
    pub viscous: super::ViscousFlags,
    #[command(flatten)]
    pub out: crate::output::OutDir,
    /// Also solve the finite model in strong form (Chebyshev collocation of degree 2 x basis)
    /// and report its rate and the relative difference: the two discretizations' agreement.
    #[arg(long)]
    pub cross_check: bool,
}

#[derive(Serialize)]
struct FiniteOutput {
    model: &'static str,
    about: u8,
    delta: f64,
    lambda: f64,
    ly: f64,
    basis: usize,
    fluid_panels: usize,
    sigma: Option<f64>,
    omega: Option<f64>,
    mu: Vec<f64>,
    shape: Vec<[f64; 2]>,
    mass_asymmetry: f64,
    beta: Option<f64>,
    strong_form_rate: Option<f64>,
    discretization_difference: Option<f64>,
    /// The principal eigenvalue's relative error bound (the certificate; refused above 1e-8).
    residual: f64,
}

fn run_finite(args: &Args, format: Format) -> Result<String, Error> {
    use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics, Resolution};
    let about = args.about.about();
    let modes = args.modes.unwrap_or(32);
    let res = Resolution {
        modes,
        panels: 5 * modes,
        ..Resolution::STABILITY
    };
    let delta = Excess::new(args.delta.unwrap_or(0.01))?;
    let chamber = args.model.chamber(args.lambda)?;
    let s = FiniteProblem::new(delta, args.model.ly, about, res, Kinematics::Consistent)?
        .at(args.lambda)?;
    let strong = if args.cross_check {
        let sf = fluttering_runtime::finite::strong_form::strong_form(
            delta,
            chamber,
            about,
            2 * modes,
            res,
        )?;
        Some(sf.rate)
    } else {
        None
    };
    let difference = strong.map(|r| (r - s.rate).abs() / s.rate);
    let out = FiniteOutput {
        model: "finite",
        about: about.mode() as u8,
        delta: delta.get(),
        lambda: args.lambda,
        ly: args.model.ly,
        basis: res.modes,
        fluid_panels: res.panels,
        sigma: (about == About::Second).then_some(s.rate),
        omega: (about == About::First).then_some(s.rate),
        mu: s.mu.clone(),
        shape: s.shape.iter().map(|&(a, b)| [a, b]).collect(),
        mass_asymmetry: s.mass_asymmetry,
        beta: s.beta,
        strong_form_rate: strong,
        discretization_difference: difference,
        residual: s.residual,
    };
    let title = format!("finite-Delta linear stability about mode {}, Delta = {}, lambda = {}, L_y = {}, basis {}, fluid panels {}", out.about, out.delta, out.lambda, out.ly, res.modes, res.panels);
    let mut t = Table::new(title, &["quantity", "value"]);
    t.push(vec![
        if about == About::Second {
            "sigma"
        } else {
            "omega"
        }
        .into(),
        num(s.rate),
    ]);
    t.push(vec!["added-mass asymmetry".into(), num(s.mass_asymmetry)]);
    if let Some(b) = s.beta {
        t.push(vec!["beta".into(), num(b)]);
    }
    if let (Some(r), Some(d)) = (strong, difference) {
        t.push(vec!["strong-form rate".into(), num(r)]);
        t.push(vec!["relative difference".into(), num(d)]);
    }
    let mut sh = Table::new("eigenfunction y_hat(s)", &["s", "y_hat"]);
    let y_hat: Vec<f64> = s.shape.iter().map(|&(_, y)| y).collect();
    for (i, y) in crate::output::chop(&y_hat).iter().enumerate().step_by(4) {
        sh.push(vec![num(s.shape[i].0), num(*y)]);
    }
    let meta = [
        out.about.to_string(),
        num(out.delta),
        num(out.lambda),
        num(out.ly),
        res.modes.to_string(),
        res.panels.to_string(),
    ];
    let mut shape = Table::new(
        "eigenfunction",
        &[
            "about", "delta", "lambda", "ly", "modes", "panels", "s", "y_hat",
        ],
    )
    .named("eigenfunction");
    for (a, b) in &s.shape {
        shape.push(meta.iter().cloned().chain([num(*a), num(*b)]).collect());
    }
    let summary = Table::one_row(
        "summary",
        "summary",
        &[
            ("about", meta[0].clone()),
            ("delta", meta[1].clone()),
            ("lambda", meta[2].clone()),
            ("ly", meta[3].clone()),
            ("modes", meta[4].clone()),
            ("panels", meta[5].clone()),
            ("rate", num(s.rate)),
            ("mass_asymmetry", num(s.mass_asymmetry)),
            ("beta", s.beta.map(num).unwrap_or_default()),
            ("strong_form_rate", strong.map(num).unwrap_or_default()),
            (
                "discretization_difference",
                difference.map(num).unwrap_or_default(),
            ),
            ("residual", num(s.residual)),
        ],
    );
    crate::output::emit(format, &out, &[t, sh], &[shape, summary], &args.out)
}

#[derive(Serialize)]
struct Growth {
    re: f64,
    im: f64,
}

#[derive(Serialize)]
struct Output {
    about: u8,
    n: usize,
    fluid_modes: usize,
    lambda: f64,
    ly: f64,
    sigma: Option<f64>,
    omega: Option<f64>,
    mu: Vec<f64>,
    eigenvalues: Vec<Growth>,
    class: Option<Parity>,
    beta: Option<f64>,
    amplitudes: Vec<f64>,
    /// The spectrum's certificate: the principal eigenvalue's relative error bound
    /// (`residual`), the largest over all modes, and the inertia count it was checked against.
    /// (With the extensions `residual` is instead the principal root's backward error on its
    /// polynomial: see `ChannelOutput`.)
    #[serde(flatten)]
    certificate: fluttering_runtime::small::stability::Certificate,
    warnings: Vec<String>,
}

/// The flags of this command that one model takes and the other does not, for
/// [`super::check_model_flags`].
fn given(args: &Args) -> Vec<(&'static str, Option<f64>)> {
    let mut g = vec![
        ("--delta", args.delta),
        ("--modes", args.modes.map(|m| m as f64)),
        ("--cross-check", args.cross_check.then_some(1.0)),
    ];
    g.extend(args.channel.given());
    g.extend(args.viscous.given());
    g
}

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    let kind = args.choice.kind();
    let warnings = super::check_model_flags(kind, &given(args))?;
    if kind == super::ModelKind::Finite {
        return run_finite(args, format);
    }
    let losses = args.viscous.losses(&args.channel)?;
    if !losses.is_none() {
        return run_losses(args, format, losses, warnings);
    }
    let tr = args.model.truncation()?;
    let m = ModalMatrices::new(tr, args.model.chamber(args.lambda)?);
    let about = args.about.about();
    let spectrum = Spectrum::new(&m, about, Excess::new(0.01)?)?;
    let certificate = spectrum.certificate();
    let mut found = Vec::new();
    if certificate.max_residual.is_nan()
        || certificate.max_residual > fluttering_runtime::small::stability::ERROR_BOUND
    {
        found.push(format!(
            "the largest eigenvalue error bound over all modes is {:e} (the principal mode's: {:e}): some modes are less accurate than {:e}",
            certificate.max_residual,
            certificate.residual,
            fluttering_runtime::small::stability::ERROR_BOUND
        ));
    }
    let warnings: Vec<String> = warnings
        .into_iter()
        .chain(crate::output::warnings(found))
        .collect();
    let principal = spectrum.principal().ok_or(Error::NoPrincipalMode {
        what: "linear stability",
        about,
    })?;
    let out = Output {
        warnings,
        about: about.mode() as u8,
        n: tr.sheet_modes(),
        fluid_modes: tr.fluid_modes(),
        lambda: args.lambda,
        ly: args.model.ly,
        sigma: (about == About::Second).then_some(principal.sigma.re),
        omega: (about == About::First).then_some(principal.sigma.im),
        mu: spectrum.modes().iter().map(|e| e.mu).collect(),
        eigenvalues: spectrum
            .modes()
            .iter()
            .map(|e| Growth {
                re: e.sigma.re,
                im: e.sigma.im,
            })
            .collect(),
        class: Some(principal.class),
        beta: compressibility(&m, principal),
        amplitudes: principal.amplitudes.clone(),
        certificate,
    };
    let title = format!(
        "linear stability about mode {}, N = {}, M = {}, lambda = {}, L_y = {}",
        out.about, out.n, out.fluid_modes, out.lambda, out.ly
    );
    let mut t = Table::new(title, &["quantity", "value"]);
    if let Some(s) = out.sigma {
        t.push(vec!["sigma".into(), num(s)]);
    }
    if let Some(w) = out.omega {
        t.push(vec!["omega".into(), num(w)]);
    }
    t.push(vec![
        "class".into(),
        format!("{:?}", principal.class).to_lowercase(),
    ]);
    t.push(vec![
        "beta".into(),
        out.beta
            .map(num)
            .unwrap_or_else(|| "null (pbar_ud = 0)".into()),
    ]);
    for (i, a) in crate::output::chop(&out.amplitudes).iter().enumerate() {
        t.push(vec![format!("A_{}", i + 1), num(*a)]);
    }
    let mut e = Table::new(
        "all eigenvalues, largest growth rate first",
        &["mu", "sigma = sqrt(-mu)", "class"],
    );
    for m in spectrum.modes() {
        let s = if m.sigma.im == 0.0 {
            num(m.sigma.re)
        } else {
            format!("{}i", num(m.sigma.im))
        };
        e.push(vec![num(m.mu), s, format!("{:?}", m.class).to_lowercase()]);
    }
    // Tidy tables: the parameters on every row, growth rates as real and imaginary parts.
    let meta = |row: &mut Vec<String>| {
        row.splice(
            0..0,
            [
                out.about.to_string(),
                num(out.lambda),
                num(out.ly),
                out.n.to_string(),
                out.fluid_modes.to_string(),
            ],
        );
    };
    let meta_cols = ["about", "lambda", "ly", "n", "fluid_modes"];
    let cols = |extra: &[&'static str]| -> Vec<&'static str> {
        meta_cols.iter().chain(extra).copied().collect()
    };
    let mut eig = Table::new(
        "eigenvalues",
        &cols(&["mu", "sigma_re", "sigma_im", "class", "principal"]),
    )
    .named("eigenvalues");
    for mode in spectrum.modes() {
        let mut row = vec![
            num(mode.mu),
            num(mode.sigma.re),
            num(mode.sigma.im),
            format!("{:?}", mode.class).to_lowercase(),
            (std::ptr::eq(mode, principal)).to_string(),
        ];
        meta(&mut row);
        eig.push(row);
    }
    let mut amp = Table::new("eigenvector", &cols(&["k", "amplitude"])).named("eigenvector");
    for (i, a) in out.amplitudes.iter().enumerate() {
        let mut row = vec![(i + 1).to_string(), num(*a)];
        meta(&mut row);
        amp.push(row);
    }
    let mut summary = vec![
        ("about", out.about.to_string()),
        ("lambda", num(out.lambda)),
        ("ly", num(out.ly)),
        ("n", out.n.to_string()),
        ("fluid_modes", out.fluid_modes.to_string()),
    ];
    summary.push(("sigma", out.sigma.map(num).unwrap_or_default()));
    summary.push(("omega", out.omega.map(num).unwrap_or_default()));
    summary.push(("class", format!("{:?}", principal.class).to_lowercase()));
    summary.push(("beta", out.beta.map(num).unwrap_or_default()));
    summary.push(("residual", num(certificate.residual)));
    summary.push(("max_residual", num(certificate.max_residual)));
    let summary = Table::one_row("summary", "summary", &summary);
    crate::output::emit(format, &out, &[t, e], &[eig, amp, summary], &args.out)
}

#[derive(Serialize)]
struct ChannelOutput {
    about: u8,
    n: usize,
    fluid_modes: usize,
    lambda: f64,
    ly: f64,
    channel: fluttering_runtime::small::channel::Channel,
    #[serde(skip_serializing_if = "Option::is_none")]
    viscous: Option<fluttering_runtime::small::stokes::Viscous>,
    sigma: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_first_order: Option<f64>,
    sigma_n2_closed_form: Option<f64>,
    omega: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    omega_first_order: Option<f64>,
    decay_rate: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    decay_rate_first_order: Option<f64>,
    quality_factor: Option<f64>,
    eigenvalues: Vec<Growth>,
    class: Option<Parity>,
    amplitudes: Vec<f64>,
    amplitudes_imag: Vec<f64>,
    /// The principal root's backward error on its polynomial, after refinement (the
    /// certificate; refused above 1e-8).
    residual: f64,
    warnings: Vec<String>,
}

/// Linear stability with the losses of the extensions: a connecting channel (the quadratic
/// eigenproblem $(s^2T_\iota + sR + K)x = b\bar F$ on the constraint's tangent space) and Stokes
/// layers (the quartic in $s^{1/2}$, exact for the fractional term). About the second mode:
/// `sigma` (largest real root) beside the N = 2 closed form (A.5) of the channel; about the
/// first: the lowest damped oscillation $s = -\gamma + i\omega$ with `decay_rate` $\gamma$ and
/// `quality_factor` $\omega/(2\gamma)$ (null when undamped). With Stokes layers the first-order
/// values (method B6) are reported beside the exact root.
fn run_losses(
    args: &Args,
    format: Format,
    losses: fluttering_runtime::small::damped::Losses,
    warnings: Vec<String>,
) -> Result<String, Error> {
    use fluttering_runtime::small::damped::{first_order_shift, DampedSpectrum};
    let channel = losses.channel;
    let tr = args.model.truncation()?;
    let chamber = ModalMatrices::new(tr, args.model.chamber(args.lambda)?);
    let about = args.about.about();
    let delta = Excess::new(0.01)?;
    let (spectrum, mi, rayleigh, cd) = losses.spectrum(&chamber, about, delta)?;
    let missing = || Error::NoPrincipalMode {
        what: "linear stability",
        about,
    };
    let p = spectrum.principal().ok_or_else(missing)?;
    let second = about == About::Second;
    let gamma = -p.s.re;
    let viscous = !losses.viscous.is_none();
    let first_order = if viscous {
        let plain = DampedSpectrum::new(&mi, &rayleigh, about, delta)?;
        let p0 = plain.principal().ok_or_else(missing)?;
        Some(p0.s + first_order_shift(&mi, &rayleigh, &cd, p0))
    } else {
        None
    };
    let out = ChannelOutput {
        about: about.mode() as u8,
        n: tr.sheet_modes(),
        fluid_modes: tr.fluid_modes(),
        lambda: args.lambda,
        ly: args.model.ly,
        channel,
        viscous: viscous.then_some(losses.viscous),
        sigma: second.then_some(spectrum.growth_rate()),
        sigma_first_order: first_order.filter(|_| second).map(|s| s.re),
        sigma_n2_closed_form: (second && !viscous).then(|| {
            fluttering_runtime::small::channel::growth_rate_n2(args.lambda, args.model.ly, channel)
        }),
        omega: (!second).then_some(p.s.im),
        omega_first_order: first_order.filter(|_| !second).map(|s| s.im),
        decay_rate: (!second).then_some(gamma),
        decay_rate_first_order: first_order.filter(|_| !second).map(|s| -s.re),
        // An even mode carries no flux and is undamped: its decay is round-off (~1e-12 omega),
        // and its quality factor is reported as null, not as 1e12.
        quality_factor: (!second && gamma > 1e-9 * p.s.im).then(|| p.s.im / (2.0 * gamma)),
        eigenvalues: spectrum
            .modes()
            .iter()
            .map(|e| Growth {
                re: e.s.re,
                im: e.s.im,
            })
            .collect(),
        class: Some(p.class),
        amplitudes: p.amplitudes.iter().map(|a| a.re).collect(),
        amplitudes_imag: p.amplitudes.iter().map(|a| a.im).collect(),
        residual: spectrum.residual(),
        warnings,
    };
    let title = format!(
        "linear stability with losses (iota = {}, r = {}, eps = {}) about mode {}, N = {}, M = {}, lambda = {}, L_y = {}",
        channel.inertance(), channel.resistance(), losses.viscous.eps(), out.about, out.n, out.fluid_modes, out.lambda, out.ly
    );
    let mut t = Table::new(title, &["quantity", "value"]);
    let opt = |x: Option<f64>| x.map(num);
    for (k, v) in [
        ("sigma", opt(out.sigma)),
        ("sigma, first order in eps", opt(out.sigma_first_order)),
        (
            "sigma, N = 2 closed form (A.5)",
            opt(out.sigma_n2_closed_form),
        ),
        ("omega", opt(out.omega)),
        ("omega, first order in eps", opt(out.omega_first_order)),
        ("decay rate", opt(out.decay_rate)),
        (
            "decay rate, first order in eps",
            opt(out.decay_rate_first_order),
        ),
        ("quality factor", opt(out.quality_factor)),
    ] {
        if let Some(v) = v {
            t.push(vec![k.into(), v]);
        }
    }
    t.push(vec![
        "class".into(),
        format!("{:?}", p.class).to_lowercase(),
    ]);
    for (i, a) in crate::output::chop(&out.amplitudes).iter().enumerate() {
        t.push(vec![format!("Re A_{}", i + 1), num(*a)]);
    }
    let mut e = Table::new("all roots s, largest real part first", &["re s", "im s"]);
    for r in &out.eigenvalues {
        e.push(vec![num(r.re), num(r.im)]);
    }
    let meta = [
        out.about.to_string(),
        num(out.lambda),
        num(out.ly),
        out.n.to_string(),
        out.fluid_modes.to_string(),
        num(channel.inertance()),
        num(channel.resistance()),
        num(losses.viscous.eps()),
    ];
    let cols = [
        "about",
        "lambda",
        "ly",
        "n",
        "fluid_modes",
        "channel_inertance",
        "channel_resistance",
        "viscous_eps",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        cols.iter().chain(extra).copied().collect()
    };
    let mut eig = Table::new("eigenvalues", &with(&["s_re", "s_im"])).named("eigenvalues");
    for r in &out.eigenvalues {
        eig.push(meta.iter().cloned().chain([num(r.re), num(r.im)]).collect());
    }
    let mut amp = Table::new("eigenvector", &with(&["k", "amplitude_re", "amplitude_im"]))
        .named("eigenvector");
    for (i, (a, b)) in out.amplitudes.iter().zip(&out.amplitudes_imag).enumerate() {
        amp.push(
            meta.iter()
                .cloned()
                .chain([(i + 1).to_string(), num(*a), num(*b)])
                .collect(),
        );
    }
    let summary = Table::one_row(
        "summary",
        "summary",
        &[
            ("about", meta[0].clone()),
            ("lambda", meta[1].clone()),
            ("ly", meta[2].clone()),
            ("n", meta[3].clone()),
            ("fluid_modes", meta[4].clone()),
            ("channel_inertance", meta[5].clone()),
            ("channel_resistance", meta[6].clone()),
            ("viscous_eps", meta[7].clone()),
            ("sigma", out.sigma.map(num).unwrap_or_default()),
            (
                "sigma_first_order",
                out.sigma_first_order.map(num).unwrap_or_default(),
            ),
            ("omega", out.omega.map(num).unwrap_or_default()),
            ("decay_rate", out.decay_rate.map(num).unwrap_or_default()),
            (
                "quality_factor",
                out.quality_factor.map(num).unwrap_or_default(),
            ),
            (
                "omega_first_order",
                out.omega_first_order.map(num).unwrap_or_default(),
            ),
            (
                "decay_rate_first_order",
                out.decay_rate_first_order.map(num).unwrap_or_default(),
            ),
            ("residual", num(out.residual)),
        ],
    );
    crate::output::emit(format, &out, &[t, e], &[eig, amp, summary], &args.out)
}

#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Which buckling mode to linearize about.
    #[arg(long, value_enum)]
    pub about: AboutArg,
    /// Smallest lambda.
    #[arg(long)]
    pub lambda_min: f64,
    /// Largest lambda.
    #[arg(long)]
    pub lambda_max: f64,
    /// Number of log-spaced lambdas, both ends included.
    #[arg(long, default_value_t = 1000)]
    pub points: usize,
    /// Write only the i-th of k contiguous blocks (1 <= i <= k), e.g. 2/4.
    #[arg(long)]
    pub shard: Option<String>,
    /// Run a sweep estimated at more than 10 minutes on one core (refused without it, with the
    /// estimate, measured on its first row).
    #[arg(long)]
    pub yes: bool,
    #[command(flatten)]
    pub model: ModelFlags,
}

fn parse_shard(s: &str, points: usize) -> Result<std::ops::Range<usize>, String> {
    let bad = || format!("--shard: {s:?} is not i/k with 1 <= i <= k");
    let (i, k) = s.split_once('/').ok_or_else(bad)?;
    let (i, k): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        k.trim().parse().map_err(|_| bad())?,
    );
    if !(1..=k).contains(&i) {
        return Err(bad());
    }
    Ok((i - 1) * points / k..i * points / k)
}

/// Streams `lambda,sigma` (or `lambda,omega`) rows to stdout, flushed one by one, with a
/// progress line on stderr when it is a terminal. Errors are (message, exit status).
/// CSV streams its rows as they are computed; the other formats collect them and print once
/// at the end (an interrupted table sweep prints the rows done so far).
pub fn sweep(args: &SweepArgs, format: Format) -> Result<(), (String, u8)> {
    // Rows are flushed one by one: Ctrl-C stops after the row in progress.
    crate::interrupt::cooperate();
    let bad = |e: Error| (format!("{e}"), 2u8);
    let (lo, hi) = (args.lambda_min, args.lambda_max);
    if !(lo.is_finite() && lo > 0.0) {
        return Err((
            format!("--lambda-min: {lo} is out of range: must be finite and > 0"),
            2,
        ));
    }
    if !(hi.is_finite() && hi >= lo) {
        return Err((
            format!(
                "--lambda-max: {hi} is out of range: must be finite and >= --lambda-min = {lo}"
            ),
            2,
        ));
    }
    if args.points < 1 || (args.points < 2 && hi > lo) {
        return Err((
            format!(
                "--points: {} is out of range: must be >= 2 (or 1 with lambda-min = lambda-max)",
                args.points
            ),
            2,
        ));
    }
    let range = match &args.shard {
        Some(s) => parse_shard(s, args.points).map_err(|e| (e, 2))?,
        None => 0..args.points,
    };
    let tr = args.model.truncation().map_err(bad)?;
    args.model.chamber(lo).map_err(bad)?;
    let about = args.about.about();
    let added = AddedMass::new(Coefficients::new(tr), args.model.ly).map_err(bad)?;
    let mut rates = GrowthRates::new(&added).map_err(bad)?;
    let delta = Excess::new(0.01).map_err(bad)?;
    let name = if about == About::Second {
        "sigma"
    } else {
        "omega"
    };
    let stream = format == Format::Csv;
    let total = range.len();
    if total > 10_000 && !args.yes {
        // Long sweeps are refused before any work, with the time they would take from one row
        // measured (a large sweep of fast rows runs).
        let start = std::time::Instant::now();
        let lambda = fluttering_runtime::sampling::logspace_point(lo, hi, args.points, range.start);
        // The row's own path: the secular equation about the second mode, the whole spectrum
        // about the first.
        let timed = match about {
            About::Second => rates.at(lambda).map(|_| ()),
            About::First => args.model.chamber(lambda).and_then(|c| {
                Spectrum::new(&ModalMatrices::from_added_mass(&added, c), about, delta).map(|_| ())
            }),
        };
        timed.map_err(|e| {
            (
                format!("lambda = {lambda}: {e}"),
                crate::errors::exit_code(&e),
            )
        })?;
        let each = start.elapsed().as_secs_f64();
        if each * (total as f64) > MAX_SECONDS_UNASKED {
            return Err((
            format!(
                "--points: {total} rows would take about {} on one core (one measured: {:.2e} s); pass --yes to run them, or --shard to split them",
                human_duration(each * total as f64),
                each
            ),
            2,
        ));
        }
    }
    if stream && !crate::interrupt::write_stdout(&format!("lambda,{name}\n"))? {
        return Ok(());
    }
    let mut rows: Vec<(f64, f64)> = Vec::new();
    let finish = |rows: &[(f64, f64)]| -> Result<(), (String, u8)> {
        if stream {
            return Ok(());
        }
        let mut t = Table::new(
            format!("sweep about mode {}, L_y = {}", about.mode(), args.model.ly),
            &["lambda", name],
        );
        for (l, v) in rows {
            t.push(vec![num(*l), num(*v)]);
        }
        let json: Vec<serde_json::Value> = rows
            .iter()
            .map(|(l, v)| serde_json::json!({"lambda": l, name: v}))
            .collect();
        crate::interrupt::write_stdout(&crate::output::render(format, &json, &[t])).map(|_| ())
    };
    // Progress with the rate and the time left, on a terminal only, in every format.
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total as u64).with_style(
            indicatif::ProgressStyle::with_template(
                "sweep {bar:30} {pos}/{len} rows, {per_sec}, {eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(bar)
    } else {
        None
    };
    let interrupted = crate::interrupt::interrupt_flag();
    for (done, i) in range.enumerate() {
        if interrupted.load(std::sync::atomic::Ordering::Relaxed) {
            if let Some(b) = &bar {
                b.abandon();
            }
            finish(&rows)?;
            return Err((
                format!("interrupted after {done} of {total} rows (every row written is complete)"),
                130,
            ));
        }
        let lambda = fluttering_runtime::sampling::logspace_point(lo, hi, args.points, i);
        let chamber = args.model.chamber(lambda).map_err(bad)?;
        let value = match about {
            About::Second => rates.at(lambda),
            About::First => Spectrum::new(
                &ModalMatrices::from_added_mass(&added, chamber),
                about,
                delta,
            )
            .and_then(|s| {
                s.principal()
                    .map(|p| p.sigma.im)
                    .ok_or(Error::NoPrincipalMode {
                        what: "linear stability",
                        about,
                    })
            }),
        }
        .map_err(|e| {
            (
                format!("lambda = {lambda}: {e}"),
                crate::errors::exit_code(&e),
            )
        })?;
        // A closed pipe ends the sweep quietly; every row written so far is complete. A full
        // device is an error.
        if !stream {
            rows.push((lambda, value));
        } else if !crate::interrupt::write_stdout(&format!("{lambda:e},{value:e}\n"))? {
            return Ok(());
        }
        if let Some(b) = &bar {
            b.set_position(done as u64 + 1);
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    finish(&rows)
}

/// The estimated time (seconds, one core) above which a sweep needs `--yes`: measured on its
/// first row, for sweeps of more than 10 000 rows.
pub const MAX_SECONDS_UNASKED: f64 = 600.0;

/// Seconds for people: `42 s`, `17 min`, `3.2 h`, `4.1 days`.
fn human_duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86_400.0)
    }
}

//! The paper's figures computed through the runtime: the small-amplitude model, with the
//! finite-Delta linear stability and the nonlinear model's symbols (at
//! [`finite::dynamics::Resolution::COARSE`]) where the paper shows them.

use super::plot::{
    self, Chart, FieldMap, Legend, Series, Style, BLUE_, GREEN_, GREY_, ORANGE_, PURPLE_, RED_,
};
use fluttering_runtime::finite;
use fluttering_runtime::sampling::logspace;
use fluttering_runtime::small::convergence::converged_fluid_modes;
use fluttering_runtime::small::dynamics::{simulate, Options, Sample, Until};
use fluttering_runtime::small::matrices::{AddedMass, ModalMatrices};
use fluttering_runtime::small::stability::{self, compressibility, About, GrowthRates, Spectrum};
use fluttering_runtime::small::{fields, moderate, statics};
use fluttering_runtime::{Chamber, Coefficients, Error, Excess, InitialVolume, Truncation};
use std::f64::consts::PI;

/// One figure: file name (under docs/figures/), caption, SVG text.
pub struct Figure {
    pub file: String,
    pub label: &'static str,
    pub caption: String,
    pub svg: String,
    /// The figure's data as one tidy CSV table (written beside it as NAME.csv).
    pub csv: String,
}

const DELTA: f64 = 0.01;
const LY: f64 = 2.0;

fn mm(n: usize, m: usize, lambda: f64, ly: f64) -> Result<ModalMatrices, Error> {
    Ok(ModalMatrices::new(
        Truncation::with_fluid_modes(n, m)?,
        Chamber::new(lambda, ly)?,
    ))
}

fn excess() -> Excess {
    Excess::new(DELTA).unwrap_or_else(|_| unreachable!())
}

fn run(n: usize, lambda: f64, ratio: f64, until: Until) -> Result<Vec<Sample>, Error> {
    let m = mm(n, n - 1, lambda, LY)?;
    Ok(simulate(
        &m,
        InitialVolume::from_ratio(excess(), ratio)?,
        Options {
            until,
            record: true,
            ..Options::default()
        },
    )?
    .1)
}

// The paper's nonlinear runs (Delta = 0.01, L_y = 2, the coarse resolution) that several
// figures show are [`paper_run`]s, each computed once per process: the figures share them with
// each other and with the claims registry's FIN-3..7, which `docs` runs beside them (the first
// caller of a run computes it, a concurrent one waits for it).
use finite::dynamics::{paper_run, prefetch_paper_runs};

/// The paper's run at `lambda` to 1.3 times its first maximum of y(1/2, t), recorded.
fn past_first_max(lambda: f64) -> Result<Vec<Sample>, Error> {
    let first = paper_run(lambda, 0.01, Until::FirstMax, false)?.summary;
    let t = first.midpoint_max_t.unwrap_or(first.t_end) * 1.3;
    Ok(paper_run(lambda, 0.01, Until::Time(t), true)?.samples)
}

/// [`past_first_max`] for these `lambdas` on rayon's threads, each whole on one thread (errors
/// surface at the reading).
fn prefetch_past_first_max(lambdas: &[f64]) {
    use rayon::prelude::*;
    lambdas.par_iter().with_max_len(1).for_each(|&l| {
        let _ = past_first_max(l);
    });
}

/// About `k` evenly spread samples (symbols on a curve).
fn thin(samples: &[Sample], k: usize) -> impl Iterator<Item = &Sample> {
    samples.iter().step_by((samples.len() / k.max(1)).max(1))
}

/// About `k` symbols evenly spread along the curve `points` in the plot's plane (each axis
/// scaled to its range), the last point included: a run's fast final stretch keeps its symbols.
fn spread(points: Vec<(f64, f64)>, k: usize) -> Vec<(f64, f64)> {
    let range = |f: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = points
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        (hi - lo).max(f64::MIN_POSITIVE)
    };
    let (sx, sy) = (range(|p| p.0), range(|p| p.1));
    let step = std::f64::consts::SQRT_2 / k.max(1) as f64;
    let mut out: Vec<(f64, f64)> = Vec::new();
    for &p in &points {
        let far = out
            .last()
            .is_none_or(|q| ((p.0 - q.0) / sx).hypot((p.1 - q.1) / sy) >= step);
        if far {
            out.push(p);
        }
    }
    if let (Some(&last), Some(&kept)) = (points.last(), out.last()) {
        if last != kept {
            out.push(last);
        }
    }
    out
}

/// The caption's note on the nonlinear symbols.
const NONLINEAR_NOTE: &str = "Triangles: the nonlinear finite-Delta model (8 cosine modes of theta, 48 fluid panels, RK4; see finite::dynamics).";

fn fig(file: &str, label: &'static str, caption: String, chart: Chart) -> Figure {
    Figure {
        file: file.into(),
        label,
        caption,
        svg: plot::render(&chart),
        csv: plot::csv(&chart),
    }
}

fn field_fig(file: String, label: &'static str, caption: String, map: FieldMap) -> Figure {
    Figure {
        file,
        label,
        caption,
        svg: plot::render_field(&map),
        csv: plot::field_csv(&map),
    }
}

pub fn all() -> Result<Vec<Figure>, Error> {
    use rayon::prelude::*;
    type Group = fn() -> Result<Vec<Figure>, Error>;
    // Every group on its own rayon task, those with nonlinear runs too (they share the runs
    // through paper_run). Each figure is computed by one thread and the list keeps its
    // order, so the output does not depend on the scheduling.
    let groups: [Group; 13] = [
        static_evolution,
        || Ok(vec![sigma_second()?]),
        eigenfunctions_second,
        || fields_figure(About::Second),
        finite_fields_figure,
        || Ok(vec![compressibility_figure()?]),
        sigma_first,
        || fields_figure(About::First),
        midpoint,
        energies,
        peak_time,
        pressure_volume,
        || Ok(vec![sheet_pressure()?]),
    ];
    Ok(groups
        .par_iter()
        .with_max_len(1)
        .map(|g| g())
        .collect::<Result<Vec<Vec<Figure>>, Error>>()?
        .into_iter()
        .flatten()
        .collect())
}

fn static_evolution() -> Result<Vec<Figure>, Error> {
    let vcr = statics::v_critical(DELTA);
    let asym: Vec<(f64, f64)> = (0..=60)
        .map(|i| vcr * i as f64 / 60.0)
        .map(|v| (statics::asymmetric_pressure(v), v))
        .collect();
    let sym: Vec<(f64, f64)> = (0..=200)
        .map(|i| PI * PI - (PI * PI + 60.0) * i as f64 / 200.0)
        .map(|z| {
            (
                statics::symmetric_pressure(z) * DELTA.sqrt(),
                statics::symmetric_volume(z) * DELTA.sqrt(),
            )
        })
        .collect();
    let labels = [
        (0.0, 0.0),
        (statics::asymmetric_pressure(0.5 * vcr), 0.5 * vcr),
        (statics::asymmetric_pressure(vcr), vcr),
        (0.0, 8.0 * DELTA.sqrt() / (PI * PI)),
    ];
    let a = fig(
        "static-evolution-a.svg",
        "static-evolution",
        "Static v_du(0) against p_ud, Delta = 0.01: asymmetric branch (eq. asym-branch-static-2) up to v_cr, symmetric branch (eqs. sym-branch-static-2, -3) beyond, continued into tension; squares: states 1 (second mode), 2 (0.5 v_cr), 3 (v_cr), 4 (first mode).".into(),
        Chart {
            title: "static p_ud - v_du relation (Delta = 0.01)".into(),
            x_label: "p_ud".into(),
            y_label: "v_du(0)".into(),
            log_x: false,
            log_y: false,
            series: vec![
                Series::new("asymmetric branch", asym, Style::Solid, BLUE_),
                Series::new("symmetric branch", sym, Style::Solid, ORANGE_),
                Series::new("states 1-4", labels.to_vec(), Style::Squares, BLACK_),
            ],
            legend: Legend::LowerLeft,
            // The paper's circled numbers: each state's number beside its square.
            notes: labels
                .iter()
                .enumerate()
                .map(|(k, &(p, v))| (p, v, format!("{}", k + 1)))
                .collect(),
        },
    );
    let d = excess();
    let mut series = Vec::new();
    let colors = [BLUE_, GREEN_, ORANGE_, RED_];
    for (k, (name, v)) in [
        ("1: v = 0", 0.0),
        ("2: v = 0.5 v_cr", 0.5 * vcr),
        ("3: v = v_cr", vcr),
        ("4: first mode", 8.0 * DELTA.sqrt() / (PI * PI)),
    ]
    .into_iter()
    .enumerate()
    {
        let s = statics::StaticState::solve(InitialVolume::new(d, v)?)?;
        series.push(Series::new(
            name,
            (0..=100)
                .map(|i| i as f64 / 100.0)
                .map(|x| (x, s.shape(x)))
                .collect(),
            Style::Solid,
            colors[k],
        ));
    }
    let b = fig(
        "static-evolution-b.svg",
        "static-evolution",
        "Static shapes y(x) at the states 1-4 of panel (a).".into(),
        Chart {
            title: "static shapes (Delta = 0.01)".into(),
            x_label: "x".into(),
            y_label: "y(x)".into(),
            log_x: false,
            log_y: false,
            series,
            legend: Legend::LowerLeft,
            notes: Vec::new(),
        },
    );
    Ok(vec![a, b])
}

const BLACK_: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);

fn sigma_second() -> Result<Figure, Error> {
    let lambdas = logspace(1e-3, 1e3, 61);
    let n2: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| (l, stability::growth_rate_n2(l, LY)))
        .collect();
    let mut rates8 =
        GrowthRates::new(&AddedMass::new(Coefficients::new(Truncation::new(8)?), LY)?)?;
    let n8: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| Ok((l, rates8.at(l)?)))
        .collect::<Result<_, Error>>()?;
    let m = converged_fluid_modes(64, 1e-3, LY)?;
    let mut rates_c = GrowthRates::new(&AddedMass::new(
        Coefficients::new(Truncation::with_fluid_modes(64, m)?),
        LY,
    )?)?;
    let conv: Vec<(f64, f64)> = lambdas
        .iter()
        .step_by(4)
        .map(|&l| Ok((l, rates_c.at(l)?)))
        .collect::<Result<_, Error>>()?;
    let (solid, fluid) = limit_lines(&lambdas, |l| stability::growth_rate_limits(l, LY));
    Ok(fig(
        "sigma-2nd-mode.svg",
        "sigma-2nd-mode",
        format!("Highest growth rate about the second mode against lambda, L_y = 2: N = 2 (eq. growth-rate-2nd-app), N = 8 (M = 7), and N = 64 with the fluid sum converged (M = {m}); grey dashed: the two limits of LIN-4; symbols: the finite-Delta model (elastica, boundary-integral fluid, Rayleigh-Ritz) at Delta = 0.001, 0.01, 0.05, 0.1 (FIN-1)."),
        Chart {
            title: "growth rate about the second mode (L_y = 2)".into(),
            x_label: "lambda".into(),
            y_label: "sigma".into(),
            log_x: true,
            log_y: true,
            series: [
                Series::new("N = 2", n2, Style::Solid, BLUE_),
                Series::new("N = 8", n8, Style::Dashed, ORANGE_),
                Series::new("N = 64, M converged", conv, Style::Points, GREEN_),
                Series::new("limits", solid, Style::Dashed, GREY_),
                Series::new("", fluid, Style::Dashed, GREY_),
            ]
            .into_iter()
            .chain(finite_symbols(About::Second)?)
            .collect(),
            legend: Legend::LowerRight,
            notes: Vec::new(),
        },
    ))
}

/// Finite-Delta symbols: the rate at 13 log-spaced lambdas for each Delta of the paper's figures.
fn finite_symbols(about: About) -> Result<Vec<Series>, Error> {
    finite_symbols_of(about, |s| Some(s.rate))
}

/// One series per finite Delta (0.001, 0.01, 0.05, 0.1) of `pick` of the finite-Delta
/// spectrum at 13 lambdas (points where `pick` is `None` are left out).
fn finite_symbols_of(
    about: About,
    pick: impl Fn(&fluttering_runtime::finite::stability::FiniteSpectrum) -> Option<f64>,
) -> Result<Vec<Series>, Error> {
    use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics, Resolution};
    let colors = [PURPLE_, RED_, GREY_, BLACK_];
    let styles = [Style::Squares, Style::Points, Style::Squares, Style::Points];
    let mut out = Vec::new();
    for (i, d) in [0.001, 0.01, 0.05, 0.1].into_iter().enumerate() {
        let problem = FiniteProblem::new(
            Excess::new(d)?,
            LY,
            about,
            Resolution::STABILITY,
            Kinematics::Consistent,
        )?;
        let pts = logspace(1e-3, 1e3, 13)
            .into_iter()
            .map(|l| Ok(pick(&problem.at(l)?).map(|v| (l, v))))
            .collect::<Result<Vec<_>, Error>>()?
            .into_iter()
            .flatten()
            .collect();
        out.push(Series::new(
            format!("finite Delta = {d}"),
            pts,
            styles[i],
            colors[i],
        ));
    }
    Ok(out)
}

type Lines = Vec<(f64, f64)>;

/// The solid-dominated limit drawn for lambda >= 1 and the fluid-dominated one for lambda <= 1.
fn limit_lines(lambdas: &[f64], limits: impl Fn(f64) -> (f64, f64)) -> (Lines, Lines) {
    let line = |keep: fn(f64) -> bool, pick: fn((f64, f64)) -> f64| {
        lambdas
            .iter()
            .filter(|&&l| keep(l))
            .map(|&l| (l, pick(limits(l))))
            .collect()
    };
    (line(|l| l >= 1.0, |p| p.0), line(|l| l <= 1.0, |p| p.1))
}

fn mode_curve(amplitudes: &[f64]) -> Vec<(f64, f64)> {
    (0..=100)
        .map(|i| i as f64 / 100.0)
        .map(|x| (x, fields::sheet_height(amplitudes, x)))
        .collect()
}

fn principal(n: usize, lambda: f64, about: About) -> Result<stability::Eigenmode, Error> {
    Spectrum::new(&mm(n, n - 1, lambda, LY)?, about, excess())?
        .principal()
        .cloned()
        .ok_or(Error::NoPrincipalMode {
            what: "figures",
            about,
        })
}

fn eigenfunctions_second() -> Result<Vec<Figure>, Error> {
    let mut out = Vec::new();
    for (tag, lambda) in [("a", 100.0), ("b", 0.1)] {
        let mut series = vec![
            Series::new(
                "N = 2",
                mode_curve(&principal(2, lambda, About::Second)?.amplitudes),
                Style::Solid,
                BLUE_,
            ),
            Series::new(
                "N = 8",
                mode_curve(&principal(8, lambda, About::Second)?.amplitudes),
                Style::Dashed,
                ORANGE_,
            ),
        ];
        // The paper's open circles: the finite-Delta linear stability (Delta = 0.01), y_hat at
        // the arclength s (x = s to O(Delta)).
        {
            use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics, Resolution};
            let problem = FiniteProblem::new(
                Excess::new(0.01)?,
                LY,
                About::Second,
                Resolution::STABILITY,
                Kinematics::Consistent,
            )?;
            let shape = problem.at(lambda)?.shape;
            series.push(Series::new(
                "finite Delta = 0.01",
                shape.into_iter().step_by(2).collect(),
                Style::Points,
                BLACK_,
            ));
        }
        if lambda < 1.0 {
            let q = |x: f64| {
                (2.0 * PI * PI * (1.0 - x) * x + 1.0 - (2.0 * PI * x).cos()) / (PI * PI / 2.0 + 2.0)
            };
            series.push(Series::new(
                "quasi-static (linear in p)",
                (0..=20)
                    .map(|i| i as f64 / 20.0)
                    .map(|x| (x, q(x)))
                    .collect(),
                Style::Squares,
                GREEN_,
            ));
        }
        out.push(fig(
            &format!("eigenfunctions-2nd-mode-{tag}.svg"),
            "eigenfunctions-2nd-mode",
            format!("Unstable eigenfunction about the second mode, lambda = {lambda}, L_y = 2, normalized y_hat(1/2) = 1; circles: the finite-Delta model (Delta = 0.01, elastica base state, boundary-integral fluid, Rayleigh-Ritz), y_hat against the arclength s{}.", if lambda < 1.0 { "; squares: the linear-in-p part of eq. asym-branch-static-1 (LIN-6)" } else { "" }),
            Chart { title: format!("eigenfunction about mode 2, lambda = {lambda}"), x_label: "x".into(), y_label: "y_hat(x)".into(), log_x: false, log_y: false, series, legend: Legend::LowerMiddle, notes: Vec::new() },
        ));
    }
    Ok(out)
}

fn fields_figure(about: About) -> Result<Vec<Figure>, Error> {
    let (n, lambda) = (8, 0.1);
    let m = mm(n, n - 1, lambda, LY)?;
    let mode = principal(n, lambda, about)?;
    let c = Coefficients::new(Truncation::new(n)?);
    // Velocity per unit e^(sigma t): A_dot = sigma A_bar, acceleration sigma^2 A_bar = -mu A_bar.
    let sigma = if about == About::Second {
        mode.sigma.re
    } else {
        mode.sigma.im
    };
    let vel: Vec<f64> = mode.amplitudes.iter().map(|a| sigma * a).collect();
    let acc: Vec<f64> = mode.amplitudes.iter().map(|a| -mode.mu * a).collect();
    let (nx, ny) = (60, 120);
    // The grid at half the cell size: the cells' centres are its odd points, never on y = 0
    // (ny even), so every cell shows the field of its own strip (the average of a cell's
    // corners mixed the two strips' values in the rows along the jump at y = 0).
    let pts = fields::grid(&c, LY, lambda, &vel, &acc, 2 * nx + 1, 2 * ny + 1);
    let at = |i: usize, j: usize| &pts[j * (2 * nx + 1) + i];
    let mut speed = Vec::with_capacity(nx * ny);
    let mut pressure = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let p = at(2 * i + 1, 2 * j + 1);
            speed.push(p.u.hypot(p.v));
            pressure.push(p.p);
        }
    }
    let vmax = speed.iter().cloned().fold(0.0, f64::max);
    let mut arrows = Vec::new();
    for j in (6..ny).step_by(12) {
        for i in (3..nx).step_by(6) {
            let p = at(2 * i, 2 * j);
            let s = 0.07 / vmax;
            arrows.push((p.x, p.y, p.u * s, p.v * s));
        }
    }
    let a0 = about.base_amplitudes(n, DELTA);
    let curve = mode_curve(&a0);
    let (tag, label) = match about {
        About::Second => ("2nd-mode", "second"),
        About::First => ("1st-mode", "first"),
    };
    let norm = if about == About::Second {
        "y_hat(1/2) = 1"
    } else {
        "y_hat(1/4) = 1"
    };
    let (vlo, vhi) = speed
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let pmax = pressure.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let beta = compressibility(&m, &mode)
        .map(|b| format!(", beta = {b:.4e}"))
        .unwrap_or_default();
    Ok(vec![
        field_fig(
            format!("flow-{tag}.svg"),
            if about == About::Second { "flow-pressures-2nd-mode" } else { "flow-pressure-1st-mode" },
            format!("Flow of the {label}-mode eigenfunction, Delta = 0.01, lambda = 0.1, L_y = 2, N = 8, normalized {norm}: speed |grad phi| (colour, range [{vlo:.3}, {vhi:.3}]) and direction (arrows); black: the base shape{beta}."),
            FieldMap { title: format!("{label}-mode eigenfunction: flow (N = 8)"), bar_label: "|v| (nondim.)".into(), nx, ny, lx: 1.0, ly: LY, jump_at_zero: true, values: speed, arrows, curve: curve.clone(), symmetric: false },
        ),
        field_fig(
            format!("pressure-{tag}.svg"),
            if about == About::Second { "flow-pressures-2nd-mode" } else { "flow-pressure-1st-mode" },
            format!("Pressure of the same eigenfunction, p_i = -d(phi_i)/dt/lambda (range [-{pmax:.1}, {pmax:.1}]); black: the base shape. The small-amplitude fields are those of the linearization about the flat sheet (upper and lower strips meeting at y = 0), so the pressure jump sits on y = 0, not on the drawn base shape: the finite-Delta maps put it on the sheet."),
            FieldMap { title: format!("{label}-mode eigenfunction: pressure (N = 8)"), bar_label: "p (nondim.)".into(), nx, ny, lx: 1.0, ly: LY, jump_at_zero: true, values: pressure, arrows: Vec::new(), curve, symmetric: true },
        ),
    ])
}

/// The second-mode eigenfunction's flow and pressure at finite Delta = 0.1 (lambda = 0.1), from
/// the boundary-integral fluid: cells within 0.02 of the sheet (about five panel lengths at 512
/// panels, where the nodes' quadrature of the double layer is not resolved) show the field
/// just outside that band; the map covers the chamber [0, L_x].
fn finite_fields_figure() -> Result<Vec<Figure>, Error> {
    use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics, Resolution};
    let (delta, lambda) = (0.1, 0.1);
    let res = Resolution {
        panels: 512,
        ..Resolution::STABILITY
    };
    let problem = FiniteProblem::new(
        Excess::new(delta)?,
        LY,
        About::Second,
        res,
        Kinematics::Consistent,
    )?;
    let spec = problem.at(lambda)?;
    let lx = 1.0 - delta;
    // The chamber [0, L_x] in cells of the small-amplitude maps' size, 1/60.
    let (nx, ny) = ((60.0 * lx).round() as usize, 120);
    let sheet = problem.sheet();
    let centers: Vec<(f64, f64)> = (0..ny)
        .flat_map(|j| {
            (0..nx).map(move |i| {
                (
                    lx * (i as f64 + 0.5) / nx as f64,
                    -LY / 2.0 + LY * (j as f64 + 0.5) / ny as f64,
                )
            })
        })
        .collect();
    // The boundary-integral field is not resolved within 0.02 of the sheet (the double layer's
    // quadrature): a cell whose centre lies there shows the field at the point 0.021 off the
    // sheet on the line from its nearest sheet point, on the cell's side, so the map reaches
    // the sheet without a mask of blocks (each cell within one cell size of where it is drawn,
    // as everywhere else in the raster).
    const BAND: f64 = 0.02;
    let nearest = |&(x, y): &(f64, f64)| {
        sheet
            .iter()
            .map(|&(a, b)| ((x - a).hypot(y - b), (a, b)))
            .fold(
                (f64::INFINITY, (0.0, 0.0)),
                |m, c| if c.0 < m.0 { c } else { m },
            )
    };
    let probe = |c: &(f64, f64)| -> Option<(f64, f64)> {
        if c.0 >= lx {
            return None;
        }
        let (d, q) = nearest(c);
        if d > BAND {
            return Some(*c);
        }
        let (nx_, ny_) = if d > 1e-12 {
            ((c.0 - q.0) / d, (c.1 - q.1) / d)
        } else {
            (0.0, if c.1 >= q.1 { 1.0 } else { -1.0 })
        };
        let p = (q.0 + 1.05 * BAND * nx_, q.1 + 1.05 * BAND * ny_);
        (p.0 > 0.0 && p.0 < lx && nearest(&p).0 > BAND).then_some(p)
    };
    let probes: Vec<Option<(f64, f64)>> = centers.iter().map(probe).collect();
    let kept: Vec<(f64, f64)> = probes.iter().flatten().copied().collect();
    let fields = problem.fields(&spec, lambda, &kept);
    let mut at = fields.iter();
    let (mut speed, mut pressure) = (Vec::with_capacity(nx * ny), Vec::with_capacity(nx * ny));
    for p in &probes {
        match p.and_then(|_| at.next()) {
            // Velocity per unit e^(sigma t): sigma times the field per unit sigma.
            Some(f) => {
                speed.push(spec.rate * f.u.hypot(f.v));
                pressure.push(f.p);
            }
            None => {
                speed.push(f64::NAN);
                pressure.push(f64::NAN);
            }
        }
    }
    let vmax = speed
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let outside = |c: &(f64, f64)| c.0 < lx && nearest(c).0 > BAND;
    // The sheet's height at x (the base shape is a graph over x), for the side of a point.
    let sheet_y = |x: f64| {
        sheet
            .windows(2)
            .find(|w| (w[0].0 - x) * (w[1].0 - x) <= 0.0)
            .map_or(0.0, |w| {
                let t = if w[1].0 == w[0].0 {
                    0.0
                } else {
                    (x - w[0].0) / (w[1].0 - w[0].0)
                };
                w[0].1 + t * (w[1].1 - w[0].1)
            })
    };
    let arrow_pts: Vec<(f64, f64)> = (6..ny)
        .step_by(12)
        .flat_map(|j| (3..nx).step_by(6).map(move |i| (i, j)))
        .map(|(i, j)| centers[j * nx + i])
        .filter(outside)
        .collect();
    // Arrows whose tip would reach the band or cross the sheet are left out.
    let arrows = problem
        .fields(&spec, lambda, &arrow_pts)
        .iter()
        .map(|f| {
            let s = 0.07 / vmax * spec.rate;
            (f.x, f.y, f.u * s, f.v * s)
        })
        .filter(|&(x, y, u, v)| {
            let tip = (x + u, y + v);
            outside(&tip) && (y - sheet_y(x)) * (tip.1 - sheet_y(tip.0)) > 0.0
        })
        .collect();
    let curve: Vec<(f64, f64)> = sheet.to_vec();
    let pmax = pressure
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let beta = spec
        .beta
        .map(|b| format!(", beta = {b:.4e}"))
        .unwrap_or_default();
    Ok(vec![
        field_fig(
            "flow-2nd-mode-finite.svg".into(),
            "flow-pressures-2nd-mode",
            format!("Flow of the second-mode eigenfunction at finite Delta = {delta} (elastica base state, boundary-integral fluid with 512 panels, Rayleigh-Ritz), lambda = {lambda}, L_y = 2, normalized y_hat(1/2) = 1: speed (colour, largest {vmax:.3}) and direction (arrows); sigma = {:.6}{beta}. The chamber is [0, L_x = {lx}]. Within 0.02 of the sheet, where the double layer's quadrature is not resolved, a cell shows the field 0.021 off the sheet on the line to its nearest sheet point (its own side); arrows that would reach that band or cross the sheet are left out.", spec.rate),
            FieldMap { title: format!("finite Delta = {delta}: flow"), bar_label: "|v| (nondim.)".into(), nx, ny, lx, ly: LY, jump_at_zero: false, values: speed, arrows, curve: curve.clone(), symmetric: false },
        ),
        field_fig(
            "pressure-2nd-mode-finite.svg".into(),
            "flow-pressures-2nd-mode",
            format!("Pressure of the same eigenfunction, p = -(sigma^2/lambda)[phi - phi(L_x/2, -L_y/2)] (range [-{pmax:.1}, {pmax:.1}])."),
            FieldMap { title: format!("finite Delta = {delta}: pressure"), bar_label: "p (nondim.)".into(), nx, ny, lx, ly: LY, jump_at_zero: false, values: pressure, arrows: Vec::new(), curve, symmetric: true },
        ),
    ])
}

fn compressibility_figure() -> Result<Figure, Error> {
    let lambdas = logspace(1e-3, 1e3, 31);
    let n2: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| {
            (
                l,
                stability::compressibility_n2(l, stability::growth_rate_n2(l, LY), LY),
            )
        })
        .collect();
    let mut n8 = Vec::new();
    for &l in &lambdas {
        let m = mm(8, 7, l, LY)?;
        let p = principal(8, l, About::Second)?;
        if let Some(b) = compressibility(&m, &p) {
            n8.push((l, b));
        }
    }
    let (solid, fluid) = limit_lines(&lambdas, |l| {
        let (solid, fluid, _) = stability::compressibility_limits(l, LY);
        (solid, fluid)
    });
    let finite = finite_symbols_of(About::Second, |s| s.beta)?;
    Ok(fig(
        "compressibility-2nd-mode.svg",
        "compressibility-2nd-mode",
        "Compressibility beta = v_du/pbar_ud of the unstable mode against lambda, L_y = 2: N = 2 (eq. compressibility-N2) and N = 8 from the fields; grey: the limits 2 lambda/(3 pi^4 L_y) and 16/(3 pi^6); symbols: the finite-Delta model at Delta = 0.001, 0.01, 0.05, 0.1 (the paper's symbols).".into(),
        Chart {
            title: "compressibility at the onset (L_y = 2)".into(),
            x_label: "lambda".into(),
            y_label: "beta".into(),
            log_x: true,
            log_y: true,
            series: vec![Series::new("N = 2", n2, Style::Solid, BLUE_), Series::new("N = 8 (fields)", n8, Style::Points, ORANGE_), Series::new("limits", solid, Style::Dashed, GREY_), Series::new("", fluid, Style::Dashed, GREY_)].into_iter().chain(finite).collect(),
            legend: Legend::UpperLeft,
            notes: Vec::new(),
        },
    ))
}

fn sigma_first() -> Result<Vec<Figure>, Error> {
    let lambdas = logspace(1e-3, 1e3, 41);
    let n2: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| (l, stability::frequency_n2(l, LY)))
        .collect();
    let n8: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| Ok((l, principal(8, l, About::First)?.sigma.im)))
        .collect::<Result<_, Error>>()?;
    let a = fig(
        "sigma-1st-mode-a.svg",
        "sigma-1st-mode",
        "Lowest frequency about the first mode against lambda, L_y = 2: N = 2 (eq. omega-1st-mode-N2) and N = 8; symbols: the finite-Delta model at Delta = 0.001, 0.01, 0.05, 0.1 (FIN-2).".into(),
        Chart { title: "frequency about the first mode (L_y = 2)".into(), x_label: "lambda".into(), y_label: "omega".into(), log_x: true, log_y: true, series: [Series::new("N = 2", n2, Style::Solid, BLUE_), Series::new("N = 8", n8, Style::Dashed, ORANGE_)].into_iter().chain(finite_symbols(About::First)?).collect(), legend: Legend::LowerRight, notes: Vec::new() },
    );
    let b = fig(
        "sigma-1st-mode-b.svg",
        "sigma-1st-mode",
        "Eigenfunctions of the lowest oscillation about the first mode, N = 8, normalized y_hat(1/4) = 1.".into(),
        Chart {
            title: "eigenfunctions about mode 1 (N = 8)".into(),
            x_label: "x".into(),
            y_label: "y_hat(x)".into(),
            log_x: false,
            log_y: false,
            series: vec![
                Series::new("lambda = 100", mode_curve(&principal(8, 100.0, About::First)?.amplitudes), Style::Solid, BLUE_),
                Series::new("lambda = 0.1", mode_curve(&principal(8, 0.1, About::First)?.amplitudes), Style::Dashed, ORANGE_),
            ],
            legend: Legend::UpperRight,
            notes: Vec::new(),
        },
    );
    // The paper's inset of (b): the sheet oscillating about the first mode, an illustration:
    // the base shape (A_1 = 2 Delta^(1/2)/pi, so C A . A = Delta) and the base plus and minus
    // the lambda = 0.1 eigenfunction, scaled to a quarter of the base's height.
    let hat = principal(8, 0.1, About::First)?.amplitudes;
    let base_height = 2.0 * DELTA.sqrt() / PI;
    let hat_max = (0..=100)
        .map(|i| fluttering_runtime::small::fields::sheet_height(&hat, i as f64 / 100.0).abs())
        .fold(0.0, f64::max);
    let scale = 0.25 * base_height / hat_max;
    let shape = |sign: f64| -> Vec<(f64, f64)> {
        (0..=100)
            .map(|i| {
                let x = i as f64 / 100.0;
                let y = base_height * (PI * x).sin()
                    + sign * scale * fluttering_runtime::small::fields::sheet_height(&hat, x);
                (x, y)
            })
            .collect()
    };
    let inset = fig(
        "sigma-1st-mode-inset.svg",
        "sigma-1st-mode",
        "The inset of panel (b): an illustration of the sheet's oscillation about the first mode (Delta = 0.01): solid, the base shape; dashed, the base plus and minus the lambda = 0.1 eigenfunction of panel (b) at a quarter of the base's height (the amplitude is arbitrary in the linear theory).".into(),
        Chart {
            title: "oscillation about the first mode (illustration)".into(),
            x_label: "x".into(),
            y_label: "y(x, t)".into(),
            log_x: false,
            log_y: false,
            series: vec![
                Series::new("base shape", shape(0.0), Style::Solid, BLACK_),
                Series::new("base + eigenfunction", shape(1.0), Style::Dashed, BLUE_),
                Series::new("base - eigenfunction", shape(-1.0), Style::Dashed, ORANGE_),
            ],
            legend: Legend::LowerMiddle,
            notes: Vec::new(),
        },
    );
    Ok(vec![a, b, inset])
}

fn midpoint() -> Result<Vec<Figure>, Error> {
    let mut out = Vec::new();
    prefetch_past_first_max(&[100.0, 0.1]);
    for (tag, lambda) in [("a", 100.0), ("b", 0.1)] {
        let sigma = stability::growth_rate_n2(lambda, LY);
        let mut series = Vec::new();
        let mut marked = Vec::new();
        for (n, style, color) in [
            (2, Style::Solid, BLUE_),
            (3, Style::Dashed, ORANGE_),
            (16, Style::Dashed, GREEN_),
        ] {
            let first = run(n, lambda, 0.01, Until::FirstMax)?;
            let t_max = first.last().map(|s| s.t).unwrap_or(1.0);
            let s = run(n, lambda, 0.01, Until::Time(1.3 * t_max))?;
            if n == 16 {
                // The paper's states along the trajectory of panel (b): 1 the start, 2 the mid-point
                // half-way up, 3 its first maximum, 4 the end (1.3 times the first maximum).
                let (y0, y_max) = (s[0].y_mid, first.last().map_or(s[0].y_mid, |x| x.y_mid));
                let half = s
                    .iter()
                    .position(|x| x.y_mid >= 0.5 * (y0 + y_max))
                    .unwrap_or(0);
                let top = s.iter().position(|x| x.t >= t_max).unwrap_or(s.len() - 1);
                marked = [0, half, top, s.len() - 1]
                    .into_iter()
                    .map(|i| s[i].clone())
                    .collect();
            }
            series.push(Series::new(
                format!("N = {n}"),
                s.iter().map(|s| (sigma * s.t, s.y_mid)).collect(),
                style,
                color,
            ));
        }
        let notes: Vec<(f64, f64, String)> = if tag == "b" {
            marked
                .iter()
                .enumerate()
                .map(|(k, x)| (sigma * x.t, x.y_mid, format!("{}", k + 1)))
                .collect()
        } else {
            Vec::new()
        };
        if tag == "b" {
            series.push(Series::new(
                "states 1-4 (N = 16)",
                marked.iter().map(|x| (sigma * x.t, x.y_mid)).collect(),
                Style::Squares,
                BLACK_,
            ));
        }
        let fin = past_first_max(lambda)?;
        series.push(Series::new(
            "nonlinear",
            thin(&fin, 40).map(|s| (sigma * s.t, s.y_mid)).collect(),
            Style::Triangles,
            BLACK_,
        ));
        out.push(fig(
            &format!("ysh-half-two-lambda-{tag}.svg"),
            "ysh-half-two-lambda",
            format!("Mid-point y(1/2, t) against sigma t (sigma of eq. growth-rate-2nd-app), lambda = {lambda}, Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr, to 1.3 times the first maximum: N = 2, 3 and 16 (y at x = 1/2) and the nonlinear model (y at s = 1/2, FIN-4). {NONLINEAR_NOTE}"),
            Chart { title: format!("y(1/2, t), lambda = {lambda}"), x_label: "sigma t".into(), y_label: "y(1/2, t)".into(), log_x: false, log_y: false, series, legend: Legend::UpperLeft, notes },
        ));
        if tag == "b" {
            let colors = [BLUE_, GREEN_, ORANGE_, RED_];
            let shapes = marked
                .iter()
                .enumerate()
                .map(|(k, x)| {
                    let y: Vec<(f64, f64)> = (0..=100)
                        .map(|i| {
                            let xx = i as f64 / 100.0;
                            (
                                xx,
                                fluttering_runtime::small::fields::sheet_height(&x.a, xx),
                            )
                        })
                        .collect();
                    Series::new(
                        format!("{}: sigma t = {:.2}", k + 1, sigma * x.t),
                        y,
                        Style::Solid,
                        colors[k],
                    )
                })
                .collect();
            out.push(fig(
                "ysh-half-two-lambda-c.svg",
                "ysh-half-two-lambda",
                format!("The sheet y(x, t) at the states 1-4 marked in panel (b) (lambda = {lambda}, N = 16): 1 the start (second mode), 2 the mid-point half-way up, 3 its first maximum (the sheet near the first mode), 4 at 1.3 times that time, when the mid-point has come down again."),
                Chart { title: format!("sheet configurations, lambda = {lambda}"), x_label: "x".into(), y_label: "y(x, t)".into(), log_x: false, log_y: false, series: shapes, legend: Legend::LowerLeft, notes: Vec::new() },
            ));
        }
    }
    Ok(out)
}

fn energies() -> Result<Vec<Figure>, Error> {
    let mut out = Vec::new();
    prefetch_past_first_max(&[10.0, 0.1]);
    for (tag, lambda) in [("a", 10.0), ("b", 0.1)] {
        let sigma = stability::growth_rate_n2(lambda, LY);
        let first = run(2, lambda, 0.01, Until::FirstMax)?;
        let t_end = first.last().map(|s| s.t).unwrap_or(1.0) * 1.3;
        let s = run(2, lambda, 0.01, Until::Time(t_end))?;
        let scale = PI * PI * DELTA;
        let pick = |f: &dyn Fn(&Sample) -> f64| {
            s.iter()
                .map(|x| (sigma * x.t, f(x) / scale))
                .collect::<Vec<_>>()
        };
        let fin = past_first_max(lambda)?;
        let pick_fin = |f: &dyn Fn(&Sample) -> f64| {
            thin(&fin, 30)
                .map(|x| (sigma * x.t, f(x) / scale))
                .collect::<Vec<_>>()
        };
        out.push(fig(
            &format!("energies-{tag}.svg"),
            "energies",
            format!("Energies against sigma t, N = 2 (lines) and the nonlinear model (triangles), lambda = {lambda}, Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr, in units of pi^2 Delta. {NONLINEAR_NOTE}"),
            Chart {
                title: format!("energies, lambda = {lambda} (N = 2 and nonlinear)"),
                x_label: "sigma t".into(),
                y_label: "E / (pi^2 Delta)".into(),
                log_x: false,
                log_y: false,
                series: vec![
                    Series::new("E_sh^p, N = 2", pick(&|x| x.energies.sheet_potential), Style::Solid, BLUE_),
                    Series::new("E_sh^k, N = 2", pick(&|x| x.energies.sheet_kinetic), Style::Solid, ORANGE_),
                    Series::new("E_f, N = 2", pick(&|x| x.energies.fluid), Style::Solid, GREEN_),
                    Series::new("E, N = 2", pick(&|x| x.energies.total), Style::Dashed, BLACK_),
                    Series::new("E_sh^p, nonlinear", pick_fin(&|x| x.energies.sheet_potential), Style::Triangles, BLUE_),
                    Series::new("E_sh^k, nonlinear", pick_fin(&|x| x.energies.sheet_kinetic), Style::Triangles, ORANGE_),
                    Series::new("E_f, nonlinear", pick_fin(&|x| x.energies.fluid), Style::Triangles, GREEN_),
                ],
                legend: Legend::MiddleLeft,
                notes: Vec::new(),
            },
        ));
    }
    let lambdas = logspace(1e-3, 1e3, 61);
    let kin: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| (l, moderate::peak_kinetic_fraction(l, LY)))
        .collect();
    let flu: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| (l, moderate::peak_fluid_fraction(l, LY)))
        .collect();
    let (mut sk, mut sf, mut nk, mut nf) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let scale = 3.0 * PI * PI * DELTA;
    let wanted: Vec<_> = lambdas
        .iter()
        .step_by(5)
        .map(|&l| (l, 0.01, Until::Peak, false))
        .collect();
    prefetch_paper_runs(&wanted);
    for &l in lambdas.iter().step_by(5) {
        let m = mm(2, 1, l, LY)?;
        let (s, _) = simulate(
            &m,
            InitialVolume::from_ratio(excess(), 0.01)?,
            Options::default(),
        )?;
        if let (Some(k), Some(f)) = (s.e_sheet_kinetic_peak, s.e_fluid_peak) {
            sk.push((l, k / scale));
            sf.push((l, f / scale));
        }
        let n = paper_run(l, 0.01, Until::Peak, false)?.summary;
        if let (Some(k), Some(f)) = (n.e_sheet_kinetic_peak, n.e_fluid_peak) {
            nk.push((l, k / scale));
            nf.push((l, f / scale));
        }
    }
    out.push(fig(
        "energies-c.svg",
        "energies",
        format!("Kinetic energy of the sheet and of the fluid at t_p over 3 pi^2 Delta against lambda: eqs. energies-Ek-Ef-1, -2 (lines), N = 2 simulations (circles, squares) and the nonlinear model (triangles, FIN-5), Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr. {NONLINEAR_NOTE}"),
        Chart {
            title: "energies at t_p (L_y = 2)".into(),
            x_label: "lambda".into(),
            y_label: "E(t_p) / (3 pi^2 Delta)".into(),
            log_x: true,
            log_y: false,
            series: vec![Series::new("E_sh^k, eq. energies-Ek-Ef-1", kin, Style::Solid, ORANGE_), Series::new("E_f, eq. energies-Ek-Ef-2", flu, Style::Dashed, GREEN_), Series::new("E_sh^k, N = 2", sk, Style::Points, ORANGE_), Series::new("E_f, N = 2", sf, Style::Squares, GREEN_), Series::new("E_sh^k, nonlinear", nk, Style::Triangles, ORANGE_), Series::new("E_f, nonlinear", nf, Style::Triangles, GREEN_)],
            legend: Legend::MiddleLeft,
            notes: Vec::new(),
        },
    ));
    Ok(out)
}

fn peak_time() -> Result<Vec<Figure>, Error> {
    let lambdas = logspace(1e-3, 1e3, 25);
    let vcr = statics::v_critical(DELTA);
    let ratios = logspace(1e-4, 1e-1, 13);
    let mut wanted: Vec<_> = [1e-2, 1e-4]
        .iter()
        .flat_map(|&r| {
            lambdas
                .iter()
                .step_by(4)
                .map(move |&l| (l, r, Until::Peak, false))
        })
        .collect();
    wanted.extend(ratios.iter().map(|&r| (100.0, r, Until::Peak, false)));
    prefetch_paper_runs(&wanted);
    let mut series = Vec::new();
    for (ratio, color) in [(1e-2, BLUE_), (1e-4, ORANGE_)] {
        let integral: Vec<(f64, f64)> = lambdas
            .iter()
            .map(|&l| {
                Ok((
                    l,
                    moderate::peak_time_integral(
                        DELTA,
                        LY,
                        stability::growth_rate_n2(l, LY),
                        ratio * vcr,
                    )?,
                ))
            })
            .collect::<Result<_, Error>>()?;
        let mut sims = Vec::new();
        for &l in lambdas.iter().step_by(3) {
            let m = mm(2, 1, l, LY)?;
            let (s, _) = simulate(
                &m,
                InitialVolume::from_ratio(excess(), ratio)?,
                Options::default(),
            )?;
            if let Some(v) = s.sigma_t_peak {
                sims.push((l, v));
            }
        }
        series.push(Series::new(
            format!("eq. sigma-tp-analytic, v0 = {ratio} v_cr"),
            integral,
            Style::Dashed,
            color,
        ));
        series.push(Series::new(
            format!("N = 2 simulation, v0 = {ratio} v_cr"),
            sims,
            Style::Points,
            color,
        ));
        let mut fin = Vec::new();
        for &l in lambdas.iter().step_by(4) {
            if let Some(v) = paper_run(l, ratio, Until::Peak, false)?
                .summary
                .sigma_t_peak
            {
                fin.push((l, v));
            }
        }
        series.push(Series::new(
            format!("nonlinear, v0 = {ratio} v_cr"),
            fin,
            Style::Triangles,
            color,
        ));
    }
    let a = fig("tp-vs-lambda-a.svg", "tp-vs-lambda", format!("sigma t_p against lambda, Delta = 0.01, L_y = 2: the integral of eq. sigma-tp-analytic (dashed), N = 2 simulations (circles) and the nonlinear model with its own finite-Delta sigma (triangles). {NONLINEAR_NOTE}"), Chart { title: "peak time against lambda".into(), x_label: "lambda".into(), y_label: "sigma t_p".into(), log_x: true, log_y: false, series, legend: Legend::MiddleRight, notes: Vec::new() });
    let (mut sims, mut fin) = (Vec::new(), Vec::new());
    for &r in &ratios {
        let m = mm(2, 1, 100.0, LY)?;
        let (s, _) = simulate(
            &m,
            InitialVolume::from_ratio(excess(), r)?,
            Options::default(),
        )?;
        if let Some(v) = s.sigma_t_peak {
            sims.push((r, v));
        }
        if let Some(v) = paper_run(100.0, r, Until::Peak, false)?
            .summary
            .sigma_t_peak
        {
            fin.push((r, v));
        }
    }
    let law = |c: f64| {
        ratios
            .iter()
            .map(|&r| (r, moderate::peak_time_law(c, DELTA, r * vcr)))
            .collect::<Vec<_>>()
    };
    let b = fig(
        "tp-vs-lambda-b.svg",
        "tp-vs-lambda",
        format!("sigma t_p against v_du(0)/v_cr at lambda = 100: N = 2 simulations (circles) and the nonlinear model (triangles; FIN-3 fits its c) against eq. scaling-sigma-tp with the exact constant of the N = 2 dynamics c(100, 2) = {:.4} (derived here, DYN-4b; the simulations sit on it), the paper's c = 2.9, the Discussion's c = 2 and the c = {:.4} of the printed integral eq. sigma-tp-analytic (DYN-4). {NONLINEAR_NOTE}", moderate::peak_constant(100.0, LY), moderate::derived_peak_constant()),
        Chart {
            title: "peak-time law (lambda = 100)".into(),
            x_label: "v_du(0)/v_cr".into(),
            y_label: "sigma t_p".into(),
            log_x: true,
            log_y: false,
            series: vec![
                Series::new("N = 2 simulation", sims, Style::Points, BLACK_),
                Series::new("nonlinear", fin, Style::Triangles, BLUE_),
                Series::new("c = 2.9 (paper)", law(moderate::PAPER_PEAK_CONSTANT), Style::Dashed, RED_),
                Series::new("c = 2 (eq. exp-sigma-tp-2)", law(2.0), Style::Dashed, GREEN_),
                Series::new("c = 1.891 (printed integral)", law(moderate::derived_peak_constant()), Style::Dashed, PURPLE_),
                Series::new("c exact (N = 2 dynamics)", law(moderate::peak_constant(100.0, LY)), Style::Solid, BLACK_),
            ],
            legend: Legend::UpperRight,
            notes: Vec::new(),
        },
    );
    Ok(vec![a, b])
}

fn pressure_volume() -> Result<Vec<Figure>, Error> {
    let mut out = Vec::new();
    let d = excess();
    let lambdas = logspace(1e-3, 1e3, 61);
    let mut wanted = vec![
        (100.0, 0.01, Until::Peak, true),
        (0.01, 0.01, Until::Peak, true),
    ];
    wanted.extend(
        lambdas
            .iter()
            .step_by(5)
            .map(|&l| (l, 0.01, Until::Peak, false)),
    );
    prefetch_paper_runs(&wanted);
    for (tag, lambda) in [("a", 100.0), ("b", 0.01)] {
        let s = run(2, lambda, 0.01, Until::Peak)?;
        let dynamic: Vec<(f64, f64)> = s.iter().map(|x| (x.p_bar, x.v_du)).collect();
        let vmax = s.iter().map(|x| x.v_du).fold(0.0, f64::max);
        let stat: Vec<(f64, f64)> = (0..=80)
            .map(|i| vmax * i as f64 / 80.0)
            .filter_map(|v| {
                statics::StaticState::solve(InitialVolume::new(d, v).ok()?)
                    .ok()
                    .map(|st| (st.p_ud(), v))
            })
            .collect();
        let ends = vec![
            (s[0].p_bar, s[0].v_du),
            (s[s.len() - 1].p_bar, s[s.len() - 1].v_du),
        ];
        let fin = paper_run(lambda, 0.01, Until::Peak, true)?.samples;
        let fin = spread(fin.iter().map(|x| (x.p_bar, x.v_du)).collect(), 40);
        out.push(fig(
            &format!("pud-vs-vdu-moderate-{tag}.svg"),
            "pud-vs-vdu-moderate",
            format!("v_du against pbar_ud for t in [0, t_p], N = 2, lambda = {lambda}, Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr (solid), the nonlinear model (triangles), the static relation (dashed), and the points t = 0 and t = t_p of N = 2. {NONLINEAR_NOTE}"),
            Chart {
                title: format!("pbar - v relation, lambda = {lambda} (N = 2 and nonlinear)"),
                x_label: "pbar_ud".into(),
                y_label: "v_du".into(),
                log_x: false,
                log_y: false,
                series: vec![Series::new("dynamic (N = 2)", dynamic, Style::Solid, BLACK_), Series::new("nonlinear", fin, Style::Triangles, ORANGE_), Series::new("static", stat, Style::Dashed, GREY_), Series::new("t = 0, t_p", ends, Style::Points, BLUE_)],
                legend: if tag == "a" { Legend::LowerRight } else { Legend::LowerLeft },
                notes: Vec::new(),
            },
        ));
    }
    let closed: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| (l, -moderate::peak_pressure(DELTA, l, LY)))
        .collect();
    let (mut sims, mut fin) = (Vec::new(), Vec::new());
    for &l in lambdas.iter().step_by(5) {
        let m = mm(2, 1, l, LY)?;
        let (s, _) = simulate(
            &m,
            InitialVolume::from_ratio(excess(), 0.01)?,
            Options::default(),
        )?;
        if let Some(p) = s.p_bar_peak {
            sims.push((l, -p));
        }
        if let Some(p) = paper_run(l, 0.01, Until::Peak, false)?.summary.p_bar_peak {
            fin.push((l, -p));
        }
    }
    out.push(fig(
        "pud-vs-vdu-moderate-c.svg",
        "pud-vs-vdu-moderate",
        format!("|pbar_ud(t_p)| against lambda, Delta = 0.01, L_y = 2: eq. maximum-ave-pud (line), N = 2 simulations (circles) and the nonlinear model (triangles, FIN-5). {NONLINEAR_NOTE}"),
        Chart { title: "maximum backward pressure (L_y = 2)".into(), x_label: "lambda".into(), y_label: "|pbar_ud(t_p)|".into(), log_x: true, log_y: true, series: vec![Series::new("eq. maximum-ave-pud", closed, Style::Solid, BLUE_), Series::new("N = 2 simulation", sims, Style::Points, ORANGE_), Series::new("nonlinear", fin, Style::Triangles, BLACK_)], legend: Legend::UpperRight, notes: Vec::new() },
    ));
    Ok(out)
}

/// The nonlinear model's pointwise pressure jump along the sheet (the Bernoulli route, checked
/// against the Lagrangian force to 1e-10) at several times up to t_p, lambda = 0.1.
fn sheet_pressure() -> Result<Figure, Error> {
    use finite::dynamics::{Model, Resolution};
    use fluttering_runtime::nalgebra::DVector;
    let lambda = 0.1;
    let run = paper_run(lambda, 0.01, Until::Peak, true)?;
    let model = Model::new(excess(), Chamber::new(lambda, LY)?, Resolution::COARSE)?;
    let (s, _) = model.nodes();
    let sigma = run.summary.sigma;
    let tp = run.summary.t_peak.unwrap_or(run.summary.t_end);
    let colors = [GREY_, BLUE_, GREEN_, ORANGE_, RED_];
    let mut series = Vec::new();
    for (k, f) in [0.0, 0.5, 0.8, 0.95, 1.0].into_iter().enumerate() {
        // The recorded state closest to f t_p.
        let Some(x) = run
            .samples
            .iter()
            .min_by(|a, b| (a.t - f * tp).abs().total_cmp(&(b.t - f * tp).abs()))
        else {
            continue;
        };
        let (q, qd) = (
            DVector::from_vec(x.a.clone()),
            DVector::from_vec(x.da.clone()),
        );
        let jump = model.evaluate(&q, &qd)?.pressure_jump;
        series.push(Series::new(
            format!("sigma t = {:.2}", sigma * x.t),
            s.iter().zip(jump.iter()).map(|(&s, &p)| (s, p)).collect(),
            if f == 1.0 {
                Style::Solid
            } else {
                Style::Dashed
            },
            colors[k],
        ));
    }
    Ok(fig(
        "sheet-pressure-nonlinear.svg",
        "maximum-ave-pud",
        format!("The nonlinear model's pressure jump p_u - p_d along the sheet (arclength s) at times up to t_p (solid), lambda = {lambda}, Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr: the Bernoulli route -(mu_t + gamma (v_t - x_t . t))/lambda with the mean tangential velocity v_t, whose generalized force matches the Lagrangian one and whose integral matches pbar_ud = (L_y/lambda) dQ(1)/dt to 1e-10. Beyond the paper, which gives only the mean pbar_ud. {NONLINEAR_NOTE}"),
        Chart {
            title: format!("pressure jump along the sheet, lambda = {lambda} (nonlinear)"),
            x_label: "s".into(),
            y_label: "p_u - p_d".into(),
            log_x: false,
            log_y: false,
            series,
            legend: Legend::MiddleLeft,
            notes: Vec::new(),
        },
    ))
}

/// The figures of docs/extensions.md: not counterparts of the paper's figures, so
/// [`all`] does not list them and the figures page leaves them out.
pub fn extension_figures() -> Result<Vec<Figure>, Error> {
    Ok(vec![
        channel_sigma()?,
        channel_peak()?,
        viscous_losses()?,
        viscous_validity()?,
    ])
}

/// The dissipated fraction by t_p and the relative changes of sigma and t_p against eps
/// (extension B), N = 4 (the runs in parallel).
fn viscous_losses() -> Result<Figure, Error> {
    use fluttering_runtime::small::dynamics::{simulate_with_losses, Losses};
    use fluttering_runtime::small::stokes::Viscous;
    use rayon::prelude::*;
    let epsilons = logspace(1e-4, 3e-2, 6);
    let lambdas = [(0.01, BLUE_), (0.1, GREEN_), (10.0, RED_)];
    let v0 = InitialVolume::from_ratio(excess(), 0.01)?;
    let jobs: Vec<(f64, f64)> = lambdas
        .iter()
        .flat_map(|&(l, _)| epsilons.iter().map(move |&e| (l, e)))
        .collect();
    let results = jobs
        .par_iter()
        .map(|&(lambda, eps)| -> Result<(f64, f64, f64), Error> {
            let m = mm(4, 3, lambda, LY)?;
            let losses = Losses {
                viscous: Viscous::new(eps, None)?,
                ..Losses::none()
            };
            let (s, _) = simulate_with_losses(&m, losses, v0, Options::default(), &mut |_, _| {})?;
            let (p, _) = simulate(&m, v0, Options::default())?;
            let need = |x: Option<f64>| x.unwrap_or(f64::NAN);
            Ok((
                need(s.loss(|l| l.dissipated_fraction)),
                1.0 - s.sigma / p.sigma,
                need(s.t_peak) / need(p.t_peak) - 1.0,
            ))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let mut series = Vec::new();
    for (k, &(lambda, color)) in lambdas.iter().enumerate() {
        let rows = &results[k * epsilons.len()..(k + 1) * epsilons.len()];
        let pick = |f: fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            epsilons.iter().zip(rows).map(|(&e, r)| (e, f(r))).collect()
        };
        series.push(Series::new(
            format!("dissipated fraction, lambda = {lambda}"),
            pick(|r| r.0),
            Style::Solid,
            color,
        ));
        series.push(Series::new(
            format!("-d sigma/sigma, lambda = {lambda}"),
            pick(|r| r.1),
            Style::Dashed,
            color,
        ));
        series.push(Series::new(
            format!("d t_p/t_p, lambda = {lambda}"),
            pick(|r| r.2),
            Style::Points,
            color,
        ));
    }
    Ok(fig(
        "ext-viscous-losses.svg",
        "extension-B",
        "Stokes-layer losses against eps = Re_*^(-1/2), N = 4, L_y = 2, Delta = 0.01, v_du(0) = 0.01 v_cr: the fraction of the released energy dissipated by t_p (solid), the relative lowering of sigma (dashed, the quartic's exact root) and the relative delay of t_p (points); all grow linearly in eps, most where the fluid dominates (lambda small).".into(),
        Chart {
            title: "Stokes-layer losses against eps (N = 4)".into(),
            x_label: "eps".into(),
            y_label: "relative size".into(),
            log_x: true,
            log_y: true,
            series,
            legend: Legend::LowerRight,
            notes: Vec::new(),
        },
    ))
}

/// The lowest Re_* for which the first-order theory holds (method B9), against lambda: the
/// layer thin against the decay length L/pi and the half-height at t_p, eps t_p^(1/2) < 0.1/pi
/// and < 0.1 L_y/2, and the neglected terms small, eps sigma^(-1/2) < 0.1; N = 8.
fn viscous_validity() -> Result<Figure, Error> {
    use rayon::prelude::*;
    let lambdas = logspace(1e-3, 1e3, 25);
    let v0 = InitialVolume::from_ratio(excess(), 0.01)?;
    let rows = lambdas
        .par_iter()
        .map(|&l| -> Result<(f64, f64, f64, f64), Error> {
            let m = mm(8, 7, l, LY)?;
            let (s, _) = simulate(&m, v0, Options::default())?;
            let tp = s.t_peak.unwrap_or(f64::NAN);
            // Re_* = eps^-2: eps < 0.1 sqrt(sigma) <=> Re > 100/sigma, and so on.
            Ok((
                l,
                100.0 / s.sigma,
                (10.0 * PI).powi(2) * tp,
                tp * (10.0 / (LY / 2.0)).powi(2),
            ))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let curve = |f: fn(&(f64, f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.0, f(r))).collect()
    };
    let p = fluttering_runtime::units::pet_in_water();
    let s = p.scales()?;
    let re_pet = p.sheet_length * p.sheet_length / (1.0e-6 * s.t_star);
    Ok(fig(
        "ext-viscous-validity.svg",
        "extension-B",
        format!("Where the first-order Stokes-layer theory holds (above the curves), L_y = 2, N = 8, Delta = 0.01: the layer's thickness at t_p below a tenth of the decay length L/pi (solid) and of the half-height (dashed), and the neglected terms eps sigma^(-1/2) below 0.1 (points). The square: the paper's PET-in-water example (lambda = {:.4}, Re_* = {:.0}, its own L_y = {:.3}).", s.lambda, re_pet, s.ly),
        Chart {
            title: "validity of the first-order theory (Re_* = eps^-2)".into(),
            x_label: "lambda".into(),
            y_label: "lowest Re_*".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series::new("layer < 0.1 L/pi at t_p", curve(|r| r.2), Style::Solid, BLUE_),
                Series::new("layer < 0.1 L_y/2 at t_p", curve(|r| r.3), Style::Dashed, GREEN_),
                Series::new("eps sigma^(-1/2) < 0.1", curve(|r| r.1), Style::Points, RED_),
                Series::new("PET in water", vec![(s.lambda, re_pet)], Style::Squares, BLACK_),
            ],
            legend: Legend::UpperRight,
            notes: Vec::new(),
        },
    ))
}

/// sigma against lambda with a connecting channel, N = 8 (extension A).
fn channel_sigma() -> Result<Figure, Error> {
    use fluttering_runtime::small::channel::Channel;
    use fluttering_runtime::small::dynamics::growth_rate_with_channel;
    let lambdas = logspace(1e-3, 1e3, 49);
    let cases = [
        ("paper (no channel)", 0.0, 0.0, Style::Solid, BLACK_),
        ("iota = 1", 1.0, 0.0, Style::Solid, BLUE_),
        ("iota = 5", 5.0, 0.0, Style::Dashed, BLUE_),
        ("r = 1", 0.0, 1.0, Style::Solid, RED_),
        ("r = 10", 0.0, 10.0, Style::Dashed, RED_),
        ("iota = 2, r = 2", 2.0, 2.0, Style::Solid, GREEN_),
    ];
    let mut series = Vec::new();
    for (name, iota, r, style, color) in cases {
        let ch = Channel::new(iota, r, 0.0)?;
        let pts = lambdas
            .iter()
            .map(|&l| Ok((l, growth_rate_with_channel(&mm(8, 7, l, LY)?, ch)?)))
            .collect::<Result<Vec<_>, Error>>()?;
        series.push(Series::new(name, pts, style, color));
    }
    Ok(fig(
        "ext-sigma-channel.svg",
        "extension-A",
        "Growth rate about the second mode against lambda with a connecting channel, N = 8, L_y = 2: an inertance iota lengthens the uniform flow's column (L_y -> L_y + iota), a resistance r damps the flux; both lower sigma, most in the fluid-dominated region (quadratic eigenproblem on the constraint's tangent space).".into(),
        Chart {
            title: "growth rate with a connecting channel (N = 8, L_y = 2)".into(),
            x_label: "lambda".into(),
            y_label: "sigma".into(),
            log_x: true,
            log_y: true,
            series,
            legend: Legend::LowerRight,
            notes: Vec::new(),
        },
    ))
}

/// t_p and |pbar(t_p)| against the inertance, relative to the paper's chamber (extension A).
fn channel_peak() -> Result<Figure, Error> {
    use fluttering_runtime::small::channel::Channel;
    use fluttering_runtime::small::dynamics::simulate_with_channel;
    let iotas: Vec<f64> = (0..=20).map(|i| i as f64 * 0.5).collect();
    let mut series = Vec::new();
    for (lambda, color) in [(0.1, BLUE_), (10.0, RED_)] {
        let m = mm(8, 7, lambda, LY)?;
        let v0 = InitialVolume::from_ratio(excess(), 0.01)?;
        let mut tp = Vec::new();
        let mut pb = Vec::new();
        let mut base = (f64::NAN, f64::NAN);
        for &iota in &iotas {
            let (s, _) = simulate_with_channel(
                &m,
                Channel::new(iota, 0.0, 0.0)?,
                v0,
                Options::default(),
                &mut |_, _| {},
            )?;
            let (t, p) = (
                s.t_peak.unwrap_or(f64::NAN),
                s.p_bar_peak.unwrap_or(f64::NAN),
            );
            if iota == 0.0 {
                base = (t, p);
            }
            tp.push((iota, t / base.0));
            pb.push((iota, p / base.1));
        }
        series.push(Series::new(
            format!("t_p, lambda = {lambda}"),
            tp,
            Style::Solid,
            color,
        ));
        series.push(Series::new(
            format!("|pbar(t_p)|, lambda = {lambda}"),
            pb,
            Style::Dashed,
            color,
        ));
    }
    series.push(Series::new(
        "(L_y + iota)/L_y (N = 2, exact for pbar)",
        iotas.iter().map(|&i| (i, (LY + i) / LY)).collect(),
        Style::Points,
        GREY_,
    ));
    Ok(fig(
        "ext-peak-channel.svg",
        "extension-A",
        "Peak time and the load on the sheet at t_p against the channel's inertance, relative to the paper's chamber, N = 8, L_y = 2, Delta = 0.01, v_du(0) = 0.01 v_cr: the column of fluid stopped at t_p grows with iota, and at N = 2 |pbar(t_p)| grows exactly as (L_y + iota)/L_y (grey). At N = 8 the solid-dominated load (lambda = 10) follows that line while t_p hardly moves; at lambda = 0.1 the load first grows and then falls again as iota lengthens t_p and spreads the release over more modes: the N = 2 exactness of the load does not carry over where the fluid dominates.".into(),
        Chart {
            title: "t_p and |pbar(t_p)| with a channel's inertance (N = 8)".into(),
            x_label: "iota".into(),
            y_label: "ratio to the paper's chamber".into(),
            log_x: false,
            log_y: false,
            series,
            legend: Legend::UpperLeft,
            notes: Vec::new(),
        },
    ))
}

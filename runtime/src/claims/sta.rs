//! STA: the static branches (sec. recap-static).

use super::numerics::{integrate, sine_coefficients, Chebyshev, ModalStatics};
use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::{claimed, ids};
use crate::small::moderate::{initial_first_amplitude, initial_second_amplitude};
use crate::small::statics::{self, StaticState};
use crate::{About, Error, Excess, InitialVolume};
use std::f64::consts::PI;

const EXACT: Rule = Rule::Identity {
    rtol: 1e-10,
    why: "exact identity",
};
const SPECTRAL: Rule = Rule::Identity {
    rtol: 1e-9,
    why: "Chebyshev differentiation (n = 48) amplifies round-off ~n^2 per derivative",
};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "STA-1", labels: "asym-branch-static-1, asym-branch-static-2", statement: "the asymmetric shape solves y'''' + F_x y'' + p_ud = 0 with F_x = 4 pi^2, hinged BCs, the constraint, and p_ud = 24 pi^4 v_du/(3+pi^2)", scope: Scope::Global, run: std::sync::Arc::new(sta1) },
        Claim { id: "STA-2", labels: "energy-as-static", statement: "E_as = 4 pi^2 Delta - 6 pi^4 v_du^2/(3+pi^2) equals (1/2) int y''^2", scope: Scope::Global, run: std::sync::Arc::new(sta2) },
        Claim { id: "STA-3", labels: "recap-static", statement: "v_du^cr = 2(3+pi^2)/(pi sqrt(3(15+2 pi^2))) Delta^(1/2) is where the branches meet", scope: Scope::Global, run: std::sync::Arc::new(sta3) },
        Claim { id: "STA-4", labels: "sym-branch-static-1..3", statement: "the symmetric parametric solution solves force balance, constraint and volume", scope: Scope::Global, run: std::sync::Arc::new(sta4) },
        Claim { id: "STA-5", labels: "recap-static", statement: "limits: first mode (v = 8 Delta^(1/2)/pi^2, E = pi^2 Delta), second mode (E = 4 pi^2 Delta), p_ud diverges as v -> sqrt(2 Delta/3)", scope: Scope::Global, run: std::sync::Arc::new(sta5) },
        Claim { id: "STA-6", labels: "moderate-time (footnote)", statement: "A_1(0) = 32 v_du(0)/(3 pi + pi^3), A_2(0) from the constraint", scope: Scope::Global, run: std::sync::Arc::new(sta6) },
    ]
}

/// Max over $k \le 24$ of the sine-Galerkin residual of the hinged static equation in its
/// twice-integrated form: with $y''(0) = y''(1) = 0$, $y'''' + F y'' + p = 0$ is
/// $y'' + F y = p\,x(1-x)/2$, whose sine moments give
/// $r_k = (F - \pi^2k^2)A_k/2 - p(1 - (-1)^k)/(\pi^3k^3)$ (relative to the larger term). The
/// end conditions are checked separately; this form multiplies the quadrature's round-off in
/// $A_k$ by $\pi^2k^2$ only.
fn galerkin_residual(shape: &dyn Fn(f64) -> f64, f: f64, p: f64) -> f64 {
    let kmax = 24;
    let a = sine_coefficients(shape, kmax);
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for (i, ak) in a.iter().enumerate() {
        let k = (i + 1) as f64;
        let load = p * (1.0 - (-1f64).powi(i as i32 + 1)) / (PI * k).powi(3);
        let stiff = (f - PI * PI * k * k) * ak / 2.0;
        worst = worst.max((stiff - load).abs());
        scale = scale.max(load.abs()).max(stiff.abs());
    }
    worst / scale.max(f64::MIN_POSITIVE)
}

struct Measured {
    max_abs: f64,
    constraint: f64,
    energy: f64,
    volume: f64,
    ends: f64,
}

/// Constraint, bending energy, volume and end values of a shape, from its values alone.
fn measure(shape: &dyn Fn(f64) -> f64) -> Measured {
    let c = Chebyshev::fit(shape, 48);
    let d1 = c.derivative();
    let d2 = d1.derivative();
    Measured {
        max_abs: (0..=100)
            .map(|i| shape(i as f64 / 100.0).abs())
            .fold(0.0, f64::max),
        constraint: 0.5 * integrate(|x| d1.eval(x).powi(2), 80),
        energy: 0.5 * integrate(|x| d2.eval(x).powi(2), 80),
        volume: 2.0 * integrate(shape, 80),
        ends: [shape(0.0), shape(1.0), d2.eval(0.0), d2.eval(1.0)]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs())),
    }
}

fn state(delta: f64, v: f64) -> Result<StaticState, Error> {
    StaticState::solve(InitialVolume::new(Excess::new(delta)?, v)?)
}

fn sta1(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for (delta, frac) in [(0.01, 0.5), (0.001, 0.9)] {
        let v = frac * statics::v_critical(delta);
        let s = state(delta, v)?;
        let shape = |x: f64| s.shape(x);
        let m = measure(&shape);
        let label = format!("Delta={delta} v_du={frac} v_cr");
        out.push(entry(
            "STA-1a",
            "asym-branch-static-1",
            &label,
            "force balance (y'' + 4 pi^2 y = p x(1-x)/2): max sine-Galerkin residual (K = 24), relative",
            Rule::Zero { atol: 1e-10, why: "round-off of the shape values (~1e-15) times pi^2 K^2 = 5.7e3" },
            0.0,
            galerkin_residual(&shape, s.fx(), s.p_ud()),
        )
            .route("sine-Galerkin residual (K = 24, Gauss-Legendre moments of the shape's values) of the twice-integrated static equation y'' + F y = p x(1-x)/2")
            .cites(&[ids::ASYM_SHAPE]));
        out.push(entry(
            "STA-1b",
            "asym-branch-static-1",
            &label,
            "hinged ends: max(|y(0)|, |y(1)|, |y''(0)|, |y''(1)|)",
            Rule::Zero { atol: 1e-8 * m.max_abs, why: "Chebyshev y'' at the ends: round-off ~ n^4 eps max|y| = 1.2e-9 max|y| at n = 48" },
            0.0,
            m.ends,
        )
            .route("Chebyshev y and y'' of the shape's values at the ends")
            .statement());
        out.push(entry(
            "STA-1c",
            "constraint-app",
            &label,
            "excess length (1/2) int y'^2 (Chebyshev y')",
            SPECTRAL,
            delta,
            m.constraint,
        )
            .route("Chebyshev interpolation (n = 48) of the shape's values, differentiated and integrated by Gauss-Legendre: (1/2) int y'^2")
            .cites(&[ids::ASYM_SHAPE]));
        out.push(entry(
            "STA-1d",
            "asym-branch-static-2",
            &label,
            "p_ud = 24 pi^4 v/(3+pi^2): closed form at v against the modal solution holding v",
            EXACT,
            statics::asymmetric_pressure(v),
            ModalStatics::asymmetric_pressure(v),
        )
            .route("the asymmetric branch in 10001 odd sine modes (diagonal Galerkin at F = 4 pi^2): p = v / sum b_k a_k")
            .cites(&[ids::ASYM_PRESSURE]));
    }
    Ok(out)
}

fn sta2(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let mut out = Vec::new();
    for frac in [0.0, 0.5, 1.0] {
        let v = frac * statics::v_critical(delta);
        let s = state(delta, v)?;
        let m = measure(&|x| s.shape(x));
        out.push(entry(
            "STA-2",
            "energy-as-static",
            &format!("Delta={delta} v_du={frac} v_cr"),
            "E_as against (1/2) int y''^2 (Chebyshev y'')",
            SPECTRAL,
            statics::asymmetric_energy(delta, v),
            m.energy,
        )
            .route("Chebyshev interpolation (n = 48) of the shape's values, differentiated and integrated by Gauss-Legendre: (1/2) int y''^2 of the static shape")
            .cites(&[ids::ASYM_ENERGY]));
    }
    Ok(out)
}

fn sta3(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let vcr = statics::v_critical(delta);
    let label = format!("Delta={delta}");
    // The meeting point computed in sine modes: no closed form of the paper is used.
    let (v_modal, p_modal) = ModalStatics::critical(delta);
    let (f_above, _) =
        ModalStatics::symmetric(delta, v_modal * (1.0 + 1e-9)).ok_or(Error::NotConverged {
            what: "STA-3: the modal symmetric branch",
            iterations: 200,
        })?;
    let p_asym = statics::asymmetric_pressure(vcr);
    let mut worst = 0.0f64;
    for i in 0..=100 {
        let x = i as f64 / 100.0;
        worst = worst.max(
            (statics::asymmetric_shape(delta, p_asym, x)
                - ModalStatics::shape(4.0 * PI * PI, p_modal, x))
            .abs(),
        );
    }
    let route = "the static equation in 10001 odd sine modes (diagonal Galerkin, summed from the tail): the volume where the load modes alone use up the excess length";
    Ok(vec![
        entry("STA-3a", "recap-static", &label, "v_du^cr against the volume where the asymmetric branch's sin(2 pi x) amplitude vanishes, in sine modes", EXACT, vcr, v_modal)
            .route(route)
            .cites(&[ids::V_CRITICAL]),
        entry("STA-3b", "recap-static", &label, "F_x of the symmetric branch (sine modes, Brent) at v = v_cr (1 + 1e-9) -> 4 pi^2", Rule::Identity { rtol: 1e-6, why: "the root sits 1e-9 above v_cr, dF/dv finite" }, About::Second.fx(), f_above)
            .route("the symmetric branch in 10001 odd sine modes: the compression at which the load modes hold the excess length, by Brent")
            .cites(&[ids::BUCKLING_LOAD]),
        entry("STA-3c", "asym-branch-static-2, sym-branch-static-2", &label, "pressure continuity at v_cr: the closed form against the modal meeting point's p", EXACT, p_asym, p_modal)
            .route(route)
            .cites(&[ids::ASYM_PRESSURE]),
        entry("STA-3d", "asym-branch-static-1, sym-branch-static-1", &label, "shape continuity at v_cr: max |y_asym - y_modal| (101 points)", Rule::Zero { atol: 1e-9 * delta.sqrt(), why: "the asymmetric sin(2 pi x) amplitude is a square root of a vanishing radicand: sqrt(eps) ~ 1e-8 relative" }, 0.0, worst)
            .route("the load modes' shape (1001 odd sine modes) at the modal meeting point")
            .cites(&[ids::ASYM_SHAPE]),
    ])
}

fn sta4(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let mut out = Vec::new();
    for z in [9.0, 5.0, PI * PI / 4.0 + 0.5, 1.0, 1e-6, -10.0, -40.0] {
        let shape = |x: f64| statics::symmetric_shape(delta, z, x);
        let p = statics::symmetric_pressure(z) * delta.sqrt();
        let m = measure(&shape);
        let label = format!("Delta={delta} F_x={}", 4.0 * z);
        out.push(entry(
            "STA-4a",
            "sym-branch-static-1",
            &label,
            "force balance: max sine-Galerkin residual (K = 24), relative",
            Rule::Zero {
                atol: 1e-10,
                why: "round-off of the shape values (~1e-15) times pi^2 K^2 = 5.7e3",
            },
            0.0,
            galerkin_residual(&shape, 4.0 * z, p),
        )
            .route("sine-Galerkin residual (K = 24, Gauss-Legendre moments of the shape's values) of the twice-integrated static equation y'' + F y = p x(1-x)/2")
            .cites(&[ids::SYM_SHAPE]));
        out.push(entry(
            "STA-4b",
            "sym-branch-static-2",
            &label,
            "constraint (1/2) int y'^2 = Delta (Chebyshev y')",
            SPECTRAL,
            delta,
            m.constraint,
        )
            .route("Chebyshev interpolation (n = 48) of the shape's values, differentiated and integrated by Gauss-Legendre: (1/2) int y'^2")
            .cites(&[ids::SYM_SHAPE]));
        out.push(entry(
            "STA-4c",
            "sym-branch-static-3",
            &label,
            "volume 2 int y (quadrature) against eq. sym-branch-static-3",
            EXACT,
            statics::symmetric_volume(z) * delta.sqrt(),
            m.volume,
        )
            .route("Gauss-Legendre quadrature 2 int y of eq. sym-branch-static-1's values (agrees with the closed form to the last bit at some F_x: two roads that round alike)")
            .cites(&[ids::SYM_VOLUME]));
    }
    Ok(out)
}

fn sta5(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let label = format!("Delta={delta}");
    let mut out = Vec::new();
    // Second mode: v = 0.
    let s0 = state(delta, 0.0)?;
    let mut worst = 0.0f64;
    for i in 0..=100 {
        let x = i as f64 / 100.0;
        worst = worst.max((s0.shape(x) - delta.sqrt() / PI * (2.0 * PI * x).sin()).abs());
    }
    out.push(
        entry(
            "STA-5a",
            "asym-branch-static-1",
            &label,
            "p -> 0 gives the second mode sqrt(Delta)/pi sin(2 pi x): max difference",
            Rule::Zero {
                atol: 1e-15,
                why: "round-off",
            },
            0.0,
            worst,
        )
        .route("the static state solved at v = 0, sampled at 101 points")
        .cites(&[ids::ASYM_SHAPE]),
    );
    out.push(entry(
        "STA-5b",
        "energy-as-static",
        &label,
        "second-mode energy 4 pi^2 Delta against (1/2) int y''^2",
        SPECTRAL,
        claimed(ids::SECOND_MODE_ENERGY, 4.0 * PI * PI * delta),
        measure(&|x| s0.shape(x)).energy,
    )
        .route("Chebyshev interpolation (n = 48) of the shape's values, differentiated and integrated by Gauss-Legendre: (1/2) int y''^2 of the v = 0 state")
        .cites(&[ids::SECOND_MODE_ENERGY]));
    // First mode: the zero of the symmetric branch's pressure, found by Brent's method.
    let mut conv = roots::SimpleConvergency {
        eps: 1e-15,
        max_iter: 200,
    };
    let z =
        roots::find_root_brent(1.0, 4.0, statics::symmetric_pressure, &mut conv).map_err(|e| {
            Error::RootFinding {
                what: "STA-5",
                source: crate::error::Foreign::new(e),
            }
        })?;
    out.push(
        entry(
            "STA-5c",
            "sym-branch-static-2",
            &label,
            "p_ud = 0 on the symmetric branch at F_x = pi^2 (root by Brent)",
            EXACT,
            About::First.fx(),
            4.0 * z,
        )
        .route("Brent's root of the symmetric branch's p_ud(F_x)")
        .cites(&[ids::BUCKLING_LOAD]),
    );
    out.push(
        entry(
            "STA-5d",
            "sym-branch-static-3",
            &label,
            "first-mode volume 8 Delta^(1/2)/pi^2 at that root",
            EXACT,
            claimed(ids::FIRST_MODE_VOLUME, 8.0 * delta.sqrt() / (PI * PI)),
            statics::symmetric_volume(z) * delta.sqrt(),
        )
        .route("eq. sym-branch-static-3 at that root")
        .cites(&[ids::FIRST_MODE_VOLUME]),
    );
    out.push(entry(
        "STA-5e",
        "recap-static",
        &label,
        "first-mode energy pi^2 Delta against (1/2) int y''^2",
        SPECTRAL,
        claimed(ids::FIRST_MODE_ENERGY, PI * PI * delta),
        measure(&|x| statics::symmetric_shape(delta, z, x)).energy,
    )
        .route("Chebyshev interpolation (n = 48) of the shape's values, differentiated and integrated by Gauss-Legendre: (1/2) int y''^2 of the symmetric shape at that root")
        .cites(&[ids::FIRST_MODE_ENERGY]));
    // The volume limit: v(z) -> sqrt(2 Delta/3) and |p| without bound as F_x -> -infinity.
    let far = -1e14;
    out.push(
        entry(
            "STA-5f",
            "recap-static",
            &label,
            "v_du -> sqrt(2 Delta/3): the volume at F_x = -4e14",
            Rule::Identity {
                rtol: 1e-12,
                why: "v approaches the limit like 1/|F_x|",
            },
            statics::v_limit(delta),
            statics::symmetric_volume(far) * delta.sqrt(),
        )
        .route("eq. sym-branch-static-3 at F_x = -4e14")
        .cites(&[ids::V_LIMIT]),
    );
    out.push(
        entry(
            "STA-5g",
            "recap-static",
            &label,
            "p_ud diverges there: 1/|p_ud| at F_x = -4e14 below 1e-6",
            Rule::Bound,
            1e-6,
            1.0 / (statics::symmetric_pressure(far) * delta.sqrt()).abs(),
        )
        .route("eq. sym-branch-static-2 at F_x = -4e14")
        .statement(),
    );
    Ok(out)
}

fn sta6(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let mut out = Vec::new();
    for frac in [0.01, 0.5] {
        let v = frac * statics::v_critical(delta);
        let s = state(delta, v)?;
        let a = sine_coefficients(|x| s.shape(x), 2);
        let label = format!("Delta={delta} v_du={frac} v_cr");
        out.push(
            entry(
                "STA-6a",
                "moderate-time (footnote)",
                &label,
                "A_1(0) = 32 v/(3 pi + pi^3) against 2 int y sin(pi x) (quadrature)",
                EXACT,
                initial_first_amplitude(v),
                a[0],
            )
            .route("Gauss-Legendre sine moment 2 int y sin(pi x) of the static shape")
            .cites(&[ids::INITIAL_A1]),
        );
        let (a1, a2) = (
            initial_first_amplitude(v),
            initial_second_amplitude(delta, v),
        );
        out.push(
            entry(
                "STA-6b",
                "eom-An-2",
                &label,
                "the footnote's (A_1, A_2) satisfy C A A = Delta at N = 2",
                EXACT,
                delta,
                PI * PI / 4.0 * a1 * a1 + PI * PI * a2 * a2,
            )
            .route("C A A of the footnote's amplitudes")
            .diagnostic(
                "A_2(0) is defined from the constraint, so C A A = Delta holds by construction",
            ),
        );
        out.push(
            entry(
                "STA-6c",
                "moderate-time (footnote)",
                &label,
                "the footnote's A_2(0) against the shape's own sin(2 pi x) coefficient",
                Rule::Qualitative,
                a2,
                a[1],
            )
            .route("Gauss-Legendre sine moment 2 int y sin(2 pi x) of the static shape")
            .cites(&[ids::INITIAL_A2]),
        );
    }
    Ok(out)
}

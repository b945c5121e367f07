//! DIM: the dimensional form (sec. discussion).

use super::numerics::ModalStatics;
use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::{claimed, ids};
use crate::small::matrices::ModalMatrices;
use crate::small::{fields, moderate, stability};
use crate::units::{self, pet_in_water};
use crate::{Chamber, Error, Truncation};

const EXACT: Rule = Rule::Identity {
    rtol: 1e-10,
    why: "exact identity",
};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "DIM-1", labels: "exp-sigma-tp-1, exp-sigma-tp-2, dimensional-omega", statement: "the SI forms of sigma, t_p, omega, v_du^cr and the first-mode volume", scope: Scope::Global, run: std::sync::Arc::new(dim1) },
        Claim { id: "DIM-2", labels: "discussion", statement: "the PET-in-water example: B ~ 9e-5 J, t* ~ 1e-3 s, lambda ~ 0.03, sigma ~ 3.2/t*, omega ~ 8.5/t*, t_p ~ 3.1 t* and 1.7 t*, pbar(t_p) ~ -160 kPa, Re ~ 1e3", scope: Scope::Global, run: std::sync::Arc::new(dim2) },
    ]
}

fn dim1(_: &Case) -> Result<Vec<Entry>, Error> {
    let p = pet_in_water();
    let s = p.scales()?;
    let label = "PET in water";
    let m2 = ModalMatrices::new(Truncation::new(2)?, Chamber::new(s.lambda, s.ly)?);
    let spectrum = |about| -> Result<f64, Error> {
        let mode = super::lin::principal(&m2, about)?;
        Ok(mode.sigma.re.max(mode.sigma.im))
    };
    let first_mode = crate::About::First.base_amplitudes(1, s.delta);
    let eig = "eigen-solve of the projected N = 2 pencil at the chamber's lambda and L_y, in units of 1/t*";
    Ok(vec![
        entry("DIM-1a", "exp-sigma-tp-1", label, "SI growth rate (the printed dimensional formula) vs the N = 2 eigen-solve / t*", EXACT, p.growth_rate_si()?, spectrum(crate::About::Second)? / s.t_star)
            .route(eig)
            .cites(&[ids::SIGMA_SI]),
        entry("DIM-1b", "dimensional-omega", label, "SI frequency (the printed dimensional formula) vs the N = 2 eigen-solve / t*", EXACT, p.frequency_si()?, spectrum(crate::About::First)? / s.t_star)
            .route(eig)
            .cites(&[ids::OMEGA_SI]),
        entry("DIM-1d", "discussion", label, "SI v_du^cr vs the meeting point of the static branches in sine modes, times L^2 W", EXACT, p.v_critical_si(), ModalStatics::critical(s.delta).0 * s.volume)
            .route("the static equation in 10001 odd sine modes (STA-3's road) at the chamber's Delta, times the volume scale L^2 W")
            .cites(&[ids::VCR_SI]),
        entry("DIM-1e", "discussion", label, "SI first-mode volume vs 2 int y of the first buckled mode, times L^2 W", EXACT, p.first_mode_volume_si(), fields::volume_difference(&first_mode) * s.volume)
            .route("Gauss-Legendre quadrature 2 int y of the first buckled mode (amplitude from the constraint), times L^2 W")
            .cites(&[ids::FIRST_MODE_VOLUME_SI]),
    ])
}

fn dim2(_: &Case) -> Result<Vec<Entry>, Error> {
    let p = pet_in_water();
    let s = p.scales()?;
    let label = "PET in water (closed forms, as the paper)";
    let sigma = stability::growth_rate_n2(s.lambda, s.ly);
    let omega = stability::frequency_n2(s.lambda, s.ly);
    let m8 = ModalMatrices::new(Truncation::new(8)?, Chamber::new(s.lambda, s.ly)?);
    let sigma8 = stability::growth_rate(&m8)?;
    let tp = |r: f64| units::peak_time_law_si(r) / sigma;
    let pbar = moderate::peak_pressure(s.delta, s.lambda, s.ly) * s.pressure;
    let re = units::reynolds(&p, &s, 1e-3)?;
    Ok(vec![
        entry(
            "DIM-2a",
            "discussion",
            label,
            "bending modulus B [J] vs the printed 9e-5",
            Rule::Decimal { unit: 1e-5 },
            claimed(ids::PRINTED_PET, 9e-5),
            s.bending_modulus,
        )
            .route("B = E h^3/(12 (1 - nu^2)) from the inputs")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2b",
            "discussion",
            label,
            "t* [s] vs the printed 1e-3",
            Rule::Decimal { unit: 1e-3 },
            claimed(ids::PRINTED_PET, 1e-3),
            s.t_star,
        )
            .route("t* = (rho_sh h L^4/B)^(1/2) from the inputs")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2c",
            "discussion",
            label,
            "lambda vs the printed 0.03",
            Rule::Decimal { unit: 0.01 },
            claimed(ids::PRINTED_PET, 0.03),
            s.lambda,
        )
            .route("lambda = rho_sh h/(rho_l L) from the inputs")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2d",
            "exp-sigma-tp-1",
            label,
            "sigma t* vs the printed 3.2",
            Rule::Decimal { unit: 0.1 },
            claimed(ids::PRINTED_PET, 3.2),
            sigma,
        )
            .route("the PET example's inputs through the SI scales (B, t*, lambda, L_y) and the paper's N = 2 closed forms, as the paper computes it")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2e",
            "exp-sigma-tp-1",
            "PET in water, N = 8 eigen-solve",
            "sigma t* (N = 8) vs the printed 3.2",
            Rule::Decimal { unit: 0.1 },
            claimed(ids::PRINTED_PET, 3.2),
            sigma8,
        )
            .route("eigen-solve of the projected N = 8 pencil at the chamber's lambda and L_y")
            .beyond_the_paper(),
        entry(
            "DIM-2f",
            "dimensional-omega",
            label,
            "omega t* vs the printed 8.5",
            Rule::Decimal { unit: 0.1 },
            claimed(ids::PRINTED_PET, 8.5),
            omega,
        )
            .route("the PET example's inputs through the SI scales (B, t*, lambda, L_y) and the paper's N = 2 closed forms, as the paper computes it")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2g",
            "exp-sigma-tp-2",
            "v0/v_cr=1e-4",
            "t_p/t* vs the printed 3.1",
            Rule::Decimal { unit: 0.1 },
            claimed(ids::PRINTED_PET, 3.1),
            tp(1e-4),
        )
            .route("the PET example's inputs through the SI scales (B, t*, lambda, L_y) and the paper's N = 2 closed forms, as the paper computes it (eq. exp-sigma-tp-2)")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2h",
            "exp-sigma-tp-2",
            "v0/v_cr=1e-2",
            "t_p/t* vs the printed 1.7",
            Rule::Decimal { unit: 0.1 },
            claimed(ids::PRINTED_PET, 1.7),
            tp(1e-2),
        )
            .route("the PET example's inputs through the SI scales (B, t*, lambda, L_y) and the paper's N = 2 closed forms, as the paper computes it (eq. exp-sigma-tp-2)")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2i",
            "maximum-ave-pud",
            label,
            "pbar(t_p) [kPa] vs the printed -160",
            Rule::Decimal { unit: 10.0 },
            claimed(ids::PRINTED_PET, -160.0),
            pbar / 1e3,
        )
            .route("the PET example's inputs through the SI scales (B, t*, lambda, L_y) and the paper's N = 2 closed forms, as the paper computes it (eq. maximum-ave-pud times B/L^3)")
            .cites(&[ids::PRINTED_PET]),
        entry(
            "DIM-2j",
            "discussion",
            "PET in water, mu = 1e-3 Pa s",
            "log10 Re vs the printed ~1e3",
            Rule::Decimal { unit: 1.0 },
            claimed(ids::PRINTED_PET, 3.0),
            re.log10(),
        )
            .route("Re = rho_l v L/mu with the paper's velocity estimate")
            .cites(&[ids::PRINTED_PET]),
    ])
}

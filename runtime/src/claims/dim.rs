//! DIM: the dimensional form (sec. discussion).

use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::small::matrices::ModalMatrices;
use crate::small::{moderate, stability, statics};
use crate::units::{self, pet_in_water};
use crate::{Chamber, Error, Truncation};
use std::f64::consts::PI;

const EXACT: Rule = Rule::Identity {
    rtol: 1e-10,
    why: "exact identity",
};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "DIM-1", labels: "exp-sigma-tp-1, exp-sigma-tp-2, dimensional-omega", statement: "the SI forms of sigma, t_p, omega, v_du^cr and the first-mode volume", scope: Scope::Global, run: dim1 },
        Claim { id: "DIM-2", labels: "discussion", statement: "the PET-in-water example: B ~ 9e-5 J, t* ~ 1e-3 s, lambda ~ 0.03, sigma ~ 3.2/t*, omega ~ 8.5/t*, t_p ~ 3.1 t* and 1.7 t*, pbar(t_p) ~ -160 kPa, Re ~ 1e3", scope: Scope::Global, run: dim2 },
    ]
}

fn dim1(_: &Case) -> Result<Vec<Entry>, Error> {
    let p = pet_in_water();
    let s = p.scales()?;
    let label = "PET in water";
    Ok(vec![
        entry(
            "DIM-1a",
            "exp-sigma-tp-1",
            label,
            "SI growth rate vs sigma(lambda, L_y)/t* (eq. growth-rate-2nd-app)",
            EXACT,
            p.growth_rate_si()?,
            stability::growth_rate_n2(s.lambda, s.ly) / s.t_star,
        ),
        entry(
            "DIM-1b",
            "dimensional-omega",
            label,
            "SI frequency vs omega(lambda, L_y)/t* (eq. omega-1st-mode-N2)",
            EXACT,
            p.frequency_si()?,
            stability::frequency_n2(s.lambda, s.ly) / s.t_star,
        ),
        entry(
            "DIM-1c",
            "exp-sigma-tp-2",
            "v0/v_cr=1e-2",
            "SI peak-time law vs ln(2 Delta^(1/2)/v0) (eq. scaling-sigma-tp with its constant 2)",
            EXACT,
            units::peak_time_law_si(1e-2),
            moderate::peak_time_law(2.0, s.delta, 1e-2 * statics::v_critical(s.delta)),
        ),
        entry(
            "DIM-1d",
            "discussion",
            label,
            "SI v_du^cr vs v_du^cr(Delta) L^2 W",
            EXACT,
            p.v_critical_si(),
            statics::v_critical(s.delta) * s.volume,
        ),
        entry(
            "DIM-1e",
            "discussion",
            label,
            "SI first-mode volume vs (8 Delta^(1/2)/pi^2) L^2 W",
            EXACT,
            p.first_mode_volume_si(),
            8.0 * s.delta.sqrt() / (PI * PI) * s.volume,
        ),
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
            9e-5,
            s.bending_modulus,
        ),
        entry(
            "DIM-2b",
            "discussion",
            label,
            "t* [s] vs the printed 1e-3",
            Rule::Decimal { unit: 1e-3 },
            1e-3,
            s.t_star,
        ),
        entry(
            "DIM-2c",
            "discussion",
            label,
            "lambda vs the printed 0.03",
            Rule::Decimal { unit: 0.01 },
            0.03,
            s.lambda,
        ),
        entry(
            "DIM-2d",
            "exp-sigma-tp-1",
            label,
            "sigma t* vs the printed 3.2",
            Rule::Decimal { unit: 0.1 },
            3.2,
            sigma,
        ),
        entry(
            "DIM-2e",
            "exp-sigma-tp-1",
            "PET in water, N = 8 eigen-solve",
            "sigma t* (N = 8) vs the printed 3.2",
            Rule::Decimal { unit: 0.1 },
            3.2,
            sigma8,
        ),
        entry(
            "DIM-2f",
            "dimensional-omega",
            label,
            "omega t* vs the printed 8.5",
            Rule::Decimal { unit: 0.1 },
            8.5,
            omega,
        ),
        entry(
            "DIM-2g",
            "exp-sigma-tp-2",
            "v0/v_cr=1e-4",
            "t_p/t* vs the printed 3.1",
            Rule::Decimal { unit: 0.1 },
            3.1,
            tp(1e-4),
        ),
        entry(
            "DIM-2h",
            "exp-sigma-tp-2",
            "v0/v_cr=1e-2",
            "t_p/t* vs the printed 1.7",
            Rule::Decimal { unit: 0.1 },
            1.7,
            tp(1e-2),
        ),
        entry(
            "DIM-2i",
            "maximum-ave-pud",
            label,
            "pbar(t_p) [kPa] vs the printed -160",
            Rule::Decimal { unit: 10.0 },
            -160.0,
            pbar / 1e3,
        ),
        entry(
            "DIM-2j",
            "discussion",
            "PET in water, mu = 1e-3 Pa s",
            "log10 Re vs the printed ~1e3",
            Rule::Decimal { unit: 1.0 },
            3.0,
            re.log10(),
        ),
    ])
}

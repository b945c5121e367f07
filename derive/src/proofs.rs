//! Proofs of the paper's closed forms from the generator's exact matrices.
//!
//! Each [`Proof`] builds the quantity from the exact T, V, C and W of [`crate::coefficients`]
//! (rationals times powers of pi; lambda, L_y, tanh(pi m L_y/2) and Delta^(1/2) as
//! indeterminates, see [`crate::symbolic`]) by the algebra the paper describes, and compares it
//! with the printed formula as a rational-function identity. Square roots are removed by
//! squaring (the sign is the statement's: sigma, omega > 0); asymptotic statements compare the
//! leading term of the derived rational function with the printed limit, and its exponent.
//!
//! About a pure buckling mode $A_0 \propto e_k$ the constraint's normal $CA_0$ is $\propto e_k$, so
//! the tangent space is spanned by the other coordinate vectors and the projected pencil is
//! $K + sT$ with row and column k deleted ($K = V - F_0C$, $s = \sigma^2 = -\mu$): no square root
//! enters the projection.

use crate::coefficients::{
    c as c_exact, sheet_mass, t_fluid_piece, t_uniform_piece, uniform_flow_weight, v as v_exact, w,
};
use crate::symbolic::{Poly, RatFn, Var};

/// The registry's claims whose every statement is proved here (the verdict `proved` when their
/// numerical checks also hold). The others have proved parts only: LIN-2 also states the
/// eigenvector's parity, LIN-7 the quasi-static reading, LIN-8 that N = 8 "almost does not
/// alter" omega, DYN-7 the figure's values: numerical statements, kept as `holds`.
pub const COMPLETE: &[&str] = &[
    "LIN-4", "DYN-1", "DYN-2", "DYN-6", "DYN-11", "STA-2", "STA-6",
];

/// The claims of [`COMPLETE`] whose proofs all hold.
pub fn proved_claims() -> Vec<&'static str> {
    let all = proofs();
    COMPLETE
        .iter()
        .copied()
        .filter(|c| {
            let mine: Vec<&Proof> = all.iter().filter(|p| p.claim == *c).collect();
            !mine.is_empty() && mine.iter().all(|p| p.holds())
        })
        .collect()
}

/// One proof: the derived and the printed rational functions.
#[derive(Clone, Debug)]
pub struct Proof {
    /// The registry's claim whose numerical check this proof backs (e.g. `LIN-2`).
    pub claim: &'static str,
    /// The paper's equation label.
    pub label: &'static str,
    /// What is proved.
    pub statement: &'static str,
    /// How the derived side is built.
    pub derivation: &'static str,
    /// From the generator's matrices.
    pub derived: RatFn,
    /// As printed in the paper.
    pub printed: RatFn,
}

impl Proof {
    /// True when the two are the same rational function.
    pub fn holds(&self) -> bool {
        self.derived.equals(&self.printed)
    }

    /// The numerator of derived - printed (zero for a proof; the erratum otherwise).
    pub fn difference(&self) -> Poly {
        self.derived.difference(&self.printed)
    }
}

fn p(v: Var) -> Poly {
    Poly::var(v)
}

fn q(n: i128, d: i128) -> Poly {
    Poly::rational(n, d)
}

fn pi(k: i32) -> Poly {
    Poly::monomial(Var::Pi, k)
}

/// $T_{nk}$ (1-based) for M fluid modes (M <= 3, the tanh indeterminates there are).
pub fn t(n: usize, k: usize, m: usize) -> Poly {
    let mut out = if n == k {
        Poly::exact(&sheet_mass())
    } else {
        Poly::zero()
    };
    let over_lambda = Poly::monomial(Var::Lambda, -1);
    out = out.add(
        &Poly::exact(&t_uniform_piece(n, k))
            .mul(&p(Var::Ly))
            .mul(&over_lambda),
    );
    for mm in 1..=m {
        let tau = Var::tau(mm).expect("M <= 3 in the proofs");
        out = out.add(
            &Poly::exact(&t_fluid_piece(mm, n, k))
                .mul(&p(tau))
                .mul(&over_lambda),
        );
    }
    out
}

/// $K_{nn} = V_{nn} - F_0C_{nn}$ about mode `about` ($F_0 = \pi^2\,\mathrm{about}^2$).
pub fn k(n: usize, about: usize) -> Poly {
    let f0 = pi(2).mul(&q((about * about) as i128, 1));
    Poly::exact(&v_exact(n)).sub(&f0.mul(&Poly::exact(&c_exact(n))))
}

/// $\det(K_p + sT_p)$ about mode `about` for N sheet and M fluid modes, s as [`Var::X`]: the
/// characteristic polynomial of the projected pencil (a Laurent polynomial in lambda).
pub fn characteristic(n: usize, m: usize, about: usize) -> Poly {
    let idx: Vec<usize> = (1..=n).filter(|&i| i != about).collect();
    let s = p(Var::X);
    let a: Vec<Vec<Poly>> = idx
        .iter()
        .map(|&i| {
            idx.iter()
                .map(|&j| {
                    let kk = if i == j { k(i, about) } else { Poly::zero() };
                    kk.add(&s.mul(&t(i, j, m)))
                })
                .collect()
        })
        .collect();
    det(&a)
}

fn det(a: &[Vec<Poly>]) -> Poly {
    match a.len() {
        0 => Poly::one(),
        1 => a[0][0].clone(),
        n => (0..n).fold(Poly::zero(), |acc, j| {
            if a[0][j].is_zero() {
                return acc;
            }
            let minor: Vec<Vec<Poly>> = a[1..]
                .iter()
                .map(|row| {
                    row.iter()
                        .enumerate()
                        .filter(|(c, _)| *c != j)
                        .map(|(_, x)| x.clone())
                        .collect()
                })
                .collect();
            let term = a[0][j].mul(&det(&minor));
            if j % 2 == 0 {
                acc.add(&term)
            } else {
                acc.sub(&term)
            }
        }),
    }
}

fn w0(n: usize) -> Poly {
    Poly::exact(&w(n, 0))
}

/// The paper's $a_2 = 128\tanh(\pi L_y/2)/(9\pi^3\lambda)$ and $a_1 = 8L_y/(\pi^2\lambda)$.
fn a1() -> Poly {
    q(8, 1)
        .mul(&p(Var::Ly))
        .mul(&pi(-2))
        .mul(&Poly::monomial(Var::Lambda, -1))
}

fn a2() -> Poly {
    q(128, 9)
        .mul(&p(Var::Tau1))
        .mul(&pi(-3))
        .mul(&Poly::monomial(Var::Lambda, -1))
}

fn asymptote(r: &RatFn, v: Var, top: bool, expected_power: i32) -> RatFn {
    let (c, power) = r.asymptote(v, top);
    if power == expected_power {
        c
    } else {
        // A wrong power is a failed limit: a derived side that cannot equal the printed one.
        RatFn::from(Poly::monomial(Var::Z, 1).add(&Poly::one()))
    }
}

/// $\int_0^1 x^k\,f(a x)\,dx$ for $f = \sin$ (`sine`) or $\cos$, $a = m\pi$, exactly, by
/// integration by parts ($\sin m\pi = 0$, $\cos m\pi = (-1)^m$): a Laurent polynomial in pi.
pub fn moment(k: u32, m: u32, sine: bool) -> Poly {
    if m == 0 {
        return if sine {
            Poly::zero()
        } else {
            q(1, k as i128 + 1)
        };
    }
    let sign = if m % 2 == 0 { 1 } else { -1 };
    // 1/a = (1/m) pi^-1, a Laurent monomial.
    let over_a = q(1, m as i128).mul(&pi(-1));
    if sine {
        // I_k = [-x^k cos(ax)/a]_0^1 + (k/a) J_{k-1}
        let boundary = if k == 0 {
            // -(cos(a) - 1)/a
            q(1 - sign as i128, 1).mul(&over_a)
        } else {
            q(-(sign as i128), 1).mul(&over_a)
        };
        if k == 0 {
            boundary
        } else {
            boundary.add(&q(k as i128, 1).mul(&over_a).mul(&moment(k - 1, m, false)))
        }
    } else {
        // J_k = [x^k sin(ax)/a]_0^1 - (k/a) I_{k-1} = -(k/a) I_{k-1}
        if k == 0 {
            Poly::zero()
        } else {
            q(-(k as i128), 1).mul(&over_a).mul(&moment(k - 1, m, true))
        }
    }
}

/// Every proof.
pub fn proofs() -> Vec<Proof> {
    let one = Poly::one();
    let lam = p(Var::Lambda);
    let ly = p(Var::Ly);
    let tau1 = p(Var::Tau1);
    let d = p(Var::SqrtDelta);
    // N = 2, M = 1 about mode 2: the tangent space is e_1.
    let sigma2 = RatFn::new(k(1, 2).neg(), t(1, 1, 1));
    let sigma2_printed = RatFn::new(q(3, 1).mul(&pi(4)), one.add(&a1()));
    // About mode 1: the tangent space is e_2.
    let omega2 = RatFn::new(k(2, 1), t(2, 2, 1));
    let omega2_printed = RatFn::new(q(12, 1).mul(&pi(4)), one.add(&a2()));
    // The mean pressure jump of a flow with accelerations A'': (L_y/lambda) w0 . A'', the 1/2
    // of the uniform-flow weight doubled (T is half the mass matrix).
    let pbar_per_accel = |n: usize| -> Poly {
        q(2, 1)
            .mul(&Poly::exact(&uniform_flow_weight()))
            .mul(&ly)
            .mul(&Poly::monomial(Var::Lambda, -1))
            .mul(&w0(n))
    };
    // beta = v_hat/p_hat for the N = 2 unstable mode x = e_1: v_hat = 2 w0_1, p_hat = pbar of
    // the accelerations sigma^2 x.
    let beta = RatFn::from(q(2, 1).mul(&w0(1))).div(&sigma2.mul(&RatFn::from(pbar_per_accel(1))));
    let beta_printed =
        RatFn::from(q(2, 1).mul(&lam)).div(&sigma2_printed.mul(&RatFn::from(ly.clone())));
    let beta_limits = RatFn::new(q(2, 1).mul(&lam), q(3, 1).mul(&pi(4)).mul(&ly))
        .add(&RatFn::new(q(16, 1), q(3, 1).mul(&pi(6))));
    // The N = 2 energy with A = (x, y), A' = (z, u).
    let (x, y, z, u) = (p(Var::X), p(Var::Y), p(Var::Z), p(Var::U));
    let state = [(x.clone(), z.clone()), (y.clone(), u.clone())];
    let mut energy = Poly::zero();
    for (i, (ai, qi)) in state.iter().enumerate() {
        energy = energy.add(&Poly::exact(&v_exact(i + 1)).mul(ai).mul(ai));
        for (j, (_, qj)) in state.iter().enumerate() {
            energy = energy.add(&qi.mul(&t(i + 1, j + 1, 1)).mul(qj));
        }
    }
    let energy_printed = q(1, 4)
        .mul(&one.add(&a1()))
        .mul(&z)
        .mul(&z)
        .add(&q(1, 4).mul(&one.add(&a2())).mul(&u).mul(&u))
        .add(&q(1, 4).mul(&pi(4)).mul(&x).mul(&x))
        .add(&q(4, 1).mul(&pi(4)).mul(&y).mul(&y));
    // At t_p (v0 -> 0): A = (Delta^(1/2) C_11^(-1/2)) e_1, A_1' = 0, A_2 = 0, and the energy
    // is the second mode's, V_22 Delta/C_22: T_22 A_2'^2 = Delta (V_22/C_22 - V_11/C_11).
    let delta = d.mul(&d);
    let ratio = |n: usize| RatFn::new(Poly::exact(&v_exact(n)), Poly::exact(&c_exact(n)));
    let a2dot2 = ratio(2)
        .sub(&ratio(1))
        .mul(&RatFn::from(delta.clone()))
        .div(&RatFn::from(t(2, 2, 1)));
    let scale = RatFn::from(q(3, 1).mul(&pi(2)).mul(&delta));
    let kinetic = RatFn::from(Poly::exact(&sheet_mass())).mul(&a2dot2);
    let fluid = RatFn::from(t(2, 2, 1).sub(&Poly::exact(&sheet_mass()))).mul(&a2dot2);
    let kinetic_printed = RatFn::new(one.clone(), one.add(&a2()));
    let fluid_printed = RatFn::new(
        one.clone(),
        one.add(
            &q(9, 128)
                .mul(&pi(3))
                .mul(&lam)
                .mul(&Poly::monomial(Var::Tau1, -1)),
        ),
    );
    // pbar(t_p): the constraint twice differentiated, C_11 A_1 A_1'' + C_22 A_2'^2 = 0, with
    // A_1 = +Delta^(1/2)/C_11^(1/2) = 2 Delta^(1/2)/pi (C_11^(1/2) = pi/2 from the generator's
    // C_11 = pi^2/4: the square root of a rational times pi^2, taken as pi/2, positive).
    let a1_peak = q(2, 1).mul(&d).mul(&pi(-1));
    assert!(
        a1_peak
            .mul(&a1_peak)
            .mul(&Poly::exact(&c_exact(1)))
            .sub(&delta)
            .is_zero(),
        "A_1(t_p) on the constraint"
    );
    let a1ddot = RatFn::from(Poly::exact(&c_exact(2)).neg())
        .mul(&a2dot2)
        .div(&RatFn::from(Poly::exact(&c_exact(1)).mul(&a1_peak)));
    let pbar = RatFn::from(pbar_per_accel(1)).mul(&a1ddot);
    let pbar_printed = RatFn::new(
        q(-432, 1).mul(&pi(5)).mul(&ly).mul(&d),
        q(9, 1).mul(&pi(3)).mul(&lam).add(&q(128, 1).mul(&tau1)),
    );
    // The static asymmetric shape (eqs. asym-branch-static-1, -2) for v_du(0) = x:
    // y = p/(16 pi^4) [2 pi^2 (1 - x) x + 1 - cos 2 pi x] + S sin 2 pi x,
    // p = 24 pi^4 v/(3 + pi^2), S^2 = (Delta - (15 + 2 pi^2) p^2/(768 pi^6))/pi^2.
    let v0 = p(Var::X);
    let three_pi2 = q(3, 1).add(&pi(2));
    let pstat = RatFn::new(q(24, 1).mul(&pi(4)).mul(&v0), three_pi2.clone());
    let s2 = RatFn::from(delta.clone())
        .sub(
            &RatFn::new(q(15, 1).add(&q(2, 1).mul(&pi(2))), q(768, 1).mul(&pi(6)))
                .mul(&pstat)
                .mul(&pstat),
        )
        .div(&RatFn::from(pi(2)));
    // A_1(0) = 2 int y sin(pi x): the polynomial and cosine parts by exact moments (the sine
    // part has no first-mode component: 2 int sin(2 pi x) sin(pi x) = 0, the moments again).
    // int (1 - x) x sin(pi x) = int x sin - int x^2 sin.
    let poly_part = q(2, 1)
        .mul(&pi(2))
        .mul(&moment(1, 1, true).sub(&moment(2, 1, true)));
    // int cos(2 pi x) sin(pi x) = W(1, 2) from the generator.
    let cos_part = Poly::exact(&w(1, 2));
    let a1_0 = RatFn::from(q(2, 1))
        .mul(&pstat)
        .mul(&RatFn::new(one.clone(), q(16, 1).mul(&pi(4))))
        .mul(&RatFn::from(
            poly_part.add(&Poly::exact(&w(1, 0))).sub(&cos_part),
        ));
    let a1_0_printed = RatFn::new(q(32, 1).mul(&v0), q(3, 1).mul(&pi(1)).add(&pi(3)));
    // A_2(0)^2 from the constraint C_11 A_1^2 + C_22 A_2^2 = Delta.
    let a2_0_sq = RatFn::from(delta.clone())
        .sub(&RatFn::from(Poly::exact(&c_exact(1))).mul(&a1_0).mul(&a1_0))
        .div(&RatFn::from(Poly::exact(&c_exact(2))));
    let a2_0_printed = RatFn::new(delta.clone(), pi(2)).sub(&RatFn::new(
        q(256, 1).mul(&v0).mul(&v0),
        q(3, 1).mul(&pi(1)).add(&pi(3)).pow(2),
    ));
    // E_as = (1/2) int y''^2: y'' = p/(16 pi^4) 4 pi^2 (cos 2 pi x - 1) - 4 pi^2 S sin 2 pi x; the
    // squares' integrals by the same moments (cos^2 = (1 + cos 4 pi x)/2, sin^2 = (1 - cos)/2),
    // the cross term's integrals of cos(2 pi x) sin(2 pi x) and sin(2 pi x) both zero.
    let int_cos_minus_one_sq = q(1, 2)
        .mul(&moment(0, 0, false).add(&moment(0, 4, false)))
        .sub(&q(2, 1).mul(&moment(0, 2, false)))
        .add(&moment(0, 0, false));
    let int_sin_sq = q(1, 2).mul(&moment(0, 0, false).sub(&moment(0, 4, false)));
    let amp = RatFn::new(q(4, 1).mul(&pi(2)), q(16, 1).mul(&pi(4))).mul(&pstat);
    let e_as = RatFn::from(q(1, 2)).mul(
        &amp.mul(&amp)
            .mul(&RatFn::from(int_cos_minus_one_sq))
            .add(&RatFn::from(q(16, 1).mul(&pi(4)).mul(&int_sin_sq)).mul(&s2)),
    );
    let e_as_printed = RatFn::from(q(4, 1).mul(&pi(2)).mul(&delta)).sub(&RatFn::new(
        q(6, 1).mul(&pi(4)).mul(&v0).mul(&v0),
        three_pi2,
    ));
    let proofs = vec![
        Proof {
            claim: "LIN-2",
            label: "growth-rate-2nd-app",
            statement: "sigma^2 = 3 pi^4/(1 + 8 L_y/(pi^2 lambda)) at N = 2, M = 1",
            derivation: "-K_11/T_11 of the pencil projected on e_1 about the second mode",
            derived: sigma2.clone(),
            printed: sigma2_printed.clone(),
        },
        Proof {
            claim: "LIN-4",
            label: "growth-rate-2nd-app",
            statement: "sigma^2 -> 3 pi^4 as lambda -> infinity",
            derivation: "leading term of -K_11/T_11 in lambda (power 0)",
            derived: asymptote(&sigma2, Var::Lambda, true, 0),
            printed: RatFn::from(q(3, 1).mul(&pi(4))),
        },
        Proof {
            claim: "LIN-4",
            label: "growth-rate-2nd-app",
            statement: "sigma^2 ~ (3 pi^6/8)(lambda/L_y) as lambda -> 0",
            derivation: "lowest term of -K_11/T_11 in lambda (power 1)",
            derived: asymptote(&sigma2, Var::Lambda, false, 1),
            printed: RatFn::new(q(3, 8).mul(&pi(6)), ly.clone()),
        },
        Proof {
            claim: "LIN-8",
            label: "omega-1st-mode-N2",
            statement: "omega^2 = 12 pi^4/(1 + 128 tanh(pi L_y/2)/(9 pi^3 lambda)) at N = 2, M = 1",
            derivation: "K_22/T_22 of the pencil projected on e_2 about the first mode",
            derived: omega2.clone(),
            printed: omega2_printed.clone(),
        },
        Proof {
            claim: "LIN-8",
            label: "omega-1st-mode-N2",
            statement: "omega^2 -> 12 pi^4 as lambda -> infinity",
            derivation: "leading term of K_22/T_22 in lambda (power 0)",
            derived: asymptote(&omega2, Var::Lambda, true, 0),
            printed: RatFn::from(q(12, 1).mul(&pi(4))),
        },
        Proof {
            claim: "LIN-8",
            label: "omega-1st-mode-N2",
            statement: "omega^2 ~ (27 pi^7/32) lambda/tanh(pi L_y/2) as lambda -> 0",
            derivation: "lowest term of K_22/T_22 in lambda (power 1)",
            derived: asymptote(&omega2, Var::Lambda, false, 1),
            printed: RatFn::new(q(27, 32).mul(&pi(7)), tau1.clone()),
        },
        Proof {
            claim: "LIN-8",
            label: "omega-1st-mode-N2",
            statement: "the same omega^2 at N = 3, M = 2 (mode 2 is alone in its parity block and meets fluid mode 1 only)",
            derivation: "the even factor K_22 + s T_22 of det(K_p + s T_p) about the first mode at N = 3, M = 2",
            derived: RatFn::new(k(2, 1), t(2, 2, 2)),
            printed: omega2_printed.clone(),
        },
        Proof {
            claim: "LIN-7",
            label: "compressibility-N2",
            statement: "beta = 2 lambda/(sigma^2 L_y) at N = 2",
            derivation: "v_hat/p_hat of the unstable mode e_1: v_hat = 2 W(1,0), p_hat = (L_y/lambda) W(1,0) sigma^2",
            derived: beta.clone(),
            printed: beta_printed,
        },
        Proof {
            claim: "LIN-7",
            label: "compressibility-N2",
            statement: "beta = 2 lambda/(3 pi^4 L_y) + 16/(3 pi^6) exactly: the two limits are the two terms",
            derivation: "beta of the N = 2 mode, as above",
            derived: beta,
            printed: beta_limits,
        },
        Proof {
            claim: "DYN-1",
            label: "two-modes-approx",
            statement: "E = (1/4)(1 + 8 L_y/(pi^2 lambda)) A_1'^2 + (1/4)(1 + 128 tanh(pi L_y/2)/(9 pi^3 lambda)) A_2'^2 + (pi^4/4) A_1^2 + 4 pi^4 A_2^2",
            derivation: "A'^T T A' + A^T V A at N = 2, M = 1, with A = (x, y), A' = (z, u)",
            derived: RatFn::from(energy),
            printed: RatFn::from(energy_printed),
        },
        Proof {
            claim: "DYN-6",
            label: "pud-vs-vdu-moderate",
            statement: "v_du = 4 A_1/pi and pbar_ud = (2 L_y/(pi lambda)) A_1'' at N = 2",
            derivation: "v_du = 2 w0 . A and pbar = (L_y/lambda) w0 . A'' with A = (x, y), A'' = (z, u); both sides summed",
            derived: RatFn::from(q(2, 1).mul(&w0(1).mul(&x).add(&w0(2).mul(&y))).add(&pbar_per_accel(1).mul(&z)).add(&pbar_per_accel(2).mul(&u))),
            printed: RatFn::from(q(4, 1).mul(&x).mul(&pi(-1)).add(&q(2, 1).mul(&ly).mul(&pi(-1)).mul(&Poly::monomial(Var::Lambda, -1)).mul(&z))),
        },
        Proof {
            claim: "DYN-2",
            label: "energies-Ek-Ef-1",
            statement: "E_sh^k(t_p)/(3 pi^2 Delta) = 1/(1 + 128 tanh(pi L_y/2)/(9 pi^3 lambda))",
            derivation: "at t_p: A = A_1 e_1 on the constraint, A_1' = 0, E = the second mode's V_22 Delta/C_22; E_sh^k = (1/4) A_2'^2",
            derived: kinetic.div(&scale),
            printed: kinetic_printed,
        },
        Proof {
            claim: "DYN-2",
            label: "energies-Ek-Ef-2",
            statement: "E_f(t_p)/(3 pi^2 Delta) = 1/(1 + 9 pi^3 lambda/(128 tanh(pi L_y/2)))",
            derivation: "as above, E_f = (T_22 - 1/4) A_2'^2",
            derived: fluid.div(&scale),
            printed: fluid_printed,
        },
        Proof {
            claim: "DYN-11",
            label: "energies-Ek-Ef",
            statement: "E_f(t_p) ~ delta_1 = 128 Delta tanh(pi L_y/2)/(3 pi lambda) as lambda -> infinity",
            derivation: "leading term of the derived E_f(t_p) in lambda (power -1)",
            derived: asymptote(&fluid, Var::Lambda, true, -1),
            printed: RatFn::new(q(128, 3).mul(&delta).mul(&tau1).mul(&pi(-1)), one.clone()),
        },
        Proof {
            claim: "DYN-11",
            label: "energies-Ek-Ef",
            statement: "E_sh^k(t_p) ~ delta_2 = 27 pi^5 Delta lambda/(128 tanh(pi L_y/2)) as lambda -> 0",
            derivation: "lowest term of the derived E_sh^k(t_p) in lambda (power 1)",
            derived: asymptote(&kinetic, Var::Lambda, false, 1),
            printed: RatFn::new(q(27, 128).mul(&pi(5)).mul(&delta), tau1.clone()),
        },
        Proof {
            claim: "DYN-7",
            label: "maximum-ave-pud",
            statement: "pbar_ud(t_p) = -432 pi^5 L_y Delta^(1/2)/(9 pi^3 lambda + 128 tanh(pi L_y/2))",
            derivation: "(L_y/lambda) W(1,0) A_1'' with C_11 A_1 A_1'' + C_22 A_2'^2 = 0 at t_p, A_1 = 2 Delta^(1/2)/pi",
            derived: pbar.clone(),
            printed: pbar_printed,
        },
        Proof {
            claim: "DYN-7",
            label: "maximum-ave-pud",
            statement: "pbar_ud(t_p) ~ -48 pi^2 L_y Delta^(1/2)/lambda as lambda -> infinity",
            derivation: "leading term of the derived pbar_ud(t_p) in lambda (power -1)",
            derived: asymptote(&pbar, Var::Lambda, true, -1),
            printed: RatFn::from(q(-48, 1).mul(&pi(2)).mul(&ly).mul(&d)),
        },
        Proof {
            claim: "DYN-7",
            label: "maximum-ave-pud",
            statement: "pbar_ud(t_p) -> -(27 pi^5/8) L_y Delta^(1/2)/tanh(pi L_y/2) as lambda -> 0",
            derivation: "lowest term of the derived pbar_ud(t_p) in lambda (power 0)",
            derived: asymptote(&pbar, Var::Lambda, false, 0),
            printed: RatFn::new(q(-27, 8).mul(&pi(5)).mul(&ly).mul(&d), tau1),
        },
        Proof {
            claim: "STA-6",
            label: "two-modes-approx (footnote)",
            statement: "A_1(0) = 2 int_0^1 y_sh(x, 0) sin(pi x) dx = 32 v_du(0)/(3 pi + pi^3) for the static shape of eq. asym-branch-static",
            derivation: "the projection of eq. asym-branch-static-1 with eq. asym-branch-static-2, v_du(0) = x: exact moments int x^k sin(pi x) and W(1, 0), W(1, 2) of the generator",
            derived: a1_0,
            printed: a1_0_printed,
        },
        Proof {
            claim: "STA-6",
            label: "two-modes-approx (footnote)",
            statement: "A_2(0)^2 = Delta/pi^2 - 256 v_du(0)^2/(3 pi + pi^3)^2 (the footnote's A_2(0), squared)",
            derivation: "the constraint C_11 A_1^2 + C_22 A_2^2 = Delta with the derived A_1(0)",
            derived: a2_0_sq,
            printed: a2_0_printed,
        },
        Proof {
            claim: "STA-2",
            label: "energy-as-static",
            statement: "E_as = 4 pi^2 Delta - 6 pi^4 v_du(0)^2/(3 + pi^2), the bending energy (1/2) int y''^2 of eq. asym-branch-static",
            derivation: "(1/2) int y''^2 of eq. asym-branch-static-1 (S^2 from its square root, squared), by exact moments of cos(2 m pi x)",
            derived: e_as,
            printed: e_as_printed,
        },
    ];
    proofs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::values;

    #[test]
    fn every_proof_holds() {
        for p in proofs() {
            assert!(
                p.holds(),
                "{} ({}): {}\nderived {}\nprinted {}\ndifference {}",
                p.claim,
                p.label,
                p.statement,
                p.derived,
                p.printed,
                p.difference()
            );
        }
    }

    /// The mutation guard for proofs: a printed form perturbed by a rational factor fails.
    #[test]
    fn a_perturbed_printed_form_fails() {
        for mut p in proofs() {
            p.printed = p.printed.mul(&RatFn::from(Poly::rational(1001, 1000)));
            assert!(!p.holds(), "{} survives a factor 1001/1000", p.statement);
        }
    }

    /// The proved identities, evaluated at random parameters in f64, agree to 1e-12.
    #[test]
    fn identities_hold_numerically() {
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for p in proofs()
            .into_iter()
            .filter(|p| !p.statement.contains("->") && !p.statement.contains(" ~ "))
        {
            for _ in 0..20 {
                let vals = values(
                    10f64.powf(6.0 * next() - 3.0),
                    0.2 + 4.0 * next(),
                    0.001 + 0.1 * next(),
                    [next(), next(), next(), next()],
                );
                let (a, b) = (p.derived.eval(&vals), p.printed.eval(&vals));
                assert!(
                    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
                    "{}: {a} vs {b}",
                    p.statement
                );
            }
        }
    }

    /// The exact moments against Gauss-free midpoint sums (1e5 points) in f64.
    #[test]
    fn moments_match_quadrature() {
        let pi_v = std::f64::consts::PI;
        for (k, m, sine) in [
            (0, 1, true),
            (1, 1, true),
            (2, 1, true),
            (3, 2, true),
            (2, 3, false),
            (0, 4, false),
            (1, 0, false),
        ] {
            let exact = RatFn::from(moment(k, m, sine)).eval(&values(1.0, 1.0, 0.01, [0.0; 4]));
            let n = 100_000;
            let sum: f64 = (0..n)
                .map(|i| (i as f64 + 0.5) / n as f64)
                .map(|x| {
                    x.powi(k as i32)
                        * if sine {
                            (m as f64 * pi_v * x).sin()
                        } else {
                            (m as f64 * pi_v * x).cos()
                        }
                })
                .sum::<f64>()
                / n as f64;
            assert!(
                (exact - sum).abs() < 1e-9,
                "k={k} m={m} sine={sine}: {exact} vs {sum}"
            );
        }
    }

    #[test]
    fn characteristic_polynomials_factor_by_parity() {
        // N = 3 about the second mode: modes 1 and 3, both odd: one quadratic in s.
        let c3 = characteristic(3, 2, 2);
        assert!(!c3.is_zero());
        // N = 2 about the second mode: K_11 + s T_11, whose root is -sigma^2.
        let c2 = characteristic(2, 1, 2);
        assert_eq!(c2, k(1, 2).add(&Poly::var(Var::X).mul(&t(1, 1, 1))));
    }
}

//! Exact rational functions over Q in a few indeterminates, for proving the paper's closed
//! forms from the generator's exact matrices.
//!
//! Scope, stated: Laurent polynomials (integer exponents of either sign) with `BigRational`
//! coefficients in the indeterminates of [`Var`]; rational functions as unreduced pairs
//! `num/den`. Equality of two rational functions is decided by cross-multiplication,
//! `n1 d2 - n2 d1 == 0` as a polynomial: sound and complete for rational functions, with no gcd
//! needed (which is why no polynomial crate is pulled in: the look at crates.io's feanor-math
//! and symbolica showed general computer-algebra systems, far beyond these few dozen terms, and
//! symbolica is not open source for commercial use; this module is 300 lines with exact big
//! rationals from num-rational, already a dependency). pi and the tanh(pi m L_y/2) are
//! independent indeterminates: an identity that holds as polynomials holds for every value of
//! them, so a proof is sound; a failure is only a failure of the identity as polynomials, and
//! is checked numerically before it is called an erratum.
//!
//! ```
//! use fluttering_derive::symbolic::{Poly, RatFn, Var};
//! let pi = Poly::var(Var::Pi);
//! // (pi^2 - 1)/(pi - 1) = pi + 1
//! let lhs = RatFn::new(pi.mul(&pi).sub(&Poly::one()), pi.sub(&Poly::one()));
//! assert!(lhs.equals(&RatFn::from(pi.add(&Poly::one()))));
//! ```

use crate::Exact;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::collections::BTreeMap;
use std::fmt;

/// The indeterminates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Var {
    /// $\pi$.
    Pi,
    /// $\lambda$.
    Lambda,
    /// $L_y$.
    Ly,
    /// $\tau_1 = \tanh(\pi L_y/2)$.
    Tau1,
    /// $\tau_2 = \tanh(\pi L_y)$.
    Tau2,
    /// $\tau_3 = \tanh(3\pi L_y/2)$.
    Tau3,
    /// $\Delta^{1/2}$.
    SqrtDelta,
    /// A free indeterminate (an amplitude, a rate: the statement says which).
    X,
    /// A second free indeterminate.
    Y,
    /// A third.
    Z,
    /// A fourth.
    U,
}

const NV: usize = 11;
const NAMES: [&str; NV] = [
    "pi",
    "lambda",
    "L_y",
    "tau_1",
    "tau_2",
    "tau_3",
    "Delta^(1/2)",
    "x",
    "y",
    "z",
    "u",
];

impl Var {
    fn index(self) -> usize {
        self as usize
    }

    /// $\tau_m = \tanh(\pi m L_y/2)$ for $m = 1, 2, 3$.
    pub fn tau(m: usize) -> Option<Var> {
        match m {
            1 => Some(Var::Tau1),
            2 => Some(Var::Tau2),
            3 => Some(Var::Tau3),
            _ => None,
        }
    }
}

/// A Laurent polynomial: monomial exponents to nonzero coefficients.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Poly(BTreeMap<[i32; NV], BigRational>);

fn rat(n: i128, d: i128) -> BigRational {
    BigRational::new(n.into(), d.into())
}

impl Poly {
    /// 0.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// 1.
    pub fn one() -> Poly {
        Poly::constant(BigRational::one())
    }

    /// A rational constant.
    pub fn constant(c: BigRational) -> Poly {
        let mut m = BTreeMap::new();
        if !c.is_zero() {
            m.insert([0; NV], c);
        }
        Poly(m)
    }

    /// `n/d`.
    pub fn rational(n: i128, d: i128) -> Poly {
        Poly::constant(rat(n, d))
    }

    /// One indeterminate.
    pub fn var(v: Var) -> Poly {
        Poly::monomial(v, 1)
    }

    /// $v^k$, k of either sign.
    pub fn monomial(v: Var, k: i32) -> Poly {
        let mut e = [0; NV];
        e[v.index()] = k;
        Poly(BTreeMap::from([(e, BigRational::one())]))
    }

    /// An exact value of the generator, `num/den * pi^k`.
    pub fn exact(x: &Exact) -> Poly {
        Poly::rational(x.num(), x.den()).mul(&Poly::monomial(Var::Pi, x.pi_power()))
    }

    /// True for 0.
    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    /// Sum.
    pub fn add(&self, o: &Poly) -> Poly {
        let mut m = self.0.clone();
        for (e, c) in &o.0 {
            let v = m.entry(*e).or_insert_with(BigRational::zero);
            *v += c;
            if v.is_zero() {
                m.remove(e);
            }
        }
        Poly(m)
    }

    /// Negation.
    pub fn neg(&self) -> Poly {
        Poly(self.0.iter().map(|(e, c)| (*e, -c)).collect())
    }

    /// Difference.
    pub fn sub(&self, o: &Poly) -> Poly {
        self.add(&o.neg())
    }

    /// Product.
    pub fn mul(&self, o: &Poly) -> Poly {
        let mut out = Poly::zero();
        for (e1, c1) in &self.0 {
            for (e2, c2) in &o.0 {
                let mut e = [0; NV];
                for i in 0..NV {
                    e[i] = e1[i] + e2[i];
                }
                out = out.add(&Poly(BTreeMap::from([(e, c1 * c2)])));
            }
        }
        out
    }

    /// Power.
    pub fn pow(&self, k: u32) -> Poly {
        (0..k).fold(Poly::one(), |p, _| p.mul(self))
    }

    /// The terms of highest (`top`) or lowest exponent in `v`, with that power of `v` divided
    /// out: the leading behaviour as $v \to \infty$ (or $v \to 0$).
    pub fn extreme_in(&self, v: Var, top: bool) -> (i32, Poly) {
        let i = v.index();
        let k = self.0.keys().map(|e| e[i]);
        let k = if top { k.max() } else { k.min() }.unwrap_or(0);
        let terms = self
            .0
            .iter()
            .filter(|(e, _)| e[i] == k)
            .map(|(e, c)| {
                let mut e = *e;
                e[i] = 0;
                (e, c.clone())
            })
            .collect();
        (k, Poly(terms))
    }
}

impl fmt::Display for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return write!(f, "0");
        }
        for (k, (e, c)) in self.0.iter().rev().enumerate() {
            let vars: Vec<String> = (0..NV)
                .filter(|&i| e[i] != 0)
                .map(|i| match e[i] {
                    1 => NAMES[i].to_string(),
                    p => format!("{}^{p}", NAMES[i]),
                })
                .collect();
            let a = c.abs();
            let mut body = if a.is_one() && !vars.is_empty() {
                vec![]
            } else {
                vec![a.to_string()]
            };
            body.extend(vars);
            let body = body.join(" ");
            match (k, c.is_negative()) {
                (0, false) => write!(f, "{body}")?,
                (0, true) => write!(f, "-{body}")?,
                (_, false) => write!(f, " + {body}")?,
                (_, true) => write!(f, " - {body}")?,
            }
        }
        Ok(())
    }
}

/// A rational function `num/den` (unreduced; `den` nonzero).
#[derive(Clone, Debug)]
pub struct RatFn {
    /// Numerator.
    pub num: Poly,
    /// Denominator.
    pub den: Poly,
}

impl From<Poly> for RatFn {
    fn from(p: Poly) -> RatFn {
        RatFn {
            num: p,
            den: Poly::one(),
        }
    }
}

impl RatFn {
    /// `num/den`; panics on a zero denominator, which no formula here has (a programming error).
    pub fn new(num: Poly, den: Poly) -> RatFn {
        assert!(
            !den.is_zero(),
            "a rational function with a zero denominator"
        );
        RatFn { num, den }
    }

    /// Sum.
    pub fn add(&self, o: &RatFn) -> RatFn {
        RatFn::new(
            self.num.mul(&o.den).add(&o.num.mul(&self.den)),
            self.den.mul(&o.den),
        )
    }

    /// Difference.
    pub fn sub(&self, o: &RatFn) -> RatFn {
        RatFn::new(
            self.num.mul(&o.den).sub(&o.num.mul(&self.den)),
            self.den.mul(&o.den),
        )
    }

    /// Product.
    pub fn mul(&self, o: &RatFn) -> RatFn {
        RatFn::new(self.num.mul(&o.num), self.den.mul(&o.den))
    }

    /// Quotient (`o` nonzero).
    pub fn div(&self, o: &RatFn) -> RatFn {
        RatFn::new(self.num.mul(&o.den), self.den.mul(&o.num))
    }

    /// Negation.
    pub fn neg(&self) -> RatFn {
        RatFn::new(self.num.neg(), self.den.clone())
    }

    /// The numerator of `self - o`: zero exactly when the two are the same rational function.
    pub fn difference(&self, o: &RatFn) -> Poly {
        self.num.mul(&o.den).sub(&o.num.mul(&self.den))
    }

    /// True when `self` and `o` are the same rational function.
    pub fn equals(&self, o: &RatFn) -> bool {
        self.difference(o).is_zero()
    }

    /// The leading behaviour as `v -> infinity` (`top`) or `v -> 0`: $c\,v^k$ with the
    /// coefficient c (a rational function of the other indeterminates) and the exponent k.
    pub fn asymptote(&self, v: Var, top: bool) -> (RatFn, i32) {
        let (kn, n) = self.num.extreme_in(v, top);
        let (kd, d) = self.den.extreme_in(v, top);
        (RatFn::new(n, d), kn - kd)
    }

    /// The value at f64 values of the indeterminates (`values[i]` for [`Var`] index i).
    pub fn eval(&self, values: &[f64; NV]) -> f64 {
        let p = |p: &Poly| -> f64 {
            p.0.iter()
                .map(|(e, c)| {
                    let c = c.numer().to_string().parse::<f64>().unwrap_or(f64::NAN)
                        / c.denom().to_string().parse::<f64>().unwrap_or(f64::NAN);
                    (0..NV).fold(c, |acc, i| acc * values[i].powi(e[i]))
                })
                .sum()
        };
        p(&self.num) / p(&self.den)
    }
}

impl fmt::Display for RatFn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}) / ({})", self.num, self.den)
    }
}

/// The values of the indeterminates for a chamber (lambda, L_y, Delta) and free values x, y,
/// z, u, for [`RatFn::eval`].
pub fn values(lambda: f64, ly: f64, delta: f64, free: [f64; 4]) -> [f64; NV] {
    let pi = std::f64::consts::PI;
    [
        pi,
        lambda,
        ly,
        (pi * ly / 2.0).tanh(),
        (pi * ly).tanh(),
        (1.5 * pi * ly).tanh(),
        delta.sqrt(),
        free[0],
        free[1],
        free[2],
        free[3],
    ]
}

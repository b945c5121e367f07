//! The paper's closed forms as mutation points of the claims' guard.
//!
//! Every closed-form function of the paper returns its value through [`claimed`] under an id
//! (its equation label, with a suffix where one label holds several formulas). The claims
//! registry's guard ([`crate::claims::guard`]) runs each check again with its cited closed form
//! multiplied by a factor beyond the check's rule ([`with_mutation`]) and requires the verdict
//! to change: a numeric side that secretly evaluates the same closed form moves with it, keeps
//! its verdict, and is reported as a defect.
//!
//! The mutation is thread-local and off unless a guard sets it, so [`claimed`] costs one
//! thread-local read; a computation that hands work to other threads does not see it (the
//! claims run each check on the calling thread).
//!
//! ```
//! use fluttering_runtime::closed_form::{claimed, with_mutation};
//! let f = || claimed("example", 2.0);
//! assert_eq!(f(), 2.0);
//! assert_eq!(with_mutation("example", 1.5, f), 3.0);
//! assert_eq!(with_mutation("another", 1.5, f), 2.0);
//! ```

use std::cell::Cell;

thread_local! {
    static ACTIVE: Cell<Option<(&'static str, f64)>> = const { Cell::new(None) };
}

/// `value`, the result of the closed form `id`; multiplied by the active mutation's factor when
/// [`with_mutation`] targets `id`.
#[inline]
pub fn claimed(id: &'static str, value: f64) -> f64 {
    match ACTIVE.with(Cell::get) {
        Some((target, factor)) if target == id => value * factor,
        _ => value,
    }
}

/// Run `f` with the closed form `id` multiplied by `factor` (restored afterwards, also when `f`
/// panics).
pub fn with_mutation<R>(id: &'static str, factor: f64, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<(&'static str, f64)>);
    impl Drop for Restore {
        fn drop(&mut self) {
            ACTIVE.with(|a| a.set(self.0));
        }
    }
    let _restore = Restore(ACTIVE.with(|a| a.replace(Some((id, factor)))));
    f()
}

/// The ids of the paper's closed forms: the equation label, with a suffix where one label holds
/// several formulas. A claim cites these; the library's closed-form functions report through
/// [`claimed`] under them.
pub mod ids {
    /// $W(n, m) = \int_0^1\sin(\pi nx)\cos(\pi mx)dx$, exact from the generator.
    pub const W: &str = "TVC-matrices: W(n,m)";
    /// The modal Lagrangian of eq. lag11.
    pub const LAG11: &str = "lag11";
    /// The reduced Lagrangian of eq. lag-app2, $TA'A' - VAA + F_x CAA - \Delta F_x$.
    pub const LAG_APP2: &str = "lag-app2";
    /// The first variation of the action, eq. var-L (the sum of its lines).
    pub const VAR_L: &str = "var-L";
    /// The variation reduced to the sheet-fluid interfaces, eq. var-L1.
    pub const VAR_L1: &str = "var-L1";
    /// Extension A (a connecting channel): the N = 2 growth rate of eq. (A.5).
    pub const CHANNEL_GROWTH_N2: &str = "ext-A5: sigma(lambda, L_y, iota, r), N = 2";
    /// Extension A: the overdamped limit 3 pi^6/(8 r) of eq. (A.5).
    pub const CHANNEL_OVERDAMPED: &str = "ext-A5: sigma -> 3 pi^6/(8 r)";
    /// Extension A: pbar_ud(t_p) with a channel, eq. (A.6).
    pub const CHANNEL_PEAK_PRESSURE: &str = "ext-A6: pbar_ud(t_p; iota, w_d)";
    /// Extension A: Delta p_ch/pbar_ud at t_p = iota/(L_y + iota) (method A5.3).
    pub const CHANNEL_PRESSURE_RATIO: &str = "ext-A5.3: R = iota/(L_y + iota)";
    /// Extension B (Stokes layers): the N = 2, M = 1 slip Gram matrix (method B3).
    pub const SLIP_GRAM_N2: &str = "ext-B3: D at N = 2, M = 1";
    /// Extension B: the N = 2 first-order growth-rate change (method B6).
    pub const VISCOUS_GROWTH_N2: &str = "ext-B6: delta sigma/sigma, N = 2";
    /// Extension B: the N = 2 first-order decay rate about mode 1 (method B6).
    pub const VISCOUS_DECAY_N2: &str = "ext-B6: gamma, N = 2";
    /// The mass matrix $T$ of eq. TVC-matrices-1 (its quadratic form).
    pub const T_MATRIX: &str = "TVC-matrices-1: T";
    /// The minimizing fluid coefficients $a_0$, $a_m = -c_m$ of eq. am-sol.
    pub const AM_SOL: &str = "am-sol";
    /// The second mode's bending energy $4\pi^2\Delta$ (sec. recap-static).
    pub const SECOND_MODE_ENERGY: &str = "recap-static: E = 4 pi^2 Delta (second mode)";
    /// The first mode's bending energy $\pi^2\Delta$ (sec. recap-static).
    pub const FIRST_MODE_ENERGY: &str = "recap-static: E = pi^2 Delta (first mode)";
    /// The first mode's volume $8\Delta^{1/2}/\pi^2$ (sec. recap-static).
    pub const FIRST_MODE_VOLUME: &str = "recap-static: v = 8 Delta^(1/2)/pi^2 (first mode)";
    /// The printed decimal $16/(3\pi^6) \approx 5.54\times10^{-3}$ (sec. LS-2nd-mode).
    pub const PRINTED_BETA_FLUID: &str = "printed: 16/(3 pi^6) = 5.54e-3";
    /// The printed decimal $(3+\pi^2)/(24\pi^4) \approx 5.50\times10^{-3}$.
    pub const PRINTED_BETA_STATIC: &str = "printed: (3+pi^2)/(24 pi^4) = 5.50e-3";
    /// The paper's constant $c \simeq 2.9$ of eq. scaling-sigma-tp.
    pub const PRINTED_PEAK_CONSTANT: &str = "printed: c ~ 2.9";
    /// The figure values of $\bar p_{ud}(t_p)$: about $-200$ ($\lambda = 0.01$), about $-1$
    /// ($\lambda = 100$).
    pub const PRINTED_PEAK_PRESSURE: &str = "printed: pbar(t_p) ~ -200, -1 (figure)";
    /// The lower end of $\sigma$ over the figure's range, printed 0.4.
    pub const PRINTED_SIGMA_LOW: &str = "printed: sigma from 0.4";
    /// The numbers of the PET-in-water example (sec. discussion).
    pub const PRINTED_PET: &str = "printed: the PET-in-water example";
    /// The paper's bound on the spread of $\sigma t_p$ over $\lambda$: "less than 5%".
    pub const PRINTED_TP_SPREAD: &str = "printed: sigma t_p changes by less than 5%";
    /// The Discussion's constant of eq. exp-sigma-tp-2 ($c = 2$).
    pub const DISCUSSION_PEAK_CONSTANT: &str = "exp-sigma-tp-2: c";
    /// $\bar p_{ud} = (2L_y/(\pi\lambda))\ddot A_1$ at $N = 2$ (sec. moderate-time).
    pub const PBAR_N2: &str = "pud-vs-vdu-moderate: pbar = (2 L_y/(pi lambda)) A_1''";
    /// $v_{du} = 4A_1/\pi$ at $N = 2$ (sec. moderate-time).
    pub const VDU_N2: &str = "pud-vs-vdu-moderate: v_du = 4 A_1/pi";
    /// $\tilde\sigma$ in SI units (eq. exp-sigma-tp-1).
    pub const SIGMA_SI: &str = "exp-sigma-tp-1";
    /// $\tilde\omega$ in SI units (eq. dimensional-omega).
    pub const OMEGA_SI: &str = "dimensional-omega";
    /// $\tilde v_{du}^{cr}$ in SI units (sec. discussion).
    pub const VCR_SI: &str = "discussion: v_cr in SI units";
    /// The first-mode volume in SI units (sec. discussion).
    pub const FIRST_MODE_VOLUME_SI: &str = "discussion: first-mode volume in SI units";
    /// The nonlinear model's best-fit constant "c ~ 2.0" (figure tp-vs-lambda b).
    pub const PRINTED_NONLINEAR_C: &str = "printed: nonlinear c ~ 2.0";
    /// The exact constant $c(\lambda, L_y)$ of the $N = 2$ peak-time law, derived here
    /// (docs/derivations.md section 1).
    pub const EXACT_PEAK_CONSTANT: &str = "scaling-sigma-tp: exact N = 2 constant (derived)";
    /// The constant the printed integral eq. sigma-tp-analytic gives, 1.8912 (derived here).
    pub const INTEGRAL_PEAK_CONSTANT: &str = "sigma-tp-analytic: its constant (derived)";
    /// The colour-bar ranges of figure flow-pressures-2nd-mode: speed [0.98, 2.94], pressure
    /// [-78, 78].
    pub const PRINTED_COLOUR_BARS: &str = "printed: flow-pressures-2nd-mode colour bars";
    /// The colour-bar ranges of figure flow-pressure-1st-mode: speed [5.3, 26.5], pressure
    /// [-560, 560].
    pub const PRINTED_COLOUR_BARS_FIRST: &str = "printed: flow-pressure-1st-mode colour bars";
    /// $v_{du}^{cr}$ (sec. recap-static).
    pub const V_CRITICAL: &str = "recap-static: v_cr";
    /// $\sqrt{2\Delta/3}$ (sec. recap-static).
    pub const V_LIMIT: &str = "recap-static: v_limit";
    /// $p_{ud}(v_{du})$ on the asymmetric branch.
    pub const ASYM_PRESSURE: &str = "asym-branch-static-2";
    /// $E_{as}$.
    pub const ASYM_ENERGY: &str = "energy-as-static";
    /// $y(x)$ on the asymmetric branch.
    pub const ASYM_SHAPE: &str = "asym-branch-static-1";
    /// $y(x)$ on the symmetric branch.
    pub const SYM_SHAPE: &str = "sym-branch-static-1";
    /// $p_{ud}/\Delta^{1/2}$ on the symmetric branch.
    pub const SYM_PRESSURE: &str = "sym-branch-static-2";
    /// $v_{du}/\Delta^{1/2}$ on the symmetric branch.
    pub const SYM_VOLUME: &str = "sym-branch-static-3";
    /// $F^0 = \pi^2 j^2$ of the buckled modes.
    pub const BUCKLING_LOAD: &str = "lin-eqn-app-epsilon0";
    /// $\sigma$ at $N = 2$.
    pub const GROWTH_RATE_N2: &str = "growth-rate-2nd-app";
    /// $\sqrt3\pi^2$ ($\lambda/L_y \gg 1$).
    pub const GROWTH_RATE_SOLID: &str = "growth-rate-2nd-app: lambda/L_y >> 1";
    /// $\sqrt{3\pi^6/8}(\lambda/L_y)^{1/2}$ ($\lambda/L_y \ll 1$).
    pub const GROWTH_RATE_FLUID: &str = "growth-rate-2nd-app: lambda/L_y << 1";
    /// $\omega$ at $N = 2$.
    pub const FREQUENCY_N2: &str = "omega-1st-mode-N2";
    /// $2\sqrt3\pi^2$ ($\lambda \gg 1$).
    pub const FREQUENCY_SOLID: &str = "omega-1st-mode-N2: lambda >> 1";
    /// $\sqrt{27\pi^7/32}(\lambda/\tanh)^{1/2}$ ($\lambda \ll 1$).
    pub const FREQUENCY_FLUID: &str = "omega-1st-mode-N2: lambda << 1";
    /// $\beta = 2\lambda/(\sigma^2L_y)$.
    pub const COMPRESSIBILITY_N2: &str = "compressibility-N2";
    /// $2\lambda/(3\pi^4L_y)$.
    pub const COMPRESSIBILITY_SOLID: &str = "compressibility-N2: solid-dominated";
    /// $16/(3\pi^6)$.
    pub const COMPRESSIBILITY_FLUID: &str = "compressibility-N2: fluid-dominated";
    /// $(3+\pi^2)/(24\pi^4)$.
    pub const COMPRESSIBILITY_STATIC: &str = "compressibility-N2: quasi-static";
    /// The $N = 2$ energy.
    pub const TWO_MODE_ENERGY: &str = "two-modes-approx";
    /// $E^k_{sh}(t_p)/(3\pi^2\Delta)$.
    pub const PEAK_KINETIC: &str = "energies-Ek-Ef-1";
    /// $E_f(t_p)/(3\pi^2\Delta)$.
    pub const PEAK_FLUID: &str = "energies-Ek-Ef-2";
    /// $\delta_1$.
    pub const DELTA_1: &str = "energies-Ek-Ef: delta_1";
    /// $\delta_2$.
    pub const DELTA_2: &str = "energies-Ek-Ef: delta_2";
    /// $\bar p_{ud}(t_p)$.
    pub const PEAK_PRESSURE: &str = "maximum-ave-pud";
    /// $-48\pi^2L_y\Delta^{1/2}/\lambda$.
    pub const PEAK_PRESSURE_SOLID: &str = "maximum-ave-pud: lambda >> 1";
    /// $-(27\pi^5/8)L_y\Delta^{1/2}/\tanh(\pi L_y/2)$.
    pub const PEAK_PRESSURE_FLUID: &str = "maximum-ave-pud: lambda << 1";
    /// $A_1(0)$ of the footnote.
    pub const INITIAL_A1: &str = "moderate-time footnote: A_1(0)";
    /// $A_2(0)$ of the footnote.
    pub const INITIAL_A2: &str = "moderate-time footnote: A_2(0)";
    /// The integral for $\sigma t_p$.
    pub const PEAK_TIME_INTEGRAL: &str = "sigma-tp-analytic";
    /// $\ln(c\Delta^{1/2}/v_{du}(0))$.
    pub const PEAK_TIME_LAW: &str = "scaling-sigma-tp";
}

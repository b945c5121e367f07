//! One module per subcommand: each validates its flags through the runtime's typed parameters,
//! computes through the runtime, and returns the rendered text.

pub mod convergence;
pub mod dimensional;
pub mod matrices;
pub mod simulate;
pub mod stability;
pub mod statics;
pub mod verify;

use fluttering_runtime::{Chamber, Error, Excess, InitialVolume, Truncation};

/// The model a command runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The paper's small-amplitude modal model (any N and M).
    Small,
    /// The finite-Delta model: elastica base state, boundary-integral fluid (and, for
    /// `simulate`, the fully nonlinear dynamics).
    Finite,
}

/// `--model small|finite`, shared by `stability`, `simulate` and `statics`.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelChoice {
    /// Which model runs: `small` (the paper's small-amplitude model) or `finite` (the
    /// finite-Delta elastica with the boundary-integral fluid).
    #[arg(long, value_enum, default_value_t = ModelKind::Small)]
    pub model: ModelKind,
    /// An alias of `--model finite`, kept for scripts written before `--model` existed.
    #[arg(long, conflicts_with = "model")]
    pub finite: bool,
}

impl ModelChoice {
    /// The model chosen (`--finite` is `--model finite`).
    pub fn kind(&self) -> ModelKind {
        if self.finite {
            ModelKind::Finite
        } else {
            self.model
        }
    }
}

/// A flag whose default is 0: `Some(value)` when it was set to anything else.
fn set(value: f64) -> Option<f64> {
    (value != 0.0).then_some(value)
}

/// What a command does with a flag the chosen model does not take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Misfit {
    /// Refuse (exit 2): the flag changes the physics, and the model cannot include it (a
    /// result without it would answer another question).
    Refuse,
    /// Warn and ignore: a resolution or output setting of the other model.
    Warn,
}

/// Every model-specific flag, the one model that takes it, and what the other does with it
/// (and why): the one table behind every "does not apply" of `stability`, `simulate` and
/// `statics`.
const MODEL_FLAGS: &[(&str, ModelKind, Misfit, &str)] = &[
    ("--channel-inertance", ModelKind::Small, Misfit::Refuse, "the channel extension is of the small-amplitude model (docs/extensions.md)"),
    ("--channel-resistance", ModelKind::Small, Misfit::Refuse, "the channel extension is of the small-amplitude model (docs/extensions.md)"),
    ("--channel-loss", ModelKind::Small, Misfit::Refuse, "the channel extension is of the small-amplitude model (docs/extensions.md)"),
    ("--viscous-eps", ModelKind::Small, Misfit::Refuse, "the Stokes-layer extension is of the small-amplitude model (docs/extensions.md); the finite-amplitude base shape with losses is not modelled yet"),
    ("--viscous-span", ModelKind::Small, Misfit::Refuse, "the Stokes-layer extension is of the small-amplitude model (docs/extensions.md)"),
    ("--sample-dt", ModelKind::Small, Misfit::Warn, "the nonlinear run records every RK4 step"),
    ("--integrator", ModelKind::Small, Misfit::Warn, "the nonlinear run steps by RK4 with projection"),
    ("--rtol", ModelKind::Small, Misfit::Warn, "the nonlinear run's accuracy is set by --dt"),
    ("--delta", ModelKind::Finite, Misfit::Warn, "the small-amplitude eigenvalues do not depend on Delta"),
    ("--modes", ModelKind::Finite, Misfit::Warn, "the small-amplitude model's truncation is --n (and --fluid-modes)"),
    ("--panels", ModelKind::Finite, Misfit::Warn, "the small-amplitude model's truncation is --n (and --fluid-modes)"),
    ("--grid", ModelKind::Finite, Misfit::Warn, "the small-amplitude model's truncation is --n (and --fluid-modes)"),
    ("--dt", ModelKind::Finite, Misfit::Warn, "the small-amplitude model's step is chosen by --rtol"),
    ("--cross-check", ModelKind::Finite, Misfit::Warn, "it compares the finite model's two discretizations"),
];

/// Check the flags a command was given (`given`: each flag and its value where it was set; 1
/// for a switch) against the model: an error naming the first that must be refused, else one
/// warning per ignored flag (already noted for stderr and JSON).
pub fn check_model_flags(
    kind: ModelKind,
    given: &[(&'static str, Option<f64>)],
) -> Result<Vec<String>, Error> {
    let mut warnings = Vec::new();
    for &(flag, value) in given {
        let Some(&(_, takes, misfit, why)) = MODEL_FLAGS.iter().find(|(f, ..)| *f == flag) else {
            continue;
        };
        let Some(value) = value else {
            continue;
        };
        if takes == kind {
            continue;
        }
        let model = match kind {
            ModelKind::Small => "small",
            ModelKind::Finite => "finite",
        };
        match misfit {
            Misfit::Refuse => {
                return Err(Error::OutOfRange {
                    name: crate::errors::parameter_of(flag),
                    value,
                    range: format!("0 (not given) with --model {model}: {why}"),
                })
            }
            Misfit::Warn => warnings.push(format!("{flag} is ignored with --model {model}: {why}")),
        }
    }
    Ok(crate::output::warnings(warnings))
}

/// The truncation and chamber flags shared by the model's subcommands.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelFlags {
    /// Number of sheet modes N.
    #[arg(long, default_value_t = 8)]
    pub n: usize,
    /// Number of fluid modes M (default N - 1, the paper's choice).
    #[arg(long)]
    pub fluid_modes: Option<usize>,
    /// Chamber height L_y (in sheet lengths).
    #[arg(long, default_value_t = 2.0)]
    pub ly: f64,
}

impl ModelFlags {
    pub fn truncation(&self) -> Result<Truncation, Error> {
        Ok(match self.fluid_modes {
            None => Truncation::new(self.n)?,
            Some(m) => Truncation::with_fluid_modes(self.n, m)?,
        })
    }

    pub fn chamber(&self, lambda: f64) -> Result<Chamber, Error> {
        Chamber::new(lambda, self.ly)
    }
}

/// The connecting channel of extension A (docs/extensions.md), shared by `stability` and
/// `simulate`; all zero (the default) is the paper's model, bit for bit.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ChannelFlags {
    /// The channel's inertance iota (the paper: 0): the uniform flow's column grows from L_y
    /// to L_y + iota.
    #[arg(long, default_value_t = 0.0)]
    pub channel_inertance: f64,
    /// The channel's linear resistance r: pressure drop r Q for the flux Q.
    #[arg(long, default_value_t = 0.0)]
    pub channel_resistance: f64,
    /// The channel's quadratic loss k: pressure drop k Q|Q| (enters the dynamics only).
    #[arg(long, default_value_t = 0.0)]
    pub channel_loss: f64,
}

impl ChannelFlags {
    /// The flags set, for [`check_model_flags`].
    pub fn given(&self) -> [(&'static str, Option<f64>); 3] {
        [
            ("--channel-inertance", set(self.channel_inertance)),
            ("--channel-resistance", set(self.channel_resistance)),
            ("--channel-loss", set(self.channel_loss)),
        ]
    }

    pub fn channel(&self) -> Result<fluttering_runtime::small::channel::Channel, Error> {
        fluttering_runtime::small::channel::Channel::new(
            self.channel_inertance,
            self.channel_resistance,
            self.channel_loss,
        )
    }
}

/// The Stokes layers of extension B (docs/extensions.md), shared by `stability` and
/// `simulate`; `--viscous-eps 0` (the default) is the paper's inviscid fluid, bit for bit.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ViscousFlags {
    /// The small parameter of the Stokes layers, eps = Re_*^(-1/2) = (nu t*)^(1/2)/L (the
    /// paper: 0; `dimensional --viscosity` gives it for a device).
    #[arg(long, default_value_t = 0.0)]
    pub viscous_eps: f64,
    /// The chamber's span W (in sheet lengths): its front and back walls then carry Stokes
    /// layers too (not part of the paper's 2-D model).
    #[arg(long, requires = "viscous_eps")]
    pub viscous_span: Option<f64>,
}

impl ViscousFlags {
    /// The losses of both extensions (the model's table has refused them already where they
    /// do not apply).
    pub fn losses(
        &self,
        channel: &ChannelFlags,
    ) -> Result<fluttering_runtime::small::damped::Losses, Error> {
        Ok(fluttering_runtime::small::damped::Losses {
            channel: channel.channel()?,
            viscous: fluttering_runtime::small::stokes::Viscous::new(
                self.viscous_eps,
                self.viscous_span,
            )?,
        })
    }

    /// The flags set, for [`check_model_flags`].
    pub fn given(&self) -> [(&'static str, Option<f64>); 2] {
        [
            ("--viscous-eps", set(self.viscous_eps)),
            ("--viscous-span", self.viscous_span),
        ]
    }
}

/// `--delta` with `--v0` or `--v0-ratio`.
#[derive(clap::Args, Debug, Clone)]
pub struct Volume {
    /// Excess length Delta = 1 - L_x, in (0, 1).
    #[arg(long, default_value_t = 0.01)]
    pub delta: f64,
    /// Initial volume difference v_du(0) (nondimensional); overrides --v0-ratio.
    #[arg(long)]
    pub v0: Option<f64>,
    /// v_du(0) as a fraction of v_du^cr, below sqrt(2 Delta/3)/v_du^cr = 1.0174.
    #[arg(long, default_value_t = 0.01)]
    pub v0_ratio: f64,
}

impl Volume {
    pub fn excess(&self) -> Result<Excess, Error> {
        Excess::new(self.delta)
    }

    pub fn initial(&self) -> Result<InitialVolume, Error> {
        let d = self.excess()?;
        match self.v0 {
            Some(v) => InitialVolume::new(d, v),
            None => InitialVolume::from_ratio(d, self.v0_ratio),
        }
    }
}

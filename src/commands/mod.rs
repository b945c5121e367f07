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
    pub fn channel(&self) -> Result<fluttering_runtime::small::channel::Channel, Error> {
        fluttering_runtime::small::channel::Channel::new(
            self.channel_inertance,
            self.channel_resistance,
            self.channel_loss,
        )
    }

    /// The channel, refusing one with the finite model (extension A is of the small-amplitude
    /// model).
    pub fn small_only(
        &self,
        finite: bool,
    ) -> Result<fluttering_runtime::small::channel::Channel, Error> {
        let c = self.channel()?;
        if finite && !c.is_none() {
            return Err(Error::OutOfRange {
                name: "channel_inertance",
                value: c.inertance(),
                range: "0 with --finite (the channel extension is of the small-amplitude model; see docs/extensions.md)".into(),
            });
        }
        Ok(c)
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
    /// The losses of both extensions, refusing them with the finite model.
    pub fn losses(
        &self,
        channel: &ChannelFlags,
        finite: bool,
    ) -> Result<fluttering_runtime::small::damped::Losses, Error> {
        let viscous =
            fluttering_runtime::small::stokes::Viscous::new(self.viscous_eps, self.viscous_span)?;
        if finite && !viscous.is_none() {
            return Err(Error::OutOfRange {
                name: "viscous_eps",
                value: viscous.eps(),
                range: "0 with --finite (the Stokes-layer extension is of the small-amplitude model; see docs/extensions.md)".into(),
            });
        }
        Ok(fluttering_runtime::small::damped::Losses {
            channel: channel.small_only(finite)?,
            viscous,
        })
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

//! What a caller chooses about a periodic-orbit computation: the return time (how many forcing
//! periods), which parameter is the forcing frequency, the section time, the integration
//! tolerances, Newton's settings and the limits of the accuracy diagnostics.

use crate::integrate::Options;
use crate::newton::NewtonOptions;

/// Settings shared by shooting, Floquet analysis and continuation of forced periodic orbits.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitOptions {
    /// `K >= 1`: the orbit is a fixed point of the map over `K` forcing periods (`K > 1`:
    /// subharmonics).
    pub periods: usize,
    /// Name of the forcing-frequency parameter `Omega` (the forcing period is `2 pi / Omega`);
    /// `None` (the default) takes the one the model declares
    /// ([`ModelInfo::forcing_frequency`](sleigh_generated::ModelInfo::forcing_frequency)).
    pub forcing_param: Option<String>,
    /// Section time `t0`: the map is `xi(t0) -> xi(t0 + K T)`. The forcing phase at the section
    /// is `Omega t0`; `t0 = 0` keeps it fixed when `Omega` changes.
    pub t0: f64,
    /// Integration settings of every map evaluation. The default is tight (`rtol = atol =
    /// 1e-12`): multipliers then do not move when the tolerance is halved (see the tests), and
    /// the Liouville defect stays near `1e-11`.
    pub integration: Options,
    /// Newton's method on the shooting equations (damped by default); where it stalls (a
    /// singular Jacobian, no decrease) below `residual_tol max(1, |x|_inf)`, the scale of the
    /// map's noise, the iterate is accepted.
    pub newton: NewtonOptions,
    /// A map evaluation that reaches `|xi|_inf > max_state_norm` is reported as an escape.
    pub max_state_norm: f64,
    /// `max |mu| / min |mu|` above which a warning says single shooting is unreliable.
    pub spread_limit: f64,
    /// Liouville defect above which a warning says the monodromy is inaccurate.
    pub liouville_limit: f64,
    /// Sub-intervals of the return time over which the variational equations are integrated
    /// separately and composed (see [`stroboscopic`](crate::periodic::Stroboscopic)): keeps each factor well
    /// conditioned for strongly contracting orbits.
    pub monodromy_segments: usize,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            periods: 1,
            forcing_param: None,
            t0: 0.0,
            integration: Options::with_tol(1e-12, 1e-12),
            newton: NewtonOptions {
                max_iterations: 40,
                residual_tol: 1e-11,
                step_tol: 1e-12,
                damped: true,
                max_backtracks: 20,
            },
            max_state_norm: 1e8,
            spread_limit: 1e8,
            liouville_limit: 1e-8,
            monodromy_segments: 4,
        }
    }
}

impl OrbitOptions {
    /// These options with the map over `k` forcing periods.
    pub fn with_periods(mut self, k: usize) -> Self {
        self.periods = k;
        self
    }

    /// These options with the forcing-frequency parameter named `name` (instead of the model's
    /// declared one).
    pub fn with_forcing_param(mut self, name: impl Into<String>) -> Self {
        self.forcing_param = Some(name.into());
        self
    }

    /// These options with the section time `t0`.
    pub fn with_t0(mut self, t0: f64) -> Self {
        self.t0 = t0;
        self
    }

    /// Both integration tolerances.
    pub fn with_tol(mut self, rtol: f64, atol: f64) -> Self {
        self.integration.tol.rtol = rtol;
        self.integration.tol.atol = atol;
        self
    }

    /// These options with the integration settings `options` of every map evaluation.
    pub fn with_integration(mut self, options: Options) -> Self {
        self.integration = options;
        self
    }

    /// These options with the Newton settings `options` of the shooting.
    pub fn with_newton(mut self, options: NewtonOptions) -> Self {
        self.newton = options;
        self
    }

    /// A sentence naming the first unusable setting, if any.
    pub(crate) fn validate(&self) -> Result<(), String> {
        if self.periods == 0 {
            return Err("the number of forcing periods K must be at least 1".into());
        }
        if !self.t0.is_finite() {
            return Err(format!("the section time t0 = {} is not finite", self.t0));
        }
        if self.max_state_norm.is_nan() || self.max_state_norm <= 0.0 {
            return Err("max_state_norm must be positive".into());
        }
        if self.monodromy_segments == 0 {
            return Err("monodromy_segments must be at least 1".into());
        }
        if !(self.spread_limit > 1.0 && self.liouville_limit > 0.0) {
            return Err("spread_limit must exceed 1 and liouville_limit be positive".into());
        }
        Ok(())
    }
}

//! One FMI 2.0 instance: the shared [`Core`] (the state machine of FMI 2.0 co-simulation,
//! §4.2.4, the simulator, the FMU states) with the FMI 2.0 scalar variables looked up by value
//! reference, and what only FMI 2.0 has: fmi2SetupExperiment and input derivatives. Safe Rust;
//! the C boundary is in `exports`.

use crate::fmi::core::{self, Computed, Core, Phase, Version};
use crate::fmi::log::Status as Shared;
use crate::fmi::resources::BundledModel;
use crate::fmi::variables::{Causality, Variable};

use super::types::{Category, Logger, Status};

/// How the core words FMI 2.0's messages and marks its states. The phase codes are those of
/// §4.2.4's states in their order (Instantiated 0 … Fatal 7), which stepFailed (3) and
/// stepCanceled (4) are never entered of: fmi2DoStep is synchronous and refuses a step it
/// cannot take, changing nothing.
pub static FMI2: Version = Version {
    prefix: "fmi2",
    state_machine: "FMI 2.0 §4.2.4",
    stepping: "StepComplete",
    phase_codes: [0, 1, 2, 5, 6, 7],
    state_type: "FMUstate",
    identity_prefix: "",
    stop_time_rule: " (FMI 2.0 §2.1.6)",
};

impl core::Logger for Logger {
    fn log(&self, status: Shared, category: Category, text: &str) {
        Logger::log(self, status.into(), category, text);
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        Logger::set_debug_logging(self, on, categories)
    }
}

pub struct Instance {
    pub core: Core<Logger>,
    /// The layout's variables by value reference (a lookup per element of every fmi2SetReal
    /// and fmi2GetReal, where decoding the value reference each time showed in the profile).
    variables: Vec<Variable>,
}

impl Instance {
    pub fn new(logger: Logger, bundled: BundledModel) -> Instance {
        let core = Core::new(logger, bundled, &FMI2);
        Instance {
            variables: core.layout.variables().collect(),
            core,
        }
    }

    /// Logs `text` as the reason of an fmi2Error and returns fmi2Error.
    pub fn error(&self, text: &str) -> Status {
        self.core.error(text).into()
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        const CALL: &str = "fmi2SetupExperiment";
        let core = &mut self.core;
        let result = core
            .require(CALL, &[Phase::Instantiated])
            .and_then(|()| core.set_experiment(CALL, start_time, stop_time));
        result.err().unwrap_or(Shared::Ok).into()
    }

    fn variable(&self, call: &str, vr: u32) -> Result<Variable, Shared> {
        let found = usize::try_from(vr)
            .ok()
            .and_then(|k| self.variables.get(k))
            .copied();
        found.ok_or_else(|| {
            self.core.error(&format!(
                "{call}: unknown value reference {vr} (this FMU has Real variables 0..{})",
                self.variables.len() - 1
            ))
        })
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.try_get_real(vrs, values)
            .err()
            .unwrap_or(Shared::Ok)
            .into()
    }

    fn try_get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Shared> {
        const CALL: &str = "fmi2GetReal";
        self.core.not_fatal(CALL)?;
        let computed_available = self.core.prepare_read()?;
        let mut computed = Computed::default();
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            let variable = self.variable(CALL, vr)?;
            let name = || self.core.layout.name(variable);
            *value = self
                .core
                .value(variable, computed_available, &mut computed)
                .ok_or_else(|| self.core.not_available(CALL, &name()))?;
            if !value.is_finite() {
                return Err(self.core.non_finite(CALL, &name(), *value));
            }
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.try_set_real(vrs, values)
            .err()
            .unwrap_or(Shared::Ok)
            .into()
    }

    fn try_set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Shared> {
        const CALL: &str = "fmi2SetReal";
        self.core.not_fatal(CALL)?;
        // All or nothing: every element is checked before any is applied, so a call answered
        // with fmi2Error leaves the instance as it was.
        let mut accepted = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let variable = self.variable(CALL, vr)?;
            let name = self.core.layout.name(variable);
            if !value.is_finite() {
                // Said before the causality: a NaN is wrong for every variable.
                self.core.check_value(CALL, variable, value)?;
            }
            self.core
                .check_settable(CALL, &name, variable.causality())?;
            self.core.check_value(CALL, variable, value)?;
            accepted.push((variable, value));
        }
        for (variable, value) in accepted {
            self.core.apply(variable, value);
        }
        Ok(())
    }

    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        self.try_set_real_input_derivatives(vrs, orders, values)
            .err()
            .unwrap_or(Shared::Ok)
            .into()
    }

    fn try_set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), Shared> {
        const CALL: &str = "fmi2SetRealInputDerivatives";
        self.core.require(
            CALL,
            &[
                Phase::Instantiated,
                Phase::InitializationMode,
                Phase::Stepping,
            ],
        )?;
        let mut accepted = Vec::with_capacity(vrs.len());
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let variable = self.variable(CALL, vr)?;
            let name = self.core.layout.name(variable);
            if variable.causality() != Causality::Input {
                return Err(self.core.error(&format!("{CALL}: {name} is not an input")));
            }
            if order != 1 {
                return Err(self.core.error(&format!(
                    "{CALL}: derivative order {order} of {name} is not supported (the force is \
                     interpolated linearly: order 1 only)"
                )));
            }
            if !value.is_finite() {
                return Err(self.core.error(&format!(
                    "{CALL}: d{name}/dt = {value} rejected (not a finite number)"
                )));
            }
            accepted.push((variable, value));
        }
        for (variable, value) in accepted {
            self.core.apply_rate(variable, value);
        }
        Ok(())
    }

    pub fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Status {
        self.try_get_real_output_derivatives(vrs, orders, values)
            .err()
            .unwrap_or(Shared::Ok)
            .into()
    }

    fn try_get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<(), Shared> {
        const CALL: &str = "fmi2GetRealOutputDerivatives";
        self.core.require(
            CALL,
            &[
                Phase::InitializationMode,
                Phase::Stepping,
                Phase::Terminated,
            ],
        )?;
        self.core.prepare_derivatives(CALL)?;
        let mut computed = Computed::default();
        for ((&vr, &order), value) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            let variable = self.variable(CALL, vr)?;
            let name = self.core.layout.name(variable);
            let derivative = self
                .core
                .derivative_order(CALL, Some(variable), &name, order)?;
            *value = self.core.derivative(variable, derivative, &mut computed);
            if !value.is_finite() {
                let k = order;
                return Err(self
                    .core
                    .non_finite(CALL, &format!("d^{k}/dt^{k} {name}"), *value));
            }
        }
        Ok(())
    }
}

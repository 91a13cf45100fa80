//! One FMI 3.0 co-simulation instance: the shared [`Core`] (the state machine of FMI 3.0 §4.2 /
//! §2.3 without event mode, configuration mode or intermediate updates; the simulator; the FMU
//! states) with the array variables looked up by value reference, the independent variable
//! `time`, and what only FMI 3.0 has: the variable dependencies. Safe Rust; the C boundary is in
//! `exports`.
//!
//! An array is set and got as its FMI 2.0 scalars, element by element, by the core's rules (a
//! refused call changes nothing, every refusal's reason is logged, no fmi3OK with a non-finite
//! value).

use std::ffi::c_int;

use crate::fmi::core::{self, Computed, Core, Phase, Version};
use crate::fmi::variables::{Causality, Quantity};

use super::types::{Category, DEPENDENT, Logger, Status};
use super::variables::{Layout, Variable};
use crate::fmi::resources::BundledModel;

/// How the core words FMI 3.0's messages and marks its states: a serialized state carries the
/// instantiation token marked as FMI 3.0, so that a state of the FMI 2.0 FMU of the same model
/// (other phase codes, input derivatives) is refused as foreign.
pub static FMI3: Version = Version {
    prefix: "fmi3",
    state_machine: "FMI 3.0 co-simulation state machine",
    stepping: "StepMode",
    phase_codes: [0, 1, 2, 3, 4, 5],
    state_type: "FMUState",
    identity_prefix: "FMI 3.0 ",
    stop_time_rule: "",
};

impl core::Logger for Logger {
    fn log(&self, status: Status, category: Category, text: &str) {
        Logger::log(self, status, category, text);
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        Logger::set_debug_logging(self, on, categories)
    }
}

/// One dependency of an element of an output on an element of a known, as
/// fmi3GetVariableDependencies reports it: element indices are 1-based for arrays and 0 for a
/// scalar (FMI 3.0 §2.2.10).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dependency {
    pub element_of_dependent: usize,
    pub independent: u32,
    pub element_of_independent: usize,
    pub kind: c_int,
}

pub struct Instance {
    pub core: Core<Logger>,
    layout: Layout,
}

impl Instance {
    pub fn new(logger: Logger, bundled: BundledModel) -> Instance {
        let layout = Layout::with_points(bundled.model.mode_count(), &bundled.model.points);
        Instance {
            core: Core::new(logger, bundled, &FMI3),
            layout,
        }
    }

    /// Logs `text` as the reason of an fmi3Error and returns fmi3Error.
    pub fn error(&self, text: &str) -> Status {
        self.core.error(text)
    }

    /// fmi3EnterInitializationMode: the experiment's times, then the added mass (the process
    /// cache, the baked file or the BEM) and the wet modes with the parameters as set.
    pub fn enter_initialization_mode(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        const CALL: &str = "fmi3EnterInitializationMode";
        let core = &mut self.core;
        let result = core
            .require(CALL, &[Phase::Instantiated])
            .and_then(|()| core.set_experiment(CALL, start_time, stop_time));
        match result {
            Ok(()) => core.enter_initialization_mode(CALL),
            Err(s) => s,
        }
    }

    fn variable(&self, call: &str, vr: u32) -> Result<Variable, Status> {
        self.layout.variable(vr).ok_or_else(|| {
            self.error(&format!(
                "{call}: unknown value reference {vr} (this FMU has Float64 variables 0..{})",
                self.layout.variables().len() - 1
            ))
        })
    }

    /// The variables of `vrs`, checked against `n_values`, the number of serialized values the
    /// importer passes (FMI 3.0: the sum of the variables' sizes).
    fn variables(&self, call: &str, vrs: &[u32], n_values: usize) -> Result<Vec<Variable>, Status> {
        let variables = vrs
            .iter()
            .map(|&vr| self.variable(call, vr))
            .collect::<Result<Vec<_>, _>>()?;
        let m = self.core.mode_count();
        let needed: usize = variables.iter().map(|v| v.len(m)).sum();
        if needed != n_values {
            return Err(self.error(&format!(
                "{call}: nValues = {n_values}, but the {} variables asked for have {needed} \
                 values ({m} modes)",
                variables.len(),
            )));
        }
        Ok(variables)
    }

    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.try_get_float64(vrs, values)
            .err()
            .unwrap_or(Status::Ok)
    }

    fn try_get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Status> {
        const CALL: &str = "fmi3GetFloat64";
        self.core.not_fatal(CALL)?;
        let variables = self.variables(CALL, vrs, values.len())?;
        let computed_available = self.core.prepare_read()?;
        let m = self.core.mode_count();
        let mut computed = Computed::default();
        let mut out = values.iter_mut();
        for variable in variables {
            for k in 0..variable.len(m) {
                let value = match variable.element(k, m) {
                    None => self.core.time(),
                    Some(scalar) => self
                        .core
                        .value(scalar, computed_available, &mut computed)
                        .ok_or_else(|| {
                            self.core.not_available(CALL, &self.layout.name(variable))
                        })?,
                };
                if !value.is_finite() {
                    let name = self.layout.element_name(variable, k);
                    return Err(self.core.non_finite(CALL, &name, value));
                }
                *out.next().expect("nValues was checked") = value;
            }
        }
        Ok(())
    }

    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.try_set_float64(vrs, values)
            .err()
            .unwrap_or(Status::Ok)
    }

    fn try_set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Status> {
        const CALL: &str = "fmi3SetFloat64";
        self.core.not_fatal(CALL)?;
        let variables = self.variables(CALL, vrs, values.len())?;
        let m = self.core.mode_count();
        // All or nothing: every element is checked before any is applied.
        let mut accepted = Vec::with_capacity(values.len());
        let mut given = values.iter();
        for variable in variables {
            let name = self.layout.name(variable);
            let Some(causality) = variable.scalar_causality() else {
                return Err(self.error(&format!(
                    "{CALL}: {name} is the independent variable and cannot be set"
                )));
            };
            self.core.check_settable(CALL, &name, causality)?;
            for k in 0..variable.len(m) {
                let value = *given.next().expect("nValues was checked");
                let scalar = variable.element(k, m).expect("not time, checked above");
                self.core.check_value(CALL, scalar, value)?;
                accepted.push((scalar, value));
            }
        }
        for (scalar, value) in accepted {
            self.core.apply(scalar, value);
        }
        Ok(())
    }

    /// fmi3GetOutputDerivatives: `orders` has one order per value reference, applying to all its
    /// elements; d^k p/dt^k for k = 1, 2 (and of ṗ, p̈ up to the third derivative of p) at the
    /// current communication point, with the inputs held.
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Status {
        self.try_get_output_derivatives(vrs, orders, values)
            .err()
            .unwrap_or(Status::Ok)
    }

    fn try_get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<(), Status> {
        const CALL: &str = "fmi3GetOutputDerivatives";
        self.core
            .require(CALL, &[Phase::Stepping, Phase::Terminated])?;
        let variables = self.variables(CALL, vrs, values.len())?;
        let m = self.core.mode_count();
        let mut derivatives = Vec::with_capacity(variables.len());
        for (&variable, &order) in variables.iter().zip(orders) {
            let name = self.layout.name(variable);
            // All elements of an array are outputs of the same kind: the first one's is checked.
            let first = variable.element(0, m);
            derivatives.push(self.core.derivative_order(CALL, first, &name, order)?);
        }
        self.core.prepare_derivatives(CALL)?;
        let mut computed = Computed::default();
        let mut out = values.iter_mut();
        for (variable, derivative) in variables.into_iter().zip(derivatives) {
            for k in 0..variable.len(m) {
                let scalar = variable.element(k, m).expect("an output, checked above");
                let value = self.core.derivative(scalar, derivative, &mut computed);
                if !value.is_finite() {
                    let name = self.layout.element_name(variable, k);
                    return Err(self.core.non_finite(
                        CALL,
                        &format!("a derivative of {name}"),
                        value,
                    ));
                }
                *out.next().expect("nValues was checked") = value;
            }
        }
        Ok(())
    }

    /// fmi3DoStep; answers the status and the time reached (lastSuccessfulTime).
    pub fn do_step(&mut self, communication_point: f64, step_size: f64) -> (Status, f64) {
        let status = self
            .core
            .do_step("fmi3DoStep", communication_point, step_size);
        (status, self.core.time())
    }

    /// fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies: those of
    /// modelDescription.xml's ModelStructure. p̈ and the point accelerations depend on every
    /// element of every input (f, the point forces and moments: direct feedthrough through
    /// (a + A)⁻¹); p, ṗ and the other point motions on none (states); the wet frequencies and
    /// the added mass on rho (initial unknowns); every other variable has no dependencies.
    pub fn dependencies(&self, call: &str, vr: u32) -> Result<Vec<Dependency>, Status> {
        self.core.not_fatal(call)?;
        let variable = self.variable(call, vr)?;
        let m = self.core.mode_count();
        let accelerates = match variable {
            Variable::Pddot => true,
            Variable::Point { quantity, .. } => quantity == Quantity::Acceleration,
            _ => false,
        };
        Ok(match variable {
            _ if accelerates => {
                let inputs: Vec<(u32, usize)> = self
                    .layout
                    .variables()
                    .iter()
                    .filter(|v| v.scalar_causality() == Some(Causality::Input))
                    .flat_map(|&v| {
                        let vr = self.layout.value_reference(v);
                        (1..=v.len(m)).map(move |j| (vr, j))
                    })
                    .collect();
                (1..=variable.len(m))
                    .flat_map(|i| {
                        inputs.iter().map(move |&(independent, j)| Dependency {
                            element_of_dependent: i,
                            independent,
                            element_of_independent: j,
                            kind: DEPENDENT,
                        })
                    })
                    .collect()
            }
            Variable::WetFrequency | Variable::AddedMass => (1..=variable.len(m))
                .map(|i| Dependency {
                    element_of_dependent: i,
                    independent: Variable::Rho.value_reference(),
                    element_of_independent: 0,
                    kind: DEPENDENT,
                })
                .collect(),
            _ => Vec::new(),
        })
    }
}

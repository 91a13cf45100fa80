//! The instance core both FMI versions stand on: the co-simulation state machine (instantiated,
//! initialization mode, stepping, terminated, plus the error phase after a failed
//! initialization and Fatal after a caught panic), the parameters and held inputs, the added
//! mass and the simulator behind them, the step with its time checks, and the FMU states.
//! `fmi2::instance` and `fmi3::instance` are adapters over it: they look their variables up
//! (FMI 2.0 scalars, FMI 3.0 arrays of them) and add what only their version has (input
//! derivatives; variable dependencies and the independent variable `time`). What differs in
//! the words of a message (the call names, the name of the stepping state) is a [`Version`].
//!
//! The rules, for both versions: a refused call changes nothing (every element is checked before
//! any is applied), the reason of every refusal is logged, no value leaves with OK unless it is
//! finite, a failed initialization moves the instance to its error phase, and a panic caught at
//! the C boundary makes it unusable (Fatal). Every method answers the shared [`Status`]; the
//! FMI 2.0 adapter converts it to fmi2Status.

use std::sync::Arc;
use std::time::Instant;

use crate::dynamics::{DynamicsError, MAX_ZETA, Parameters, Simulator, State, Structure};

use super::MAX_OUTPUT_DERIVATIVE_ORDER;
use super::log::{Category, Status};
use super::resources::BundledModel;
use super::states::States;
use super::structure::{StructureError, shared_structure, status_of};
use super::variables::{Causality, Layout, Quantity, Variable};

/// What sends an instance's messages to the importer: each version's logger over its callback.
pub trait Logger {
    /// Logs `text` with `status` in `category`, if the instance's switches pass it.
    fn log(&self, status: Status, category: Category, text: &str);

    /// Set-debug-logging, by the rule of [`super::log::Switches::switch`].
    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String>;
}

/// The states of co-simulation this FMU goes through. `Stepping` is FMI 2.0's stepComplete and
/// FMI 3.0's Step Mode (entered by exitInitializationMode in both: fmi2DoStep is synchronous
/// and FMI 3.0's event mode is not used).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    Stepping,
    Terminated,
    /// After a failed initialization: only reset, free and the FMU states are allowed.
    Error,
    /// After a panic caught at the C boundary: nothing is allowed.
    Fatal,
}

impl Phase {
    const ALL: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::Stepping,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];
}

/// How one FMI version words the core's messages and marks its serialized states.
#[derive(Debug)]
pub struct Version {
    /// The prefix of the version's function names: `fmi2`, `fmi3`.
    pub prefix: &'static str,
    /// The rule a call outside its states breaks, e.g. `FMI 2.0 §4.2.4`.
    pub state_machine: &'static str,
    /// The name of [`Phase::Stepping`] in the version's standard.
    pub stepping: &'static str,
    /// The byte that stands for each phase (in the order of [`Phase::ALL`]) in a serialized state.
    pub phase_codes: [u8; 6],
    /// The name of the FMU-state type without prefix: `FMUstate`, `FMUState`.
    pub state_type: &'static str,
    /// What the guid is prefixed with in a serialized state, so that a state of the other
    /// version's FMU of the same model is refused as foreign.
    pub identity_prefix: &'static str,
    /// The rule cited when a step would end after the stop time (may be empty).
    pub stop_time_rule: &'static str,
}

impl Version {
    /// The phase's name as the version's standard calls it.
    pub fn phase_name(&self, phase: Phase) -> &'static str {
        match phase {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::Stepping => self.stepping,
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }

    fn code(&self, phase: Phase) -> u8 {
        let k = Phase::ALL
            .iter()
            .position(|&p| p == phase)
            .expect("a phase");
        self.phase_codes[k]
    }

    fn phase(&self, code: u8) -> Option<Phase> {
        let k = self.phase_codes.iter().position(|&c| c == code)?;
        Some(Phase::ALL[k])
    }
}

/// A snapshot for get-FMU-state: the phase and everything that determines the future.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    phase: Phase,
    state: State,
}

/// The values one get call reads, computed at most once per call and only if asked for: the
/// derivatives of p (order 0 = p) and of the point motions (order 0 = displacement and
/// rotation), by order.
#[derive(Default)]
pub struct Computed {
    p: [Option<Vec<f64>>; MAX_DERIVATIVE + 1],
    points: [Option<Vec<f64>>; MAX_DERIVATIVE + 1],
    dry_frequencies: Option<Vec<f64>>,
}

/// The highest time derivative of p any call reads: p̈'s of the highest output derivative order.
const MAX_DERIVATIVE: usize = 2 + MAX_OUTPUT_DERIVATIVE_ORDER as usize;

/// One FMU instance of either version, without its C types and variable lookup.
pub struct Core<L> {
    pub logger: L,
    version: &'static Version,
    pub bundled: BundledModel,
    /// The scalar variables (FMI 3.0's arrays are made of them).
    pub layout: Layout,
    phase: Phase,
    defaults: Parameters,
    parameters: Parameters,
    start_time: f64,
    /// The experiment's stopTime, if defined: a step ending after it is an error (FMI 2.0
    /// §2.1.6).
    stop_time: Option<f64>,
    force: Vec<f64>,
    /// The rates of the inputs for the next step (FMI 2.0's input derivatives; always zero in
    /// FMI 3.0, which holds the inputs over a step).
    force_rate: Vec<f64>,
    /// The point loads (the point force and moment inputs) and their rates, in the order of
    /// [`Layout::point_component`].
    point_load: Vec<f64>,
    point_load_rate: Vec<f64>,
    /// The simulator does not have the inputs and their rates yet.
    inputs_changed: bool,
    structure: Option<Arc<Structure>>,
    simulator: Option<Simulator>,
    /// Parameters were set after the simulator was built.
    parameters_changed: bool,
    /// The FMU states handed to the importer.
    states: States<Snapshot>,
}

impl<L: Logger> Core<L> {
    pub fn new(logger: L, bundled: BundledModel, version: &'static Version) -> Core<L> {
        let m = bundled.model.mode_count();
        let defaults = Parameters {
            rho: bundled.model.fluid.density,
            zeta: vec![0.0; m],
            p_start: vec![0.0; m],
            pdot_start: vec![0.0; m],
        };
        let layout = Layout::with_points(m, &bundled.model.points);
        let n = layout.point_component_count();
        Core {
            logger,
            version,
            point_load: vec![0.0; n],
            point_load_rate: vec![0.0; n],
            layout,
            phase: Phase::Instantiated,
            parameters: defaults.clone(),
            defaults,
            start_time: 0.0,
            stop_time: None,
            force: vec![0.0; m],
            force_rate: vec![0.0; m],
            inputs_changed: false,
            structure: None,
            simulator: None,
            parameters_changed: false,
            states: States::default(),
            bundled,
        }
    }

    pub fn version(&self) -> &'static Version {
        self.version
    }

    pub fn mode_count(&self) -> usize {
        self.layout.mode_count()
    }

    /// Marks the instance unusable after a panic was caught at the C boundary.
    pub fn set_fatal(&mut self) {
        self.phase = Phase::Fatal;
    }

    /// Logs `text` as the reason of an Error and answers Error.
    pub fn error(&self, text: &str) -> Status {
        self.logger.log(Status::Error, Category::Error, text);
        Status::Error
    }

    /// Error for a NULL pointer passed as `argument` of `call`.
    pub fn null_argument(&self, call: &str, argument: &str) -> Status {
        self.error(&format!("{call}: argument {argument} is NULL"))
    }

    /// Logs `context: error` and answers the status of [`status_of`] for it.
    fn fail(&self, context: &str, error: &DynamicsError) -> Status {
        let status = status_of(error);
        self.logger
            .log(status, Category::Error, &format!("{context}{error}"));
        status
    }

    fn progress(&self, text: &str) {
        self.logger.log(Status::Ok, Category::Progress, text);
    }

    /// Error for a call not allowed in the current phase.
    pub fn illegal(&self, call: &str) -> Status {
        self.error(&format!(
            "{call} is not allowed in state {} ({})",
            self.version.phase_name(self.phase),
            self.version.state_machine
        ))
    }

    /// Fails unless the phase is one of `allowed`.
    pub fn require(&self, call: &str, allowed: &[Phase]) -> Result<(), Status> {
        if allowed.contains(&self.phase) {
            Ok(())
        } else {
            Err(self.illegal(call))
        }
    }

    /// Fails with Fatal after a fatal error: nothing is allowed then; says so once more.
    pub fn not_fatal(&self, call: &str) -> Result<(), Status> {
        if self.phase == Phase::Fatal {
            self.logger.log(
                Status::Fatal,
                Category::Error,
                &format!("{call}: the instance is unusable after an earlier fatal error"),
            );
            return Err(Status::Fatal);
        }
        Ok(())
    }

    /// Error for a result that is not a finite number: no non-finite value leaves with OK.
    pub fn non_finite(&self, call: &str, name: &str, value: f64) -> Status {
        self.error(&format!(
            "{call}: {name} = {value} is not a finite number (the motion has left the range of \
             floating-point numbers; restore an FMU state or reset)"
        ))
    }

    /// Error for an output asked for before initialization.
    pub fn not_available(&self, call: &str, name: &str) -> Status {
        self.error(&format!(
            "{call}: {name} is computed in {}EnterInitializationMode and not available in state \
             {}",
            self.version.prefix,
            self.version.phase_name(self.phase)
        ))
    }

    /// The experiment's start and stop times (fmi2SetupExperiment, fmi3EnterInitializationMode),
    /// checked; the caller checks the phase.
    pub fn set_experiment(
        &mut self,
        call: &str,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), Status> {
        if !start_time.is_finite() {
            return Err(self.error(&format!("{call}: startTime {start_time} is not finite")));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(self.error(&format!(
                "{call}: stopTime {stop} s is not a finite time after startTime {start_time} s"
            )));
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    /// Enter initialization mode: the added mass (the process cache, the baked file or the BEM)
    /// and the wet modes with the parameters as set. A failure moves to the error phase.
    pub fn enter_initialization_mode(&mut self, call: &str) -> Status {
        if let Err(s) = self.require(call, &[Phase::Instantiated]) {
            return s;
        }
        let started = Instant::now();
        match self.structure() {
            Ok(s) => self.structure = Some(s),
            Err(e) => {
                self.phase = Phase::Error;
                return self.error(&format!("{call}: {e}"));
            }
        }
        if let Err(s) = self.rebuild_simulator() {
            self.phase = Phase::Error;
            return s;
        }
        self.phase = Phase::InitializationMode;
        self.progress(&format!(
            "initialization mode entered in {:.3} s",
            started.elapsed().as_secs_f64()
        ));
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self, call: &str) -> Status {
        if let Err(s) = self.require(call, &[Phase::InitializationMode]) {
            return s;
        }
        if let Err(s) = self.refresh() {
            return s;
        }
        self.phase = Phase::Stepping;
        Status::Ok
    }

    pub fn terminate(&mut self, call: &str) -> Status {
        if let Err(s) = self.require(call, &[Phase::Stepping]) {
            return s;
        }
        self.phase = Phase::Terminated;
        Status::Ok
    }

    /// Back to Instantiated with the default parameters; the added mass stays cached.
    pub fn reset(&mut self, call: &str) -> Status {
        if let Err(s) = self.not_fatal(call) {
            return s;
        }
        self.phase = Phase::Instantiated;
        self.parameters = self.defaults.clone();
        self.start_time = 0.0;
        self.stop_time = None;
        self.force.fill(0.0);
        self.force_rate.fill(0.0);
        self.point_load.fill(0.0);
        self.point_load_rate.fill(0.0);
        self.inputs_changed = false;
        self.simulator = None;
        self.parameters_changed = false;
        Status::Ok
    }

    /// The structure (added mass at the model's density) from the process cache, or by the BEM.
    fn structure(&self) -> Result<Arc<Structure>, StructureError> {
        if let Some(s) = &self.structure {
            return Ok(s.clone());
        }
        shared_structure(&self.bundled, &|text| self.progress(text))
    }

    /// Builds the simulator from the current parameters and inputs (wet analysis, start state).
    fn rebuild_simulator(&mut self) -> Result<(), Status> {
        let Some(structure) = self.structure.clone() else {
            return Err(self.error("internal: no added mass before initialization"));
        };
        let started = Instant::now();
        let mut simulator = Simulator::new(structure, self.parameters.clone(), self.start_time)
            .map_err(|e| self.fail("cannot start the simulation: ", &e))?;
        simulator
            .set_inputs(
                &self.force,
                &self.force_rate,
                &self.point_load,
                &self.point_load_rate,
            )
            .map_err(|e| self.fail("", &e))?;
        self.progress(&format!(
            "wet modes for rho = {} kg/m3 computed in {:.6} s: {} Hz",
            self.parameters.rho,
            started.elapsed().as_secs_f64(),
            simulator
                .wet_frequencies_hz()
                .iter()
                .map(|f| format!("{f:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        self.simulator = Some(simulator);
        self.parameters_changed = false;
        self.inputs_changed = false;
        Ok(())
    }

    /// Brings the simulator up to date with parameters and inputs set since it was built.
    fn refresh(&mut self) -> Result<(), Status> {
        if self.parameters_changed || self.simulator.is_none() {
            return self.rebuild_simulator();
        }
        if self.inputs_changed {
            let simulator = self.simulator.as_mut().expect("checked above");
            let result = simulator.set_inputs(
                &self.force,
                &self.force_rate,
                &self.point_load,
                &self.point_load_rate,
            );
            result.map_err(|e| self.fail("", &e))?;
            self.inputs_changed = false;
        }
        Ok(())
    }

    /// The simulation time: the simulator's, else the start time (lastSuccessfulTime).
    pub fn time(&self) -> f64 {
        self.simulator
            .as_ref()
            .map_or(self.start_time, Simulator::time)
    }

    /// Whether a variable of `causality` (named `name`) may be set now, by `call`. Inputs: FMI
    /// 2.0 §4.2.4 allows them in initialization mode and stepComplete (FMI 3.0 in Step Mode);
    /// setting them in Instantiated is a harmless deviation some checkers make, accepted.
    pub fn check_settable(
        &self,
        call: &str,
        name: &str,
        causality: Causality,
    ) -> Result<(), Status> {
        let parameters_settable =
            matches!(self.phase, Phase::Instantiated | Phase::InitializationMode);
        let inputs_settable = parameters_settable || self.phase == Phase::Stepping;
        match causality {
            Causality::Output | Causality::CalculatedParameter => Err(self.error(&format!(
                "{call}: {name} is a{} {} and cannot be set",
                if causality == Causality::Output {
                    "n"
                } else {
                    ""
                },
                causality.as_str()
            ))),
            Causality::Input if !inputs_settable => {
                Err(self.illegal(&format!("{call} of input {name}")))
            }
            Causality::Parameter if !parameters_settable => Err(self.error(&format!(
                "{call}: {name} is a fixed parameter; it can only be set before \
                 {}ExitInitializationMode (state is {})",
                self.version.prefix,
                self.version.phase_name(self.phase)
            ))),
            _ => Ok(()),
        }
    }

    /// Whether `value` is a valid value of the settable `variable`.
    pub fn check_value(&self, call: &str, variable: Variable, value: f64) -> Result<(), Status> {
        if !value.is_finite() {
            return Err(self.error(&format!(
                "{call}: {} = {value} rejected (not a finite number)",
                self.layout.name(variable)
            )));
        }
        match variable {
            Variable::Rho if value <= 0.0 => {
                Err(self.error(&format!("{call}: rho = {value} kg/m3 is not positive")))
            }
            Variable::Zeta(j) if !(0.0..=MAX_ZETA).contains(&value) => Err(self.error(&format!(
                "{call}: zeta[{}] = {value} is outside 0..={MAX_ZETA:e}",
                j + 1
            ))),
            _ => Ok(()),
        }
    }

    /// Sets the input or parameter `variable`, checked by [`Core::check_settable`] and
    /// [`Core::check_value`].
    pub fn apply(&mut self, variable: Variable, value: f64) {
        match variable {
            Variable::Force(i) => {
                self.force[i] = value;
                self.inputs_changed = true;
            }
            Variable::Point { .. } => {
                let c = self
                    .layout
                    .point_component(variable)
                    .expect("a point variable");
                self.point_load[c] = value;
                self.inputs_changed = true;
            }
            Variable::Rho => self.set_parameter(|p| p.rho = value),
            Variable::Zeta(j) => self.set_parameter(|p| p.zeta[j] = value),
            Variable::PStart(i) => self.set_parameter(|p| p.p_start[i] = value),
            Variable::PdotStart(i) => self.set_parameter(|p| p.pdot_start[i] = value),
            _ => unreachable!("outputs and calculated parameters are refused by check_settable"),
        }
    }

    fn set_parameter(&mut self, set: impl FnOnce(&mut Parameters)) {
        set(&mut self.parameters);
        self.parameters_changed = true;
    }

    /// Sets the rate of the input `variable` for the next step (FMI 2.0's input derivative of
    /// order 1; the caller checked that it is an input and that `rate` is finite).
    pub fn apply_rate(&mut self, variable: Variable, rate: f64) {
        match variable {
            Variable::Force(i) => self.force_rate[i] = rate,
            _ => {
                let c = self
                    .layout
                    .point_component(variable)
                    .expect("the inputs are f and the point loads");
                self.point_load_rate[c] = rate;
            }
        }
        self.inputs_changed = true;
    }

    /// Before the values of a get call are read: brings the simulator up to date if the
    /// computed values are available in this phase; answers whether they are.
    pub fn prepare_read(&mut self) -> Result<bool, Status> {
        let computed_available = !matches!(self.phase, Phase::Instantiated | Phase::Error);
        if computed_available {
            self.refresh()?;
        }
        Ok(computed_available)
    }

    /// The value of `variable`, or `None` if it is computed and `computed_available` (from
    /// [`Core::prepare_read`]) is false. Not checked for finiteness.
    pub fn value(
        &self,
        variable: Variable,
        computed_available: bool,
        computed: &mut Computed,
    ) -> Option<f64> {
        let known = match variable {
            Variable::Force(i) => Some(self.force[i]),
            Variable::Point {
                quantity: Quantity::Force | Quantity::Moment,
                ..
            } => self
                .layout
                .point_component(variable)
                .map(|c| self.point_load[c]),
            Variable::Rho => Some(self.parameters.rho),
            Variable::Zeta(i) => Some(self.parameters.zeta[i]),
            Variable::PStart(i) => Some(self.parameters.p_start[i]),
            Variable::PdotStart(i) => Some(self.parameters.pdot_start[i]),
            _ => None,
        };
        if known.is_some() {
            return known;
        }
        let sim = self.simulator.as_ref().filter(|_| computed_available)?;
        Some(match variable {
            Variable::P(i) => Self::p_derivative(sim, computed, 0)[i],
            Variable::Pdot(i) => Self::p_derivative(sim, computed, 1)[i],
            Variable::Pddot(i) => Self::p_derivative(sim, computed, 2)[i],
            Variable::DryFrequency(i) => {
                let structure = self.structure.as_ref()?;
                computed
                    .dry_frequencies
                    .get_or_insert_with(|| structure.dry_frequencies_hz())[i]
            }
            Variable::WetFrequency(j) => sim.wet_frequencies_hz()[j],
            Variable::AddedMass(i, j) => sim.added_mass()[(i, j)],
            Variable::Point { quantity, .. } => {
                let order = quantity.motion_order().expect("inputs are answered above");
                let c = self
                    .layout
                    .point_component(variable)
                    .expect("a point variable");
                Self::point_motion(sim, computed, order)[c]
            }
            _ => unreachable!("the settable variables are answered above"),
        })
    }

    fn p_derivative<'c>(sim: &Simulator, computed: &'c mut Computed, order: usize) -> &'c [f64] {
        computed.p[order].get_or_insert_with(|| sim.p_derivative(order))
    }

    fn point_motion<'c>(sim: &Simulator, computed: &'c mut Computed, order: usize) -> &'c [f64] {
        computed.points[order].get_or_insert_with(|| sim.point_motion(order))
    }

    /// The time derivative of p (or of the point motion) that output derivative `order` of the
    /// output `variable` (named `name`; `None` for FMI 3.0's `time`) is: its own order of
    /// derivative plus `order`.
    pub fn derivative_order(
        &self,
        call: &str,
        variable: Option<Variable>,
        name: &str,
        order: i32,
    ) -> Result<usize, Status> {
        let base = match variable {
            Some(Variable::P(_)) => 0,
            Some(Variable::Pdot(_)) => 1,
            Some(Variable::Pddot(_)) => 2,
            Some(Variable::Point { quantity, .. }) if quantity.motion_order().is_some() => {
                quantity.motion_order().expect("checked")
            }
            _ => return Err(self.error(&format!("{call}: {name} is not an output"))),
        };
        let Some(k) = usize::try_from(order)
            .ok()
            .filter(|&k| (1..=MAX_OUTPUT_DERIVATIVE_ORDER as usize).contains(&k))
        else {
            return Err(self.error(&format!(
                "{call}: order {order} of {name} is outside 1..={MAX_OUTPUT_DERIVATIVE_ORDER}"
            )));
        };
        Ok(base + k)
    }

    /// Before output derivatives are read: brings the simulator up to date.
    pub fn prepare_derivatives(&mut self, call: &str) -> Result<(), Status> {
        self.refresh()?;
        if self.simulator.is_none() {
            return Err(self.error(&format!("{call}: the simulation has not started")));
        }
        Ok(())
    }

    /// The `derivative`-th time derivative (from [`Core::derivative_order`]) of the motion
    /// output `variable`, after [`Core::prepare_derivatives`]. Not checked for finiteness.
    pub fn derivative(
        &self,
        variable: Variable,
        derivative: usize,
        computed: &mut Computed,
    ) -> f64 {
        let sim = self
            .simulator
            .as_ref()
            .expect("prepare_derivatives built the simulator");
        match variable {
            Variable::P(i) | Variable::Pdot(i) | Variable::Pddot(i) => {
                Self::p_derivative(sim, computed, derivative)[i]
            }
            _ => {
                let c = self
                    .layout
                    .point_component(variable)
                    .expect("motion outputs only, checked by derivative_order");
                Self::point_motion(sim, computed, derivative)[c]
            }
        }
    }

    /// A step from `communication_point` by `step_size`. A refused step changes nothing.
    pub fn do_step(&mut self, call: &str, communication_point: f64, step_size: f64) -> Status {
        if let Err(s) = self.require(call, &[Phase::Stepping]) {
            return s;
        }
        if !(step_size.is_finite() && step_size > 0.0) {
            return self.error(&format!(
                "{call}: communicationStepSize {step_size} is not positive"
            ));
        }
        if !communication_point.is_finite() {
            return self.error(&format!(
                "{call}: currentCommunicationPoint {communication_point} is not finite"
            ));
        }
        if let Some(stop) = self.stop_time {
            let end = communication_point + step_size;
            // The same float-noise allowance as for the communication point below.
            if end - stop > 1e-9 * (stop.abs() + step_size) {
                return self.error(&format!(
                    "{call}: the step from {communication_point} s by {step_size} s ends after \
                     stopTime {stop} s{}",
                    self.version.stop_time_rule
                ));
            }
        }
        if let Err(s) = self.refresh() {
            return s;
        }
        let simulator = self
            .simulator
            .as_mut()
            .expect("refresh built the simulator");
        // The time is taken from the master's communication point, which may differ from the
        // FMU's clock by rounding (fmpy sums float steps, libcosim counts nanoseconds); a real
        // jump means the master skipped or repeated an interval without restoring a state.
        // That noise grows with the time (a sum of steps), not with this step: an allowance
        // growing with the step would let a huge step start anywhere.
        let time = simulator.time();
        let drift = (communication_point - time).abs();
        if drift > 1e-9 * communication_point.abs().max(time.abs()) {
            return self.error(&format!(
                "{call}: currentCommunicationPoint {communication_point} s is not the FMU's time \
                 {time} s (restore an FMU state to go back)"
            ));
        }
        let result = simulator
            .set_time(communication_point)
            .and_then(|()| simulator.step(step_size));
        if let Err(e) = result {
            // A refused step changes nothing: the simulator does not take a failed step, and the
            // time the communication point set goes back.
            simulator
                .set_time(time)
                .expect("the time before the step is a valid time");
            return self.fail(&format!("{call}: "), &e);
        }
        // The inputs held after the step are the extrapolated ones, f(tc + h). An input
        // derivative holds for the step it was given for: the next step interpolates only with
        // derivatives set for it (otherwise a rate sent once would be applied forever).
        // Without rates (the simulator has the instance's, refresh gave them) nothing changed.
        let ramped = self.force_rate.iter().any(|&r| r != 0.0)
            || self.point_load_rate.iter().any(|&r| r != 0.0);
        if ramped {
            self.force.copy_from_slice(simulator.force());
            self.point_load.copy_from_slice(simulator.point_load());
            self.force_rate.fill(0.0);
            self.point_load_rate.fill(0.0);
            let result = simulator.set_inputs(
                &self.force,
                &self.force_rate,
                &self.point_load,
                &self.point_load_rate,
            );
            if let Err(e) = result {
                return self.fail(&format!("{call}: "), &e);
            }
        }
        Status::Ok
    }

    /// Keeps `snapshot` as an FMU state of this instance; returns the address the importer holds.
    pub fn keep_state(&mut self, snapshot: Snapshot) -> usize {
        self.states.keep(snapshot)
    }

    /// The FMU state at `address`, if this instance handed it out and it was not freed.
    pub fn state(&mut self, call: &str, address: usize) -> Result<&mut Snapshot, Status> {
        let logger = &self.logger;
        self.states
            .get_mut(call, self.version.state_type, address)
            .map_err(|text| {
                logger.log(Status::Error, Category::Error, &text);
                Status::Error
            })
    }

    /// Frees the FMU state at `address`; false if it is not a live state of this instance.
    pub fn free_state(&mut self, address: usize) -> bool {
        self.states.free(address)
    }

    /// The instance's state now, for get-FMU-state.
    pub fn snapshot(&mut self, call: &str) -> Result<Snapshot, Status> {
        self.not_fatal(call)?;
        if self.simulator.is_some() {
            self.refresh()?;
        }
        let state = match &self.simulator {
            Some(sim) => sim.state(),
            None => State {
                parameters: self.parameters.clone(),
                time: self.start_time,
                motion: None,
                force: self.force.clone(),
                force_rate: self.force_rate.clone(),
                point_load: self.point_load.clone(),
                point_load_rate: self.point_load_rate.clone(),
            },
        };
        Ok(Snapshot {
            phase: self.phase,
            state,
        })
    }

    /// Set-FMU-state: the instance becomes what it was when `snapshot` was taken.
    pub fn restore(&mut self, call: &str, snapshot: &Snapshot) -> Status {
        if let Err(s) = self.not_fatal(call) {
            return s;
        }
        let state = &snapshot.state;
        if let Err(e) = self.check_sizes(state) {
            return self.error(&format!("{call}: {e}"));
        }
        match &state.motion {
            None => self.simulator = None,
            Some(_) => {
                let structure = match self.structure() {
                    Ok(s) => s,
                    Err(e) => return self.error(&format!("{call}: {e}")),
                };
                self.structure = Some(structure.clone());
                let reuse = self
                    .simulator
                    .take()
                    .filter(|s| s.parameters() == &state.parameters);
                let simulator = match reuse {
                    Some(s) => Ok(s),
                    None => Simulator::new(structure, state.parameters.clone(), state.time),
                };
                match simulator.and_then(|mut s| s.set_state(state).map(|()| s)) {
                    Ok(s) => self.simulator = Some(s),
                    Err(e) => return self.error(&format!("{call}: {e}")),
                }
            }
        }
        // Before the first step the state's time is the start time: a simulation rebuilt after
        // a parameter change (legal in initialization mode) starts from it, not from the time
        // this instance was set up with (FMI 2.0 §2.1.8: the state is the whole state).
        if matches!(
            snapshot.phase,
            Phase::Instantiated | Phase::InitializationMode
        ) || state.motion.is_none()
        {
            self.start_time = state.time;
        }
        self.parameters = state.parameters.clone();
        self.force.clone_from(&state.force);
        self.force_rate.clone_from(&state.force_rate);
        self.point_load.clone_from(&state.point_load);
        self.point_load_rate.clone_from(&state.point_load_rate);
        self.inputs_changed = false;
        self.parameters_changed = false;
        self.phase = snapshot.phase;
        Status::Ok
    }

    /// The identity a serialized state carries: the guid, with the version's prefix.
    fn identity(&self) -> String {
        format!("{}{}", self.version.identity_prefix, self.bundled.guid)
    }

    /// The serialized form of a snapshot: the simulator state (versioned, with this FMU's
    /// identity), then the phase.
    pub fn serialize(&self, snapshot: &Snapshot) -> Vec<u8> {
        let mut bytes = snapshot.state.to_bytes(&self.identity());
        bytes.push(self.version.code(snapshot.phase));
        bytes
    }

    /// A snapshot from its serialized form, checked against this FMU.
    pub fn deserialize(&self, call: &str, bytes: &[u8]) -> Result<Snapshot, Status> {
        let fail = |e: String| self.error(&format!("{call}: {e}"));
        let (state, rest) = State::from_bytes(bytes, &self.identity())
            .map_err(|e| self.fail(&format!("{call}: "), &e))?;
        let phase = match rest {
            [code] => self
                .version
                .phase(*code)
                .filter(|&p| p != Phase::Fatal)
                .ok_or_else(|| fail(format!("corrupt state (phase {code})")))?,
            _ => {
                return Err(fail(format!(
                    "corrupt state ({} trailing bytes)",
                    rest.len()
                )));
            }
        };
        self.check_sizes(&state).map_err(fail)?;
        Ok(Snapshot { phase, state })
    }

    /// Whether `state` has this FMU's numbers of modes and point load components.
    fn check_sizes(&self, state: &State) -> Result<(), String> {
        if state.force.len() != self.mode_count() {
            return Err(format!(
                "the state has {} modes, this FMU {}",
                state.force.len(),
                self.mode_count()
            ));
        }
        if state.point_load.len() != self.point_load.len() {
            return Err(format!(
                "the state has {} point load components, this FMU {}",
                state.point_load.len(),
                self.point_load.len()
            ));
        }
        Ok(())
    }
}

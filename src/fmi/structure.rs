//! The structure of a bundled model (its added mass at the model's density) shared by every
//! instance of either FMI version in the process: computed once per model by the BEM on the
//! FMU's own thread pool, and the one mapping of the core's errors to an FMI status.

use std::collections::HashMap;
use std::sync::{Arc, LazyLock, Mutex, PoisonError, TryLockError, mpsc};
use std::time::Instant;

use crate::bem::{self, Progress};
use crate::dynamics::{DynamicsError, Structure};

use super::log::Status;
use super::resources::BundledModel;

/// The added mass of one geometry, once computed. The instance that finds the slot empty computes
/// it while holding the slot's lock; instances of the same FMU that arrive meanwhile wait for
/// its result instead of running the BEM again.
type Slot = Arc<Mutex<Option<Arc<Structure>>>>;

/// Added mass per geometry, shared by every instance of the same FMU in the process (keyed by
/// guid, a digest of the model file, the BEM options and the baked file): a second instance or an fmi2Reset costs no BEM.
static STRUCTURES: LazyLock<Mutex<HashMap<String, Slot>>> =
    LazyLock::new(|| Mutex::new(HashMap::new()));

/// The environment variable that sets the number of BEM threads inside the master's process.
pub const THREADS_VARIABLE: &str = "WETMODES_THREADS";

/// The size of the FMU's own BEM thread pool: `setting` (the value of [`THREADS_VARIABLE`]) if
/// given, else the cores available to the process. The BEM never runs on the master's global
/// rayon pool, so its parallelism is bounded and the master's own pool is left alone.
pub fn bem_threads(setting: Option<&str>) -> Result<usize, ThreadsSetting> {
    match setting {
        None => Ok(std::thread::available_parallelism().map_or(1, usize::from)),
        Some(text) => text
            .trim()
            .parse::<usize>()
            .ok()
            .filter(|&n| n > 0)
            .ok_or_else(|| ThreadsSetting {
                setting: text.to_string(),
            }),
    }
}

/// A [`THREADS_VARIABLE`] that is not a number of threads.
#[derive(Debug, PartialEq, thiserror::Error)]
#[error("{THREADS_VARIABLE}={setting} is not a positive whole number")]
pub struct ThreadsSetting {
    pub setting: String,
}

/// The structure of `bundled` (added mass at the model's density) from the process cache, or by
/// the BEM on the FMU's own pool, reporting through `report` (called on this thread only).
/// Shared by the FMI 2.0 and FMI 3.0 instances: both key the cache by the model's guid, so an
/// FMI 3.0 instance of a model whose FMI 2.0 instance ran in the process costs no BEM.
pub(crate) fn shared_structure(
    bundled: &BundledModel,
    report: &dyn Fn(&str),
) -> Result<Arc<Structure>, StructureError> {
    let slot = STRUCTURES
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .entry(bundled.guid.clone())
        .or_default()
        .clone();
    // A panic while the lock was held (a master's logger, say) cannot leave a half-written
    // slot: it holds a finished structure or nothing.
    let mut cached = match slot.try_lock() {
        Ok(guard) => guard,
        Err(TryLockError::Poisoned(e)) => e.into_inner(),
        Err(TryLockError::WouldBlock) => {
            report("waiting for another instance of this FMU computing the generalized added mass");
            slot.lock().unwrap_or_else(PoisonError::into_inner)
        }
    };
    if let Some(s) = cached.as_ref() {
        report("generalized added mass taken from this process's cache");
        return Ok(s.clone());
    }
    if let Some(baked) = &bundled.baked {
        let structure =
            Structure::from_model_with_added_mass(&bundled.model, baked.matrix(), baked.density)
                .map_err(StructureError::Dynamics)?;
        report(&format!(
            "generalized added mass taken from the baked resources/{} (computed by wetmodes {} \
             when the FMU was packaged): no BEM",
            super::resources::BAKED_FILE,
            baked.wetmodes_version
        ));
        let structure = Arc::new(structure);
        *cached = Some(structure.clone());
        return Ok(structure);
    }
    let threads = bem_threads(std::env::var(THREADS_VARIABLE).ok().as_deref())?;
    let model = &bundled.model;
    // The FMU's BEM options (resources/bem_options.json), as `wetmodes fmu` was given them:
    // the FMU's added mass is the one `wetmodes analyze` reports with the same options.
    report(&format!(
        "computing the generalized added mass of {} modes on {} panels (solver {}, edge \
         grading {}, symmetry {}; {threads} threads, set {THREADS_VARIABLE} to change)",
        model.mode_count(),
        model.mesh.panels.len(),
        bundled.options.solver,
        bem::edge_grading_text(bundled.options.edge_grading.as_ref()),
        if bundled.options.use_symmetry {
            "used"
        } else {
            "not used"
        }
    ));
    let started = Instant::now();
    // The BEM may report from worker threads; only this (the master's) thread calls the
    // logger, passing the messages on as they arrive.
    let (sender, receiver) = mpsc::channel::<String>();
    let progress: Progress = Arc::new(move |text: &str| {
        // A closed receiver only means nobody listens any more.
        let _ = sender.send(text.to_string());
    });
    // The BEM runs on a pool of its own (WETMODES_THREADS, else as many threads as cores),
    // dropped when it is done: the master's process may use rayon's global pool for its own
    // work.
    let options = bundled.options.applied_to(bem::Options {
        progress: Some(progress),
        threads,
        ..bem::Options::default()
    });
    let result = std::thread::scope(|scope| {
        let worker = scope.spawn(move || Structure::from_model(model, &options));
        for text in receiver {
            report(&text);
        }
        worker.join()
    });
    let structure = match result {
        Ok(Ok(s)) => Arc::new(s),
        Ok(Err(e)) => return Err(StructureError::Dynamics(e)),
        Err(_) => return Err(StructureError::Panicked),
    };
    report(&format!(
        "generalized added mass computed in {:.3} s",
        started.elapsed().as_secs_f64()
    ));
    *cached = Some(structure.clone());
    Ok(structure)
}

/// Why the added mass of an instance could not be had.
#[derive(Debug, thiserror::Error)]
pub(crate) enum StructureError {
    #[error("the added-mass computation panicked")]
    Panicked,
    #[error(transparent)]
    Threads(#[from] ThreadsSetting),
    #[error(transparent)]
    Dynamics(DynamicsError),
}

/// The FMI status that answers a failure of the plain-Rust layers below. Every one of them
/// leaves the instance consistent (a failed call changes no state, a failed initialization moves
/// the instance to its error phase), so each answers fmi2Error with its message logged; fmi2Fatal
/// is kept for a panic caught at the C boundary. The match names every variant, so that a new
/// one has to be placed here.
pub(crate) fn status_of(error: &DynamicsError) -> Status {
    use DynamicsError as E;
    match error {
        // The structure: the BEM, the wet analysis, the sizes of its parts.
        E::NoModes
        | E::StiffnessCount { .. }
        | E::AddedMassShape { .. }
        | E::ReferenceDensity { .. }
        | E::AddedMass(_)
        | E::WetAnalysis(_)
        | E::Hydrostatics(_)
        | E::HydrostaticStiffnessShape { .. }
        | E::NonFiniteHydrostaticStiffness
        | E::PointModes { .. }
        | E::NonFinitePoint { .. }
        | E::StepMap { .. } => Status::Error,
        // Parameters, inputs and times the master set.
        E::Density { .. }
        | E::Length { .. }
        | E::PointLoadLength { .. }
        | E::NonFinite { .. }
        | E::Zeta { .. }
        | E::StartTime { .. }
        | E::Time { .. }
        | E::StepSize { .. } => Status::Error,
        // A state the master handed back.
        E::NoMotion
        | E::StateSize { .. }
        | E::NotAState
        | E::StateVersion { .. }
        | E::ForeignState { .. }
        | E::MotionFlag { .. }
        | E::BadLength
        | E::Truncated => Status::Error,
        // A step that would leave the range of floating-point numbers (it is not taken).
        E::StepOverflow { .. } => Status::Error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bem_threads_from_the_setting_or_the_cores() {
        assert_eq!(bem_threads(Some("3")), Ok(3));
        assert_eq!(bem_threads(Some(" 1 ")), Ok(1));
        assert!(bem_threads(None).unwrap() >= 1);
        for bad in ["0", "-2", "many", ""] {
            let e = bem_threads(Some(bad)).unwrap_err().to_string();
            assert!(e.contains(THREADS_VARIABLE) && e.contains(bad), "{e}");
        }
    }
}

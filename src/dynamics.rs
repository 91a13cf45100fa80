//! Time integration of the wet modal equations (a + A) p̈ + d ṗ + c p = f.
//!
//! p are the dry principal coordinates (dimensionless), a = diag(a_r) and c = diag(c_r) the
//! generalized structural masses (kg·m²) and stiffnesses (N·m), A the generalized added mass at
//! infinite frequency (kg·m², proportional to the fluid density ρ) and f the generalized forces
//! (N·m). The damping is given per wet mode: with the wet modes Φ (Φᵀ(a+A)Φ = I,
//! ΦᵀcΦ = diag(ω_j²)) and the damping ratios ζ_j,
//!
//!   d = (a+A) Φ diag(2 ζ_j ω_j) Φᵀ (a+A),
//!
//! so that the wet coordinates q = Φᵀ(a+A) p decouple into q̈_j + 2ζ_jω_j q̇_j + ω_j² q_j = g_j,
//! g = Φᵀ f. Each wet mode is advanced EXACTLY over a step for a force that is constant or varies
//! linearly over the step (first-order hold): the step is the exponential of the small augmented
//! system [q, q̇, g, ġ], which is exact for any step size, ω = 0 (rigid-body modes) and any ζ ≥ 0
//! (under-, critically and over-damped alike). The propagators are cached per step size, so a
//! fixed-step run costs a few multiplications per mode and step.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Matrix4};
use thiserror::Error;

use crate::bem;
use crate::model::Model;
use crate::wet;

/// Why a simulator could not be built or driven: each variant names the item and the value.
/// Vector entries are numbered from 1, as in the FMU's variables.
#[derive(Debug, Error)]
pub enum DynamicsError {
    #[error("the structure has no modes")]
    NoModes,
    #[error("{stiffnesses} generalized stiffnesses for {modes} modes")]
    StiffnessCount { stiffnesses: usize, modes: usize },
    #[error("the added-mass matrix is {}×{} for {modes} modes", .shape.0, .shape.1)]
    AddedMassShape { shape: (usize, usize), modes: usize },
    #[error("the reference density {density} kg/m3 is not positive")]
    ReferenceDensity { density: f64 },
    #[error("added mass: {0}")]
    AddedMass(bem::BemError),
    #[error("rho = {rho} kg/m3 is not a positive density")]
    Density { rho: f64 },
    /// A vector (`zeta`, `p_start`, `pdot_start`, `f`, `df/dt`) of the wrong length.
    #[error("{name} has {values} values for {modes} modes")]
    Length {
        name: &'static str,
        values: usize,
        modes: usize,
    },
    #[error("{name}[{index}] = {value} is not finite")]
    NonFinite {
        name: &'static str,
        index: usize,
        value: f64,
    },
    #[error("zeta[{index}] = {value} is outside 0..={MAX_ZETA:e}")]
    Zeta { index: usize, value: f64 },
    #[error("wet analysis: {0}")]
    WetAnalysis(wet::WetError),
    #[error("no finite step map for a wet mode of ω = {omega} rad/s, ζ = {zeta} over h = {h} s")]
    StepMap { omega: f64, zeta: f64, h: f64 },
    #[error("the start time {time} s is not finite")]
    StartTime { time: f64 },
    #[error("the time {time} s is not finite")]
    Time { time: f64 },
    #[error("the step size {h} s is not positive")]
    StepSize { h: f64 },
    #[error("the state has no motion (taken before the simulation started)")]
    NoMotion,
    #[error("the state has {coordinates} wet coordinates for {modes} modes")]
    StateSize { coordinates: usize, modes: usize },
    #[error("not a serialized wetmodes state (wrong leading bytes)")]
    NotAState,
    #[error("serialized state version {version}, this wetmodes reads version {STATE_VERSION}")]
    StateVersion { version: u32 },
    #[error("the serialized state belongs to another FMU (guid {theirs}, this one is {ours})")]
    ForeignState { theirs: String, ours: String },
    #[error("corrupt serialized state (motion flag {flag})")]
    MotionFlag { flag: u8 },
    #[error("corrupt serialized state (bad length)")]
    BadLength,
    #[error("truncated serialized state")]
    Truncated,
}

/// The structure in its fluid, independent of the simulation parameters: the dry generalized
/// masses and stiffnesses and the added mass at a reference density. A is linear in ρ, so the
/// (expensive) BEM solution is computed once per geometry and rescaled for any density.
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    generalized_masses: Vec<f64>,
    generalized_stiffnesses: Vec<f64>,
    added_mass: DMatrix<f64>,
    reference_density: f64,
}

impl Structure {
    /// Assembles a structure from its parts: a_r (kg·m², > 0), c_r (N·m, ≥ 0) and the added mass
    /// (kg·m², M×M, symmetric) at `reference_density` (kg/m³, > 0).
    pub fn new(
        generalized_masses: Vec<f64>,
        generalized_stiffnesses: Vec<f64>,
        added_mass: DMatrix<f64>,
        reference_density: f64,
    ) -> Result<Structure, DynamicsError> {
        let m = generalized_masses.len();
        if m == 0 {
            return Err(DynamicsError::NoModes);
        }
        if generalized_stiffnesses.len() != m {
            return Err(DynamicsError::StiffnessCount {
                stiffnesses: generalized_stiffnesses.len(),
                modes: m,
            });
        }
        if added_mass.nrows() != m || added_mass.ncols() != m {
            return Err(DynamicsError::AddedMassShape {
                shape: added_mass.shape(),
                modes: m,
            });
        }
        if !(reference_density.is_finite() && reference_density > 0.0) {
            return Err(DynamicsError::ReferenceDensity {
                density: reference_density,
            });
        }
        Ok(Structure {
            generalized_masses,
            generalized_stiffnesses,
            added_mass,
            reference_density,
        })
    }

    /// Computes the added mass of the model's dry modes in its fluid by the BEM.
    pub fn from_model(model: &Model, options: &bem::Options) -> Result<Structure, DynamicsError> {
        let added =
            bem::generalized_added_mass(model, options).map_err(DynamicsError::AddedMass)?;
        Structure::new(
            model.generalized_masses(),
            model.generalized_stiffnesses(),
            added.matrix,
            model.fluid.density,
        )
    }

    /// Number of dry modes M.
    pub fn mode_count(&self) -> usize {
        self.generalized_masses.len()
    }

    /// The density the added mass was computed for, in kg/m³.
    pub fn reference_density(&self) -> f64 {
        self.reference_density
    }

    /// Dry natural frequencies f_r = √(c_r/a_r)/2π in Hz.
    pub fn dry_frequencies_hz(&self) -> Vec<f64> {
        self.generalized_masses
            .iter()
            .zip(&self.generalized_stiffnesses)
            .map(|(a, c)| (c / a).sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// The generalized added mass A(ρ) = (ρ/ρ_ref) A(ρ_ref) in kg·m².
    pub fn added_mass(&self, rho: f64) -> DMatrix<f64> {
        &self.added_mass * (rho / self.reference_density)
    }
}

/// The parameters of a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    /// Fluid density ρ in kg/m³ (> 0).
    pub rho: f64,
    /// Damping ratio ζ_j of every wet mode j (in ascending order of wet frequency), ≥ 0.
    pub zeta: Vec<f64>,
    /// Initial principal coordinates p(t0) (dimensionless).
    pub p_start: Vec<f64>,
    /// Initial principal velocities ṗ(t0) in 1/s.
    pub pdot_start: Vec<f64>,
}

impl Parameters {
    /// The structure's reference density, no damping, at rest.
    pub fn defaults(structure: &Structure) -> Parameters {
        let m = structure.mode_count();
        Parameters {
            rho: structure.reference_density,
            zeta: vec![0.0; m],
            p_start: vec![0.0; m],
            pdot_start: vec![0.0; m],
        }
    }

    fn check(&self, m: usize) -> Result<(), DynamicsError> {
        if !(self.rho.is_finite() && self.rho > 0.0) {
            return Err(DynamicsError::Density { rho: self.rho });
        }
        for (name, values) in [
            ("zeta", &self.zeta),
            ("p_start", &self.p_start),
            ("pdot_start", &self.pdot_start),
        ] {
            if values.len() != m {
                return Err(DynamicsError::Length {
                    name,
                    values: values.len(),
                    modes: m,
                });
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(DynamicsError::NonFinite {
                    name,
                    index: i + 1,
                    value: values[i],
                });
            }
        }
        if let Some(i) = self.zeta.iter().position(|z| !(0.0..=MAX_ZETA).contains(z)) {
            return Err(DynamicsError::Zeta {
                index: i + 1,
                value: self.zeta[i],
            });
        }
        Ok(())
    }
}

/// The wet modes of the structure for one set of parameters.
#[derive(Clone, Debug)]
struct WetModes {
    /// Wet frequencies f_j in Hz, ascending.
    frequencies_hz: Vec<f64>,
    /// ω_j = 2π f_j in rad/s.
    omega: Vec<f64>,
    /// ζ_j.
    zeta: Vec<f64>,
    /// Φ: column j is wet mode j in dry principal coordinates (p = Φ q).
    shapes: DMatrix<f64>,
    /// Φᵀ, stored for the force projection g = Φᵀ f.
    shapes_transposed: DMatrix<f64>,
    /// Φᵀ(a+A): the map from p to q.
    projection: DMatrix<f64>,
    /// a + A in kg·m².
    total_mass: DMatrix<f64>,
    /// A(ρ) in kg·m².
    added_mass: DMatrix<f64>,
}

impl WetModes {
    fn new(structure: &Structure, parameters: &Parameters) -> Result<WetModes, DynamicsError> {
        let added_mass = structure.added_mass(parameters.rho);
        let analysis = wet::analyze(
            &structure.generalized_masses,
            &structure.generalized_stiffnesses,
            &added_mass,
        )
        .map_err(DynamicsError::WetAnalysis)?;
        let mut total_mass = added_mass.clone();
        for (r, a) in structure.generalized_masses.iter().enumerate() {
            total_mass[(r, r)] += a;
        }
        let projection = analysis.modes.transpose() * &total_mass;
        let omega = analysis
            .frequencies_hz
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        Ok(WetModes {
            frequencies_hz: analysis.frequencies_hz,
            omega,
            zeta: parameters.zeta.clone(),
            shapes_transposed: analysis.modes.transpose(),
            shapes: analysis.modes,
            projection,
            total_mass,
            added_mass,
        })
    }
}

/// The largest damping ratio accepted: far beyond any structure (ζ = 1 is critical), and small
/// enough that the step map's matrix exponential stays finite and quick to compute (for
/// ζ ~ 1e50 it does not return).
pub const MAX_ZETA: f64 = 1e6;

/// The exact one-step map of one wet mode for one step size h: with the force g(τ) = g0 + ġ τ
/// over the step, q(h) = row 0 · [q0, q̇0, g0, ġ] and q̇(h) = row 1 · [q0, q̇0, g0, ġ].
#[derive(Clone, Copy, Debug)]
struct Propagator {
    rows: [[f64; 4]; 2],
}

impl Propagator {
    fn new(omega: f64, zeta: f64, h: f64) -> Result<Propagator, DynamicsError> {
        // d/dt [q, q̇, g, ġ] = S [q, q̇, g, ġ]: q̈ = −ω²q − 2ζωq̇ + g, g' = ġ, ġ' = 0.
        #[rustfmt::skip]
        let system = Matrix4::new(
            0.0, 1.0, 0.0, 0.0,
            -omega * omega, -2.0 * zeta * omega, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            0.0, 0.0, 0.0, 0.0,
        );
        let scaled = system * h;
        let e = scaled.exp();
        if !(scaled.iter().all(|v| v.is_finite()) && e.iter().all(|v| v.is_finite())) {
            return Err(DynamicsError::StepMap { omega, zeta, h });
        }
        Ok(Propagator {
            rows: [
                [e[(0, 0)], e[(0, 1)], e[(0, 2)], e[(0, 3)]],
                [e[(1, 0)], e[(1, 1)], e[(1, 2)], e[(1, 3)]],
            ],
        })
    }
}

/// How many step sizes keep their propagators: a master's grid seen through float noise takes
/// two or three distinct values of h.
const PROPAGATOR_CACHE: usize = 4;

/// Everything that determines a simulation's future: parameters, time, motion and inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub parameters: Parameters,
    /// Time in s.
    pub time: f64,
    /// Wet coordinates q and their rates q̇ (1/s), or `None` before the simulation starts.
    pub motion: Option<(Vec<f64>, Vec<f64>)>,
    /// The generalized forces f (N·m) at `time`.
    pub force: Vec<f64>,
    /// Their rate ḟ (N·m/s), held over the following steps.
    pub force_rate: Vec<f64>,
}

/// First bytes of a serialized [`State`].
const STATE_MAGIC: &[u8] = b"wetmodes-state\0";
/// Version of the serialized [`State`] layout.
const STATE_VERSION: u32 = 1;

impl State {
    /// Serializes the state, tagged with `identity` (the FMU's guid), in a versioned
    /// little-endian layout.
    pub fn to_bytes(&self, identity: &str) -> Vec<u8> {
        let m = self.force.len();
        let mut out = Vec::with_capacity(64 + identity.len() + 8 * 8 * m);
        out.extend_from_slice(STATE_MAGIC);
        out.extend_from_slice(&STATE_VERSION.to_le_bytes());
        out.extend_from_slice(&(identity.len() as u64).to_le_bytes());
        out.extend_from_slice(identity.as_bytes());
        out.extend_from_slice(&(m as u64).to_le_bytes());
        out.push(u8::from(self.motion.is_some()));
        let mut put = |values: &[f64]| {
            for v in values {
                out.extend_from_slice(&v.to_le_bytes());
            }
        };
        put(&[self.parameters.rho, self.time]);
        put(&self.parameters.zeta);
        put(&self.parameters.p_start);
        put(&self.parameters.pdot_start);
        put(&self.force);
        put(&self.force_rate);
        if let Some((q, qdot)) = &self.motion {
            put(q);
            put(qdot);
        }
        out
    }

    /// Reads a state written by [`State::to_bytes`] from the start of `bytes`; it must carry
    /// `identity`. Returns the state and the bytes after it.
    pub fn from_bytes<'a>(
        bytes: &'a [u8],
        identity: &str,
    ) -> Result<(State, &'a [u8]), DynamicsError> {
        let mut reader = Reader { bytes };
        if reader.take(STATE_MAGIC.len())? != STATE_MAGIC {
            return Err(DynamicsError::NotAState);
        }
        let version = u32::from_le_bytes(reader.array()?);
        if version != STATE_VERSION {
            return Err(DynamicsError::StateVersion { version });
        }
        let identity_len = reader.length()?;
        let theirs = reader.take(identity_len)?;
        if theirs != identity.as_bytes() {
            return Err(DynamicsError::ForeignState {
                theirs: String::from_utf8_lossy(theirs).into_owned(),
                ours: identity.to_string(),
            });
        }
        let m = reader.length()?;
        let has_motion = match reader.take(1)?[0] {
            0 => false,
            1 => true,
            other => {
                return Err(DynamicsError::MotionFlag { flag: other });
            }
        };
        let rho = reader.f64()?;
        let time = reader.f64()?;
        let parameters = Parameters {
            rho,
            zeta: reader.f64s(m)?,
            p_start: reader.f64s(m)?,
            pdot_start: reader.f64s(m)?,
        };
        let force = reader.f64s(m)?;
        let force_rate = reader.f64s(m)?;
        let motion = if has_motion {
            Some((reader.f64s(m)?, reader.f64s(m)?))
        } else {
            None
        };
        let state = State {
            parameters,
            time,
            motion,
            force,
            force_rate,
        };
        Ok((state, reader.bytes))
    }
}

/// Sequential reads from a byte slice, failing on truncation.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], DynamicsError> {
        if self.bytes.len() < n {
            return Err(DynamicsError::Truncated);
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], DynamicsError> {
        let mut out = [0; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    fn length(&mut self) -> Result<usize, DynamicsError> {
        let n = u64::from_le_bytes(self.array()?);
        usize::try_from(n)
            .ok()
            .filter(|&n| n <= self.bytes.len())
            .ok_or(DynamicsError::BadLength)
    }

    fn f64(&mut self) -> Result<f64, DynamicsError> {
        Ok(f64::from_le_bytes(self.array()?))
    }

    fn f64s(&mut self, n: usize) -> Result<Vec<f64>, DynamicsError> {
        (0..n).map(|_| self.f64()).collect()
    }
}

/// Integrates (a + A) p̈ + d ṗ + c p = f from a start state, exactly for piecewise-linear forces.
#[derive(Clone, Debug)]
pub struct Simulator {
    structure: Arc<Structure>,
    parameters: Parameters,
    wet: WetModes,
    time: f64,
    q: Vec<f64>,
    qdot: Vec<f64>,
    force: Vec<f64>,
    force_rate: Vec<f64>,
    /// g = Φᵀ f and ġ = Φᵀ ḟ.
    modal_force: Vec<f64>,
    modal_force_rate: Vec<f64>,
    /// (h as bits, one propagator per wet mode), most recent last.
    propagators: Vec<(u64, Vec<Propagator>)>,
}

impl Simulator {
    /// Starts at `start_time` (s) from p_start, ṗ_start with zero force.
    pub fn new(
        structure: Arc<Structure>,
        parameters: Parameters,
        start_time: f64,
    ) -> Result<Simulator, DynamicsError> {
        let m = structure.mode_count();
        parameters.check(m)?;
        if !start_time.is_finite() {
            return Err(DynamicsError::StartTime { time: start_time });
        }
        let wet = WetModes::new(&structure, &parameters)?;
        let q = (&wet.projection * DVector::from_column_slice(&parameters.p_start))
            .as_slice()
            .to_vec();
        let qdot = (&wet.projection * DVector::from_column_slice(&parameters.pdot_start))
            .as_slice()
            .to_vec();
        Ok(Simulator {
            structure,
            parameters,
            wet,
            time: start_time,
            q,
            qdot,
            force: vec![0.0; m],
            force_rate: vec![0.0; m],
            modal_force: vec![0.0; m],
            modal_force_rate: vec![0.0; m],
            propagators: Vec::new(),
        })
    }

    /// Number of modes M.
    pub fn mode_count(&self) -> usize {
        self.q.len()
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// Current time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Wet frequencies in Hz, ascending (the order of `zeta`).
    pub fn wet_frequencies_hz(&self) -> &[f64] {
        &self.wet.frequencies_hz
    }

    /// The wet modes Φ in dry principal coordinates (column j = wet mode j).
    pub fn wet_mode_shapes(&self) -> &DMatrix<f64> {
        &self.wet.shapes
    }

    /// The generalized added mass A(ρ) in kg·m².
    pub fn added_mass(&self) -> &DMatrix<f64> {
        &self.wet.added_mass
    }

    /// a + A in kg·m².
    pub fn total_mass(&self) -> &DMatrix<f64> {
        &self.wet.total_mass
    }

    /// The damping matrix d = (a+A) Φ diag(2ζ_jω_j) Φᵀ (a+A) in N·m·s.
    pub fn damping_matrix(&self) -> DMatrix<f64> {
        let rates = DVector::from_iterator(
            self.mode_count(),
            self.wet
                .zeta
                .iter()
                .zip(&self.wet.omega)
                .map(|(z, w)| 2.0 * z * w),
        );
        self.wet.projection.transpose() * DMatrix::from_diagonal(&rates) * &self.wet.projection
    }

    /// The generalized forces f (N·m) at the current time.
    pub fn force(&self) -> &[f64] {
        &self.force
    }

    /// Sets the generalized forces f (N·m) at the current time.
    pub fn set_force(&mut self, force: &[f64]) -> Result<(), DynamicsError> {
        self.check_vector("f", force)?;
        self.force.copy_from_slice(force);
        Self::project(&self.wet.shapes_transposed, force, &mut self.modal_force);
        Ok(())
    }

    /// Sets the rate ḟ (N·m/s) with which the forces vary linearly over the following steps.
    pub fn set_force_rate(&mut self, force_rate: &[f64]) -> Result<(), DynamicsError> {
        self.check_vector("df/dt", force_rate)?;
        self.force_rate.copy_from_slice(force_rate);
        Self::project(
            &self.wet.shapes_transposed,
            force_rate,
            &mut self.modal_force_rate,
        );
        Ok(())
    }

    fn check_vector(&self, name: &'static str, values: &[f64]) -> Result<(), DynamicsError> {
        if values.len() != self.mode_count() {
            return Err(DynamicsError::Length {
                name,
                values: values.len(),
                modes: self.mode_count(),
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                name,
                index: i + 1,
                value: values[i],
            });
        }
        Ok(())
    }

    /// g = Φᵀ f into `out` without allocating, from `transposed` = Φᵀ: g += f_i · (column i of
    /// Φᵀ), contiguous and free of a serial reduction, so it vectorizes.
    fn project(transposed: &DMatrix<f64>, force: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        let columns = transposed.as_slice().chunks_exact(transposed.nrows());
        for (column, &f) in columns.zip(force) {
            for (g, a) in out.iter_mut().zip(column) {
                *g += a * f;
            }
        }
    }

    /// Moves the clock to `time` (s) without changing the motion: a master's communication
    /// point is the time, not a running sum of step sizes.
    pub fn set_time(&mut self, time: f64) -> Result<(), DynamicsError> {
        if !time.is_finite() {
            return Err(DynamicsError::Time { time });
        }
        self.time = time;
        Ok(())
    }

    /// Advances by `h` s (> 0) with the force f + ḟ τ over the step; afterwards the time is
    /// t + h and the force f + ḟ h.
    pub fn step(&mut self, h: f64) -> Result<(), DynamicsError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DynamicsError::StepSize { h });
        }
        let slot = self.propagators_for(h)?;
        let propagators = &self.propagators[slot].1;
        for (j, prop) in propagators.iter().enumerate() {
            let x = [
                self.q[j],
                self.qdot[j],
                self.modal_force[j],
                self.modal_force_rate[j],
            ];
            let [r0, r1] = &prop.rows;
            self.q[j] = r0[0] * x[0] + r0[1] * x[1] + r0[2] * x[2] + r0[3] * x[3];
            self.qdot[j] = r1[0] * x[0] + r1[1] * x[1] + r1[2] * x[2] + r1[3] * x[3];
        }
        if self.force_rate.iter().any(|&r| r != 0.0) {
            for (f, r) in self.force.iter_mut().zip(&self.force_rate) {
                *f += r * h;
            }
            // Projected afresh rather than advanced, so that the modal force is a function of
            // the state alone and a restored state continues bit for bit.
            Self::project(
                &self.wet.shapes_transposed,
                &self.force,
                &mut self.modal_force,
            );
        }
        self.time += h;
        Ok(())
    }

    /// The index in the cache of the propagators for step size h, computing them if needed.
    fn propagators_for(&mut self, h: f64) -> Result<usize, DynamicsError> {
        let key = h.to_bits();
        if let Some(i) = self.propagators.iter().position(|(k, _)| *k == key) {
            return Ok(i);
        }
        if self.propagators.len() == PROPAGATOR_CACHE {
            self.propagators.remove(0);
        }
        let set = self
            .wet
            .omega
            .iter()
            .zip(&self.wet.zeta)
            .map(|(&w, &z)| Propagator::new(w, z, h))
            .collect::<Result<_, _>>()?;
        self.propagators.push((key, set));
        Ok(self.propagators.len() - 1)
    }

    /// The k-th time derivative of the wet coordinates, q^(k), from the equations of motion:
    /// q^(k+2) = g^(k) − 2ζω q^(k+1) − ω² q^(k), with g^(1) = Φᵀḟ and g^(k≥2) = 0.
    fn wet_derivative(&self, order: usize) -> Vec<f64> {
        let mut lower = self.q.clone();
        let mut upper = self.qdot.clone();
        if order == 0 {
            return lower;
        }
        for n in 0..order - 1 {
            let next = (0..self.mode_count())
                .map(|j| {
                    let g = match n {
                        0 => self.modal_force[j],
                        1 => self.modal_force_rate[j],
                        _ => 0.0,
                    };
                    let w = self.wet.omega[j];
                    g - 2.0 * self.wet.zeta[j] * w * upper[j] - w * w * lower[j]
                })
                .collect();
            lower = std::mem::replace(&mut upper, next);
        }
        upper
    }

    /// The k-th time derivative of the principal coordinates p^(k) (in 1/s^k) at the current
    /// time, exact for the current force and force rate: k = 0 is p, 1 is ṗ, 2 is p̈.
    pub fn p_derivative(&self, order: usize) -> Vec<f64> {
        (&self.wet.shapes * DVector::from_vec(self.wet_derivative(order)))
            .as_slice()
            .to_vec()
    }

    /// The mechanical energy ½ ṗᵀ(a+A)ṗ + ½ pᵀcp = ½ Σ (q̇_j² + ω_j² q_j²) in J.
    pub fn energy(&self) -> f64 {
        0.5 * (0..self.mode_count())
            .map(|j| self.qdot[j].powi(2) + (self.wet.omega[j] * self.q[j]).powi(2))
            .sum::<f64>()
    }

    /// Everything that determines the future of the simulation.
    pub fn state(&self) -> State {
        State {
            parameters: self.parameters.clone(),
            time: self.time,
            motion: Some((self.q.clone(), self.qdot.clone())),
            force: self.force.clone(),
            force_rate: self.force_rate.clone(),
        }
    }

    /// Restores a state taken by [`Simulator::state`] (of this or another simulator of the same
    /// structure); with other parameters the wet modes are recomputed for them.
    pub fn set_state(&mut self, state: &State) -> Result<(), DynamicsError> {
        let m = self.mode_count();
        state.parameters.check(m)?;
        let Some((q, qdot)) = &state.motion else {
            return Err(DynamicsError::NoMotion);
        };
        if q.len() != m || qdot.len() != m {
            return Err(DynamicsError::StateSize {
                coordinates: q.len(),
                modes: m,
            });
        }
        if state.parameters != self.parameters {
            self.wet = WetModes::new(&self.structure, &state.parameters)?;
            self.parameters = state.parameters.clone();
            self.propagators.clear();
        }
        self.set_time(state.time)?;
        self.set_force(&state.force)?;
        self.set_force_rate(&state.force_rate)?;
        self.q.clone_from(q);
        self.qdot.clone_from(qdot);
        Ok(())
    }
}

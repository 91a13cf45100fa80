//! The FMU's variables: names, value references, causality, variability and units, in one place
//! for the C interface and for modelDescription.xml.
//!
//! Every variable has its own value reference, which is its 0-based position in the list (so the
//! modelDescription index is the value reference + 1). For M modes the list is
//! f[1..M], p[1..M], pdot[1..M], pddot[1..M], rho, zeta[1..M], p_start[1..M], pdot_start[1..M],
//! dry_frequency[1..M], wet_frequency[1..M], added_mass[1..M,1..M] (row-major).

/// One variable of the FMU; the indices are 0-based (the names are 1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variable {
    /// Input: generalized force on dry mode i, N·m.
    Force(usize),
    /// Output: principal coordinate p_i (dimensionless).
    P(usize),
    /// Output: ṗ_i in 1/s.
    Pdot(usize),
    /// Output: p̈_i in 1/s², direct feedthrough of f.
    Pddot(usize),
    /// Parameter: fluid density in kg/m³.
    Rho,
    /// Parameter: damping ratio of wet mode j (ascending wet frequency).
    Zeta(usize),
    /// Parameter: p_i at the start time.
    PStart(usize),
    /// Parameter: ṗ_i at the start time, 1/s.
    PdotStart(usize),
    /// Calculated parameter: dry natural frequency of dry mode i, Hz.
    DryFrequency(usize),
    /// Calculated parameter: wet natural frequency j, Hz.
    WetFrequency(usize),
    /// Calculated parameter: generalized added mass A_ij, kg·m².
    AddedMass(usize, usize),
}

/// `causality` of a variable in modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
        }
    }
}

/// The units the variables use, as (name, SI base-unit exponents kg, m, s).
pub const UNITS: [(&str, [i32; 3]); 7] = [
    ("1", [0, 0, 0]),
    ("1/s", [0, 0, -1]),
    ("1/s2", [0, 0, -2]),
    ("N.m", [1, 2, -2]),
    ("kg/m3", [1, -3, 0]),
    ("Hz", [0, 0, -1]),
    ("kg.m2", [1, 2, 0]),
];

/// The variables of an FMU of M modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    modes: usize,
}

impl Layout {
    pub fn new(modes: usize) -> Layout {
        Layout { modes }
    }

    pub fn mode_count(&self) -> usize {
        self.modes
    }

    /// Number of variables: 9 M + 1 + M².
    pub fn len(&self) -> usize {
        9 * self.modes + 1 + self.modes * self.modes
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// The variable with value reference `vr`, if there is one.
    pub fn variable(&self, vr: u32) -> Option<Variable> {
        let m = self.modes;
        let k = usize::try_from(vr).ok()?;
        if k < 4 * m {
            let i = k % m;
            return Some(match k / m {
                0 => Variable::Force(i),
                1 => Variable::P(i),
                2 => Variable::Pdot(i),
                _ => Variable::Pddot(i),
            });
        }
        if k == 4 * m {
            return Some(Variable::Rho);
        }
        let k = k - 4 * m - 1;
        if k < 5 * m {
            let i = k % m;
            return Some(match k / m {
                0 => Variable::Zeta(i),
                1 => Variable::PStart(i),
                2 => Variable::PdotStart(i),
                3 => Variable::DryFrequency(i),
                _ => Variable::WetFrequency(i),
            });
        }
        let k = k - 5 * m;
        (k < m * m).then(|| Variable::AddedMass(k / m, k % m))
    }

    /// The value reference of `variable`.
    pub fn value_reference(&self, variable: Variable) -> u32 {
        let m = self.modes;
        let k = match variable {
            Variable::Force(i) => i,
            Variable::P(i) => m + i,
            Variable::Pdot(i) => 2 * m + i,
            Variable::Pddot(i) => 3 * m + i,
            Variable::Rho => 4 * m,
            Variable::Zeta(i) => 4 * m + 1 + i,
            Variable::PStart(i) => 5 * m + 1 + i,
            Variable::PdotStart(i) => 6 * m + 1 + i,
            Variable::DryFrequency(i) => 7 * m + 1 + i,
            Variable::WetFrequency(i) => 8 * m + 1 + i,
            Variable::AddedMass(i, j) => 9 * m + 1 + i * m + j,
        };
        u32::try_from(k).expect("an FMU has fewer than 2³² variables")
    }

    /// All variables in value-reference order.
    pub fn variables(&self) -> impl Iterator<Item = Variable> + '_ {
        (0..self.len()).filter_map(|k| self.variable(u32::try_from(k).ok()?))
    }
}

impl Variable {
    /// The structured name, e.g. `f[3]`, `added_mass[1,2]`.
    pub fn name(self) -> String {
        match self {
            Variable::Force(i) => format!("f[{}]", i + 1),
            Variable::P(i) => format!("p[{}]", i + 1),
            Variable::Pdot(i) => format!("pdot[{}]", i + 1),
            Variable::Pddot(i) => format!("pddot[{}]", i + 1),
            Variable::Rho => "rho".to_string(),
            Variable::Zeta(i) => format!("zeta[{}]", i + 1),
            Variable::PStart(i) => format!("p_start[{}]", i + 1),
            Variable::PdotStart(i) => format!("pdot_start[{}]", i + 1),
            Variable::DryFrequency(i) => format!("dry_frequency[{}]", i + 1),
            Variable::WetFrequency(i) => format!("wet_frequency[{}]", i + 1),
            Variable::AddedMass(i, j) => format!("added_mass[{},{}]", i + 1, j + 1),
        }
    }

    pub fn causality(self) -> Causality {
        match self {
            Variable::Force(_) => Causality::Input,
            Variable::P(_) | Variable::Pdot(_) | Variable::Pddot(_) => Causality::Output,
            Variable::Rho | Variable::Zeta(_) | Variable::PStart(_) | Variable::PdotStart(_) => {
                Causality::Parameter
            }
            Variable::DryFrequency(_) | Variable::WetFrequency(_) | Variable::AddedMass(..) => {
                Causality::CalculatedParameter
            }
        }
    }

    /// `variability`: inputs and outputs are continuous, parameters fixed (they take effect when
    /// the wet modes are computed during initialization).
    pub fn variability(self) -> &'static str {
        match self.causality() {
            Causality::Input | Causality::Output => "continuous",
            Causality::Parameter | Causality::CalculatedParameter => "fixed",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Variable::Force(_) => "N.m",
            Variable::P(_) | Variable::PStart(_) | Variable::Zeta(_) => "1",
            Variable::Pdot(_) | Variable::PdotStart(_) => "1/s",
            Variable::Pddot(_) => "1/s2",
            Variable::Rho => "kg/m3",
            Variable::DryFrequency(_) | Variable::WetFrequency(_) => "Hz",
            Variable::AddedMass(..) => "kg.m2",
        }
    }

    /// A one-line description; `mode_names` are the dry modes' names.
    pub fn description(self, mode_names: &[String]) -> String {
        let dry = |i: usize| {
            let name = mode_names.get(i).map(String::as_str).unwrap_or("");
            format!("dry mode {} ({name})", i + 1)
        };
        match self {
            Variable::Force(i) => format!("generalized force on {}", dry(i)),
            Variable::P(i) => format!("principal coordinate of {}", dry(i)),
            Variable::Pdot(i) => format!("rate of the principal coordinate of {}", dry(i)),
            Variable::Pddot(i) => format!("acceleration of the principal coordinate of {}", dry(i)),
            Variable::Rho => "fluid density".to_string(),
            Variable::Zeta(j) => {
                format!("damping ratio of wet mode {} (ascending frequency)", j + 1)
            }
            Variable::PStart(i) => format!("initial principal coordinate of {}", dry(i)),
            Variable::PdotStart(i) => {
                format!("initial rate of the principal coordinate of {}", dry(i))
            }
            Variable::DryFrequency(i) => format!("natural frequency of {} in vacuo", dry(i)),
            Variable::WetFrequency(j) => format!("natural frequency of wet mode {}", j + 1),
            Variable::AddedMass(i, j) => format!(
                "generalized added mass between dry modes {} and {} (infinite frequency)",
                i + 1,
                j + 1
            ),
        }
    }
}

//! The FMI 3.0 FMU's variables: the FMI 2.0 scalars ([`crate::fmi::variables::Variable`]) grouped
//! into one array variable each, plus the independent variable `time`.
//!
//! Value references are the positions in [`Variable::ALL`]: `time` 0, then `f`, `p`, `pdot`,
//! `pddot` (each `[M]`), `rho` (a scalar), `zeta`, `p_start`, `pdot_start`, `dry_frequency`,
//! `wet_frequency` (each `[M]`) and `added_mass[M,M]`. Arrays are serialized row-major (FMI 3.0
//! §2.2.6.1: the last index varies fastest), so element k of `added_mass` is A[k / M, k % M] and
//! element i of every other array belongs to dry mode i + 1 (wet mode i + 1 for `zeta` and
//! `wet_frequency`), as `f[i+1]` … of the FMI 2.0 FMU.

use crate::fmi::variables::{Causality, Variable as Scalar};

/// One variable of the FMI 3.0 FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variable {
    /// The independent variable, s.
    Time,
    Force,
    P,
    Pdot,
    Pddot,
    Rho,
    Zeta,
    PStart,
    PdotStart,
    DryFrequency,
    WetFrequency,
    AddedMass,
}

impl Variable {
    /// All variables in value-reference order.
    pub const ALL: [Variable; 12] = [
        Variable::Time,
        Variable::Force,
        Variable::P,
        Variable::Pdot,
        Variable::Pddot,
        Variable::Rho,
        Variable::Zeta,
        Variable::PStart,
        Variable::PdotStart,
        Variable::DryFrequency,
        Variable::WetFrequency,
        Variable::AddedMass,
    ];

    /// The variable with value reference `vr`, if there is one.
    pub fn from_value_reference(vr: u32) -> Option<Variable> {
        Variable::ALL.get(usize::try_from(vr).ok()?).copied()
    }

    pub fn value_reference(self) -> u32 {
        Variable::ALL
            .iter()
            .position(|&v| v == self)
            .and_then(|k| u32::try_from(k).ok())
            .expect("every variable is in ALL")
    }

    pub fn name(self) -> &'static str {
        match self {
            Variable::Time => "time",
            Variable::Force => "f",
            Variable::P => "p",
            Variable::Pdot => "pdot",
            Variable::Pddot => "pddot",
            Variable::Rho => "rho",
            Variable::Zeta => "zeta",
            Variable::PStart => "p_start",
            Variable::PdotStart => "pdot_start",
            Variable::DryFrequency => "dry_frequency",
            Variable::WetFrequency => "wet_frequency",
            Variable::AddedMass => "added_mass",
        }
    }

    /// The array dimensions for `m` modes: none for a scalar.
    pub fn dimensions(self, m: usize) -> Vec<usize> {
        match self {
            Variable::Time | Variable::Rho => vec![],
            Variable::AddedMass => vec![m, m],
            _ => vec![m],
        }
    }

    /// Number of serialized values for `m` modes (1 for a scalar).
    pub fn len(self, m: usize) -> usize {
        self.dimensions(m).iter().product()
    }

    /// The FMI 2.0 scalar that is element `k` (serialized, 0-based) of this variable; `None`
    /// for `time`, which FMI 2.0 has no variable for.
    pub fn element(self, k: usize, m: usize) -> Option<Scalar> {
        Some(match self {
            Variable::Time => return None,
            Variable::Force => Scalar::Force(k),
            Variable::P => Scalar::P(k),
            Variable::Pdot => Scalar::Pdot(k),
            Variable::Pddot => Scalar::Pddot(k),
            Variable::Rho => Scalar::Rho,
            Variable::Zeta => Scalar::Zeta(k),
            Variable::PStart => Scalar::PStart(k),
            Variable::PdotStart => Scalar::PdotStart(k),
            Variable::DryFrequency => Scalar::DryFrequency(k),
            Variable::WetFrequency => Scalar::WetFrequency(k),
            Variable::AddedMass => Scalar::AddedMass(k / m, k % m),
        })
    }

    /// `causality` in modelDescription.xml.
    pub fn causality(self) -> &'static str {
        self.element(0, 1)
            .map_or("independent", |s| s.causality().as_str())
    }

    /// The FMI 2.0 causality; `None` for `time`.
    pub fn scalar_causality(self) -> Option<Causality> {
        self.element(0, 1).map(Scalar::causality)
    }

    pub fn variability(self) -> &'static str {
        self.element(0, 1).map_or("continuous", Scalar::variability)
    }

    pub fn unit(self) -> &'static str {
        self.element(0, 1).map_or("s", Scalar::unit)
    }

    /// A one-line description; `mode_names` are the dry modes' names, in element order.
    pub fn description(self, mode_names: &[String]) -> String {
        let per_mode = |what: &str| {
            format!(
                "{what}, element i for dry mode i ({})",
                mode_names.join(", ")
            )
        };
        match self {
            Variable::Time => "simulation time".to_string(),
            Variable::Force => per_mode("generalized forces on the dry modes"),
            Variable::P => per_mode("principal coordinates"),
            Variable::Pdot => per_mode("rates of the principal coordinates"),
            Variable::Pddot => per_mode("accelerations of the principal coordinates"),
            Variable::Rho => "fluid density".to_string(),
            Variable::Zeta => "damping ratios of the wet modes (ascending frequency)".to_string(),
            Variable::PStart => per_mode("initial principal coordinates"),
            Variable::PdotStart => per_mode("initial rates of the principal coordinates"),
            Variable::DryFrequency => per_mode("natural frequencies of the dry modes in vacuo"),
            Variable::WetFrequency => "natural frequencies of the wet modes, ascending".to_string(),
            Variable::AddedMass => {
                "generalized added mass between the dry modes (infinite frequency), row-major"
                    .to_string()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::variables::Layout;

    /// Every FMI 2.0 scalar is exactly one element of one FMI 3.0 array, with the same
    /// causality, variability and unit.
    #[test]
    fn arrays_cover_the_fmi2_scalars_once() {
        let m = 3;
        let mut seen = Vec::new();
        for v in Variable::ALL {
            assert_eq!(Variable::from_value_reference(v.value_reference()), Some(v));
            for k in 0..v.len(m) {
                if let Some(s) = v.element(k, m) {
                    assert_eq!(s.causality().as_str(), v.causality());
                    assert_eq!(s.variability(), v.variability());
                    assert_eq!(s.unit(), v.unit());
                    seen.push(s);
                }
            }
        }
        let all: Vec<Scalar> = Layout::new(m).variables().collect();
        assert_eq!(seen.len(), all.len());
        for s in all {
            assert_eq!(seen.iter().filter(|&&x| x == s).count(), 1, "{s:?}");
        }
        assert_eq!(Variable::from_value_reference(12), None);
    }
}

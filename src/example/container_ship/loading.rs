//! The two loading conditions of the paper (Table 2) as mass items distributed along the hull.
//!
//! Each item is a mass spread uniformly over a length of the ship, with the height of its centre
//! of mass above the keel and the transverse and vertical radii of gyration of its cross-section
//! about that centre (k_y² = ∫y² dm / m, k_z² = ∫(z − z_c)² dm / m). These are what the beam
//! needs: the mass per length, the height of the mass centre (which couples horizontal bending
//! with torsion), the rotary inertias and the roll inertia.
//!
//! The weights are the paper's: lightweight 9 000 t (its split here — hull steel, machinery aft,
//! deckhouse aft, hatch covers and outfit — is ours), plus Table 2's load groups placed where a
//! feeder container ship carries them: cargo in the holds between the engine room and the fore
//! peak, ballast in double-bottom and wing tanks and in the peaks, heavy fuel in double-bottom
//! tanks forward of the engine room, diesel oil and fresh water aft.

/// A loading condition of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Condition {
    /// Full load: design draught 10 m, 31 593 t.
    FullLoad,
    /// Ballast: 20 783.5 t, even keel at the draught that floats it.
    Ballast,
}

impl Condition {
    /// Both conditions, full load first.
    pub const ALL: [Condition; 2] = [Condition::FullLoad, Condition::Ballast];

    /// The name used on the command line and in model names: "full-load" or "ballast".
    pub fn name(self) -> &'static str {
        match self {
            Condition::FullLoad => "full-load",
            Condition::Ballast => "ballast",
        }
    }

    /// The condition's mass items: the lightweight and the load groups of Table 2.
    pub fn items(self) -> Vec<MassItem> {
        let mut items = lightweight();
        items.extend(match self {
            Condition::FullLoad => full_load_deadweight(),
            Condition::Ballast => ballast_deadweight(),
        });
        items
    }

    /// The condition's total mass (displacement) in kg.
    pub fn total_mass(self) -> f64 {
        self.items().iter().map(|item| item.mass).sum()
    }
}

/// A mass spread uniformly over aft..forward (m from the AP).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassItem {
    /// What it is, e.g. "cargo, hold 3".
    pub name: &'static str,
    /// Mass in kg.
    pub mass: f64,
    /// Aft end in m from the AP.
    pub aft: f64,
    /// Forward end in m from the AP.
    pub forward: f64,
    /// Height of the centre of mass above the keel in m.
    pub centre_height: f64,
    /// Transverse radius of gyration k_y of the cross-section about the centreline in m.
    pub gyradius_y: f64,
    /// Vertical radius of gyration k_z of the cross-section about its centre of mass in m.
    pub gyradius_z: f64,
}

impl MassItem {
    /// Mass per length in kg/m.
    pub fn mass_per_length(&self) -> f64 {
        self.mass / (self.forward - self.aft)
    }

    /// The length of [a, b] (m from the AP) that the item covers, in m.
    pub fn overlap(&self, a: f64, b: f64) -> f64 {
        (b.min(self.forward) - a.max(self.aft)).max(0.0)
    }
}

const TONNE: f64 = 1000.0;

#[allow(clippy::too_many_arguments)]
const fn item(
    name: &'static str,
    tonnes: f64,
    aft: f64,
    forward: f64,
    centre_height: f64,
    gyradius_y: f64,
    gyradius_z: f64,
) -> MassItem {
    MassItem {
        name,
        mass: tonnes * TONNE,
        aft,
        forward,
        centre_height,
        gyradius_y,
        gyradius_z,
    }
}

/// Lightweight, 9 000 t. The hull steel is a shell: plating of bottom, sides and deck of a
/// 28 m × 16.1 m box has k_y = 10.6 m about the centreline and k_z = 7.0 m about mid-depth.
fn lightweight() -> Vec<MassItem> {
    vec![
        item("hull steel, aft body", 1_000.0, 0.0, 30.0, 9.0, 8.0, 6.0),
        item("hull steel, midbody", 4_700.0, 30.0, 150.0, 8.0, 10.6, 7.0),
        item("hull steel, fore body", 700.0, 150.0, 171.0, 9.0, 6.0, 6.0),
        item(
            "main engine and machinery",
            1_000.0,
            14.0,
            32.0,
            5.0,
            4.5,
            3.0,
        ),
        item("deckhouse", 450.0, 12.0, 28.0, 24.0, 7.0, 5.0),
        item(
            "hatch covers and outfit",
            1_150.0,
            32.0,
            160.0,
            16.5,
            9.0,
            1.5,
        ),
    ]
}

/// Full-load deadweight (Table 2, 22 593 t): containers in the holds and stacked on the hatch
/// covers, their centre 11.35 m above the keel (heavy boxes low in the holds, light ones on
/// deck), roll gyradii 8.1–10.5 m (boxes across the full 25 m hold width and over its depth:
/// B/√12 = 7.2 m across, ~6 m over the stack height).
fn full_load_deadweight() -> Vec<MassItem> {
    vec![
        item("cargo, aft holds", 5_000.0, 32.0, 70.0, 11.35, 9.45, 6.5),
        item(
            "cargo, midship holds",
            3_500.0,
            70.0,
            100.0,
            11.35,
            10.53,
            6.5,
        ),
        item(
            "cargo, forward holds",
            8_650.0,
            100.0,
            162.0,
            11.35,
            8.1,
            6.5,
        ),
        item(
            "ballast water, fore peak",
            900.0,
            160.0,
            171.0,
            6.0,
            3.0,
            3.0,
        ),
        item("ballast water, aft peak", 600.0, 0.0, 12.0, 8.0, 3.5, 3.0),
        item(
            "ballast water, forward double bottom",
            1_521.0,
            130.0,
            160.0,
            0.8,
            7.0,
            0.5,
        ),
        item("heavy fuel oil", 1_886.0, 32.0, 50.0, 2.5, 7.0, 1.2),
        item("marine diesel oil", 165.0, 20.0, 30.0, 9.0, 5.0, 2.0),
        item("fresh water", 206.0, 4.0, 14.0, 10.0, 4.0, 2.0),
        item("other weights", 165.0, 0.0, 171.0, 10.0, 8.0, 4.0),
    ]
}

/// Ballast deadweight (Table 2, 11 783.5 t): no cargo, 11 250 t of ballast water. Part of it is
/// held midship (double bottom and lower wing tanks, 60–115 m, centre 1.5 m above the keel), most
/// in the wing and hopper tanks alongside the first and last holds, filled up into the upper wing
/// tanks (centre 12.13 m; 32–48 m and 128–144 m, near 0.2 Lbp and 0.8 Lbp, where the
/// 1st torsion mode twists and the 2nd has its nodes) and in deep tanks at the ends of the
/// cargo space: this gives the ballast condition roll inertia where the 1-node torsion mode has
/// its amplitude, while keeping the longitudinal mass distribution that sets the vertical modes.
fn ballast_deadweight() -> Vec<MassItem> {
    vec![
        item(
            "ballast water, double bottom",
            2_020.0,
            60.0,
            115.0,
            0.8,
            8.0,
            0.5,
        ),
        item(
            "ballast water, midship lower wing tanks",
            1_531.0,
            65.0,
            110.0,
            1.5,
            13.0,
            4.0,
        ),
        item(
            "ballast water, aft wing and hopper tanks",
            3_212.0,
            32.0,
            48.0,
            12.13,
            12.8,
            3.0,
        ),
        item(
            "ballast water, forward wing and hopper tanks",
            1_757.0,
            128.0,
            144.0,
            12.13,
            12.8,
            3.0,
        ),
        item(
            "ballast water, aft deep tank",
            990.0,
            12.0,
            20.0,
            4.0,
            5.0,
            2.0,
        ),
        item(
            "ballast water, forward deep tank",
            990.0,
            150.0,
            160.0,
            4.0,
            5.0,
            2.0,
        ),
        item(
            "ballast water, fore peak",
            300.0,
            160.0,
            171.0,
            6.0,
            3.0,
            3.0,
        ),
        item("ballast water, aft peak", 450.0, 0.0, 12.0, 8.0, 3.5, 3.0),
        item("heavy fuel oil", 305.0, 32.0, 46.0, 2.5, 7.0, 1.2),
        item("marine diesel oil", 36.8, 20.0, 30.0, 9.0, 5.0, 2.0),
        item("fresh water", 26.7, 4.0, 14.0, 10.0, 4.0, 2.0),
        item("other weights", 165.0, 0.0, 171.0, 10.0, 8.0, 4.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_the_papers() {
        let lightweight: f64 = lightweight().iter().map(|i| i.mass).sum();
        assert!((lightweight - 9_000.0e3).abs() < 1e-6);
        assert!((Condition::FullLoad.total_mass() - 31_593.0e3).abs() < 1e-6);
        assert!((Condition::Ballast.total_mass() - 20_783.5e3).abs() < 1e-6);
    }
}

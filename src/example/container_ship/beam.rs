//! The free–free hull-girder beam: Timoshenko finite elements for vertical bending and for
//! horizontal bending coupled with torsion, and its dry modes from K x = λ M x.
//!
//! The beam runs along x from the AP to the FP. Two uncoupled families (the hull is symmetric
//! port/starboard):
//! - vertical: per node the deflection w (m, up) and the section rotation θ_v (rad, ≈ dw/dx) of
//!   the neutral axis at height ζ_NA above the keel. Strain energy ½∫EI_v θ_v'² + kGA_v
//!   (w' − θ_v)²; kinetic energy ½∫ μ ẇ² + J_v θ̇_v² with J_v = ∫(ζ − ζ_NA)² dm per length.
//! - lateral: per node the sway v (m, to port) of the shear centre, the section rotation φ_h
//!   (rad, ≈ dv/dx) of horizontal bending, the twist θ (rad, right-handed about +x) about the
//!   shear centre at height ζ_S and its rate θ' (rad/m). Strain energy ½∫EI_h φ_h'² + kGA_h
//!   (v' − φ_h)² + GJ θ'² + EI_w θ''² (St Venant and warping torsion of the open section; loads
//!   through the shear centre do not twist it, so stiffness does not couple v and θ). Kinetic
//!   energy from the section kinematics below: ½∫ μ (v̇ − e θ̇)² + (I_S − μ e²) θ̇² + J_h φ̇_h²,
//!   with e = ζ_G − ζ_S the height of the mass centre above the shear centre, I_S = ∫(y² +
//!   (ζ − ζ_S)²) dm the roll inertia about the shear centre and J_h = ∫y² dm per length. The mass
//!   centre above the shear centre couples horizontal bending and torsion through inertia.
//!
//! A point of the cross-section at (y, ζ) moves (see [`SectionMotion::displacement`])
//! u_x = −(ζ − ζ_NA) θ_v − y φ_h, u_y = v − (ζ − ζ_S) θ, u_z = w + y θ:
//! plane sections (warping of the section is left out of the displacements) that translate,
//! rotate about the neutral axes and twist about the shear centre. The kinetic energies above are
//! exactly ½∫ |u̇|² dm over the mass items with these kinematics.
//!
//! Discretization: equal two-node elements; w, θ_v, v, φ_h linear (shear terms integrated with
//! one Gauss point, which avoids shear locking), θ cubic Hermite in (θ, θ') so the warping
//! term is conforming; mass matrices consistent (3-point Gauss), each element's mass properties
//! the average of the mass items over it, its stiffnesses those at its midpoint.

use nalgebra::{DMatrix, DVector};

use super::GenerateError;
use super::hull::LENGTH;
use super::loading::MassItem;

/// Midship section properties of the hull girder and the heights of its axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Structure {
    /// Vertical bending stiffness EI_v in N·m².
    pub vertical_bending: f64,
    /// Vertical shear stiffness kGA_v in N.
    pub vertical_shear: f64,
    /// Horizontal bending stiffness EI_h in N·m².
    pub horizontal_bending: f64,
    /// Horizontal shear stiffness kGA_h in N.
    pub horizontal_shear: f64,
    /// St Venant torsional stiffness GJ in N·m².
    pub torsion: f64,
    /// Warping stiffness EI_w in N·m⁴.
    pub warping: f64,
    /// The St Venant stiffness of the closed torsion boxes outside the open holds (aft body with
    /// the engine room, fore body; see [`Structure::closed_fraction`]) over that of the open
    /// section, at the same fraction of the midship properties.
    pub closed_torsion_ratio: f64,
    /// The warping stiffness of the closed torsion boxes over that of the open section.
    pub closed_warping_ratio: f64,
    /// Where the aft torsion box ends and the open holds begin, m from the AP.
    pub holds_aft_end: f64,
    /// Where the open holds end and the fore torsion box begins, m from the AP.
    pub holds_fore_end: f64,
    /// Height ζ_NA of the horizontal neutral axis above the keel in m.
    pub neutral_axis_height: f64,
    /// Height ζ_S of the shear centre above the keel in m (negative: below the keel).
    pub shear_centre_height: f64,
}

/// Young's modulus of steel in Pa.
pub const YOUNGS_MODULUS: f64 = 2.06e11;
/// Shear modulus of steel in Pa.
pub const SHEAR_MODULUS: f64 = 0.79e11;

/// The hull girder of the container ship, one structure for both loading conditions, midship
/// values (see [`taper`] for the distribution along the length).
///
/// An open-deck container ship: the holds are open sections whose shear centre lies below the
/// keel (here 2.0 m), the aft body with the engine room and the fore body are closed torsion
/// boxes. The boxes have 2.38 times the St Venant stiffness of the open section and restrain its
/// warping: their effective warping stiffness is 20 times the open section's (the open holds'
/// warping is carried into the closed ends, which is where an open girder gets most of its
/// warping resistance). The closed regions reach 10 m into the first hold (to 42 m from the AP)
/// and start 17 m aft of the last hold's end (145 m), each with the 6 m [`CLOSED_TRANSITION`]:
/// effective positions, not the bulkheads themselves.
///
/// Tuned together with the tank positions of `loading` (least squares, then minimax of the log
/// frequency errors, Nelder–Mead, with the strain-energy character of the lateral modes as a
/// constraint) so that the first five flexible dry modes of both conditions are within 3 % of the
/// paper's Tables 3 and 4 and in the paper's order: 1st torsion lowest, then 2-node vertical
/// bending, a coupled horizontal bending & torsion mode, the 2nd torsion and 3-node vertical
/// bending. I_v = 118.0 m⁴ and I_h = 307.0 m⁴ are ordinary for a 28 m beam ship; the shear areas
/// (vertical 0.566 m², horizontal 0.877 m²) are low, effective values: they bring the ratios of
/// the higher to the lowest frequencies down to the paper's, which its FE model gets from more
/// than a beam's shear flexibility. The low St Venant constant J = 38.9 m⁴ and warping constant
/// I_w = 736.5 m⁶ of the open section put the 1-node torsion below horizontal bending; the shear
/// centre below the keel, far below the mass centres, couples the two through inertia. The shear
/// centre was free from 2 m to 16 m below the keel: the tuning drives it to the 2 m bound (3 m
/// below the keel gives at best 3.5 % worst error).
pub const HULL_GIRDER: Structure = Structure {
    vertical_bending: YOUNGS_MODULUS * 117.95,
    vertical_shear: SHEAR_MODULUS * 0.5656,
    horizontal_bending: YOUNGS_MODULUS * 307.0,
    horizontal_shear: SHEAR_MODULUS * 0.8773,
    torsion: SHEAR_MODULUS * 38.93,
    warping: YOUNGS_MODULUS * 736.5,
    closed_torsion_ratio: 2.384,
    closed_warping_ratio: 20.0,
    holds_aft_end: 42.0,
    holds_fore_end: 145.05,
    neutral_axis_height: 7.2,
    shear_centre_height: -2.0,
};

/// The fraction of the midship section properties at x: 1 over the cargo region, falling
/// linearly to the ends (piecewise linear in x/Lbp).
pub fn taper(x: f64) -> f64 {
    const POINTS: [(f64, f64); 6] = [
        (0.0, 0.3),
        (0.15, 0.75),
        (0.3, 1.0),
        (0.75, 1.0),
        (0.9, 0.7),
        (1.0, 0.3),
    ];
    let xi = (x / LENGTH).clamp(0.0, 1.0);
    for w in POINTS.windows(2) {
        let ((x0, f0), (x1, f1)) = (w[0], w[1]);
        if xi <= x1 {
            return f0 + (f1 - f0) * (xi - x0) / (x1 - x0);
        }
    }
    POINTS[POINTS.len() - 1].1
}

/// Length in m over which the section changes from closed to open at each end of the holds.
pub const CLOSED_TRANSITION: f64 = 6.0;

impl Structure {
    /// The fraction 0..1 of the section at x (m from the AP) that is closed: 1 in the torsion
    /// boxes (aft of [`Structure::holds_aft_end`] and forward of [`Structure::holds_fore_end`]),
    /// 0 in the open holds, linear over [`CLOSED_TRANSITION`] inside each end of the holds.
    pub fn closed_fraction(&self, x: f64) -> f64 {
        let aft = (self.holds_aft_end - x) / CLOSED_TRANSITION + 1.0;
        let fore = (x - self.holds_fore_end) / CLOSED_TRANSITION + 1.0;
        aft.clamp(0.0, 1.0).max(fore.clamp(0.0, 1.0))
    }
}

/// Which family of beam degrees of freedom a mode belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Vertical bending: (w, θ_v) per node.
    Vertical,
    /// Horizontal bending and torsion: (v, φ_h, θ, θ') per node.
    Lateral,
}

impl Family {
    /// Degrees of freedom per node.
    pub fn dofs_per_node(self) -> usize {
        match self {
            Family::Vertical => 2,
            Family::Lateral => 4,
        }
    }
}

/// Mass properties per length of one element, averaged over it.
#[derive(Clone, Copy, Debug, Default)]
struct ElementMass {
    /// μ in kg/m.
    mass: f64,
    /// ∫(ζ − ζ_S) dm per length = μ e, kg.
    shear_centre_moment: f64,
    /// J_v = ∫(ζ − ζ_NA)² dm per length, kg·m.
    vertical_rotary: f64,
    /// J_h = ∫y² dm per length, kg·m.
    horizontal_rotary: f64,
    /// I_S = ∫((ζ − ζ_S)² + y²) dm per length, kg·m.
    roll: f64,
}

/// The assembled beam: node positions, stiffness and mass matrices of both families.
#[derive(Clone, Debug)]
pub struct Beam {
    /// Node positions x in m from the AP.
    pub nodes: Vec<f64>,
    /// The structure it was built from.
    pub structure: Structure,
    vertical_stiffness: DMatrix<f64>,
    vertical_mass: DMatrix<f64>,
    lateral_stiffness: DMatrix<f64>,
    lateral_mass: DMatrix<f64>,
    /// The torsional part (GJ and EI_w) of `lateral_stiffness`, kept to name the modes.
    lateral_torsion_stiffness: DMatrix<f64>,
}

/// A dry mode of the beam, its degrees of freedom scaled to the requested generalized mass.
#[derive(Clone, Debug)]
pub struct BeamMode {
    /// Name from its character, e.g. "2-node vertical bending" or "1st torsion".
    pub name: String,
    pub family: Family,
    /// Natural frequency in Hz.
    pub frequency_hz: f64,
    /// Generalized mass xᵀ M x in kg·m² (displacements in m per unit of the dimensionless
    /// principal coordinate p).
    pub generalized_mass: f64,
    /// The degrees of freedom of its family, node by node.
    pub dofs: DVector<f64>,
}

/// The motion of one cross-section in a mode (per unit principal coordinate).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SectionMotion {
    /// Vertical deflection w of the neutral axis in m.
    pub heave: f64,
    /// Rotation θ_v of the section in vertical bending in rad (≈ dw/dx).
    pub vertical_rotation: f64,
    /// Sway v of the shear centre in m.
    pub sway: f64,
    /// Rotation φ_h of the section in horizontal bending in rad (≈ dv/dx).
    pub horizontal_rotation: f64,
    /// Twist θ about the shear centre in rad, right-handed about +x.
    pub twist: f64,
}

impl SectionMotion {
    /// The displacement [u_x, u_y, u_z] in m of the section point at y (m, to port) and height ζ
    /// (m above the keel) of a beam with the given axes.
    pub fn displacement(&self, structure: &Structure, y: f64, zeta: f64) -> [f64; 3] {
        let above_na = zeta - structure.neutral_axis_height;
        let above_sc = zeta - structure.shear_centre_height;
        [
            -above_na * self.vertical_rotation - y * self.horizontal_rotation,
            self.sway - above_sc * self.twist,
            self.heave + y * self.twist,
        ]
    }
}

/// Gauss–Legendre points on [0, 1] and weights (3 points, exact to degree 5).
const GAUSS3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// Cubic Hermite shape functions on an element of length l at ξ ∈ [0, 1], for (θ₁, θ'₁, θ₂, θ'₂):
/// values, first and second derivatives with respect to x.
fn hermite(xi: f64, l: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ];
    let d = [
        (-6.0 * xi + 6.0 * x2) / l,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / l,
        3.0 * x2 - 2.0 * xi,
    ];
    let dd = [
        (-6.0 + 12.0 * xi) / (l * l),
        (-4.0 + 6.0 * xi) / l,
        (6.0 - 12.0 * xi) / (l * l),
        (6.0 * xi - 2.0) / l,
    ];
    (n, d, dd)
}

impl Beam {
    /// Builds the beam of `elements` equal elements over Lbp carrying the mass items.
    pub fn new(structure: Structure, items: &[MassItem], elements: usize) -> Beam {
        let nodes: Vec<f64> = (0..=elements)
            .map(|i| LENGTH * i as f64 / elements as f64)
            .collect();
        let nv = 2 * nodes.len();
        let nl = 4 * nodes.len();
        let mut beam = Beam {
            nodes,
            structure,
            vertical_stiffness: DMatrix::zeros(nv, nv),
            vertical_mass: DMatrix::zeros(nv, nv),
            lateral_stiffness: DMatrix::zeros(nl, nl),
            lateral_mass: DMatrix::zeros(nl, nl),
            lateral_torsion_stiffness: DMatrix::zeros(nl, nl),
        };
        for e in 0..elements {
            let (a, b) = (beam.nodes[e], beam.nodes[e + 1]);
            let mass = element_mass(&structure, items, a, b);
            let x = 0.5 * (a + b);
            let stiffness = taper(x);
            let closed = structure.closed_fraction(x);
            let torsion = 1.0 + (structure.closed_torsion_ratio - 1.0) * closed;
            let warping = 1.0 + (structure.closed_warping_ratio - 1.0) * closed;
            beam.add_vertical_element(e, b - a, &mass, stiffness);
            beam.add_lateral_element(e, b - a, &mass, stiffness, [torsion, warping]);
        }
        beam
    }

    fn add_vertical_element(&mut self, e: usize, l: f64, mass: &ElementMass, taper: f64) {
        let s = &self.structure;
        let (ei, kga) = (s.vertical_bending * taper, s.vertical_shear * taper);
        // Local dofs: w1, θ1, w2, θ2.
        let mut k = [[0.0; 4]; 4];
        let mut m = [[0.0; 4]; 4];
        // Bending ∫EI θ'²: θ' = (θ2 − θ1)/l.
        let bend = [0.0, -1.0 / l, 0.0, 1.0 / l];
        // Shear at the midpoint: w' − θ = (w2 − w1)/l − (θ1 + θ2)/2.
        let shear = [-1.0 / l, -0.5, 1.0 / l, -0.5];
        for i in 0..4 {
            for j in 0..4 {
                k[i][j] = l * (ei * bend[i] * bend[j] + kga * shear[i] * shear[j]);
            }
        }
        for &(xi, w) in &GAUSS3 {
            let n = [1.0 - xi, xi];
            for p in 0..2 {
                for q in 0..2 {
                    let nn = w * l * n[p] * n[q];
                    m[2 * p][2 * q] += mass.mass * nn;
                    m[2 * p + 1][2 * q + 1] += mass.vertical_rotary * nn;
                }
            }
        }
        scatter(&mut self.vertical_stiffness, &k, 2 * e);
        scatter(&mut self.vertical_mass, &m, 2 * e);
    }

    fn add_lateral_element(
        &mut self,
        e: usize,
        l: f64,
        mass: &ElementMass,
        taper: f64,
        closed: [f64; 2],
    ) {
        let s = &self.structure;
        let (ei, kga) = (s.horizontal_bending * taper, s.horizontal_shear * taper);
        let (gj, eiw) = (s.torsion * taper * closed[0], s.warping * taper * closed[1]);
        // Local dofs: v1, φ1, θ1, θ'1, v2, φ2, θ2, θ'2.
        let mut k = [[0.0; 8]; 8];
        let mut m = [[0.0; 8]; 8];
        let mut torsion = [[0.0; 8]; 8];
        let mut bend = [0.0; 8];
        bend[1] = -1.0 / l;
        bend[5] = 1.0 / l;
        let mut shear = [0.0; 8];
        shear[0] = -1.0 / l;
        shear[4] = 1.0 / l;
        shear[1] = -0.5;
        shear[5] = -0.5;
        for i in 0..8 {
            for j in 0..8 {
                k[i][j] = l * (ei * bend[i] * bend[j] + kga * shear[i] * shear[j]);
            }
        }
        let twist_dofs = [2, 3, 6, 7];
        for &(xi, w) in &GAUSS3 {
            let lin = [1.0 - xi, xi];
            let (h, dh, ddh) = hermite(xi, l);
            // Value vectors of v, φ and θ over the 8 local dofs.
            let mut v = [0.0; 8];
            let mut phi = [0.0; 8];
            let mut theta = [0.0; 8];
            let mut dtheta = [0.0; 8];
            let mut ddtheta = [0.0; 8];
            v[0] = lin[0];
            v[4] = lin[1];
            phi[1] = lin[0];
            phi[5] = lin[1];
            for (c, &d) in twist_dofs.iter().enumerate() {
                theta[d] = h[c];
                dtheta[d] = dh[c];
                ddtheta[d] = ddh[c];
            }
            for i in 0..8 {
                for j in 0..8 {
                    let twist =
                        w * l * (gj * dtheta[i] * dtheta[j] + eiw * ddtheta[i] * ddtheta[j]);
                    torsion[i][j] += twist;
                    k[i][j] += twist;
                    m[i][j] += w
                        * l
                        * (mass.mass * v[i] * v[j]
                            - mass.shear_centre_moment * (v[i] * theta[j] + theta[i] * v[j])
                            + mass.roll * theta[i] * theta[j]
                            + mass.horizontal_rotary * phi[i] * phi[j]);
                }
            }
        }
        scatter(&mut self.lateral_stiffness, &k, 4 * e);
        scatter(&mut self.lateral_mass, &m, 4 * e);
        scatter(&mut self.lateral_torsion_stiffness, &torsion, 4 * e);
    }

    /// The mass matrix of a family (kg, kg·m, kg·m² blocks for its translations and rotations).
    pub fn mass_matrix(&self, family: Family) -> &DMatrix<f64> {
        match family {
            Family::Vertical => &self.vertical_mass,
            Family::Lateral => &self.lateral_mass,
        }
    }

    /// The stiffness matrix of a family.
    pub fn stiffness_matrix(&self, family: Family) -> &DMatrix<f64> {
        match family {
            Family::Vertical => &self.vertical_stiffness,
            Family::Lateral => &self.lateral_stiffness,
        }
    }

    /// The total mass of the beam in kg (translational mass of the vertical family).
    pub fn total_mass(&self) -> f64 {
        let n = self.nodes.len();
        let mut total = 0.0;
        for i in 0..n {
            for j in 0..n {
                total += self.vertical_mass[(2 * i, 2 * j)];
            }
        }
        total
    }

    /// The flexible modes of one family: the solutions of K x = λ M x above `rigid_limit_hz`, in
    /// ascending frequency, each scaled so that xᵀ M x = `generalized_mass` (kg·m²) and its sign
    /// so that the largest translation or twist-times-half-breadth is positive; unnamed. Also
    /// returns the number of rigid-body modes found below the limit.
    pub fn family_modes(
        &self,
        family: Family,
        generalized_mass: f64,
        rigid_limit_hz: f64,
    ) -> Result<(Vec<BeamMode>, usize), GenerateError> {
        let pairs = generalized_eigen(self.stiffness_matrix(family), self.mass_matrix(family))?;
        let per_node = family.dofs_per_node();
        let mut modes = Vec::new();
        let mut rigid = 0;
        for (lambda, x) in pairs {
            let frequency_hz = frequency(lambda);
            if frequency_hz < rigid_limit_hz {
                rigid += 1;
                continue;
            }
            let mut x = x * generalized_mass.sqrt();
            let mut largest = 0.0_f64;
            for node in 0..self.nodes.len() {
                let candidates: &[f64] = match family {
                    Family::Vertical => &[x[per_node * node]],
                    Family::Lateral => &[
                        x[per_node * node],
                        x[per_node * node + 2] * 0.5 * super::hull::BREADTH,
                    ],
                };
                for &value in candidates {
                    if value.abs() > largest.abs() {
                        largest = value;
                    }
                }
            }
            if largest < 0.0 {
                x = -x;
            }
            modes.push(BeamMode {
                name: String::new(),
                family,
                frequency_hz,
                generalized_mass,
                dofs: x,
            });
        }
        Ok((modes, rigid))
    }

    /// The first `count` flexible modes of both families together in ascending frequency, named
    /// from their character, scaled to `generalized_mass` (kg·m²). Fails unless exactly the
    /// rigid-body modes of a free–free ship are found (heave and pitch; sway, yaw and roll).
    pub fn modes(
        &self,
        count: usize,
        generalized_mass: f64,
    ) -> Result<Vec<BeamMode>, GenerateError> {
        let (vertical, rigid_v) =
            self.family_modes(Family::Vertical, generalized_mass, RIGID_LIMIT_HZ)?;
        let (lateral, rigid_l) =
            self.family_modes(Family::Lateral, generalized_mass, RIGID_LIMIT_HZ)?;
        if rigid_v != 2 || rigid_l != 3 {
            return Err(GenerateError::RigidModes {
                vertical: rigid_v,
                lateral: rigid_l,
            });
        }
        let mut modes: Vec<BeamMode> = vertical.into_iter().chain(lateral).collect();
        modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        modes.truncate(count);
        if modes.len() < count {
            return Err(GenerateError::TooFewModes { found: modes.len() });
        }
        self.name_modes(&mut modes);
        Ok(modes)
    }

    /// Names: a vertical mode by the nodes of w ("2-node vertical bending"); a lateral mode by
    /// where its strain energy is (stiffness does not couple sway and twist about the shear
    /// centre): more than 60 % torsional (St Venant and warping) makes it the "n-th torsion" in order of
    /// frequency, else the n-th such mode is the "(n+1)-node horizontal bending & torsion".
    /// A repeated name gets a " (2)", " (3)", ... suffix.
    fn name_modes(&self, modes: &mut [BeamMode]) {
        let (mut torsion, mut bending) = (0, 0);
        for mode in modes.iter_mut() {
            mode.name = match mode.family {
                Family::Vertical => {
                    let w: Vec<f64> = (0..self.nodes.len()).map(|i| mode.dofs[2 * i]).collect();
                    format!("{}-node vertical bending", sign_changes(&w))
                }
                Family::Lateral if self.torsion_share(mode) > TORSION_SHARE => {
                    torsion += 1;
                    format!("{} torsion", ordinal(torsion))
                }
                Family::Lateral => {
                    bending += 1;
                    format!("{}-node horizontal bending & torsion", bending + 1)
                }
            };
        }
        let mut used: Vec<String> = Vec::new();
        for mode in modes.iter_mut() {
            let base = mode.name.clone();
            let mut name = base.clone();
            let mut k = 2;
            while used.contains(&name) {
                name = format!("{base} ({k})");
                k += 1;
            }
            used.push(name.clone());
            mode.name = name;
        }
    }

    /// The fraction of a lateral mode's strain energy in torsion (St Venant and warping), 0..1;
    /// 0 for a vertical mode.
    pub fn torsion_share(&self, mode: &BeamMode) -> f64 {
        match mode.family {
            Family::Vertical => 0.0,
            Family::Lateral => {
                let x = &mode.dofs;
                x.dot(&(&self.lateral_torsion_stiffness * x))
                    / x.dot(&(&self.lateral_stiffness * x))
            }
        }
    }

    /// The section motion of a mode at x (m from the AP), interpolated as in the elements.
    pub fn section_motion(&self, mode: &BeamMode, x: f64) -> SectionMotion {
        let elements = self.nodes.len() - 1;
        let l = LENGTH / elements as f64;
        let e = ((x / l).floor() as usize).min(elements - 1);
        let xi = ((x - self.nodes[e]) / l).clamp(0.0, 1.0);
        let d = &mode.dofs;
        let lin = |a: f64, b: f64| a + xi * (b - a);
        match mode.family {
            Family::Vertical => SectionMotion {
                heave: lin(d[2 * e], d[2 * e + 2]),
                vertical_rotation: lin(d[2 * e + 1], d[2 * e + 3]),
                ..SectionMotion::default()
            },
            Family::Lateral => {
                let (h, _, _) = hermite(xi, l);
                let (a, b) = (4 * e, 4 * e + 4);
                SectionMotion {
                    sway: lin(d[a], d[b]),
                    horizontal_rotation: lin(d[a + 1], d[b + 1]),
                    twist: h[0] * d[a + 2] + h[1] * d[a + 3] + h[2] * d[b + 2] + h[3] * d[b + 3],
                    ..SectionMotion::default()
                }
            }
        }
    }
}

/// A lateral mode with more than this fraction of its strain energy in torsion is a torsion mode.
const TORSION_SHARE: f64 = 0.6;

/// Modes below this frequency in Hz are rigid-body modes.
const RIGID_LIMIT_HZ: f64 = 0.05;

/// The frequency in Hz of the eigenvalue λ = ω² (0 for λ ≤ 0).
fn frequency(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

/// The solutions (λ, x) of K x = λ M x in ascending λ, each with xᵀ M x = 1: with the Cholesky
/// factor M = L Lᵀ, the symmetric eigenproblem (L⁻¹ K L⁻ᵀ) u = λ u and x = L⁻ᵀ u.
fn generalized_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<Vec<(f64, DVector<f64>)>, GenerateError> {
    let l = m.clone().cholesky().ok_or(GenerateError::BeamMass)?.l();
    let linv_k = l.solve_lower_triangular(k).ok_or(GenerateError::BeamMass)?;
    let c = l
        .solve_lower_triangular(&linv_k.transpose())
        .ok_or(GenerateError::BeamMass)?;
    let eigen = (0.5 * (&c + c.transpose())).symmetric_eigen();
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let lt = l.transpose();
    order
        .into_iter()
        .map(|i| {
            let x = lt
                .solve_upper_triangular(&eigen.eigenvectors.column(i).into_owned())
                .ok_or(GenerateError::BeamMass)?;
            Ok((eigen.eigenvalues[i], x))
        })
        .collect()
}

/// The number of sign changes along a sequence, ignoring entries below 1e-6 of its largest.
fn sign_changes(values: &[f64]) -> usize {
    let scale = values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let significant: Vec<f64> = values
        .iter()
        .copied()
        .filter(|v| v.abs() > 1e-6 * scale)
        .collect();
    significant.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
}

/// "1st", "2nd", "3rd", "4th", ...
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, r) if r != 11 => "st",
        (2, r) if r != 12 => "nd",
        (3, r) if r != 13 => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// Adds a dense element matrix into the global matrix at the diagonal offset.
fn scatter<const N: usize>(global: &mut DMatrix<f64>, local: &[[f64; N]; N], offset: usize) {
    for i in 0..N {
        for j in 0..N {
            global[(offset + i, offset + j)] += local[i][j];
        }
    }
}

/// The mass properties per length of the element [a, b], averaged over it.
fn element_mass(structure: &Structure, items: &[MassItem], a: f64, b: f64) -> ElementMass {
    let mut sum = ElementMass::default();
    for item in items {
        let m = item.mass_per_length() * item.overlap(a, b);
        if m == 0.0 {
            continue;
        }
        let above_sc = item.centre_height - structure.shear_centre_height;
        let above_na = item.centre_height - structure.neutral_axis_height;
        let (ky2, kz2) = (item.gyradius_y.powi(2), item.gyradius_z.powi(2));
        sum.mass += m;
        sum.shear_centre_moment += m * above_sc;
        sum.vertical_rotary += m * (above_na * above_na + kz2);
        sum.horizontal_rotary += m * ky2;
        sum.roll += m * (above_sc * above_sc + kz2 + ky2);
    }
    let l = b - a;
    ElementMass {
        mass: sum.mass / l,
        shear_centre_moment: sum.shear_centre_moment / l,
        vertical_rotary: sum.vertical_rotary / l,
        horizontal_rotary: sum.horizontal_rotary / l,
        roll: sum.roll / l,
    }
}

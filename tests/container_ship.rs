//! The bundled container ship: hydrostatics, mesh, beam modes and their mapping to the mesh,
//! checked against the paper's numbers and against the beam's own mass and kinematics.

use nalgebra::DMatrix;

use wetmodes::example::container_ship::beam::{Family, HULL_GIRDER};
use wetmodes::example::container_ship::dry_modes::GENERALIZED_MASS;
use wetmodes::example::container_ship::{
    self, Condition, MeshDensity, draught, generate, hull, hydrostatics, paper,
};
use wetmodes::wet;

/// Displacement = weight within 0.5 %, both by sections and by the panel mesh (divergence
/// theorem). The section integral is exact to quadrature error (< 1e-8); the mesh, whose flat
/// panels cut inside the curved hull, converges from below with the panel count. Measured mesh
/// displacement vs weight: full load −0.167 % (coarse, 1 664 panels), −0.061 % (medium),
/// −0.010 % (paper, 10 880); ballast −0.472 % (coarse, 1 024), −0.177 % (medium), −0.064 %
/// (paper, 6 720). The coarse ballast mesh is too close to the limit to test; medium is tested.
#[test]
fn displacement_equals_weight() {
    for condition in Condition::ALL {
        let t = draught(condition).unwrap();
        let weight = condition.total_mass();
        let by_sections = hydrostatics::displacement(t);
        assert!(
            (by_sections / weight - 1.0).abs() < 5e-3,
            "{condition:?}: sections {by_sections} kg vs weight {weight} kg"
        );
        let mesh =
            container_ship::mesh::wetted_surface(t, MeshDensity::Medium.resolution(condition));
        let by_mesh = hydrostatics::SEAWATER_DENSITY * hydrostatics::mesh_volume(&mesh);
        assert!(
            (by_mesh / weight - 1.0).abs() < 5e-3,
            "{condition:?}: mesh {by_mesh} kg vs weight {weight} kg"
        );
    }
    // The full-load condition floats at the design draught; the ballast one is found.
    assert_eq!(draught(Condition::FullLoad).unwrap(), hull::DESIGN_DRAUGHT);
    let ballast = draught(Condition::Ballast).unwrap();
    assert!((6.0..8.0).contains(&ballast), "ballast draught {ballast}");
}

/// The Table 1 block coefficient: Cb = ∇/(L B T) ≈ 0.64 at the design draught.
#[test]
fn block_coefficient_is_a_container_ships() {
    let cb = hydrostatics::displaced_volume(10.0) / (171.0 * 28.0 * 10.0);
    assert!((cb - 0.6437).abs() < 0.003, "Cb {cb}");
}

/// The five dry frequencies within 3 % of the paper's Tables 3 and 4, both conditions. Beam
/// convergence (30 / 60 / 120 elements), full load: 1.1460 / 1.1481 / 1.1476 (1st torsion),
/// 1.3268 / 1.3285 / 1.3285 (2-node vertical), 1.4747 / 1.4791 / 1.4786 (bending & torsion),
/// 2.5850 / 2.5851 / 2.5849 (2nd torsion), 2.7213 / 2.7170 / 2.7151 Hz (3-node vertical);
/// ballast: 1.3244 / 1.3286 / 1.3276, 1.6075 / 1.6060 / 1.6060, 1.9758 / 1.9777 / 1.9776,
/// 3.3783 / 3.3878 / 3.3830, 3.4376 / 3.4217 / 3.4187 Hz. The 60 elements used are within
/// 0.15 % of converged; the largest deviations from the paper are +2.6 % (full-load 1st
/// torsion) and −2.4 % (full-load bending & torsion), the rest within ±1.6 %.
#[test]
fn dry_frequencies_match_the_paper() {
    for condition in Condition::ALL {
        let model = generate(condition, MeshDensity::Coarse).unwrap();
        for row in paper::modes(condition) {
            let r = paper::matched_dry_mode(&model, &row).unwrap();
            let ours = model.modes[r].frequency_hz;
            let deviation = ours / row.in_vacuo_fem_hz - 1.0;
            assert!(
                deviation.abs() < 0.03,
                "{condition:?} {}: ours {ours} Hz ({}) vs paper {} Hz",
                row.label,
                model.modes[r].name,
                row.in_vacuo_fem_hz
            );
        }
    }
}

/// The beam's modes are orthogonal in its mass matrix and have the generalized mass written
/// into the model, 1 t·m². (Within a family the eigenvectors of the Cholesky-transformed
/// symmetric problem are orthogonal to rounding, ~1e-12 relative; vertical and lateral modes are
/// orthogonal by construction.)
#[test]
fn beam_modes_are_mass_orthogonal() {
    for condition in Condition::ALL {
        let beam = container_ship::beam(condition);
        let modes = beam.modes(12, GENERALIZED_MASS).unwrap();
        for family in [Family::Vertical, Family::Lateral] {
            let m = beam.mass_matrix(family);
            let of_family: Vec<_> = modes.iter().filter(|x| x.family == family).collect();
            assert!(of_family.len() >= 2);
            for (i, a) in of_family.iter().enumerate() {
                for (j, b) in of_family.iter().enumerate() {
                    let product = a.dofs.dot(&(m * &b.dofs));
                    let expected = if i == j { GENERALIZED_MASS } else { 0.0 };
                    assert!(
                        (product - expected).abs() < 1e-8 * GENERALIZED_MASS,
                        "{condition:?} {} · {}: {product}",
                        a.name,
                        b.name
                    );
                }
            }
        }
    }
}

/// The generalized masses written into the model are the modal masses of the written shapes:
/// computed here independently of the beam's matrices, as ∫|u|² dm over the mass items with the
/// 3-D kinematics of the shapes (u is linear over a section, so each item contributes
/// m (|u(0, ζ_c)|² + k_y²|∂u/∂y|² + k_z²|∂u/∂z|²) per length), by 2 000-point midpoint
/// quadrature along the length. The beam averages the mass items over each of its 60 elements,
/// which makes the two differ: measured −0.24 % … +0.11 % over the 12 modes of both conditions
/// (largest for the 6- and 7-node modes); 0.5 % is tested.
#[test]
fn generalized_masses_are_the_modal_masses_of_the_shapes() {
    for condition in Condition::ALL {
        let model = generate(condition, MeshDensity::Coarse).unwrap();
        let beam = container_ship::beam(condition);
        let modes = beam.modes(12, GENERALIZED_MASS).unwrap();
        let items = condition.items();
        for (dry, mode) in model.modes.iter().zip(&modes) {
            assert_eq!(dry.name, mode.name);
            assert_eq!(dry.generalized_mass, GENERALIZED_MASS);
            let n = 2000;
            let dx = hull::LENGTH / n as f64;
            let mut kinetic = 0.0;
            for k in 0..n {
                let x = (k as f64 + 0.5) * dx;
                let motion = beam.section_motion(mode, x);
                for item in &items {
                    let covered = item.overlap(x - 0.5 * dx, x + 0.5 * dx);
                    if covered == 0.0 {
                        continue;
                    }
                    let zc = item.centre_height;
                    let u0 = motion.displacement(&HULL_GIRDER, 0.0, zc);
                    let uy = motion.displacement(&HULL_GIRDER, 1.0, zc);
                    let uz = motion.displacement(&HULL_GIRDER, 0.0, zc + 1.0);
                    let mut sum = 0.0;
                    for c in 0..3 {
                        sum += u0[c].powi(2)
                            + item.gyradius_y.powi(2) * (uy[c] - u0[c]).powi(2)
                            + item.gyradius_z.powi(2) * (uz[c] - u0[c]).powi(2);
                    }
                    kinetic += item.mass_per_length() * covered * sum;
                }
            }
            assert!(
                (kinetic / dry.generalized_mass - 1.0).abs() < 5e-3,
                "{condition:?} {}: ∫|u|² dm = {kinetic} vs a_r = {}",
                dry.name,
                dry.generalized_mass
            );
        }
    }
}

/// The nodal displacements are the beam's: at the stem and the sternpost (mesh stations that are
/// beam nodes) they are the node's degrees of freedom, and at every station the sections move as
/// rigid plane sections: the twist read from port and starboard vertical displacements equals
/// the beam's interpolated twist.
#[test]
fn nodal_displacements_follow_the_beam_kinematics() {
    let condition = Condition::FullLoad;
    let t = draught(condition).unwrap();
    let model = generate(condition, MeshDensity::Coarse).unwrap();
    let beam = container_ship::beam(condition);
    let modes = beam.modes(12, GENERALIZED_MASS).unwrap();
    let s = &HULL_GIRDER;
    let last = beam.nodes.len() - 1;
    for (dry, mode) in model.modes.iter().zip(&modes) {
        let scale = dry
            .shape
            .iter()
            .flat_map(|u| u.iter())
            .fold(0.0_f64, |a, v| a.max(v.abs()));
        for (node, &[x, y, z]) in model.mesh.nodes.iter().enumerate() {
            let u = dry.shape[node];
            let zeta = z + t;
            let beam_node = if x == 0.0 {
                Some(0)
            } else if x == hull::LENGTH {
                Some(last)
            } else {
                None
            };
            if let Some(b) = beam_node {
                assert_eq!(y, 0.0);
                let d = &mode.dofs;
                let expected = match mode.family {
                    Family::Vertical => [
                        -(zeta - s.neutral_axis_height) * d[2 * b + 1],
                        0.0,
                        d[2 * b],
                    ],
                    Family::Lateral => [
                        0.0,
                        d[4 * b] - (zeta - s.shear_centre_height) * d[4 * b + 2],
                        0.0,
                    ],
                };
                for c in 0..3 {
                    assert!(
                        (u[c] - expected[c]).abs() < 1e-12 * scale,
                        "{} node {node} at the {}: {u:?} vs {expected:?}",
                        dry.name,
                        if b == 0 { "sternpost" } else { "stem" }
                    );
                }
            }
        }
        // Plane sections: the mirror pairs give the twist and the horizontal rotation.
        for (node, &[x, y, z]) in model.mesh.nodes.iter().enumerate() {
            if y <= 0.0 {
                continue;
            }
            let mirror = model
                .mesh
                .nodes
                .iter()
                .position(|&p| p == [x, -y, z])
                .expect("every port node has a starboard mirror");
            let (port, starboard) = (dry.shape[node], dry.shape[mirror]);
            let motion = beam.section_motion(mode, x);
            let twist = (port[2] - starboard[2]) / (2.0 * y);
            let rotation = -(port[0] - starboard[0]) / (2.0 * y);
            let tolerance = 1e-9 * scale / y.max(1.0);
            assert!(
                (twist - motion.twist).abs() < tolerance,
                "{}: twist",
                dry.name
            );
            assert!(
                (rotation - motion.horizontal_rotation).abs() < tolerance,
                "{}: horizontal rotation",
                dry.name
            );
            // Symmetric (vertical) or antisymmetric (lateral) about the centreline, exactly.
            let sign = match mode.family {
                Family::Vertical => [1.0, -1.0, 1.0],
                Family::Lateral => [-1.0, 1.0, -1.0],
            };
            for c in 0..3 {
                assert_eq!(
                    port[c],
                    sign[c] * starboard[c],
                    "{}: mirror symmetry",
                    dry.name
                );
            }
        }
    }
}

/// The generated model passes the model validation (generate calls Model::new) at every mesh
/// density and is the same bytes every time; the beam carries the condition's whole weight.
#[test]
fn generation_is_valid_and_deterministic() {
    for condition in Condition::ALL {
        for density in MeshDensity::ALL {
            let model = generate(condition, density).unwrap();
            assert_eq!(model.mode_count(), 12);
            assert_eq!(model.fluid.free_surface_z, Some(0.0));
        }
        let a = generate(condition, MeshDensity::Coarse).unwrap().to_json();
        let b = generate(condition, MeshDensity::Coarse).unwrap().to_json();
        assert_eq!(a, b);
        // Read back, the model is bit for bit the one written (serde_json's float_roundtrip).
        let read = wetmodes::model::Model::from_json(&a, "round trip").unwrap();
        assert_eq!(read.to_json(), a);
        let beam_mass = container_ship::beam(condition).total_mass();
        assert!((beam_mass / condition.total_mass() - 1.0).abs() < 1e-12);
    }
}

/// The bundled models' bytes do not depend on the cores of the machine: the beam's eigensolver
/// runs sequentially, whatever rayon pool the generator is called in (before, faer's global
/// parallelism took the pool's threads and the round-off of the mode shapes changed with them,
/// and with it every FMU guid).
#[test]
fn generation_does_not_depend_on_the_number_of_threads() {
    let in_pool = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                container_ship::generate_floating(Condition::Ballast, MeshDensity::Coarse)
                    .unwrap()
                    .to_json()
            })
    };
    let one = in_pool(1);
    assert!(one == in_pool(2) && one == in_pool(3));
}

/// The paper-size meshes: panel counts within 5 % of the paper's, port/starboard symmetric with
/// exactly negated y and shared centreline nodes, no duplicate nodes, waterline exactly z = 0,
/// nothing above it, and every panel's normal (n2 − n1) × (n4 − n1) pointing away from the
/// hull's centre plane or down (out of the hull into the water).
#[test]
fn paper_meshes_are_symmetric_and_the_papers_size() {
    for condition in Condition::ALL {
        let t = draught(condition).unwrap();
        let mesh =
            container_ship::mesh::wetted_surface(t, MeshDensity::Paper.resolution(condition));
        let target = paper::panel_count(condition) as f64;
        let count = mesh.panels.len() as f64;
        assert!(
            (count / target - 1.0).abs() < 0.05,
            "{condition:?}: {count} panels"
        );
        let mut sorted: Vec<[u64; 3]> = mesh
            .nodes
            .iter()
            .map(|p| p.map(|c| (c + 0.0).to_bits()))
            .collect();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), mesh.nodes.len(), "duplicate nodes");
        for &[x, y, z] in &mesh.nodes {
            assert!(z <= 0.0);
            if y != 0.0 {
                let mirror = [x, -y, z].map(|c| (c + 0.0).to_bits());
                assert!(
                    sorted.binary_search(&mirror).is_ok(),
                    "no mirror of {x} {y} {z}"
                );
            }
        }
        let waterline = mesh.nodes.iter().filter(|p| p[2] == 0.0).count();
        let stations = MeshDensity::Paper.resolution(condition).stations;
        assert_eq!(waterline, 2 * (stations + 1) - 2, "waterline nodes");
        for (i, panel) in mesh.panels.iter().enumerate() {
            let p = panel.map(|n| mesh.nodes[n]);
            let a = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
            let b = [p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2]];
            let normal = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            let centroid_y = p.iter().map(|q| q[1]).sum::<f64>() / 4.0;
            let outward = normal[1] * centroid_y.signum() - normal[2];
            assert!(outward > 0.0, "{condition:?} panel {i}: normal {normal:?}");
        }
    }
}

/// The table against the paper with a synthetic added mass: A = k a (every mode's added mass k
/// times its generalized mass, uncoupled) lowers every frequency by exactly 1/√(1 + k).
#[test]
fn paper_table_with_a_synthetic_added_mass() {
    let condition = Condition::Ballast;
    let model = generate(condition, MeshDensity::Coarse).unwrap();
    let a = model.generalized_masses();
    let k = 0.44;
    let added = DMatrix::from_fn(a.len(), a.len(), |i, j| if i == j { k * a[i] } else { 0.0 });
    let analysis = wet::analyze(&a, &model.generalized_stiffnesses(), &added).unwrap();
    let rows = paper::compare(condition, &model, &analysis).unwrap();
    assert_eq!(rows.len(), 5);
    for row in &rows {
        let wet = row.wet_hz.unwrap();
        assert!((wet / row.dry_hz - 1.0 / (1.0_f64 + k).sqrt()).abs() < 1e-9);
    }
    let table = paper::format_table("ballast", &rows);
    assert!(table.contains("2. Bending"));
    assert!(table.contains(&format!("{:.3}", 1.0 / (1.0_f64 + k).sqrt())));
    assert_eq!(table.lines().count(), 3 + 5);
}

/// The text table's columns line up whatever the names' lengths: with one of the model's mode
/// names made 60 characters long, every separator `|` of the header and the rows is at the same
/// place, and the long name is printed whole.
#[test]
fn the_paper_table_lines_up_with_long_mode_names() {
    let condition = Condition::FullLoad;
    let model = generate(condition, MeshDensity::Coarse).unwrap();
    let a = model.generalized_masses();
    let added = DMatrix::from_fn(
        a.len(),
        a.len(),
        |i, j| if i == j { 0.3 * a[i] } else { 0.0 },
    );
    let analysis = wet::analyze(&a, &model.generalized_stiffnesses(), &added).unwrap();
    let mut rows = paper::compare(condition, &model, &analysis).unwrap();
    let long = "1st horizontal bending & torsion, 62 % twist, FE mode 17 (x)";
    assert!(long.chars().count() > 36);
    rows[2].name = long.to_string();
    let table = paper::format_table("full load", &rows);
    let bars = |line: &str| -> Vec<usize> {
        line.chars()
            .enumerate()
            .filter(|(_, c)| *c == '|')
            .map(|(i, _)| i)
            .collect()
    };
    let lines: Vec<&str> = table.lines().skip(2).collect();
    assert_eq!(lines.len(), 1 + 5);
    let header = bars(lines[0]);
    assert_eq!(header.len(), 2);
    for line in &lines {
        assert_eq!(bars(line), header, "{table}");
        assert_eq!(line.chars().count(), lines[0].chars().count(), "{table}");
    }
    assert!(table.contains(long));
}

/// The character of the paper's modes (Tables 3–4 labels), by the strain energy of our beam: the
/// lowest flexible mode of both conditions is the 1st torsion (more than 60 % of its strain
/// energy in St Venant and warping torsion), the "Bend.&Tors." mode is genuinely coupled (at
/// least 20 % of its strain energy in each of torsion and horizontal bending) and the "2. Torsion"
/// mode is torsional again (> 60 %). Measured (60 elements) shares: full load 0.99 / 0.57 / 0.69,
/// ballast 0.99 / 0.44 / 0.63.
#[test]
fn lateral_modes_have_the_papers_character() {
    for condition in Condition::ALL {
        let model = generate(condition, MeshDensity::Coarse).unwrap();
        let beam = container_ship::beam(condition);
        let modes = beam.modes(12, GENERALIZED_MASS).unwrap();
        let rows = paper::modes(condition);
        let share = |label: &str| {
            let row = rows.iter().find(|r| r.label == label).unwrap();
            let r = paper::matched_dry_mode(&model, row).unwrap();
            (
                r,
                model.modes[r].name.clone(),
                beam.torsion_share(&modes[r]),
            )
        };
        let (first, name, torsion) = share("1. Torsion");
        assert_eq!(
            first, 0,
            "{condition:?}: the 1st torsion is not the lowest mode"
        );
        assert_eq!(name, "1st torsion");
        assert!(torsion > 0.6, "{condition:?} 1. Torsion: share {torsion}");
        let (_, name, coupled) = share("Bend.&Tors.");
        assert_eq!(name, "2-node horizontal bending & torsion");
        assert!(
            (0.2..=0.8).contains(&coupled),
            "{condition:?} Bend.&Tors.: torsion share {coupled}"
        );
        let (_, name, torsion) = share("2. Torsion");
        assert_eq!(name, "2nd torsion");
        assert!(torsion > 0.6, "{condition:?} 2. Torsion: share {torsion}");
        println!(
            "{condition:?}: shares {:?}",
            [share("1. Torsion").2, coupled, torsion]
        );
    }
}

/// Issue 4: the open-deck hull twists about a shear centre below the keel (an open section's
/// shear centre lies outside it, on the side away from the open deck), at least 2 m below it
/// and not more than a depth (16.1 m) below. The ends are closed torsion boxes, stiffer in St
/// Venant torsion than the open holds between them.
#[test]
fn shear_centre_is_below_the_keel_of_the_open_holds() {
    for condition in Condition::ALL {
        let s = container_ship::beam(condition).structure;
        assert!(
            (-hull::DEPTH..=-2.0).contains(&s.shear_centre_height),
            "{condition:?}: shear centre {} m above the keel",
            s.shear_centre_height
        );
        assert_eq!(s.closed_fraction(0.0), 1.0, "aft body not closed");
        assert_eq!(s.closed_fraction(hull::LENGTH), 1.0, "fore body not closed");
        assert_eq!(
            s.closed_fraction(0.5 * hull::LENGTH),
            0.0,
            "midship not open"
        );
        assert!(s.closed_torsion_ratio > 1.0, "closed boxes not stiffer");
    }
}

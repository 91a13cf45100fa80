//! The container ship's rigid-body modes: mass properties from the beam's own mass matrices,
//! mass-orthogonal to its flexible modes, and the floating model's hydrostatics.

use wetmodes::example::container_ship::{
    self, Condition, MeshDensity, beam::Family, draught, rigid_body::BeamRigidMotions,
    rigid_body::mass_properties,
};

/// The rigid-body motions about G built from the mass properties are orthogonal in the beam's
/// mass matrix to its 12 flexible modes. The flexible modes are eigenvectors of K x = λ M x,
/// orthogonal in M to K's null space; the computed ones are so to the eigensolver's round-off,
/// about ε‖S‖/λ with the beam's highest eigenvalue ‖S‖ (measured below 1e-9 of the unit-scaled
/// product; the limit 1e-8 is that round-off with a margin of 10).
#[test]
fn rigid_body_motions_are_mass_orthogonal_to_the_flexible_modes() {
    for condition in Condition::ALL {
        let beam = container_ship::beam(condition);
        let t = draught(condition).unwrap();
        let properties = mass_properties(&beam, t);
        assert!((properties.mass / condition.total_mass() - 1.0).abs() < 1e-12);
        let [x_g, _, z_g] = properties.centre_of_gravity;
        let motions = BeamRigidMotions::about(&beam, x_g, z_g + t);
        let flexible = beam.modes(12, 1000.0).unwrap();
        let mut worst = 0.0_f64;
        for (family, rigid) in motions.all() {
            let m = beam.mass_matrix(family);
            let rigid_mass = rigid.dot(&(m * rigid));
            for mode in flexible.iter().filter(|mode| mode.family == family) {
                let coupling = rigid.dot(&(m * &mode.dofs));
                let scaled = coupling / (rigid_mass * mode.generalized_mass).sqrt();
                worst = worst.max(scaled.abs());
            }
        }
        eprintln!(
            "{}: largest |x_rigidᵀ M x_flex| / √(a_rigid a_flex) = {worst:.2e}",
            condition.name()
        );
        assert!(worst < 1e-8, "{worst}");
        // The sway–roll and roll–yaw couplings about G vanish by construction; heave–pitch too.
        let lateral = beam.mass_matrix(Family::Lateral);
        let vertical = beam.mass_matrix(Family::Vertical);
        let sway_roll = motions.sway.dot(&(lateral * &motions.roll));
        let heave_pitch = motions.heave.dot(&(vertical * &motions.pitch));
        assert!(sway_roll.abs() < 1e-9 * properties.mass * beam.structure.neutral_axis_height);
        assert!(heave_pitch.abs() < 1e-9 * properties.mass * 171.0);
    }
}

/// The floating model's rigid-body modes carry the mass properties (generalized masses m, m, m
/// and the principal moments of the beam's inertia tensor), and the model floats: its mass is
/// the mesh's displacement to the mesh's volume error (0.17 % coarse full load, 0.47 % ballast).
#[test]
fn floating_ship_model_has_rigid_modes_from_its_mass() {
    for condition in Condition::ALL {
        let model = container_ship::generate_floating(condition, MeshDensity::Coarse).unwrap();
        assert_eq!(model.mode_count(), 18);
        let properties = model.mass_properties.clone().unwrap();
        let (moments, axes) = properties.principal_axes();
        let names: Vec<&str> = model.modes[12..].iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["surge", "sway", "heave", "roll", "pitch", "yaw"]);
        for (k, &moment) in moments.iter().enumerate() {
            assert_eq!(model.modes[12 + k].generalized_mass, properties.mass);
            assert_eq!(model.modes[15 + k].generalized_mass, moment);
        }
        // Roll about an axis tilted from x by the product of inertia I_xz (small, in x–z).
        let tilt = axes[0][2].atan2(axes[0][0]).to_degrees();
        eprintln!(
            "{}: G = {:?}, principal moments {moments:?}, roll axis tilted {tilt:+.2}°",
            condition.name(),
            properties.centre_of_gravity
        );
        assert!(axes[0][1].abs() < 1e-12 && tilt.abs() < 10.0);
        let restoring = wetmodes::hydrostatics::generalized_restoring(&model).unwrap();
        // Flexible modes have no restoring (exactly), surge and sway none either (to the
        // round-off of the rigid fit of their shapes).
        let scale = restoring.amax();
        for r in 0..12 {
            assert!(restoring.row(r).iter().all(|&c| c == 0.0), "row {r}");
        }
        for r in 12..14 {
            assert!(restoring.row(r).amax() < 1e-12 * scale, "row {r}");
        }
    }
}

/// The paper tables' "no restoring" line names the dry rigid-body modes without hydrostatic
/// restoring, read from the restoring matrix: surge, sway and yaw, each once. Before, it named
/// each zero-frequency wet mode by its dominant dry mode, arbitrary inside their degenerate
/// null space (it printed "surge, surge, yaw"); here the added mass couples sway and yaw
/// strongly, so that the null space's basis mixes them.
#[test]
fn the_rigid_body_list_names_the_modes_without_restoring() {
    use nalgebra::DMatrix;
    use wetmodes::example::container_ship::paper;
    for condition in Condition::ALL {
        let model = container_ship::generate_floating(condition, MeshDensity::Coarse).unwrap();
        let unrestored = wetmodes::hydrostatics::unrestored_rigid_body_modes(&model).unwrap();
        let names: Vec<&str> = unrestored
            .iter()
            .map(|&(r, _)| model.modes[r].name.as_str())
            .collect();
        assert_eq!(names, ["surge", "sway", "yaw"], "{}", condition.name());
        // Surge and sway wholly without restoring (to round-off); yaw about the principal axis,
        // tilted from the vertical by the inertia's I_xz, nearly.
        eprintln!("{}: shares {unrestored:?}", condition.name());
        assert!(
            unrestored[..2]
                .iter()
                .all(|&(_, s)| (s - 1.0).abs() < 1e-12)
        );
        assert!(unrestored[2].1 > 0.99 && unrestored[2].1 <= 1.0 + 1e-12);
        // A synthetic added mass: 0.4 a on the diagonal, sway–yaw coupled at 0.9 of the
        // geometric mean (positive definite).
        let a = model.generalized_masses();
        let m = a.len();
        let (sway, yaw) = (unrestored[1].0, unrestored[2].0);
        let mut added = DMatrix::from_fn(m, m, |i, j| if i == j { 0.4 * a[i] } else { 0.0 });
        let c = 0.9 * 0.4 * (a[sway] * a[yaw]).sqrt();
        added[(sway, yaw)] = c;
        added[(yaw, sway)] = c;
        let analysis = wetmodes::wet::analyze_model(&model, &added).unwrap();
        let text = paper::format_rigid_body(&model, &analysis, &unrestored);
        let line = text
            .lines()
            .find(|l| l.contains("no restoring"))
            .unwrap_or_else(|| panic!("{text}"));
        let yaw_share = unrestored[2].1;
        let yaw_name = if yaw_share < 0.9995 {
            format!("yaw ({:.1} %)", 100.0 * yaw_share)
        } else {
            "yaw".to_string()
        };
        assert_eq!(
            line,
            format!("  no restoring: surge, sway, {yaw_name} (3 wet modes of frequency 0)")
        );
    }
}

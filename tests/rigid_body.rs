//! A freely floating rigid body: the six rigid-body modes from mass properties, the hydrostatic
//! restoring from the wetted surface, and the wet heave, roll and pitch frequencies against the
//! closed forms with the BEM's own added mass.

use std::sync::Arc;

use nalgebra::DMatrix;
use wetmodes::bem::{self, Solver};
use wetmodes::dynamics::{Parameters, Simulator, Structure};
use wetmodes::example::bodies;
use wetmodes::hydrostatics::{self, GRAVITY, SurfaceHydrostatics};
use wetmodes::model::{Fluid, Hydrostatics, MassProperties, Model};
use wetmodes::rigid_body;
use wetmodes::wet;

const RHO: f64 = 1025.0;
const LENGTH: f64 = 20.0;
const BREADTH: f64 = 6.0;
const DRAUGHT: f64 = 3.0;
/// Centre of gravity 1 m below the waterline, 0.5 m above B: GM_T = B²/12T − 0.5 = 0.5 m.
const Z_G: f64 = -1.0;

fn box_mass_properties() -> MassProperties {
    let mass = RHO * LENGTH * BREADTH * DRAUGHT;
    // A solid block of the barge's size, 8 m high: plausible, positive definite.
    let h: f64 = 8.0;
    MassProperties {
        mass,
        centre_of_gravity: [0.0, 0.0, Z_G],
        inertia: [
            [mass * (BREADTH * BREADTH + h * h) / 12.0, 0.0, 0.0],
            [0.0, mass * (LENGTH * LENGTH + h * h) / 12.0, 0.0],
            [
                0.0,
                0.0,
                mass * (LENGTH * LENGTH + BREADTH * BREADTH) / 12.0,
            ],
        ],
    }
}

/// The floating box with only its six rigid-body modes and hydrostatic restoring.
fn floating_box(properties: MassProperties) -> Model {
    let mesh = bodies::box_barge(LENGTH, BREADTH, DRAUGHT, [10, 4, 3], true);
    let fluid = Fluid {
        density: RHO,
        free_surface_z: Some(0.0),
    };
    let modes = rigid_body::rigid_body_modes(&mesh, &properties);
    Model::new("box", "box".to_string(), String::new(), fluid, mesh, modes)
        .unwrap()
        .with_rigid_body("box", Some(properties), Hydrostatics::FromSurface)
        .unwrap()
}

fn added_mass(model: &Model) -> DMatrix<f64> {
    let options = bem::Options {
        solver: Solver::DenseLu,
        ..bem::Options::default()
    };
    bem::generalized_added_mass(model, &options).unwrap().matrix
}

fn relative(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The box's waterplane and volume are exact on its flat panels: the divergence-theorem
/// integrals are exact on bilinear panels, so only round-off remains.
#[test]
fn box_waterplane_and_volume_are_exact() {
    let mesh = bodies::box_barge(LENGTH, BREADTH, DRAUGHT, [10, 4, 3], true);
    let s = SurfaceHydrostatics::of_mesh(&mesh, 0.0);
    let area = LENGTH * BREADTH;
    assert!(relative(s.waterplane_area, area) < 1e-13);
    assert!(s.waterplane_first_moments[0].abs() < 1e-12 * area * LENGTH);
    let [xx, yy, xy] = s.waterplane_second_moments;
    assert!(relative(xx, BREADTH * LENGTH.powi(3) / 12.0) < 1e-13);
    assert!(relative(yy, LENGTH * BREADTH.powi(3) / 12.0) < 1e-13);
    assert!(xy.abs() < 1e-12 * xx);
    assert!(relative(s.volume, area * DRAUGHT) < 1e-13);
    assert!((s.centre_of_buoyancy[2] + 0.5 * DRAUGHT).abs() < 1e-12);
}

/// Heave, roll and pitch of the free box from the wet analysis with hydrostatics, against the
/// closed forms with the BEM's A: ω₃² = ρgA_wp/(m + A₃₃); roll and pitch couple with sway and
/// surge through A₂₄ and A₁₅, which have no restoring, so ω₄² = C₄₄/(I₄₄ + A₄₄ − A₂₄²/(m + A₂₂))
/// and ω₅² = C₅₅/(I₅₅ + A₅₅ − A₁₅²/(m + A₁₁)) with C₄₄ = ρg(LB³/12 + ∇(z_B − z_G)). The box is
/// symmetric fore–aft and port–starboard, so every other coupling vanishes (to the dense LU's
/// round-off) and the closed forms are exact for the discrete system: the issue asks 0.1 %, the
/// measured error is ~1e-15, and 1e-9 leaves room for the LU's round-off on other machines.
#[test]
fn free_box_heave_roll_pitch_match_the_closed_forms() {
    let properties = box_mass_properties();
    let model = floating_box(properties.clone());
    let a = added_mass(&model);
    let analysis = wet::analyze_model(&model, &a).unwrap();
    let m = properties.mass;
    let volume = LENGTH * BREADTH * DRAUGHT;
    let rg = RHO * GRAVITY;
    let lever = volume * (-0.5 * DRAUGHT - Z_G);
    let (surge, sway, heave, roll, pitch) = (0, 1, 2, 3, 4);
    let heave_w2 = rg * LENGTH * BREADTH / (m + a[(heave, heave)]);
    let roll_w2 = rg * (LENGTH * BREADTH.powi(3) / 12.0 + lever)
        / (properties.inertia[0][0] + a[(roll, roll)]
            - a[(sway, roll)].powi(2) / (m + a[(sway, sway)]));
    let pitch_w2 = rg * (BREADTH * LENGTH.powi(3) / 12.0 + lever)
        / (properties.inertia[1][1] + a[(pitch, pitch)]
            - a[(surge, pitch)].powi(2) / (m + a[(surge, surge)]));
    let hz = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    let f = &analysis.frequencies_hz;
    assert_eq!(
        &f[..3],
        &[0.0, 0.0, 0.0],
        "surge, sway and yaw have no restoring"
    );
    let mut expected = [
        (hz(roll_w2), "roll"),
        (hz(pitch_w2), "pitch"),
        (hz(heave_w2), "heave"),
    ];
    expected.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (j, (want, name)) in expected.into_iter().enumerate() {
        let got = f[3 + j];
        let dominant = &model.modes[analysis.dominant[3 + j].dry_mode].name;
        eprintln!(
            "wet frequency {got:.12} Hz ({dominant}), closed form {want:.12} Hz ({name}), \
             error {:.1e}",
            relative(got, want)
        );
        assert!(relative(got, want) < 1e-9, "{got} vs {want}");
        // The wet mode is named by its dominant dry mode.
        assert_eq!(dominant, name);
    }
    eprintln!(
        "heave period {:.3} s, roll {:.3} s, pitch {:.3} s",
        1.0 / hz(heave_w2),
        1.0 / hz(roll_w2),
        1.0 / hz(pitch_w2)
    );
}

/// A constant heave force F on the damped free box ends at the static sinkage F/(ρ g A_wp) in the
/// heave coordinate (p of the heave mode is its displacement in m), and nothing drifts: surge,
/// sway and yaw get no force. Critical damping in every wet mode and 200 s (the slowest wet
/// mode, roll, decays as e^(−ω t) with ω ≈ 0.6 rad/s: e^(−120)) leave only round-off.
#[test]
fn constant_heave_force_gives_the_static_sinkage() {
    let model = floating_box(box_mass_properties());
    let structure = Structure::new(
        model.generalized_masses(),
        model.generalized_stiffnesses(),
        added_mass(&model),
        RHO,
    )
    .unwrap()
    .with_hydrostatic_stiffness(hydrostatics::generalized_restoring(&model).unwrap())
    .unwrap();
    let mut parameters = Parameters::defaults(&structure);
    parameters.zeta = vec![1.0; 6];
    let mut simulator = Simulator::new(Arc::new(structure), parameters, 0.0).unwrap();
    let force = 1.0e6;
    simulator
        .set_force(&[0.0, 0.0, force, 0.0, 0.0, 0.0])
        .unwrap();
    for _ in 0..2000 {
        simulator.step(0.1).unwrap();
    }
    let p = simulator.p_derivative(0);
    let sinkage = force / (RHO * GRAVITY * LENGTH * BREADTH);
    eprintln!("p = {p:?}, sinkage {sinkage}");
    assert!(relative(p[2], sinkage) < 1e-12, "{} vs {sinkage}", p[2]);
    for (k, value) in p.iter().enumerate().filter(|&(k, _)| k != 2) {
        assert!(value.abs() < 1e-12 * sinkage, "mode {k}: {value}");
    }
}

/// A tensor with a product of inertia gives roll and yaw about the principal axes: the rigid
/// modes are then mutually orthogonal in the body's mass (their generalized masses are the
/// principal moments), and the rigid fit recovers the axes from the shapes.
#[test]
fn rigid_modes_follow_the_principal_axes() {
    let mut properties = box_mass_properties();
    let i_xz = 0.2 * properties.inertia[0][0];
    properties.inertia[0][2] = i_xz;
    properties.inertia[2][0] = i_xz;
    let mesh = bodies::box_barge(LENGTH, BREADTH, DRAUGHT, [4, 2, 2], true);
    let modes = rigid_body::rigid_body_modes(&mesh, &properties);
    let tensor = hydrostatics::inertia_matrix(&properties);
    let g = properties.centre_of_gravity;
    let axes: Vec<_> = modes[3..]
        .iter()
        .map(|mode| {
            let motion = hydrostatics::rigid_body_motion(&mesh.nodes, &mode.shape, g).unwrap();
            assert!(
                motion.fixed_rows::<3>(0).norm() < 1e-12,
                "a rotation about G"
            );
            motion.fixed_rows::<3>(3).into_owned()
        })
        .collect();
    for (k, a) in axes.iter().enumerate() {
        assert!((a.norm() - 1.0).abs() < 1e-12);
        // aᵀ I a is the generalized mass, aᵀ I b = 0 for the other axes.
        let moment = (a.transpose() * tensor * a)[(0, 0)];
        assert!(relative(modes[3 + k].generalized_mass, moment) < 1e-12);
        for b in &axes[k + 1..] {
            let coupling = (a.transpose() * tensor * b)[(0, 0)];
            assert!(coupling.abs() < 1e-12 * moment, "{coupling}");
        }
    }
    // Roll is about the axis nearest x, tilted in the x–z plane.
    assert!(axes[0][0] > 0.9 && axes[0][2].abs() > 0.01 && axes[0][1].abs() < 1e-12);
}

/// The validation: each message names what is wrong.
#[test]
fn invalid_rigid_body_data_is_rejected() {
    let base = floating_box(box_mass_properties());
    let with = |properties: Option<MassProperties>, hydrostatics: Hydrostatics| {
        base.clone()
            .with_rigid_body("box.json", properties, hydrostatics)
            .unwrap_err()
            .to_string()
    };
    let mut bad = box_mass_properties();
    bad.mass = -1.0;
    assert!(with(Some(bad), Hydrostatics::None).contains("mass -1 kg is not a positive number"));
    let mut bad = box_mass_properties();
    bad.inertia[0][1] = 1.0;
    assert!(with(Some(bad), Hydrostatics::None).contains("inertia is not symmetric"));
    let mut bad = box_mass_properties();
    bad.inertia[2][2] = 10.0 * bad.inertia[1][1];
    assert!(with(Some(bad), Hydrostatics::None).contains("exceeds the sum"));
    assert!(with(None, Hydrostatics::FromSurface).contains("needs the mass_properties"));
    let err = with(
        Some(box_mass_properties()),
        Hydrostatics::Given(vec![vec![0.0; 5]; 6]),
    );
    assert!(err.contains("must be 6×6"), "{err}");
    // Mass and buoyancy out of equilibrium.
    let mut heavy = box_mass_properties();
    heavy.mass *= 1.05;
    let model = base
        .clone()
        .with_rigid_body("box.json", Some(heavy), Hydrostatics::FromSurface)
        .unwrap();
    let err = hydrostatics::generalized_restoring(&model)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("differs from the displacement") && err.contains("+5.00 %"),
        "{err}"
    );
    // The model file round trip keeps the new fields.
    let back = Model::from_json(&base.to_json(), "box.json").unwrap();
    assert_eq!(back, base);
    // add-rigid refuses a model without mass properties and a second set of rigid modes.
    let bare = Model::new(
        "bare",
        "bare".to_string(),
        String::new(),
        base.fluid.clone(),
        base.mesh.clone(),
        base.modes.clone(),
    )
    .unwrap();
    let err = rigid_body::with_rigid_body_modes(&bare, "bare.json", true)
        .unwrap_err()
        .to_string();
    assert!(err.contains("no mass_properties"), "{err}");
    let err = rigid_body::with_rigid_body_modes(&base, "box.json", true)
        .unwrap_err()
        .to_string();
    assert!(err.contains("the same name \"surge\""), "{err}");
}

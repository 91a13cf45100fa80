//! Point loads and point motions of the simulator (the model's `points`): against the
//! generalized-force route (the same equations, so identical to the last bit) and against closed
//! forms of one mode driven at a point.
//!
//! Measured (this machine), against the tolerances used:
//! - point route versus generalized-force route, 300 steps with loads held over each step and a
//!   state round trip: identical bit for bit (asserted with `==`);
//! - the same with load rates (the routes round l + l̇h and B l + B l̇ h differently): max
//!   relative difference 4.9e-15 (tolerance 1e-12);
//! - one mode, step force at a point, 400 steps: max relative error of the point displacement
//!   and rotation 3.1e-14 (tolerance 1e-11, the integrator tests' margin for an exact scheme);
//! - one mode, ramped moment at a point: 7.8e-14 (1e-11);
//! - the point acceleration right after a force is set (direct feedthrough): 0 (1e-14).

use std::sync::Arc;

use nalgebra::DMatrix;
use wetmodes::dynamics::{DynamicsError, Parameters, Simulator, State, Structure};
use wetmodes::model::Point;

/// Three coupled modes (one without stiffness) and two points, `bow` with rotations, `engine`
/// without: n = 6 + 3 point load components.
fn structure() -> Arc<Structure> {
    let added = DMatrix::from_row_slice(3, 3, &[0.4, 0.1, -0.05, 0.1, 0.6, 0.08, -0.05, 0.08, 0.9]);
    let points = vec![
        Point {
            name: "bow".to_string(),
            position: [50.0, 0.0, 10.0],
            shape: vec![[0.0, 0.0, 1.0], [0.1, -0.2, 0.7], [0.02, 0.3, -0.5]],
            rotation: Some(vec![
                [0.0, 0.01, 0.0],
                [0.003, 0.02, -0.01],
                [0.0, -0.04, 0.02],
            ]),
        },
        Point {
            name: "engine".to_string(),
            position: [-40.0, 0.0, 2.0],
            shape: vec![[0.0, 0.0, 1.0], [-0.05, 0.0, -0.6], [0.01, 0.1, 0.8]],
            rotation: None,
        },
    ];
    Arc::new(
        Structure::new(vec![1.0, 1.5, 2.0], vec![0.0, 60.0, 300.0], added, 1025.0)
            .unwrap()
            .with_points(points)
            .unwrap(),
    )
}

fn parameters() -> Parameters {
    Parameters {
        rho: 1025.0,
        zeta: vec![0.0, 0.02, 0.05],
        p_start: vec![0.0, 0.01, -0.02],
        pdot_start: vec![0.01, 0.0, 0.1],
    }
}

fn generalized(structure: &Structure, loads: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; structure.mode_count()];
    structure.point_generalized_force(loads, &mut out);
    out
}

#[test]
fn point_loads_are_their_generalized_forces_bit_for_bit() {
    let structure = structure();
    assert_eq!(structure.point_load_count(), 9);
    let mut by_point = Simulator::new(structure.clone(), parameters(), 0.0).unwrap();
    let mut by_force = Simulator::new(structure.clone(), parameters(), 0.0).unwrap();
    let h = 0.011;
    let load_at = |t: f64| -> Vec<f64> {
        (0..9)
            .map(|k| (k as f64 + 1.0) * (t + 0.3 * k as f64).sin())
            .collect()
    };
    // Loads held over each step (what a master without input derivatives gives): f + B l is
    // formed before the projection, so the two routes are the same arithmetic.
    for n in 0..300 {
        let load = load_at(n as f64 * h);
        by_point.set_point_load(&load).unwrap();
        by_force.set_force(&generalized(&structure, &load)).unwrap();
        for order in 0..3 {
            assert_eq!(
                by_point.p_derivative(order),
                by_force.p_derivative(order),
                "step {n}"
            );
        }
        by_point.step(h).unwrap();
        by_force.step(h).unwrap();
    }
    assert_eq!(by_point.p_derivative(0), by_force.p_derivative(0));
    // A state round trip (with point loads and rates) continues bit for bit.
    by_point
        .set_point_load_rate(&[0.5, -1.0, 2.0, 0.0, 0.1, 0.0, 3.0, 0.0, -0.2])
        .unwrap();
    by_point.step(h).unwrap();
    let bytes = by_point.state().to_bytes("guid");
    let (state, rest) = State::from_bytes(&bytes, "guid").unwrap();
    assert!(rest.is_empty());
    assert_eq!(state, by_point.state());
    let mut restored = Simulator::new(structure, parameters(), 0.0).unwrap();
    restored.set_state(&state).unwrap();
    for _ in 0..20 {
        restored.step(h).unwrap();
        by_point.step(h).unwrap();
    }
    assert_eq!(restored.p_derivative(0), by_point.p_derivative(0));
    assert_eq!(restored.point_motion(1), by_point.point_motion(1));
}

/// With rates the two routes round differently: l + l̇h then B, against B l + (B l̇) h. They
/// stay within round-off of each other.
#[test]
fn ramped_point_loads_follow_their_generalized_forces_to_round_off() {
    let structure = structure();
    let mut by_point = Simulator::new(structure.clone(), parameters(), 0.0).unwrap();
    let mut by_force = Simulator::new(structure.clone(), parameters(), 0.0).unwrap();
    let h = 0.011;
    let mut worst: f64 = 0.0;
    for n in 0..300 {
        let t = n as f64 * h;
        if n % 7 == 0 {
            let load: Vec<f64> = (0..9)
                .map(|k| (k as f64 + 1.0) * (t + 0.3 * k as f64).sin())
                .collect();
            let rate: Vec<f64> = (0..9)
                .map(|k| 0.5 * (k as f64 - 4.0) * (2.0 * t).cos())
                .collect();
            by_point.set_point_load(&load).unwrap();
            by_point.set_point_load_rate(&rate).unwrap();
            by_force.set_force(&generalized(&structure, &load)).unwrap();
            by_force
                .set_force_rate(&generalized(&structure, &rate))
                .unwrap();
        }
        by_point.step(h).unwrap();
        by_force.step(h).unwrap();
        for order in 0..3 {
            let (a, b) = (by_point.p_derivative(order), by_force.p_derivative(order));
            let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in a.iter().zip(&b) {
                worst = worst.max((x - y).abs() / scale);
            }
        }
        // The point load advanced by its rate is the generalized force advanced by its rate.
        let f = generalized(&structure, by_point.point_load());
        for (x, y) in by_force.force().iter().zip(&f) {
            assert!(
                (x - y).abs() <= 1e-14 * y.abs().max(1.0),
                "t = {t}: {x} vs {y}"
            );
        }
    }
    println!("ramped: max relative difference {worst:e}");
    assert!(worst < 1e-12, "max relative difference {worst}");
}

#[test]
fn point_motions_are_the_mode_shapes_times_the_coordinates() {
    let structure = structure();
    let mut sim = Simulator::new(structure.clone(), parameters(), 0.0).unwrap();
    sim.set_point_load(&[1.0, 2.0, -3.0, 0.5, 0.0, 0.2, 4.0, 0.0, 1.0])
        .unwrap();
    for _ in 0..50 {
        sim.step(0.02).unwrap();
    }
    let points = structure.points();
    for order in 0..3 {
        let p = sim.p_derivative(order);
        let motion = sim.point_motion(order);
        // Σ_r u_r(P) p_r written out: bow's displacement, rotation, then engine's displacement.
        let mut want = Vec::new();
        for point in points {
            let lists = [Some(&point.shape), point.rotation.as_ref()];
            for list in lists.into_iter().flatten() {
                for axis in 0..3 {
                    want.push(list.iter().zip(&p).map(|(v, p)| v[axis] * p).sum::<f64>());
                }
            }
        }
        assert_eq!(motion.len(), 9);
        for (k, (got, want)) in motion.iter().zip(&want).enumerate() {
            // Three products summed in another order: round-off of a few ulps of the terms.
            let scale: f64 = p.iter().map(|x| x.abs()).sum::<f64>();
            assert!(
                (got - want).abs() <= 1e-15 * scale,
                "order {order}, component {k}: {got} vs {want}"
            );
        }
    }
}

/// One mode (mass a + A, stiffness c) and one point with displacement u and rotation θ per unit
/// p. A force F at the point from rest: p = (u·F)/c (1 − cos ωt), the point's displacement
/// u p(t), its acceleration u (u·F)/(a+A) cos ωt; a moment M t ramped from rest:
/// p = (θ·M)/c (t − sin(ωt)/ω).
#[test]
fn one_mode_driven_at_a_point_follows_the_closed_form() {
    let (a, added, c) = (2.0, 0.5, 50.0);
    let u = [0.1, -0.2, 0.3];
    let theta = [0.01, 0.02, -0.03];
    let point = Point {
        name: "p1".to_string(),
        position: [0.0; 3],
        shape: vec![u],
        rotation: Some(vec![theta]),
    };
    let structure = Arc::new(
        Structure::new(vec![a], vec![c], DMatrix::from_element(1, 1, added), 1000.0)
            .unwrap()
            .with_points(vec![point])
            .unwrap(),
    );
    let w = (c / (a + added)).sqrt();
    let at_rest = Parameters {
        rho: 1000.0,
        zeta: vec![0.0],
        p_start: vec![0.0],
        pdot_start: vec![0.0],
    };
    let force = [3.0, 1.0, -2.0];
    let uf: f64 = (0..3).map(|i| u[i] * force[i]).sum();
    let mut sim = Simulator::new(structure.clone(), at_rest.clone(), 0.0).unwrap();
    sim.set_point_load(&[force[0], force[1], force[2], 0.0, 0.0, 0.0])
        .unwrap();
    // Direct feedthrough: the acceleration right after the force is set.
    let acc = sim.point_motion(2);
    for i in 0..3 {
        let want = u[i] * uf / (a + added);
        assert!(
            (acc[i] - want).abs() <= 1e-14 * want.abs(),
            "{} vs {want}",
            acc[i]
        );
    }
    let h = 0.013;
    let mut worst: f64 = 0.0;
    for n in 1..=400 {
        sim.step(h).unwrap();
        let t = n as f64 * h;
        let p = uf / c * (1.0 - (w * t).cos());
        let motion = sim.point_motion(0);
        for i in 0..3 {
            worst = worst.max((motion[i] - u[i] * p).abs() / (u[i] * uf / c).abs());
            // The rotation of the same point follows the same coordinate.
            worst = worst.max((motion[3 + i] - theta[i] * p).abs() / (theta[i] * uf / c).abs());
        }
    }
    println!("step force: max relative error {worst:e}");
    assert!(worst < 1e-11, "step force: max relative error {worst}");

    let moment_rate = [0.0, 0.0, 0.0, 5.0, -1.0, 2.0];
    let tm: f64 = (0..3).map(|i| theta[i] * moment_rate[3 + i]).sum();
    let mut sim = Simulator::new(structure, at_rest, 0.0).unwrap();
    sim.set_point_load_rate(&moment_rate).unwrap();
    let mut worst: f64 = 0.0;
    for n in 1..=400 {
        sim.step(h).unwrap();
        let t = n as f64 * h;
        let p = tm / c * (t - (w * t).sin() / w);
        let v = tm / c * (1.0 - (w * t).cos());
        let scale = (tm / c * t).abs();
        let motion = sim.point_motion(0);
        let rates = sim.point_motion(1);
        for i in 0..3 {
            worst = worst.max((motion[i] - u[i] * p).abs() / (u[i].abs() * scale));
            worst = worst.max((rates[3 + i] - theta[i] * v).abs() / (theta[i] * tm / c).abs());
        }
        // The load is the ramp's value, as the FMU reports its inputs after a step.
        assert!((sim.point_load()[4] + t).abs() <= 1e-12 * t);
    }
    println!("ramped moment: max relative error {worst:e}");
    assert!(worst < 1e-11, "ramped moment: max relative error {worst}");
}

#[test]
fn wrong_point_loads_and_points_are_refused() {
    let structure = structure();
    let mut sim = Simulator::new(structure, parameters(), 0.0).unwrap();
    let e = sim.set_point_load(&[0.0; 8]).unwrap_err();
    assert!(
        matches!(
            e,
            DynamicsError::PointLoadLength {
                values: 8,
                components: 9,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(
        e.to_string(),
        "the point load vector has 8 values for 9 point load components"
    );
    let mut nan = vec![0.0; 9];
    nan[4] = f64::NAN;
    let e = sim.set_point_load_rate(&nan).unwrap_err().to_string();
    assert_eq!(e, "point load rate[5] = NaN is not finite");
    // Nothing was taken from the refused calls.
    assert_eq!(sim.point_load(), &[0.0; 9]);

    let one = Structure::new(vec![1.0], vec![1.0], DMatrix::zeros(1, 1), 1000.0).unwrap();
    let point = |shape: Vec<[f64; 3]>, rotation| Point {
        name: "deck".to_string(),
        position: [0.0; 3],
        shape,
        rotation,
    };
    let e = one
        .clone()
        .with_points(vec![point(vec![[0.0; 3]; 2], None)])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "point \"deck\" has 2 shape vectors for 1 modes"
    );
    let e = one
        .with_points(vec![point(
            vec![[0.0; 3]],
            Some(vec![[f64::INFINITY, 0.0, 0.0]]),
        )])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "point \"deck\" has a non-finite rotation in mode 1"
    );
}

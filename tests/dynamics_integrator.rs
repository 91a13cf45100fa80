//! The time integrator against closed-form solutions of (a + A) p̈ + d ṗ + c p = f.
//!
//! The integrator is exact for piecewise-linear forces, so every comparison is limited by
//! rounding only. Measured errors (this machine), against the tolerances used:
//! - one mode, ζ = 0.05, constant force, 500 steps: max relative error 7.7e-15 (tolerance 1e-11);
//! - one mode, ramp force, ζ ∈ {0, 0.05, 1, 2.5}, 400 steps: 6.6e-15 (1e-11);
//! - coupled two-mode free vibration, 2000 steps: 1.4e-13 (1e-10);
//! - energy drift after 10⁴ undamped steps: 1.05e-12 relative (required 1e-10);
//! - one step versus 997 uneven steps over the same interval: 1.9e-15 (1e-11).
//!
//! The tolerances are two to three orders above the measured rounding, far below any
//! discretization error a non-exact scheme would make (a second-order scheme at these steps
//! errs by 1e-4 or more).

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use wetmodes::dynamics::{Parameters, Simulator, State, Structure};

/// One mode: mass a + A, stiffness c.
fn single_mode(a: f64, added: f64, c: f64) -> Arc<Structure> {
    Arc::new(Structure::new(vec![a], vec![c], DMatrix::from_element(1, 1, added), 1000.0).unwrap())
}

fn parameters(zeta: &[f64], p0: &[f64], v0: &[f64]) -> Parameters {
    Parameters {
        rho: 1000.0,
        zeta: zeta.to_vec(),
        p_start: p0.to_vec(),
        pdot_start: v0.to_vec(),
    }
}

/// The response of m ẍ + d ẋ + k x = f0 + r t from x0, v0 at time t (closed form, all damping regimes).
fn single_mode_response(
    m: f64,
    zeta: f64,
    k: f64,
    (f0, r): (f64, f64),
    (x0, v0): (f64, f64),
    t: f64,
) -> f64 {
    let w = (k / m).sqrt();
    let d = 2.0 * zeta * w * m;
    // Particular solution x_p = (f0 + r t)/k − d r/k²; the rest is homogeneous.
    let xp = |t: f64| (f0 + r * t) / k - d * r / (k * k);
    let y0 = x0 - xp(0.0);
    let u0 = v0 - r / k;
    let s = zeta * w;
    let y = if zeta < 1.0 {
        let wd = w * (1.0 - zeta * zeta).sqrt();
        (-s * t).exp() * (y0 * (wd * t).cos() + (u0 + s * y0) / wd * (wd * t).sin())
    } else if zeta == 1.0 {
        (-w * t).exp() * (y0 + (u0 + w * y0) * t)
    } else {
        let root = w * (zeta * zeta - 1.0).sqrt();
        let (l1, l2) = (-s + root, -s - root);
        let c1 = (u0 - l2 * y0) / (l1 - l2);
        let c2 = y0 - c1;
        c1 * (l1 * t).exp() + c2 * (l2 * t).exp()
    };
    y + xp(t)
}

fn relative_error(got: f64, want: f64, scale: f64) -> f64 {
    (got - want).abs() / scale
}

#[test]
fn single_mode_constant_force_matches_closed_form() {
    let (a, added, c) = (2.0, 0.5, 2.5 * (2.0 * std::f64::consts::PI * 1.3).powi(2));
    let structure = single_mode(a, added, c);
    let (p0, v0, f) = (0.01, -0.2, 3.0);
    let mut sim = Simulator::new(structure, parameters(&[0.05], &[p0], &[v0]), 0.0).unwrap();
    sim.set_force(&[f]).unwrap();
    let h = 0.013;
    let mut worst: f64 = 0.0;
    for n in 1..=500 {
        sim.step(h).unwrap();
        let t = n as f64 * h;
        let want = single_mode_response(a + added, 0.05, c, (f, 0.0), (p0, v0), t);
        worst = worst.max(relative_error(
            sim.p_derivative(0)[0],
            want,
            p0.abs().max(f / c),
        ));
    }
    assert!(worst < 1e-11, "max relative error {worst}");
}

#[test]
fn single_mode_ramp_force_matches_closed_form_in_every_damping_regime() {
    let (a, added) = (1.5, 0.7);
    let c = (a + added) * (2.0 * std::f64::consts::PI * 0.8).powi(2);
    for zeta in [0.0, 0.05, 1.0, 2.5] {
        let (p0, v0, f0, r) = (0.02, 0.1, -1.0, 4.0);
        let mut sim = Simulator::new(
            single_mode(a, added, c),
            parameters(&[zeta], &[p0], &[v0]),
            0.0,
        )
        .unwrap();
        sim.set_force(&[f0]).unwrap();
        sim.set_force_rate(&[r]).unwrap();
        let h = 0.021;
        let mut worst: f64 = 0.0;
        for n in 1..=400 {
            sim.step(h).unwrap();
            let t = n as f64 * h;
            let want = single_mode_response(a + added, zeta, c, (f0, r), (p0, v0), t);
            let scale = (f0.abs() + r * t) / c + p0.abs();
            worst = worst.max(relative_error(sim.p_derivative(0)[0], want, scale));
            // The force held by the simulator follows the ramp.
            assert!((sim.force()[0] - (f0 + r * t)).abs() < 1e-12 * (f0.abs() + r * t));
        }
        assert!(worst < 1e-11, "zeta {zeta}: max relative error {worst}");
    }
}

#[test]
fn rigid_mode_under_constant_force_moves_as_a_free_mass() {
    let (a, added) = (3.0, 1.0);
    let structure = single_mode(a, added, 0.0);
    let (p0, v0, f) = (0.5, -0.3, 2.0);
    // Damping of a rigid mode is 2ζω = 0 whatever ζ.
    let mut sim = Simulator::new(structure, parameters(&[0.3], &[p0], &[v0]), 1.0).unwrap();
    assert_eq!(sim.wet_frequencies_hz(), &[0.0]);
    sim.set_force(&[f]).unwrap();
    for n in 1..=100 {
        sim.step(0.05).unwrap();
        let t = n as f64 * 0.05;
        let want = p0 + v0 * t + 0.5 * f / (a + added) * t * t;
        assert!(relative_error(sim.p_derivative(0)[0], want, want.abs().max(1.0)) < 1e-12);
        let want_v = v0 + f / (a + added) * t;
        assert!((sim.p_derivative(1)[0] - want_v).abs() < 1e-12);
    }
    assert!((sim.time() - 6.0).abs() < 1e-12);
}

/// Two modes coupled through the added mass: M = a + A = [[m11, m12], [m12, m22]], c diagonal.
/// Closed form: λ = ω² solves det(c − λM) = 0, a quadratic; the mode shape is the null vector.
#[test]
fn coupled_two_modes_free_vibration_matches_closed_form() {
    let a = [1.0, 2.0];
    let c = [10.0, 40.0];
    let added = DMatrix::from_row_slice(2, 2, &[0.3, 0.1, 0.1, 0.5]);
    let m: [f64; 3] = [a[0] + 0.3, 0.1, a[1] + 0.5]; // m11, m12, m22
    // (c1 − λm11)(c2 − λm22) − λ²m12² = 0  →  α λ² + β λ + γ = 0
    let alpha = m[0] * m[2] - m[1] * m[1];
    let beta = -(c[0] * m[2] + c[1] * m[0]);
    let gamma = c[0] * c[1];
    let disc = (beta * beta - 4.0 * alpha * gamma).sqrt();
    let lambdas = [
        (-beta - disc) / (2.0 * alpha),
        (-beta + disc) / (2.0 * alpha),
    ];
    // Shape: (c1 − λ m11) x1 − λ m12 x2 = 0 → x = (λ m12, c1 − λ m11).
    let shapes: Vec<[f64; 2]> = lambdas
        .iter()
        .map(|&l| [l * m[1], c[0] - l * m[0]])
        .collect();
    let structure = Arc::new(Structure::new(a.to_vec(), c.to_vec(), added, 1000.0).unwrap());
    let (p0, v0) = ([0.01, -0.02], [0.1, 0.05]);
    let mut sim = Simulator::new(structure, parameters(&[0.0, 0.0], &p0, &v0), 0.0).unwrap();
    for (j, &l) in lambdas.iter().enumerate() {
        let f = l.sqrt() / (2.0 * std::f64::consts::PI);
        assert!((sim.wet_frequencies_hz()[j] - f).abs() < 1e-12 * f);
    }
    // p(t) = Σ_j x_j (α_j cos ω_j t + β_j sin ω_j t): solve X α = p0 and X (ω β) = v0.
    let x = DMatrix::from_row_slice(
        2,
        2,
        &[shapes[0][0], shapes[1][0], shapes[0][1], shapes[1][1]],
    );
    let lu = x.clone().lu();
    let coef_cos = lu.solve(&DVector::from_column_slice(&p0)).unwrap();
    let coef_sin = lu.solve(&DVector::from_column_slice(&v0)).unwrap();
    let omega = [lambdas[0].sqrt(), lambdas[1].sqrt()];
    let h = 0.007;
    let mut worst: f64 = 0.0;
    for n in 1..=2000 {
        sim.step(h).unwrap();
        let t = n as f64 * h;
        let p = sim.p_derivative(0);
        for i in 0..2 {
            let want: f64 = (0..2)
                .map(|j| {
                    x[(i, j)]
                        * (coef_cos[j] * (omega[j] * t).cos()
                            + coef_sin[j] / omega[j] * (omega[j] * t).sin())
                })
                .sum();
            worst = worst.max(relative_error(p[i], want, 0.05));
        }
    }
    assert!(worst < 1e-10, "max relative error {worst}");
}

fn coupled_structure() -> Arc<Structure> {
    let added = DMatrix::from_row_slice(3, 3, &[0.4, 0.1, -0.05, 0.1, 0.6, 0.08, -0.05, 0.08, 0.9]);
    Arc::new(Structure::new(vec![1.0, 1.5, 2.0], vec![0.0, 60.0, 300.0], added, 1025.0).unwrap())
}

#[test]
fn undamped_energy_is_conserved_over_ten_thousand_steps() {
    let structure = coupled_structure();
    let mut sim = Simulator::new(
        structure,
        Parameters {
            rho: 1025.0,
            zeta: vec![0.0; 3],
            p_start: vec![0.0, 0.01, -0.02],
            pdot_start: vec![0.01, 0.3, 0.1],
        },
        0.0,
    )
    .unwrap();
    let e0 = sim.energy();
    // The energy from the physical coordinates equals the modal sum.
    let p = DVector::from_vec(sim.p_derivative(0));
    let v = DVector::from_vec(sim.p_derivative(1));
    let c = DMatrix::from_diagonal(&DVector::from_vec(vec![0.0, 60.0, 300.0]));
    let e_phys = 0.5 * (v.dot(&(sim.total_mass() * &v)) + p.dot(&(&c * &p)));
    assert!((e_phys - e0).abs() < 1e-13 * e0);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        sim.step(0.0123).unwrap();
        worst = worst.max((sim.energy() - e0).abs() / e0);
    }
    assert!(worst < 1e-10, "max relative energy drift {worst}");
}

#[test]
fn result_is_independent_of_how_the_interval_is_cut() {
    let params = Parameters {
        rho: 1025.0,
        zeta: vec![0.02, 0.5, 1.7],
        p_start: vec![0.0, 0.01, -0.02],
        pdot_start: vec![0.01, 0.3, 0.1],
    };
    let force = [1.0, -2.0, 0.5];
    let rate = [0.3, 0.7, -1.1];
    let start = |sim: &mut Simulator| {
        sim.set_force(&force).unwrap();
        sim.set_force_rate(&rate).unwrap();
    };
    let mut once = Simulator::new(coupled_structure(), params.clone(), 0.0).unwrap();
    start(&mut once);
    once.step(2.0).unwrap();
    let mut cut = Simulator::new(coupled_structure(), params, 0.0).unwrap();
    start(&mut cut);
    // 997 uneven steps from a fixed linear congruential sequence, the last one the remainder.
    let mut seed: u64 = 12345;
    let mut t = 0.0;
    for _ in 0..996 {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let h = 0.0005 + 0.002 * ((seed >> 11) as f64 / (1u64 << 53) as f64);
        cut.step(h).unwrap();
        t += h;
    }
    assert!(t < 2.0);
    cut.step(2.0 - t).unwrap();
    for order in 0..3 {
        let (a, b) = (once.p_derivative(order), cut.p_derivative(order));
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..3 {
            let err = (a[i] - b[i]).abs() / scale;
            assert!(
                err < 1e-11,
                "order {order} coordinate {i}: relative difference {err}"
            );
        }
    }
}

#[test]
fn output_derivatives_satisfy_the_equations_of_motion() {
    let params = Parameters {
        rho: 1025.0,
        zeta: vec![0.1, 0.2, 0.3],
        p_start: vec![0.0, 0.01, -0.02],
        pdot_start: vec![0.01, 0.3, 0.1],
    };
    let mut sim = Simulator::new(coupled_structure(), params, 0.0).unwrap();
    let f = DVector::from_vec(vec![1.0, -2.0, 0.5]);
    let fdot = DVector::from_vec(vec![0.3, 0.7, -1.1]);
    sim.set_force(f.as_slice()).unwrap();
    sim.set_force_rate(fdot.as_slice()).unwrap();
    sim.step(0.37).unwrap();
    let f = DVector::from_column_slice(sim.force());
    let c = DMatrix::from_diagonal(&DVector::from_vec(vec![0.0, 60.0, 300.0]));
    let d = sim.damping_matrix();
    let m_lu = sim.total_mass().clone().lu();
    let p: Vec<DVector<f64>> = (0..4)
        .map(|k| DVector::from_vec(sim.p_derivative(k)))
        .collect();
    // (a+A) p̈ = f − d ṗ − c p and (a+A) p⃛ = ḟ − d p̈ − c ṗ.
    let pddot = m_lu.solve(&(&f - &d * &p[1] - &c * &p[0])).unwrap();
    let pdddot = m_lu.solve(&(&fdot - &d * &p[2] - &c * &p[1])).unwrap();
    assert!((&p[2] - pddot).norm() < 1e-12 * p[2].norm());
    assert!((&p[3] - pdddot).norm() < 1e-12 * p[3].norm());
    // The damping matrix is diagonal in the wet modes with 2ζ_jω_j.
    let phi = sim.wet_mode_shapes();
    let modal = phi.transpose() * &d * phi;
    for j in 0..3 {
        let w = 2.0 * std::f64::consts::PI * sim.wet_frequencies_hz()[j];
        let want = 2.0 * [0.1, 0.2, 0.3][j] * w;
        assert!((modal[(j, j)] - want).abs() < 1e-12 * want.max(1.0));
    }
}

#[test]
fn serialized_state_continues_exactly_and_carries_the_identity() {
    let params = Parameters {
        rho: 900.0,
        zeta: vec![0.1, 0.0, 0.3],
        p_start: vec![0.0, 0.01, -0.02],
        pdot_start: vec![0.01, 0.3, 0.1],
    };
    let mut sim = Simulator::new(coupled_structure(), params, 0.0).unwrap();
    sim.set_force(&[1.0, 2.0, 3.0]).unwrap();
    sim.set_force_rate(&[0.5, 0.0, -0.5]).unwrap();
    sim.step(0.1).unwrap();
    let bytes = sim.state().to_bytes("{guid-a}");
    for _ in 0..50 {
        sim.step(0.02).unwrap();
    }
    // A fresh simulator with other (default) parameters takes over the state and the parameters.
    let mut other = Simulator::new(
        coupled_structure(),
        Parameters::defaults(&coupled_structure()),
        5.0,
    )
    .unwrap();
    let (state, rest) = State::from_bytes(&bytes, "{guid-a}").unwrap();
    assert!(rest.is_empty());
    other.set_state(&state).unwrap();
    assert_eq!(other.parameters().rho, 900.0);
    for _ in 0..50 {
        other.step(0.02).unwrap();
    }
    assert_eq!(other.time(), sim.time());
    for k in 0..3 {
        assert_eq!(other.p_derivative(k), sim.p_derivative(k));
    }
    let err = State::from_bytes(&bytes, "{guid-b}")
        .unwrap_err()
        .to_string();
    assert!(err.contains("another FMU"), "{err}");
    let err = State::from_bytes(&bytes[..bytes.len() - 3], "{guid-a}")
        .unwrap_err()
        .to_string();
    assert!(err.contains("truncated"), "{err}");
    let err = State::from_bytes(b"garbage bytes of some other kind", "{guid-a}")
        .unwrap_err()
        .to_string();
    assert!(err.contains("not a serialized wetmodes state"), "{err}");
}

#[test]
fn bad_parameters_and_inputs_are_rejected_with_the_item_named() {
    let structure = coupled_structure();
    let mut params = Parameters::defaults(&structure);
    params.zeta[1] = -0.1;
    let err = Simulator::new(structure.clone(), params, 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("zeta[2] = -0.1 is outside 0..=1e6"), "{err}");
    // A damping ratio far beyond any structure is refused rather than left to a matrix
    // exponential that (at ζ ~ 1e50) never returns.
    let mut params = Parameters::defaults(&structure);
    params.zeta[0] = 1e50;
    let err = Simulator::new(structure.clone(), params, 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("zeta[1] = 100000000000000000000000000000000000000000000000000 is outside"),
        "{err}"
    );
    let mut params = Parameters::defaults(&structure);
    params.rho = 0.0;
    let err = Simulator::new(structure.clone(), params, 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("rho"), "{err}");
    let mut params = Parameters::defaults(&structure);
    params.p_start.pop();
    let err = Simulator::new(structure.clone(), params, 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("p_start has 2 values for 3 modes"), "{err}");
    let mut sim = Simulator::new(structure.clone(), Parameters::defaults(&structure), 0.0).unwrap();
    let err = sim
        .set_force(&[0.0, f64::NAN, 0.0])
        .unwrap_err()
        .to_string();
    assert!(err.contains("f[2]") && err.contains("not finite"), "{err}");
    assert!(sim.step(0.0).is_err());
    assert!(sim.step(f64::INFINITY).is_err());
}

//! The FMU's point ports through the C interface: point forces and moments in, point motions
//! out, with the same exact stepping as the generalized forces f.
//!
//! Two instances of the same FMU (the floating hemisphere with two points) are driven, one by
//! loads at the points, one by the generalized forces of those loads through f[i], summed in the
//! order the simulator sums them: they agree bit for bit (asserted with `==`), including input
//! derivatives and an FMU state round trip. With input derivatives the two routes round
//! l + l̇h and B l + B l̇ h differently: measured 1.4e-16 relative on the outputs, 4e-17 on the
//! inputs (tolerances 1e-12 and 1e-14).

mod common;
mod fmi_support;

use std::ffi::c_int;

use fmi_support::*;
use wetmodes::fmi::variables::{Layout, Variable};
use wetmodes::fmi2::types::Status;
use wetmodes::fmi2::*;
use wetmodes::model::Model;

fn model() -> Model {
    // Its own added-mass cache entry (the guid is the model's digest).
    common::hemisphere_with_points(1011.0)
}

fn layout(model: &Model) -> Layout {
    Layout::with_points(model.mode_count(), &model.points)
}

/// The value reference of the variable named `name`.
fn vr_of(layout: &Layout, name: &str) -> u32 {
    let v = layout
        .variables()
        .find(|&v| layout.name(v) == name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    layout.value_reference(v)
}

fn get_vrs(c: Component, vrs: &[u32]) -> (Status, Vec<f64>) {
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: arrays of nvr elements.
    let status = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    (status, out)
}

fn set_vrs(c: Component, vrs: &[u32], values: &[f64]) -> Status {
    // SAFETY: arrays of nvr elements.
    unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

fn set_rates(c: Component, vrs: &[u32], values: &[f64]) -> Status {
    let orders = vec![1 as c_int; vrs.len()];
    // SAFETY: arrays of nvr elements.
    unsafe {
        fmi2SetRealInputDerivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr())
    }
}

/// f = Σ_k B[:, k] l_k in the simulator's order (points in order, per point the force then the
/// moment components), from 0.
fn generalized(model: &Model, load: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; model.mode_count()];
    let mut k = 0;
    for point in &model.points {
        for list in [Some(&point.shape), point.rotation.as_ref()]
            .into_iter()
            .flatten()
        {
            for axis in 0..3 {
                for (f, vector) in f.iter_mut().zip(list) {
                    *f += vector[axis] * load[k];
                }
                k += 1;
            }
        }
    }
    assert_eq!(k, load.len());
    f
}

/// Asserts |a − b| ≤ tol · max|b| elementwise; keeps the largest relative difference in `worst`.
fn close(a: &[f64], b: &[f64], tol: f64, worst: &mut f64) {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    for (x, y) in a.iter().zip(b) {
        let d = (x - y).abs() / scale;
        *worst = worst.max(d);
        assert!(d <= tol, "{x} vs {y}: {d:e} relative");
    }
}

#[test]
fn point_loads_drive_the_fmu_as_their_generalized_forces_do() {
    let model = model();
    let layout = layout(&model);
    let bytes = model.to_json();
    let fixture = Fixture::new("points", bytes.as_bytes());
    let log = new_log();
    let by_point = fixture.instantiate(log);
    let by_force = fixture.instantiate(log);
    for c in [by_point, by_force] {
        assert_eq!(setup(c, 0.0, None), Status::Ok);
        assert_eq!(enter(c), Status::Ok);
        assert_eq!(exit(c), Status::Ok);
    }
    let loads: Vec<u32> = [
        "bow.force[1]",
        "bow.force[2]",
        "bow.force[3]",
        "bow.moment[1]",
        "bow.moment[2]",
        "bow.moment[3]",
        "engine.force[1]",
        "engine.force[2]",
        "engine.force[3]",
    ]
    .iter()
    .map(|n| vr_of(&layout, n))
    .collect();
    let forces: Vec<u32> = (0..2)
        .map(|i| layout.value_reference(Variable::Force(i)))
        .collect();
    let outputs: Vec<u32> = layout
        .variables()
        .filter(|v| {
            matches!(
                v,
                Variable::P(_) | Variable::Pdot(_) | Variable::Pddot(_) | Variable::Point { .. }
            )
        })
        .filter(|v| v.causality() == wetmodes::fmi::variables::Causality::Output)
        .map(|v| layout.value_reference(v))
        .collect();
    assert_eq!(outputs.len(), 6 + 15 + 9);
    let h = 0.01;
    let mut state = None;
    let (mut worst, mut worst_input) = (0.0f64, 0.0f64);
    for n in 0..120 {
        let t = n as f64 * h;
        // Loads held over each step for 60 steps (the same arithmetic on both routes: equal
        // bit for bit), then every 10th step a load with a rate (l + l̇h and B l + B l̇ h round
        // differently: equal to round-off).
        let ramped = n >= 60;
        if !ramped || n % 10 == 0 {
            let load: Vec<f64> = (0..9)
                .map(|k| 1e4 * ((k + 1) as f64 * 0.7 + t).sin())
                .collect();
            assert_eq!(set_vrs(by_point, &loads, &load), Status::Ok);
            assert_eq!(
                set_vrs(by_force, &forces, &generalized(&model, &load)),
                Status::Ok
            );
        }
        if ramped && n % 10 == 0 {
            let rate: Vec<f64> = (0..9).map(|k| 3e3 * (k as f64 - 4.0)).collect();
            assert_eq!(set_rates(by_point, &loads, &rate), Status::Ok);
            assert_eq!(
                set_rates(by_force, &forces, &generalized(&model, &rate)),
                Status::Ok
            );
        }
        if n == 75 {
            let (s, st) = get_state(by_point);
            assert_eq!(s, Status::Ok);
            state = Some((st, get_vrs(by_point, &outputs).1));
        }
        // Direct feedthrough: the outputs right after the inputs were set, then after the step.
        let (s1, a) = get_vrs(by_point, &outputs);
        let (s2, b) = get_vrs(by_force, &outputs);
        assert_eq!((s1, s2), (Status::Ok, Status::Ok));
        if ramped {
            close(&a, &b, 1e-12, &mut worst);
        } else {
            assert_eq!(a, b, "before the step at t = {t}");
        }
        assert_eq!(step(by_point, t, h), Status::Ok);
        assert_eq!(step(by_force, t, h), Status::Ok);
        // The inputs after a ramped step are the ramp's values.
        let (_, l) = get_vrs(by_point, &loads);
        let (_, f) = get_vrs(by_force, &forces);
        close(&generalized(&model, &l), &f, 1e-14, &mut worst_input);
    }
    println!("ramped: outputs {worst:e}, inputs {worst_input:e} (max relative difference)");
    // Back to t = 0.75 and on: the same outputs as then.
    let (st, then) = state.unwrap();
    assert_eq!(set_state(by_point, st), Status::Ok);
    assert_eq!(get_vrs(by_point, &outputs).1, then);
    let bytes = serialize(by_point, st);
    let (s, back) = deserialize(by_point, &bytes);
    assert_eq!(s, Status::Ok);
    assert_eq!(set_state(by_point, back), Status::Ok);
    assert_eq!(get_vrs(by_point, &outputs).1, then);

    // The output derivatives: d/dt displacement is the velocity, d/dt velocity the acceleration.
    let pairs = [
        ("bow.displacement[3]", 1, "bow.velocity[3]"),
        ("bow.velocity[1]", 1, "bow.acceleration[1]"),
        ("bow.rotation[2]", 1, "bow.angular_velocity[2]"),
        ("engine.displacement[3]", 2, "engine.acceleration[3]"),
    ];
    for (name, order, equal) in pairs {
        let vr = [vr_of(&layout, name)];
        let mut value = [0.0];
        // SAFETY: arrays of one element.
        let s = unsafe {
            fmi2GetRealOutputDerivatives(
                by_point,
                vr.as_ptr(),
                1,
                [order].as_ptr(),
                value.as_mut_ptr(),
            )
        };
        assert_eq!(s, Status::Ok);
        let (_, want) = get_vrs(by_point, &[vr_of(&layout, equal)]);
        let scale = want[0].abs().max(1e-300);
        assert!(
            (value[0] - want[0]).abs() <= 1e-14 * scale,
            "{name}: {} vs {}",
            value[0],
            want[0]
        );
    }

    // Misuse: an output cannot be set, an input derivative is of order 1 only.
    let before = errors(log).len();
    assert_eq!(
        set_vrs(by_point, &[vr_of(&layout, "bow.velocity[1]")], &[1.0]),
        Status::Error
    );
    let vr = [vr_of(&layout, "engine.force[2]")];
    // SAFETY: arrays of one element.
    let s = unsafe {
        fmi2SetRealInputDerivatives(by_point, vr.as_ptr(), 1, [2].as_ptr(), [1.0].as_ptr())
    };
    assert_eq!(s, Status::Error);
    let said = errors(log)[before..].join("\n");
    assert!(
        said.contains("bow.velocity[1] is an output and cannot be set"),
        "{said}"
    );
    assert!(
        said.contains("derivative order 2 of engine.force[2] is not supported"),
        "{said}"
    );
    free(by_point);
    free(by_force);
}

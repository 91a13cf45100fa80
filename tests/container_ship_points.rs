//! The shell ship's named points have rotations again, from the spider of a patch of nodes
//! around each (src/example/container_ship/shell_points.rs), checked against truth:
//!
//! - the FE model's own rigid-body modes (bundled): every point's stored rotation is the
//!   rotation of the whole structure's rigid motion;
//! - an Euler–Bernoulli bending field on the deck's nodes (plane sections stay plane and normal,
//!   so the material rotation is the section rotation): the spider gives it within the error
//!   bound of a least-squares fit;
//! - the duality through the FMU: a moment M at a point drives the FMU exactly as the
//!   generalized forces Σ f_i · u_i,k of the spider's nodal forces f_i (the RBE3 distribution of
//!   M) on the patch's FE displacements do.

mod fmi_support;

use nalgebra::{Matrix3, Vector3};

use fmi_support::*;
use wetmodes::example::container_ship::shell::{self, ShellDensity};
use wetmodes::example::container_ship::shell_modes::{self, RIGID_BELOW_HZ};
use wetmodes::example::container_ship::shell_points;
use wetmodes::example::container_ship::{Condition, MeshDensity, bundled_shell, dry_modes};
use wetmodes::fmi::variables::{Layout, Variable};
use wetmodes::fmi2::types::Status;
use wetmodes::fmi2::*;
use wetmodes::import::{FeMesh, FeMode, FeModes, Location};

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The centroid of `x`, the arms r_i = x_i − c and ‖J⁻¹‖₂ of J = Σ (|r|² I − r rᵀ), computed
/// here independently of the library's spider.
fn inertia(x: &[[f64; 3]]) -> ([f64; 3], Vec<[f64; 3]>, f64) {
    let n = x.len() as f64;
    let c = [0, 1, 2].map(|k| x.iter().map(|p| p[k]).sum::<f64>() / n);
    let arms: Vec<[f64; 3]> = x.iter().map(|&p| sub(p, c)).collect();
    let mut j = Matrix3::zeros();
    for r in &arms {
        let r = Vector3::from(*r);
        j += Matrix3::identity() * r.norm_squared() - r * r.transpose();
    }
    (c, arms, 1.0 / j.symmetric_eigenvalues().min())
}

/// The FE rigid-body modes of the bundle (ccx's arbitrary basis of translations and rotations):
/// at every named point of both conditions, the stored rotation is the rotation ω of the
/// least-squares rigid motion of all ~2 000 stored nodes.
///
/// Tolerance: the FE modes are rigid to the `.frd`'s six digits (the fit's largest residual on
/// the stored nodes, printed, is 1.3–2.8e-6 of the largest displacement; asserted below 2e-5),
/// and a point's spider maps a residual e_i on its patch to a rotation error of at most
/// ‖J⁻¹‖ Σ |r_i| |e_i| (J the patch's polar inertia): that bound with |e_i| the largest
/// residual (the patch's own nodes are not stored), plus the stored rotation's rounding (5e-6
/// relative), is the tolerance. Measured errors 3e-12 to 1.5e-10 rad against |ω| of 2.5e-7 to
/// 1.6e-5 rad, 4 to 100 times inside the tolerance.
#[test]
fn the_fe_rigid_modes_give_their_rotation_at_every_point() {
    for condition in Condition::ALL {
        let (deck, fe, data) = bundled_shell(condition).unwrap();
        let x: Vec<[f64; 3]> = data
            .nodes
            .iter()
            .map(|&n| fe.position(n).unwrap())
            .collect();
        let (_, arms, _) = inertia(&x);
        let spider = wetmodes::import::spider::Spider::new("all stored nodes", &x).unwrap();
        let mut rigid = 0;
        for (k, (number, u)) in data.displacements.iter().enumerate() {
            let listed = data.modes.iter().find(|m| m.number == *number).unwrap();
            if listed.frequency_hz >= RIGID_BELOW_HZ {
                continue;
            }
            rigid += 1;
            let omega = spider.rotation(u).unwrap();
            // The residual of the rigid fit at each stored node.
            let n = u.len() as f64;
            let mean = [0, 1, 2].map(|c| u.iter().map(|v| v[c]).sum::<f64>() / n);
            let residual: Vec<f64> = u
                .iter()
                .zip(&arms)
                .map(|(&v, &r)| {
                    let fit = cross(omega, r);
                    norm(sub(sub(v, mean), fit))
                })
                .collect();
            let peak = u.iter().map(|&v| norm(v)).fold(0.0, f64::max);
            let worst = residual.iter().copied().fold(0.0, f64::max);
            eprintln!(
                "{} FE mode {number}: |ω| = {:.4e} rad, rigid-fit residual {:.1e} of the largest \
                 displacement {peak:.3e} m",
                condition.name(),
                norm(omega),
                worst / peak
            );
            assert!(worst < 2e-5 * peak, "FE mode {number} is not rigid");
            for point in &data.points {
                let theta = point.rotations[k];
                let patch = shell_points::patch_nodes(&fe, point.node);
                let px: Vec<[f64; 3]> = patch.iter().map(|&id| fe.position(id).unwrap()).collect();
                let (_, parms, inverse) = inertia(&px);
                let leak: f64 = parms.iter().map(|r| norm(*r) * worst).sum();
                let tolerance = inverse * leak + 5e-6 * norm(omega);
                let error = norm(sub(theta, omega));
                eprintln!(
                    "  {}: error {error:.2e} rad, tolerance {tolerance:.2e}",
                    point.name
                );
                assert!(
                    error <= tolerance,
                    "{} FE mode {number} at {}: {theta:?} vs {omega:?}",
                    condition.name(),
                    point.name
                );
            }
        }
        assert_eq!(
            rigid,
            6,
            "{}: the bundle has the 6 rigid modes",
            condition.name()
        );
        // The bundle's points are the deck's.
        assert_eq!(data.points.len(), deck.points.len());
    }
}

/// The coarse full-load deck read back.
fn deck_mesh(condition: Condition) -> (shell::ShellDeck, FeMesh) {
    let deck = shell::deck(condition, ShellDensity::Coarse).unwrap();
    let fe = wetmodes::import::inp::parse_text(&deck.text, "deck").unwrap();
    (deck, fe)
}

/// Euler–Bernoulli bending, vertical and horizontal, of the hull girder: w(x), v(x), plane
/// sections normal to the neutral axis (z = Z_NA, y = 0): u = (−(z − Z_NA) w′ − y v′, v, w),
/// whose material rotation ½ ∇ × u is the section rotation (0, −w′, v′) everywhere.
struct Bending {
    w: f64,
    v: f64,
    /// The wavenumber in rad/m.
    k: f64,
}

const Z_NA: f64 = -3.0;

impl Bending {
    fn at(&self, p: [f64; 3]) -> [f64; 3] {
        let [x, y, z] = p;
        let (w, dw) = (
            self.w * (self.k * x).cos(),
            -self.w * self.k * (self.k * x).sin(),
        );
        let (v, dv) = (
            self.v * (self.k * x + 0.3).sin(),
            self.v * self.k * (self.k * x + 0.3).cos(),
        );
        [-(z - Z_NA) * dw - y * dv, v, w]
    }

    fn rotation(&self, x: f64) -> [f64; 3] {
        let dw = -self.w * self.k * (self.k * x).sin();
        let dv = self.v * self.k * (self.k * x + 0.3).cos();
        [0.0, -dw, dv]
    }
}

/// Bending fields of two wavelengths on the deck's nodes: at every named point the spider gives
/// the section rotation at its patch's centroid, with an error that is the field's curvature
/// over the patch (the bending strain and the change of slope across it) and so shrinks with
/// the wavenumber k: relative to the rotation's amplitude A k, measured 0.24–0.62 % at k = π/L
/// (a wavelength of 2 L, the 2-node mode's scale) and 2.5 % at the bow, whose patch is one-sided
/// (the FP), then 0.09–0.40 % at π/(2L). Asserted: below 5 % at π/L, and at least first-order
/// convergence (the error relative to A k at most 0.6 times as large at half the wavenumber;
/// measured 0.38–0.53, the bow 0.16).
#[test]
fn a_bending_field_gives_the_section_rotation() {
    let (deck, fe) = deck_mesh(Condition::FullLoad);
    let k0 = std::f64::consts::PI / 171.0;
    for (name, id) in &deck.points {
        let patch = shell_points::patch(&fe, name, *id).unwrap();
        let x: Vec<[f64; 3]> = patch
            .nodes
            .iter()
            .map(|&n| fe.position(n).unwrap())
            .collect();
        let (c, _, _) = inertia(&x);
        let relative = |k: f64| {
            let field = Bending {
                w: 1e-3,
                v: 6e-4,
                k,
            };
            let u: Vec<[f64; 3]> = x.iter().map(|&p| field.at(p)).collect();
            let theta = patch.spider.rotation(&u).unwrap();
            let amplitude = k * (field.w.powi(2) + field.v.powi(2)).sqrt();
            norm(sub(theta, field.rotation(c[0]))) / amplitude
        };
        let (coarse, fine) = (relative(k0), relative(0.5 * k0));
        eprintln!(
            "{name}: {} nodes, centroid {:+.2} m from the point along x; error {coarse:.2e} \
             (k = π/L), {fine:.2e} (π/2L) of the amplitude",
            patch.nodes.len(),
            c[0] - fe.position(*id).unwrap()[0]
        );
        assert!(coarse < 0.05, "{name}: {coarse}");
        assert!(fine <= 0.6 * coarse, "{name}: {coarse} → {fine}");
    }
}

/// A moment at a point is energy-consistent with the point's rotation output, through the FMU:
/// the ship's model from two bending fields as FE modes (its points' rotations by the spider),
/// one FMU instance driven by `bow.moment`, one by the generalized forces Σ_i f_i · u_i,k of the
/// spider's nodal forces on the patch's displacements (rigid-body modes: the patch moving
/// rigidly with the point). First, per mode, M · θ_k equals that virtual work to round-off
/// (1e-12 of |M| |θ_k|: measured 1.2e-13, the round-off of the mode's translation over the
/// patch, whose forces sum to zero only to round-off); then the two instances' outputs agree
/// to 1e-12 of their largest value (measured 1.1e-13).
#[test]
fn a_moment_does_the_work_of_the_spiders_forces_through_the_fmu() {
    let condition = Condition::FullLoad;
    let (deck, fe) = deck_mesh(condition);
    let fields = [
        Bending {
            w: 1e-3,
            v: 0.0,
            k: 2.0 * std::f64::consts::PI / 171.0,
        },
        Bending {
            w: 0.0,
            v: 1e-3,
            k: 2.0 * std::f64::consts::PI / 171.0,
        },
    ];
    let at = Location {
        file: "bending".into(),
        line: 0,
    };
    let modes = FeModes {
        source: "bending fields".into(),
        modes: fields
            .iter()
            .enumerate()
            .map(|(k, f)| FeMode {
                number: k as u32 + 1,
                frequency_hz: 1.3 + 0.5 * k as f64,
                generalized_mass: 1.0,
                displacement: fe
                    .node_ids
                    .iter()
                    .zip(&fe.positions)
                    .map(|(&id, &p)| (id, f.at(p)))
                    .collect(),
                rotation: None,
                at: at.clone(),
            })
            .collect(),
        other_steps: 0,
    };
    let (model, report) =
        shell_modes::model(condition, MeshDensity::Coarse, &deck, &fe, &modes, 2).unwrap();
    assert_eq!(report.iter().filter(|r| r.name.is_some()).count(), 2);
    let (name, node) = deck
        .points
        .iter()
        .find(|(n, _)| n == "bow")
        .unwrap()
        .clone();
    let point = model.points.iter().find(|p| p.name == name).unwrap();
    let rotation = point.rotation.as_ref().unwrap();
    let patch = shell_points::patch(&fe, &name, node).unwrap();
    let moment = [3.0e6, -2.0e6, 5.0e6];
    let forces = patch.spider.nodal_forces(moment);
    let scale = dry_modes::GENERALIZED_MASS.sqrt();
    let xp = fe.position(node).unwrap();
    let mut generalized = Vec::new();
    // The patch's displacements relative to the point's (the forces are self-equilibrated, so
    // a common translation does no work: dropping it keeps the sums free of the round-off of
    // large cancelling terms).
    for (k, mode) in model.modes.iter().enumerate() {
        let u: Vec<[f64; 3]> = if k < fields.len() {
            let at_point = fields[k].at(xp);
            patch
                .nodes
                .iter()
                .map(|&n| sub(fields[k].at(fe.position(n).unwrap()), at_point).map(|v| v * scale))
                .collect()
        } else {
            // A rigid-body mode: the point's rotation carried rigidly to the patch.
            assert_eq!(mode.frequency_hz, 0.0);
            patch
                .nodes
                .iter()
                .map(|&n| cross(rotation[k], sub(fe.position(n).unwrap(), xp)))
                .collect()
        };
        let work: f64 = forces
            .iter()
            .zip(&u)
            .map(|(f, v)| f[0] * v[0] + f[1] * v[1] + f[2] * v[2])
            .sum();
        // Round-off: relative to |M| |θ_k| (M · θ_k cancels for some modes).
        let through: f64 = (0..3).map(|c| moment[c] * rotation[k][c]).sum();
        let scale = norm(moment) * norm(rotation[k]);
        eprintln!(
            "{}: M·θ {through:.6e}, work {work:.6e} (difference {:.1e} of |M| |θ|)",
            mode.name,
            (work - through).abs() / scale.max(f64::MIN_POSITIVE)
        );
        assert!(
            (work - through).abs() <= 1e-12 * scale,
            "{}: {work} vs {through}",
            mode.name
        );
        generalized.push(work);
    }
    // Through the FMU.
    let layout = Layout::with_points(model.mode_count(), &model.points);
    let vr_of = |n: &str| {
        layout.value_reference(
            layout
                .variables()
                .find(|&v| layout.name(v) == n)
                .unwrap_or_else(|| panic!("no {n}")),
        )
    };
    let moments: Vec<u32> = (1..=3)
        .map(|c| vr_of(&format!("bow.moment[{c}]")))
        .collect();
    let f: Vec<u32> = (0..model.mode_count())
        .map(|i| layout.value_reference(Variable::Force(i)))
        .collect();
    let outputs: Vec<u32> = layout
        .variables()
        .filter(|v| {
            matches!(
                v,
                Variable::P(_) | Variable::Pdot(_) | Variable::Point { .. }
            )
        })
        .filter(|v| v.causality() == wetmodes::fmi::variables::Causality::Output)
        .map(|v| layout.value_reference(v))
        .collect();
    let json = model.to_json();
    let fixture = Fixture::new("shell-moment", json.as_bytes());
    let log = new_log();
    let (by_moment, by_force) = (fixture.instantiate(log), fixture.instantiate(log));
    for c in [by_moment, by_force] {
        assert_eq!(setup(c, 0.0, None), Status::Ok);
        assert_eq!(enter(c), Status::Ok);
        assert_eq!(exit(c), Status::Ok);
    }
    // SAFETY: arrays of nvr elements.
    unsafe {
        assert_eq!(
            fmi2SetReal(by_moment, moments.as_ptr(), 3, moment.as_ptr()),
            Status::Ok
        );
        assert_eq!(
            fmi2SetReal(by_force, f.as_ptr(), f.len(), generalized.as_ptr()),
            Status::Ok
        );
    }
    let h = 0.05;
    let mut worst = 0.0f64;
    for n in 0..40 {
        assert_eq!(step(by_moment, n as f64 * h, h), Status::Ok);
        assert_eq!(step(by_force, n as f64 * h, h), Status::Ok);
        let mut a = vec![0.0; outputs.len()];
        let mut b = vec![0.0; outputs.len()];
        // SAFETY: arrays of nvr elements.
        unsafe {
            assert_eq!(
                fmi2GetReal(by_moment, outputs.as_ptr(), outputs.len(), a.as_mut_ptr()),
                Status::Ok
            );
            assert_eq!(
                fmi2GetReal(by_force, outputs.as_ptr(), outputs.len(), b.as_mut_ptr()),
                Status::Ok
            );
        }
        let peak = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(peak > 0.0);
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs() / peak);
        }
    }
    eprintln!("outputs: largest difference {worst:.1e} of the largest output");
    assert!(worst <= 1e-12, "{worst}");
    free(by_moment);
    free(by_force);
}

//! The BEM's interface: default options, progress messages, the reported diagnostics.

use std::sync::{Arc, Mutex};

use wetmodes::bem::{self, Options, Solver};
use wetmodes::example::bodies;

#[test]
fn default_options_progress_and_diagnostics() {
    let options = Options::default();
    assert!(matches!(options.solver, Solver::Iterative { .. }) && options.use_symmetry);
    let messages = Arc::new(Mutex::new(Vec::<String>::new()));
    let sink = Arc::clone(&messages);
    let options = Options {
        progress: Some(Arc::new(move |m: &str| {
            sink.lock().unwrap().push(m.to_string())
        })),
        ..options
    };
    let model = bodies::floating_hemisphere_model(1.0, 8, &[(1, 1.0, 1000.0), (3, 2.0, 1000.0)])
        .expect("valid example");
    let a = bem::generalized_added_mass(&model, &options).expect("BEM solution");
    let messages = messages.lock().unwrap();
    // Assembling (both halves of the symmetric problem at once), solving, the summary.
    assert!(a.symmetry_used);
    assert_eq!(messages.len(), 3, "{messages:?}");
    assert!(messages.last().unwrap().contains("asymmetry"));
    assert!(a.iterations.is_some_and(|i| i > 0));
    assert!(a.timings.assembly_s > 0.0);
    assert_eq!(a.matrix.shape(), (2, 2));
    assert_eq!(a.matrix, a.matrix.transpose());
    // The discrete A is not exactly symmetric; the measure is reported (its size is a property
    // of the mesh, not of this test).
    assert!(a.asymmetry > 0.0 && a.asymmetry.is_finite());
    assert_eq!(a.potentials.shape(), (model.mesh.nodes.len(), 2));
}

#[test]
fn a_tolerance_outside_zero_one_is_an_error() {
    let model = bodies::floating_hemisphere_model(1.0, 4, &[(1, 1.0, 1000.0)]).unwrap();
    for relative_tolerance in [0.0, -1e-8, 1.0, f64::NAN] {
        let options = Options {
            solver: Solver::Iterative { relative_tolerance },
            ..Options::default()
        };
        let error = bem::generalized_added_mass(&model, &options).unwrap_err();
        assert!(
            matches!(error, bem::BemError::Tolerance { tolerance }
                if tolerance.to_bits() == relative_tolerance.to_bits()),
            "{error}"
        );
        assert!(error.to_string().contains("relative tolerance"), "{error}");
    }
}

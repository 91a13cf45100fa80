//! Progress of the BEM on stderr: a progress bar (indicatif) for the assembly and the iterative
//! solve when stderr is a terminal, the plain `wetmodes: …` log lines otherwise (pipes, CI
//! logs), as before.

use std::io::IsTerminal;
use std::sync::{Arc, Mutex};

use indicatif::{ProgressBar, ProgressStyle};
use wetmodes::bem::{self, Solver, Step};

/// The phase a bar is drawn for.
#[derive(Clone, Copy, PartialEq)]
enum Phase {
    Assembly,
    Solve,
}

/// BEM options with `solver` that report progress on stderr: a bar on a terminal, log lines
/// otherwise.
pub fn bem_options(solver: Solver) -> bem::Options {
    if !std::io::stderr().is_terminal() {
        return bem::Options {
            solver,
            progress: Some(Arc::new(|message: &str| eprintln!("wetmodes: {message}"))),
            ..bem::Options::default()
        };
    }
    let bar: Arc<Mutex<Option<(Phase, ProgressBar)>>> = Arc::new(Mutex::new(None));
    let for_messages = Arc::clone(&bar);
    let progress = move |message: &str| {
        // A message ends a phase (the BEM says "solving" after the assembly, "done" after the
        // solve): the bar of the phase stays as it is (abandon, not finish, which would fill
        // it) and the message goes below.
        // indicatif leaves the cursor at the end of the bar's line: a newline first.
        let mut current = for_messages.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, bar)) = current.take() {
            bar.abandon();
            eprintln!();
        }
        eprintln!("wetmodes: {message}");
    };
    let steps = move |step: Step| {
        let mut current = bar.lock().unwrap_or_else(|e| e.into_inner());
        let (phase, position, length, template) = match step {
            Step::Assembly { done, total } => (
                Phase::Assembly,
                done,
                total,
                "wetmodes: BEM assembly {bar:40} {pos}/{len} rows, {elapsed}",
            ),
            Step::Solve { products, limit } => (
                Phase::Solve,
                products,
                limit,
                "wetmodes: BEM solve    {bar:40} {pos} GMRES products (limit {len}), {elapsed}",
            ),
        };
        if current.as_ref().is_none_or(|(p, _)| *p != phase) {
            if let Some((_, old)) = current.take() {
                old.abandon();
            }
            let style = ProgressStyle::with_template(template)
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            *current = Some((phase, ProgressBar::new(length as u64).with_style(style)));
        }
        if let Some((_, bar)) = current.as_ref() {
            bar.set_position(position as u64);
            if phase == Phase::Assembly && position >= length {
                bar.finish();
            }
        }
    };
    bem::Options {
        solver,
        progress: Some(Arc::new(progress)),
        steps: Some(Arc::new(steps)),
        ..bem::Options::default()
    }
}

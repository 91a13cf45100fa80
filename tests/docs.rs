//! The README and docs/ cannot rot: every command in their ```sh blocks is either run here (the
//! `wetmodes …` lines, in order, in a scratch folder, so that a later command reads what an
//! earlier one wrote; `cp tests/data/…` copies the checked-in file there; `ccx -i NAME` runs
//! CalculiX there, or, where ccx is not installed, puts the checked-in result of the same deck,
//! tests/data/small_barge.frd, in its place) or is a line of a script that CI runs (`cargo …`), or
//! names a script in build/ that parses (`bash -n`); the README's library snippet is the crate's doctest, which
//! `cargo test` compiles; and every relative link points at a file that exists.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every docs/*.md, with their text.
fn documents() -> Vec<(PathBuf, String)> {
    let mut paths = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    paths.extend(docs);
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// The lines of the fenced blocks of `language` in `text`.
fn blocks(text: &str, language: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut current: Option<Vec<String>> = None;
    for line in text.lines() {
        let trimmed = line.trim_start();
        match &mut current {
            None if trimmed.strip_prefix("```") == Some(language) => current = Some(Vec::new()),
            Some(lines) if trimmed.starts_with("```") => {
                out.push(std::mem::take(lines));
                current = None;
            }
            Some(lines) => lines.push(line.to_string()),
            None => {}
        }
    }
    out
}

/// A shell line without its trailing comment.
fn command(line: &str) -> &str {
    line.split(" #").next().unwrap().trim()
}

/// The text of the scripts CI runs: .ci/run and build/*.sh.
fn scripts() -> String {
    let mut text = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    for entry in std::fs::read_dir(root().join("build")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "sh") {
            text.push_str(&std::fs::read_to_string(path).unwrap());
        }
    }
    text
}

#[test]
fn every_documented_command_runs_or_is_a_scripted_one() {
    let scripts = scripts();
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("docs_commands");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let mut ran = 0;
    for (path, text) in documents() {
        for block in blocks(&text, "sh") {
            for line in &block {
                let cmd = command(line);
                if cmd.is_empty() || cmd.starts_with('#') {
                    continue;
                }
                let words: Vec<&str> = cmd.split_whitespace().collect();
                let place = format!("{}: `{cmd}`", path.display());
                if let Some(args) = words
                    .strip_prefix(&["target/release/wetmodes"])
                    .or_else(|| words.strip_prefix(&["wetmodes"]))
                {
                    let out = Command::new(env!("CARGO_BIN_EXE_wetmodes"))
                        .args(args)
                        .current_dir(&scratch)
                        .output()
                        .unwrap();
                    assert!(
                        out.status.success(),
                        "{place} failed: {}",
                        String::from_utf8_lossy(&out.stderr)
                    );
                    ran += 1;
                } else if words[0] == "cp"
                    && words.len() == 3
                    && words[1].starts_with("tests/data/")
                {
                    std::fs::copy(root().join(words[1]), scratch.join(words[2]))
                        .unwrap_or_else(|e| panic!("{place}: {e}"));
                } else if words[0] == "ccx" && words.len() == 3 && words[1] == "-i" {
                    run_calculix(&scratch, words[2], &place);
                } else if words[0].starts_with("build/") && words[0].ends_with(".sh") {
                    let script = root().join(words[0]);
                    assert!(script.is_file(), "{place}: no such script");
                    let parsed = Command::new("bash")
                        .arg("-n")
                        .arg(&script)
                        .status()
                        .unwrap();
                    assert!(parsed.success(), "{place}: the script does not parse");
                } else {
                    assert!(
                        scripts.contains(cmd),
                        "{place} is neither a wetmodes command (run here) nor a line of .ci/run \
                         or build/*.sh"
                    );
                }
            }
        }
    }
    assert!(ran >= 4, "only {ran} wetmodes commands found in the docs");
}

/// Runs `ccx -i job` in `dir`. Without CalculiX the only deck the docs use, the tests' small
/// barge, has its ccx result checked in: that file stands in for the run (and says so).
fn run_calculix(dir: &Path, job: &str, place: &str) {
    let deck = std::fs::read_to_string(dir.join(format!("{job}.inp")))
        .unwrap_or_else(|e| panic!("{place}: {e}"));
    match Command::new("ccx")
        .arg("-i")
        .arg(job)
        .current_dir(dir)
        .output()
    {
        Ok(out) => assert!(
            out.status.success() && dir.join(format!("{job}.frd")).is_file(),
            "{place} failed: {}",
            String::from_utf8_lossy(&out.stdout)
        ),
        Err(_) => {
            let checked_in =
                std::fs::read_to_string(root().join("tests/data/small_barge.inp")).unwrap();
            assert_eq!(
                deck, checked_in,
                "{place}: no ccx, and no checked-in result of this deck"
            );
            eprintln!("{place}: ccx is not installed; using tests/data/small_barge.frd");
            std::fs::copy(
                root().join("tests/data/small_barge.frd"),
                dir.join(format!("{job}.frd")),
            )
            .unwrap();
        }
    }
}

#[test]
fn the_readme_library_snippet_is_the_crate_doctest() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let snippet = blocks(&readme, "rust");
    assert_eq!(snippet.len(), 1, "one rust block in the README");
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    let doc: String = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n");
    let doctest: Vec<String> = blocks(&doc, "rust,no_run")
        .into_iter()
        .next()
        .expect("a rust,no_run doctest in src/lib.rs")
        .into_iter()
        .filter(|l| !l.starts_with("# "))
        .collect();
    assert_eq!(snippet[0], doctest);
}

#[test]
fn relative_links_point_at_files() {
    for (path, text) in documents() {
        let dir = path.parent().unwrap();
        for piece in text.split("](").skip(1) {
            let target = piece.split(')').next().unwrap();
            if target.starts_with("http") || target.starts_with('#') {
                continue;
            }
            let file = target.split('#').next().unwrap();
            assert!(
                Path::new(dir).join(file).exists(),
                "{}: the link ({target}) points nowhere",
                path.display()
            );
        }
    }
}

//! Every way the FE import refuses bad input, each with the message that names the file, the
//! line or item, and what is wrong.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use wetmodes::import::{self, FeMode, FeModes, ImportOptions, Location, frd, inp};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

struct Dir(PathBuf);

impl Dir {
    fn new(tag: &str) -> Dir {
        let dir =
            std::env::temp_dir().join(format!("wetmodes-errors-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Dir(dir)
    }
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

fn barge_deck() -> String {
    std::fs::read_to_string(data("small_barge.inp")).unwrap()
}

fn wetted(set: &str) -> ImportOptions {
    ImportOptions {
        wetted: Some(set.to_string()),
        ..ImportOptions::default()
    }
}

/// The import's error message for the barge deck with `extra` appended.
fn barge_error(tag: &str, extra: &str, options: &ImportOptions) -> String {
    let dir = Dir::new(tag);
    let deck = dir.write("barge.inp", &(barge_deck() + extra));
    import::import(&deck, &data("small_barge.frd"), options)
        .unwrap_err()
        .to_string()
}

fn assert_contains(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "\"{part}\" not in: {message}");
    }
}

#[test]
fn an_element_in_the_wetted_set_that_cannot_be_a_panel() {
    let message = barge_error(
        "beam",
        "*ELEMENT, TYPE=B31, ELSET=WET\n1000, 1, 2\n*ELSET, ELSET=WET\nHULL\n",
        &wetted("wet"),
    );
    assert_contains(
        &message,
        &[
            "barge.inp, line",
            "element 1000",
            "B31",
            "cannot be a panel",
        ],
    );
}

#[test]
fn a_node_that_is_referenced_but_missing() {
    let dir = Dir::new("node");
    let deck = dir.write(
        "deck.inp",
        "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n*ELEMENT, TYPE=S3, ELSET=E\n7, 1, 2, 99\n",
    );
    let message = inp::read(&deck).unwrap_err().to_string();
    assert_contains(
        &message,
        &[
            "deck.inp, line 6",
            "element 7",
            "node 99",
            "does not define",
        ],
    );
}

fn barge_modes(edit: impl Fn(&mut FeMode)) -> FeModes {
    let mut modes = frd::read(&data("small_barge.frd")).unwrap();
    for mode in &mut modes.modes {
        edit(mode);
    }
    modes
}

#[test]
fn a_mode_without_a_displacement_at_a_wetted_node() {
    let mesh = inp::read(&data("small_barge.inp")).unwrap();
    let modes = barge_modes(|m| {
        m.displacement.remove(&1);
    });
    let message = import::build(&mesh, &modes, &wetted("HULL"))
        .unwrap_err()
        .to_string();
    assert_contains(
        &message,
        &[
            "small_barge.frd",
            "FE mode 7",
            "no displacement at node 1",
            "OUTPUT=2D",
        ],
    );
}

#[test]
fn results_of_another_model() {
    let mesh = inp::read(&data("small_barge.inp")).unwrap();
    let modes = FeModes {
        source: "other.frd".to_string(),
        modes: vec![FeMode {
            number: 1,
            frequency_hz: 2.0,
            generalized_mass: 1.0,
            displacement: HashMap::from([(5000, [0.0; 3]), (5001, [0.0; 3])]),
            rotation: None,
            at: Location {
                file: "other.frd".to_string(),
                line: 3,
            },
        }],
        other_steps: 0,
    };
    let message = import::build(&mesh, &modes, &wetted("HULL"))
        .unwrap_err()
        .to_string();
    assert_contains(
        &message,
        &[
            "other.frd",
            "none of the 2 nodes of FE mode 1",
            "another model",
        ],
    );
}

#[test]
fn a_wetted_set_with_nothing_below_the_waterline() {
    let message = barge_error(
        "dry",
        "",
        &ImportOptions {
            free_surface_z: -3.0,
            ..wetted("HULL")
        },
    );
    assert_contains(
        &message,
        &["set HULL", "no panel lies below the free surface z = -3"],
    );
}

#[test]
fn truncated_files() {
    let dir = Dir::new("truncated");
    let text = std::fs::read_to_string(data("small_barge.frd")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Cut inside a DISP block, and after a complete block but before 9999.
    for keep in [lines.len() / 2, lines.len() - 1] {
        let cut = dir.write("cut.frd", &lines[..keep].join("\n"));
        let message = frd::read(&cut).unwrap_err().to_string();
        assert_contains(&message, &["cut.frd", "ends early"]);
    }
    let deck = dir.write(
        "cut.inp",
        "*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=S4, ELSET=E\n1, 1, 2,\n",
    );
    let message = inp::read(&deck).unwrap_err().to_string();
    assert_contains(
        &message,
        &["cut.inp", "ends early", "line 4 ends with a comma"],
    );
}

#[test]
fn a_wetted_set_with_a_hole_or_internal_structure() {
    // Element 1 is the lowest shell of the end x = 0.
    let message = barge_error(
        "hole",
        "*ELSET, ELSET=HOLED, GENERATE\n2, 92\n",
        &wetted("holed"),
    );
    assert_contains(
        &message,
        &["set HOLED", "has a hole", "[0.0, -1.0, -0.5]", "element 2"],
    );
    let message = barge_error(
        "frames",
        "*ELSET, ELSET=BOTH\nHULL, FRAMES\n",
        &wetted("both"),
    );
    assert_contains(
        &message,
        &[
            "set BOTH",
            "joins 3 panels",
            "element 93",
            "internal structure",
        ],
    );
}

#[test]
fn a_panel_node_far_from_the_fe_surface() {
    let dir = Dir::new("far");
    // The same box 5 cm wider each side: 3.5 % of the 1.4 m element diagonal, beyond 1 %.
    let wide = barge_deck()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(", ").collect();
            if f.len() == 4
                && !l.starts_with('*')
                && f[2].parse::<f64>().is_ok_and(|y| y.abs() == 1.0)
            {
                let y: f64 = f[2].parse().unwrap();
                format!("{}, {}, {:?}, {}", f[0], f[1], 1.05 * y, f[3])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let panels = dir.write(
        "wide.inp",
        &wide
            .replace(
                "*ELEMENT, TYPE=S4, ELSET=FRAMES",
                "*ELEMENT, TYPE=B31, ELSET=FRAMES",
            )
            .replace(
                "*SHELL SECTION, ELSET=FRAMES",
                "*BEAM SECTION, ELSET=FRAMES",
            ),
    );
    let options = ImportOptions {
        panels: Some(panels.clone()),
        ..wetted("HULL")
    };
    let message = import::import(&data("small_barge.inp"), &data("small_barge.frd"), &options)
        .unwrap_err()
        .to_string();
    assert_contains(
        &message,
        &[
            "panel node",
            "from the FE surface",
            "farther than the tolerance",
            "--map-tolerance",
        ],
    );
    // A tolerance of 10 % takes it.
    let options = ImportOptions {
        map_tolerance: 0.1,
        ..options
    };
    let (_, summary) =
        import::import(&data("small_barge.inp"), &data("small_barge.frd"), &options).unwrap();
    assert!(
        (summary.max_distance - 0.05).abs() < 1e-12,
        "{}",
        summary.max_distance
    );
}

#[test]
fn unknown_sets_formats_points_and_mode_ranges() {
    let message = barge_error("set", "", &wetted("keel"));
    assert_contains(&message, &["no element set \"KEEL\"", "FRAMES, HULL"]);

    let message = import::import(
        Path::new("model.txt"),
        &data("small_barge.frd"),
        &wetted("HULL"),
    )
    .unwrap_err()
    .to_string();
    assert_contains(&message, &["model.txt", "unknown file type"]);

    let message = barge_error(
        "point",
        "",
        &ImportOptions {
            points: vec![wetmodes::import::NamedPoint {
                name: "bridge".to_string(),
                node: 4242,
                radius: None,
            }],
            ..wetted("HULL")
        },
    );
    assert_contains(&message, &["--point bridge=4242", "has no node 4242"]);

    let message = barge_error(
        "range",
        "",
        &ImportOptions {
            modes: Some("40-50".parse().unwrap()),
            ..wetted("HULL")
        },
    );
    assert_contains(
        &message,
        &["no FE mode is left", "10 modes in the file, 10 skipped"],
    );
    assert!("9-7".parse::<import::ModeRange>().is_err());
    assert!("a-7".parse::<import::ModeRange>().is_err());

    let message = barge_error("none", "", &ImportOptions::default());
    assert_contains(&message, &["--wetted SET", "--panels FILE"]);
}

#[test]
fn syntax_errors_name_the_file_and_line() {
    let dir = Dir::new("syntax");
    for (text, parts) in [
        (
            "*NODE\n1, 0, x, 0\n",
            &["line 2", "node coordinate \"x\""][..],
        ),
        (
            "*NODE\n1, 0, 0, 0\n1, 1, 0, 0\n",
            &["line 3", "node 1 is defined a second time"][..],
        ),
        (
            "*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=S4\n1, 1, 1, 1\n",
            &["line 4", "has 3 nodes, expected 4"][..],
        ),
        (
            "*ELEMENT\n1, 1, 2\n",
            &["line 1", "*ELEMENT without TYPE="][..],
        ),
        (
            "*ELSET, ELSET=A\nB\n",
            &["line 2", "set B is not defined"][..],
        ),
        (
            "*NSET, NSET=A, GENERATE\n5, 1\n",
            &["line 2", "GENERATE 5, 1, 1"][..],
        ),
        (
            "*INCLUDE, INPUT=missing.inp\n",
            &["line 1", "missing.inp", "cannot read the included file"][..],
        ),
    ] {
        let deck = dir.write("bad.inp", text);
        let message = inp::read(&deck).unwrap_err().to_string();
        assert_contains(&message, &["bad.inp"]);
        assert_contains(&message, parts);
    }
    let frd_text = std::fs::read_to_string(data("small_barge.frd")).unwrap();
    let disp = frd_text.find("DISP").unwrap();
    let first_line = disp + frd_text[disp..].find("\n -1 ").unwrap() + 1;
    let broken = format!(
        "{}{}XXXX{}",
        &frd_text[..first_line],
        &frd_text[first_line..first_line + 13],
        &frd_text[first_line + 17..]
    );
    let message = match frd::parse(&broken, "broken.frd") {
        Ok(_) => panic!("a broken number was read"),
        Err(e) => e.to_string(),
    };
    assert_contains(&message, &["broken.frd, line", "not a finite number"]);
}

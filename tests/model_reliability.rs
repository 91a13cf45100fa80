//! Model files a careless user or a fuzzer writes (issue 8): names that XML cannot carry,
//! duplicate JSON keys, magnitudes that floats cannot represent, and output names that are
//! not C identifiers. Each must be refused with a message naming the item, or handled, never
//! answered with exit 0 and a broken result.

use std::path::PathBuf;
use std::process::{Command, Output};

use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::model::{Invalid, Model, ModelErrorKind};
use wetmodes::packaging::model_description;

fn hemisphere() -> Model {
    floating_hemisphere_model(1.0, 4, &[(1, 2.0, 500.0), (3, 5.0, 300.0)]).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wetmodes-modelrel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn wetmodes(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wetmodes"))
        .args(args)
        .output()
        .unwrap()
}

/// Defect 4: a model, mode or description text with a character XML 1.0 cannot hold (§2.2:
/// U+0000, U+0001, U+FFFE, …) is refused by validation, naming the item.
#[test]
fn names_with_characters_xml_cannot_hold_are_refused() {
    for bad in ['\u{0}', '\u{1}', '\u{1b}', '\u{7f}', '\u{fffe}', '\u{ffff}'] {
        let text = format!("hull{bad}x");
        let code = u32::from(bad);
        let mut m = hemisphere();
        m.name = text.clone();
        let e = m.validate("t").unwrap_err();
        assert!(
            matches!(&e.kind, ModelErrorKind::Invalid(Invalid::NameCharacter { item, code: c, .. })
                if item == "the model name" && *c == code),
            "{bad:?}: {e}"
        );

        let mut m = hemisphere();
        m.modes[1].name = text.clone();
        let e = m.validate("t").unwrap_err();
        assert!(
            matches!(&e.kind, ModelErrorKind::Invalid(Invalid::NameCharacter { item, .. })
                if item == "the name of mode 2"),
            "{bad:?}: {e}"
        );

        let mut m = hemisphere();
        m.description = text.clone();
        let e = m.validate("t").unwrap_err();
        assert!(
            matches!(
                &e.kind,
                ModelErrorKind::Invalid(Invalid::TextCharacter { .. })
            ),
            "{bad:?}: {e}"
        );
        assert!(e.to_string().contains(&format!("U+{code:04X}")), "{e}");
        // The same through the JSON reader.
        let e = Model::from_json(&m.to_json(), "file.json").unwrap_err();
        assert!(e.to_string().starts_with("file.json: "), "{e}");
    }
    // Line breaks and tabs are text in a description, but not in a name.
    let mut m = hemisphere();
    m.description = "line one\n\tline two\r\n".to_string();
    m.validate("t").unwrap();
    m.name = "two\nlines".to_string();
    assert!(m.validate("t").is_err());
}

/// Defect 4: everything else XML needs is escaped: markup characters, and the white space an
/// XML parser would otherwise normalize to spaces in an attribute value (XML 1.0 §3.3.3).
#[test]
fn model_description_escapes_markup_and_white_space() {
    let mut m = hemisphere();
    m.name = "a<b>&\"c'".to_string();
    m.description = "line one\n\tline two\r".to_string();
    m.modes[0].name = "P<1>&".to_string();
    let bytes = m.to_json();
    let xml = model_description(&m, bytes.as_bytes(), &BemOptions::default(), "hemi");
    assert!(
        xml.contains(r#"modelName="a&lt;b&gt;&amp;&quot;c&apos;""#),
        "{xml}"
    );
    assert!(xml.contains("line one&#10;&#9;line two&#13;"), "{xml}");
    assert!(xml.contains("P&lt;1&gt;&amp;"), "{xml}");
    // Well-formed, and every attribute reads back as written.
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut seen_description = false;
    loop {
        match reader.read_event().unwrap() {
            quick_xml::events::Event::Eof => break,
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                for a in e.attributes() {
                    let a = a.unwrap();
                    let value = a
                        .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                        .unwrap();
                    let (element, key) = (
                        e.name().into_inner().to_string(),
                        a.key.into_inner().to_string(),
                    );
                    if element == "fmiModelDescription" && key == "modelName" {
                        assert_eq!(value, m.name);
                    }
                    if element == "fmiModelDescription" && key == "description" {
                        assert!(value.starts_with(&m.description), "{value:?}");
                        seen_description = true;
                    }
                }
            }
            _ => {}
        }
    }
    assert!(seen_description);
}

/// Defect 6: a key given twice in an object is a mistake, not "the last one wins".
#[test]
fn duplicate_json_keys_are_refused() {
    let json = hemisphere().to_json();
    let twice = json.replacen("\"density\":", "\"density\":1.0,\"density\":", 1);
    assert_ne!(twice, json);
    let e = Model::from_json(&twice, "ship.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("ship.json: ") && e.contains("duplicate key \"density\""),
        "{e}"
    );
    // At the top level and deep inside, too.
    let twice = json.replacen("{", "{\"name\":\"x\",", 1);
    let e = Model::from_json(&twice, "ship.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("duplicate key \"name\""), "{e}");
    let twice = json.replacen(
        "\"frequency_hz\":",
        "\"frequency_hz\":3.0,\"frequency_hz\":",
        1,
    );
    let e = Model::from_json(&twice, "ship.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("duplicate key \"frequency_hz\""), "{e}");
    // The file without duplicates still reads.
    Model::from_json(&json, "ship.json").unwrap();
}

/// True if `value` holds no JSON null anywhere (serde_json writes NaN and ±inf as null; the
/// report has no field that is null on purpose).
fn no_nulls(value: &serde_json::Value) -> bool {
    match value {
        serde_json::Value::Null => false,
        serde_json::Value::Array(a) => a.iter().all(no_nulls),
        serde_json::Value::Object(o) => o.values().all(no_nulls),
        _ => true,
    }
}

/// Defect 5: `analyze --json` never prints NaN (null) with exit 0. Models whose numbers floats
/// cannot carry are refused with a message naming the file; the norms are computed without
/// overflow, so a model that is representable gets a complete report.
#[test]
fn analyze_json_never_holds_nan_with_exit_zero() {
    let mut cases: Vec<(&str, Model)> = Vec::new();
    let mut m = hemisphere();
    for node in &mut m.mesh.nodes {
        for x in node.iter_mut() {
            *x *= 1e100;
        }
    }
    cases.push(("coordinates1e100", m));
    let mut m = hemisphere();
    m.fluid.density = 1e300;
    cases.push(("density1e300", m));
    let mut m = hemisphere();
    m.modes[0].generalized_mass = 5e-324;
    cases.push(("mass5e-324", m));
    let mut m = hemisphere();
    m.fluid.density = 1e150;
    cases.push(("density1e150", m));
    for (tag, model) in cases {
        let path = scratch(&format!("{tag}.json"));
        // Written without validation: the point is what the reader makes of such a file.
        std::fs::write(&path, model.to_json()).unwrap();
        let out = wetmodes(&["analyze".as_ref(), path.as_os_str(), "--json".as_ref()]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        if out.status.success() {
            let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
            assert!(no_nulls(&report), "{tag}: exit 0 with NaN: {stdout}");
        } else {
            assert!(
                stdout.is_empty(),
                "{tag}: printed a report and failed: {stdout}"
            );
            assert!(
                stderr.contains(&path.display().to_string()),
                "{tag}: the message does not name the file: {stderr}"
            );
        }
    }
}

/// Defect 8: without --model-identifier the identifier is derived from the output's name, made
/// a C identifier (my-ship → my_ship), and the derivation is said on stderr.
#[test]
fn default_model_identifier_is_made_a_c_identifier() {
    let model = scratch("ident.json");
    std::fs::write(&model, hemisphere().to_json()).unwrap();
    let library = scratch("libfake.so");
    std::fs::write(&library, b"\x7fELF stand-in").unwrap();
    for (file, id) in [("my-ship.fmu", "my_ship"), ("2nd hull.fmu", "_2nd_hull")] {
        let fmu = scratch(file);
        let out = wetmodes(&[
            "fmu".as_ref(),
            model.as_os_str(),
            "-o".as_ref(),
            fmu.as_os_str(),
            "--library".as_ref(),
            library.as_os_str(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{file}: {stderr}");
        assert!(
            stderr.contains(&format!("model identifier {id}"))
                && stderr.contains("--model-identifier"),
            "{file}: {stderr}"
        );
        let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        archive
            .by_name(&format!("binaries/linux64/{id}.so"))
            .unwrap_or_else(|_| panic!("{file}: no binaries/linux64/{id}.so"));
    }
    assert_eq!(wetmodes::packaging::model_identifier_from("ship"), "ship");
    assert_eq!(
        wetmodes::packaging::model_identifier_from("Schiff-ü.1"),
        "Schiff___1"
    );
    assert_eq!(wetmodes::packaging::model_identifier_from(""), "_");
}

//! Nastran bulk data and punch files: a horizontal cylinder with end caps whose grids are given
//! in a cylindrical system (CORD2C for CP and CD) in small-field, large-field and free-field
//! form must give the same model as the same structure in basic coordinates, to 1e-12 (the
//! cylindrical values are short decimals, exact in every field width; what remains is the
//! round-off of cos, sin and the rotation).

use std::fmt::Write;
use std::path::{Path, PathBuf};

use wetmodes::import::{self, ImportOptions, nastran, punch};

const M: usize = 12;
const NX: usize = 4;
const R: f64 = 1.5;

/// Grid ids and cylindrical coordinates (r, θ°, z = x) and their displacements per mode in the
/// cylindrical system (u_r, u_θ, u_z) with rotations.
fn grids() -> Vec<(u64, [f64; 3])> {
    let mut out = Vec::new();
    for i in 0..=NX {
        for j in 0..M {
            out.push((
                1 + (i * M + j) as u64,
                [R, 30.0 * j as f64 + 15.0, 1.5 * i as f64],
            ));
        }
    }
    out.push((1000, [0.0, 0.0, 0.0]));
    out.push((1001, [0.0, 0.0, 1.5 * NX as f64]));
    out
}

fn elements() -> Vec<(u64, Vec<u64>)> {
    let id = |i: usize, j: usize| 1 + (i * M + j % M) as u64;
    let mut out = Vec::new();
    for i in 0..NX {
        for j in 0..M {
            out.push((
                out.len() as u64 + 1,
                vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)],
            ));
        }
    }
    for j in 0..M {
        out.push((out.len() as u64 + 1, vec![1000, id(0, j + 1), id(0, j)]));
        out.push((out.len() as u64 + 1, vec![1001, id(NX, j), id(NX, j + 1)]));
    }
    out
}

fn cylindrical_displacement(mode: usize, grid: u64) -> ([f64; 3], [f64; 3]) {
    let g = grid as f64;
    match mode {
        0 => ([0.5, 0.25, 0.125], [0.0, 0.0, 0.01]),
        _ => (
            [0.001 * (g % 7.0), -0.5, 0.002 * (g % 5.0)],
            [0.01, 0.02 * (g % 3.0), 0.0],
        ),
    }
}

/// The basic position of cylindrical (r, θ°, z) in CORD2C 1 (its z along basic x, its x along
/// basic y): (z, r cos θ, r sin θ); the basis e_r, e_θ, e_z there.
fn basic(c: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let (s, co) = c[1].to_radians().sin_cos();
    (
        [c[2], c[0] * co, c[0] * s],
        [[0.0, co, s], [0.0, -s, co], [1.0, 0.0, 0.0]],
    )
}

fn rotate(b: &[[f64; 3]; 3], u: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| b[0][k] * u[0] + b[1][k] * u[1] + b[2][k] * u[2])
}

/// A real in at most `width` characters (the values here are short).
fn short(x: f64, width: usize) -> String {
    let text = format!("{x:?}");
    assert!(
        text.len() <= width,
        "{text} does not fit {width} characters"
    );
    text
}

fn small_field() -> String {
    let mut t = String::from("$ small field\nBEGIN BULK\n");
    writeln!(t, "CORD2C  1       0       0.      0.      0.      1.      0.      0.      +C1\n+C1     0.      1.      0.").unwrap();
    for (id, c) in grids() {
        writeln!(
            t,
            "GRID    {id:<8}1       {:<8}{:<8}{:<8}1",
            short(c[0], 8),
            short(c[1], 8),
            short(c[2], 8)
        )
        .unwrap();
    }
    for (id, nodes) in elements() {
        let name = if nodes.len() == 4 { "CQUAD4" } else { "CTRIA3" };
        write!(t, "{name:<8}{id:<8}{:<8}", 1).unwrap();
        for n in nodes {
            write!(t, "{n:<8}").unwrap();
        }
        t.push('\n');
    }
    t.push_str("ENDDATA\nGRID    9999    0       1.e9\n");
    t
}

fn large_field() -> String {
    let mut t = String::from("BEGIN BULK\n");
    writeln!(t, "CORD2C* {:<16}{:<16}{:<16}{:<16}*C1", 1, 0, "0.", "0.").unwrap();
    writeln!(
        t,
        "*C1     {:<16}{:<16}{:<16}{:<16}*C2",
        "0.", "1.", "0.", "0."
    )
    .unwrap();
    writeln!(t, "*C2     {:<16}{:<16}{:<16}", "0.", "1.", "0.").unwrap();
    for (id, c) in grids() {
        writeln!(
            t,
            "GRID*   {id:<16}{:<16}{:<16}{:<16}*G{id}",
            1,
            short(c[0], 16),
            short(c[1], 16)
        )
        .unwrap();
        writeln!(t, "*G{id:<6}{:<16}{:<16}", short(c[2], 16), 1).unwrap();
    }
    for (id, nodes) in elements() {
        let name = if nodes.len() == 4 { "CQUAD4" } else { "CTRIA3" };
        write!(t, "{name:<8}{id:<8}{:<8}", 1).unwrap();
        for n in nodes {
            write!(t, "{n:<8}").unwrap();
        }
        t.push('\n');
    }
    t
}

/// Free field, the grids in an included file, a continuation, and the exponent without E.
fn free_field(dir: &Path) -> String {
    let mut grids_text = String::new();
    for (id, c) in grids() {
        writeln!(grids_text, "GRID,{id},1,{:?},{:?},{:?},1", c[0], c[1], c[2]).unwrap();
    }
    std::fs::write(dir.join("grids.bdf"), grids_text).unwrap();
    let mut t = String::from("SOL 103\nCEND\nBEGIN BULK\nINCLUDE 'grids.bdf'\n");
    t.push_str("CORD2C,1,0,0.,0.,0.,1.+0,0.,0.\n+,0.,10.-1,0.\n");
    for (id, nodes) in elements() {
        let name = if nodes.len() == 4 { "CQUAD4" } else { "CTRIA3" };
        let list: Vec<String> = nodes.iter().map(u64::to_string).collect();
        writeln!(t, "{name},{id},1,{}", list.join(",")).unwrap();
    }
    t.push_str("ENDDATA\n");
    t
}

/// The same structure in basic coordinates (free field, full precision).
fn basic_bulk() -> String {
    let mut t = String::from("BEGIN BULK\n");
    for (id, c) in grids() {
        let (x, _) = basic(c);
        writeln!(t, "GRID,{id},,{:?},{:?},{:?}", x[0], x[1], x[2]).unwrap();
    }
    for (id, nodes) in elements() {
        let name = if nodes.len() == 4 { "CQUAD4" } else { "CTRIA3" };
        let list: Vec<String> = nodes.iter().map(u64::to_string).collect();
        writeln!(t, "{name},{id},1,{}", list.join(",")).unwrap();
    }
    t
}

fn punch_text(in_basic: bool) -> String {
    let mut t = String::from(
        "$TITLE   = CYLINDER\n$DISPLACEMENTS\n$REAL OUTPUT\n$SUBCASE ID = 1\n         1       G      1.000000E+00      0.000000E+00      0.000000E+00\n-CONT-                  0.000000E+00      0.000000E+00      0.000000E+00\n",
    );
    for (mode, lambda) in [(0, "3.9478418E+01"), (1, "1.5791367E+02")] {
        write!(t, "$EIGENVECTOR\n$REAL OUTPUT\n$SUBCASE ID =           1\n$EIGENVALUE =  {lambda}  MODE =     {}\n", mode + 1).unwrap();
        for (id, c) in grids() {
            let (mut u, mut r) = cylindrical_displacement(mode, id);
            if in_basic {
                let (_, b) = basic(c);
                u = rotate(&b, u);
                r = rotate(&b, r);
            }
            writeln!(
                t,
                "{id:>10}       G    {:>24.16E} {:>24.16E} {:>24.16E}",
                u[0], u[1], u[2]
            )
            .unwrap();
            writeln!(
                t,
                "-CONT-               {:>24.16E} {:>24.16E} {:>24.16E}",
                r[0], r[1], r[2]
            )
            .unwrap();
        }
    }
    t
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn every_field_format_with_a_cylindrical_cp_and_cd_gives_the_basic_model() {
    let dir = std::env::temp_dir().join(format!("wetmodes-nastran-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let options = ImportOptions {
        wetted: Some("1".to_string()),
        free_surface_z: 0.4,
        keep_rigid: true,
        points: [("end", 1001), ("side", 5)]
            .map(|(name, node)| wetmodes::import::NamedPoint {
                name: name.to_string(),
                node,
                radius: None,
            })
            .to_vec(),
        ..ImportOptions::default()
    };
    let basic_bdf = write(&dir, "basic.bdf", &basic_bulk());
    let basic_pch = write(&dir, "basic.pch", &punch_text(true));
    let cylindrical_pch = write(&dir, "cylindrical.pch", &punch_text(false));
    let (reference, summary) = import::import(&basic_bdf, &basic_pch, &options).unwrap();
    assert_eq!(
        summary.other_steps, 1,
        "the static $DISPLACEMENTS block is left out"
    );
    assert_eq!(reference.modes.len(), 2);
    assert!((reference.modes[0].frequency_hz - 1.0).abs() < 1e-8);
    assert!((reference.modes[1].frequency_hz - 2.0).abs() < 1e-8);
    assert!(reference.points[0].rotation.is_some());

    let free = free_field(&dir);
    for (name, text) in [
        ("small.bdf", small_field()),
        ("large.nas", large_field()),
        ("free.dat", free),
    ] {
        let bdf = write(&dir, name, &text);
        let (mesh, frames) = nastran::read(&bdf).unwrap();
        assert_eq!(
            mesh.positions.len(),
            grids().len(),
            "{name}: ENDDATA ends the bulk data"
        );
        assert!(!frames.is_empty());
        let (model, _) = import::import(&bdf, &cylindrical_pch, &options).unwrap();
        assert_eq!(model.mesh.panels, reference.mesh.panels, "{name}");
        let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() <= 1e-12);
        for (a, b) in model.mesh.nodes.iter().zip(&reference.mesh.nodes) {
            assert!(close(*a, *b), "{name}: {a:?} vs {b:?}");
        }
        for (ma, mb) in model.modes.iter().zip(&reference.modes) {
            assert_eq!(ma.name, mb.name);
            for (a, b) in ma.shape.iter().zip(&mb.shape) {
                assert!(close(*a, *b), "{name} {}: {a:?} vs {b:?}", ma.name);
            }
        }
        for (pa, pb) in model.points.iter().zip(&reference.points) {
            assert!(close(pa.position, pb.position));
            for (a, b) in pa.shape.iter().zip(&pb.shape) {
                assert!(close(*a, *b), "{name} point {}", pa.name);
            }
            let (ra, rb) = (pa.rotation.as_ref().unwrap(), pb.rotation.as_ref().unwrap());
            for (a, b) in ra.iter().zip(rb) {
                assert!(close(*a, *b), "{name} point {} rotation", pa.name);
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn nastran_reals_and_bad_cards() {
    for (text, value) in [
        ("1.5", 1.5),
        ("1.5-3", 1.5e-3),
        (".5+2", 50.0),
        ("-2.D1", -20.0),
        ("3.E-1", 0.3),
        ("7", 7.0),
    ] {
        assert_eq!(nastran::parse_real(text), Some(value), "{text}");
    }
    assert_eq!(nastran::parse_real("1.5x"), None);
    let dir = std::env::temp_dir().join(format!("wetmodes-nastran-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (text, expected) in [
        (
            "GRID,1,7,0.,0.,0.\n",
            "line 1: coordinate system 7 is not defined",
        ),
        (
            "GRID,1,,0.,abc,0.\n",
            "line 1: GRID field 5 (coordinate): \"abc\" is not valid",
        ),
        (
            "GRID,1,,0.,0.,0.\nCTRIA3,1,1,1,2,3\n",
            "line 2: element 1 refers to node 2",
        ),
        (
            "CORD2R,1,0,0.,0.,0.,1.,1.,1.\n,2.,2.,2.\n",
            "points A, B and C are collinear",
        ),
    ] {
        let path = write(&dir, "bad.bdf", text);
        let message = nastran::read(&path).unwrap_err().to_string();
        assert!(
            message.contains("bad.bdf") && message.contains(expected),
            "{expected} not in {message}"
        );
    }
    let truncated = "$EIGENVECTOR\n$REAL OUTPUT\n$EIGENVALUE = 1.0 MODE = 1\n 1 G 0. 0. 0.\n";
    let message = punch::parse(truncated, "cut.pch").unwrap_err().to_string();
    assert!(
        message.contains("cut.pch") && message.contains("ends early"),
        "{message}"
    );
    let complex = "$EIGENVECTOR\n$COMPLEX OUTPUT\n$EIGENVALUE = 1.0 MODE = 1\n";
    let message = punch::parse(complex, "c.pch").unwrap_err().to_string();
    assert!(
        message.contains("c.pch, line 3") && message.contains("REAL OUTPUT"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

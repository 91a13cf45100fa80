//! A closed box barge of S4 shells with transverse frames, as an Abaqus/CalculiX deck: the FE
//! model of the import tests.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::fmt::Write;

/// The barge: length along x from 0, breadth along y centred, depth along z from `z_bottom`,
/// `divisions` = [nx, ny, nz] elements along each edge, a frame at every `frame_every`-th
/// station (strictly inside; 0: no frames).
pub struct Barge {
    pub length: f64,
    pub breadth: f64,
    pub depth: f64,
    pub z_bottom: f64,
    pub divisions: [usize; 3],
    pub frame_every: usize,
}

/// The deck and what went into it.
pub struct Deck {
    pub text: String,
    /// Node ids and positions.
    pub nodes: BTreeMap<u64, [f64; 3]>,
    /// The hull's shells (element ids, node ids), each numbered so that its normal
    /// (n2 − n1) × (n4 − n1) points out of the box.
    pub hull: Vec<(u64, [u64; 4])>,
    pub frames: Vec<(u64, [u64; 4])>,
}

impl Barge {
    pub fn position(&self, index: [usize; 3]) -> [f64; 3] {
        let [nx, ny, nz] = self.divisions;
        [
            self.length * index[0] as f64 / nx as f64,
            -0.5 * self.breadth + self.breadth * index[1] as f64 / ny as f64,
            self.z_bottom + self.depth * index[2] as f64 / nz as f64,
        ]
    }

    /// The deck: steel (E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³), 20 mm plates, free–free, the
    /// `modes` lowest modes with the displacements on the shell nodes.
    pub fn deck(&self, modes: usize) -> Deck {
        let n = self.divisions;
        let mut ids: BTreeMap<[usize; 3], u64> = BTreeMap::new();
        let mut nodes = BTreeMap::new();
        let mut id_of = |index: [usize; 3], nodes: &mut BTreeMap<u64, [f64; 3]>| {
            let next = ids.len() as u64 + 1;
            let id = *ids.entry(index).or_insert(next);
            nodes.insert(id, self.position(index));
            id
        };
        let mut hull = Vec::new();
        let mut element = 0u64;
        for a in 0..3 {
            let (b, c) = ((a + 1) % 3, (a + 2) % 3);
            for side in [0, n[a]] {
                for i in 0..n[b] {
                    for j in 0..n[c] {
                        let corner = |di: usize, dj: usize| {
                            let mut index = [0; 3];
                            index[a] = side;
                            index[b] = i + di;
                            index[c] = j + dj;
                            index
                        };
                        let mut quad = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        if side == 0 {
                            quad.swap(1, 3);
                        }
                        element += 1;
                        hull.push((element, quad.map(|q| id_of(q, &mut nodes))));
                    }
                }
            }
        }
        let mut frames = Vec::new();
        let stations = match self.frame_every {
            0 => Vec::new(),
            every => (every..n[0]).step_by(every).collect(),
        };
        for station in stations {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    let quad = [
                        [station, j, k],
                        [station, j + 1, k],
                        [station, j + 1, k + 1],
                        [station, j, k + 1],
                    ];
                    element += 1;
                    frames.push((element, quad.map(|q| id_of(q, &mut nodes))));
                }
            }
        }
        let mut text = String::from("** box barge with transverse frames\n*NODE, NSET=NALL\n");
        for (id, x) in &nodes {
            writeln!(text, "{id}, {:?}, {:?}, {:?}", x[0], x[1], x[2]).unwrap();
        }
        for (set, elements) in [("HULL", &hull), ("FRAMES", &frames)] {
            writeln!(text, "*ELEMENT, TYPE=S4, ELSET={set}").unwrap();
            for (id, q) in elements {
                writeln!(text, "{id}, {}, {}, {}, {}", q[0], q[1], q[2], q[3]).unwrap();
            }
        }
        text.push_str(
            "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n\
             *SHELL SECTION, ELSET=HULL, MATERIAL=STEEL\n0.02\n",
        );
        if !frames.is_empty() {
            text.push_str("*SHELL SECTION, ELSET=FRAMES, MATERIAL=STEEL\n0.02\n");
        }
        writeln!(
            text,
            "*STEP\n*FREQUENCY\n{modes}\n*NODE FILE, OUTPUT=2D\nU\n*END STEP"
        )
        .unwrap();
        Deck {
            text,
            nodes,
            hull,
            frames,
        }
    }
}

/// The frequencies (cycles/time column) of the EIGENVALUE OUTPUT of a ccx `.dat` file.
pub fn dat_frequencies(dat: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let mut lines = dat.lines();
    while let Some(line) = lines.next() {
        if !line.contains("E I G E N V A L U E   O U T P U T") {
            continue;
        }
        for line in lines.by_ref() {
            let fields: Vec<&str> = line.split_whitespace().collect();
            if fields.len() == 5 && fields[0].parse::<u32>().is_ok() {
                out.push(fields[3].parse().expect("a frequency"));
            } else if line.contains("P A R T I C I P A T I O N") {
                break;
            }
        }
    }
    out
}

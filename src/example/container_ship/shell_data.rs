//! The bundled shell FE modes: what CalculiX computes from a [`super::shell`] deck and the
//! generator cannot give, stored small enough to check into the repository.
//!
//! **What is stored**, per loading condition (`data/shell-<condition>.zip`, one text entry
//! [`ENTRY`]): the deck's SHA-256 (the geometry, masses and node ids come from the
//! deterministic generator at run time, so the data is valid only for the deck it was computed
//! from), the frequency and measured [`Character`] of every FE mode of the `.frd` (the
//! characters need all nodes' displacements, which are not stored), the ids of the `OUTER`
//! shells the panel mapping uses ([`mapping_elements`]: those the panel nodes of every
//! [`MeshDensity`] project onto) and the displacements, at their nodes and at the named points'
//! nodes, of the FE rigid-body modes and of the kept global modes ([`shell_modes::select`]),
//! and those modes' rotations at the named points ([`shell_points`]: the spider of each point's
//! patch, computed from all the `.frd`'s nodes when the data is extracted; storing the three
//! numbers is 1/50 of storing the patches' displacements). Displacements are written as
//! `{:.5e}`: the six significant digits of ccx's `.frd` (`E12.5`), so a value read from the
//! `.frd` is stored exactly; rotations likewise.
//!
//! **Normalization.** ccx's `*FREQUENCY` eigenvectors are mass-normalized: φᵀMφ = 1 with M the
//! deck's consistent mass matrix in kg (SI deck), so the stored displacements are in m per unit
//! modal coordinate with generalized mass a_r = 1 kg·m² (dimensionless φ scaled by 1 m). The
//! model scales them by √1000 to the beam's a_r = 1 t·m² ([`super::dry_modes::GENERALIZED_MASS`]).
//! The rotations are in rad per unit modal coordinate, about +x, +y, +z.
//!
//! The text, line by line (`#` lines are comments):
//! ```text
//! wetmodes container-ship shell modes 1
//! condition full-load
//! structure coarse
//! deck-sha256 <64 hex digits>
//! modes <n>           then n lines: number Hz lateral vertical twist distortion axial nodes
//! elements <n>        then the ids, 16 to a line
//! nodes <n>           then the ids, ascending, 16 to a line
//! mode <number>       for each stored mode: then one line "ux uy uz" per node, in node order
//! points <n> radius <m>   the named points' patches' radius in m, then for each point
//! point <name> <node> <patch nodes>   then one line "rx ry rz" per stored mode, in their order
//! end
//! ```

use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;
use std::io::{Read, Write};

use sha2::{Digest, Sha256};
use thiserror::Error;

use super::shell::{ShellDeck, ShellDensity};
use super::shell_modes::{self, Character, KeptMode};
use super::shell_points;
use super::{Condition, MeshDensity, mesh};
use crate::import::mapping::{FeSurface, Target};
use crate::import::{ElementKind, FeMesh, FeMode, FeModes, Location, ShellShape};

/// The first line of the text: the format and its version.
/// Version 2 added the points' rotations.
pub const HEADER: &str = "wetmodes container-ship shell modes 2";
/// The name of the text in the zip archive.
pub const ENTRY: &str = "shell-modes.txt";
/// The bundled archives, by condition.
const FULL_LOAD: &[u8] = include_bytes!("data/shell-full-load.zip");
const BALLAST: &[u8] = include_bytes!("data/shell-ballast.zip");
/// The bundled fingerprints of the coarse decks (the reference of the regeneration test).
const FULL_LOAD_FINGERPRINT: &str = include_str!("data/fingerprint-full-load-coarse.txt");
const BALLAST_FINGERPRINT: &str = include_str!("data/fingerprint-ballast-coarse.txt");

/// What is wrong with a bundled data file.
#[derive(Debug, Error)]
pub enum ShellDataError {
    #[error("{file}: not a readable zip archive with {ENTRY}: {what}")]
    Archive { file: String, what: String },
    #[error("{file}, line {line}: {what}")]
    Syntax {
        file: String,
        line: usize,
        what: String,
    },
    #[error(
        "{file}: made from another deck than the generator's (deck SHA-256 {stored}, the \
         generator's {generated}): run build/regenerate-container-ship.sh"
    )]
    Stale {
        file: String,
        stored: String,
        generated: String,
    },
    #[error("{file}: {what}")]
    Inconsistent { file: String, what: String },
}

/// One FE mode as listed in the data: number, frequency and character.
#[derive(Clone, Debug, PartialEq)]
pub struct ListedMode {
    pub number: u32,
    pub frequency_hz: f64,
    pub character: Character,
}

/// The bundled data of one condition (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct ShellData {
    /// Where it was read from (for messages).
    pub file: String,
    pub condition: Condition,
    pub density: ShellDensity,
    /// SHA-256 of the deck's text, lower-case hex.
    pub deck_sha256: String,
    /// Every FE mode of the results, in their order.
    pub modes: Vec<ListedMode>,
    /// The `OUTER` shells the mapping uses, ascending.
    pub elements: Vec<u64>,
    /// The nodes with stored displacements, ascending.
    pub nodes: Vec<u64>,
    /// (FE mode number, displacement in m per node of [`Self::nodes`]) of the stored modes.
    pub displacements: Vec<(u32, Vec<[f64; 3]>)>,
    /// The radius of the points' patches in m ([`shell_points::PATCH_RADIUS`] when extracted).
    pub patch_radius: f64,
    /// The named points' rotations.
    pub points: Vec<PointRotations>,
}

/// A named point's rotations in the stored modes.
#[derive(Clone, Debug, PartialEq)]
pub struct PointRotations {
    pub name: String,
    /// The point's node.
    pub node: u64,
    /// How many nodes its patch has.
    pub patch_nodes: usize,
    /// The rotation in rad per unit modal coordinate in each stored mode, in the order of
    /// [`ShellData::displacements`].
    pub rotations: Vec<[f64; 3]>,
}

/// SHA-256 of a deck's text as lower-case hex.
pub fn deck_sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .fold(String::new(), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

/// The `OUTER` S4 shells of `fe` that the panel nodes of every [`MeshDensity`] of `condition`
/// project onto (the shells the mapping uses), ascending; an error names a panel node farther
/// than the tolerance from the outer shell.
pub fn mapping_elements(condition: Condition, fe: &FeMesh) -> Result<Vec<u64>, String> {
    let outer = outer_shells(fe, None)?;
    let surface = surface(fe, &outer);
    let draught = super::draught(condition).map_err(|e| e.to_string())?;
    let mut used = BTreeSet::new();
    for density in MeshDensity::ALL {
        let panels = mesh::wetted_surface(draught, density.resolution(condition));
        for p in &panels.nodes {
            let projection = surface.project(*p).map_err(|(nearest, tolerance)| {
                format!(
                    "panel node at {p:?} ({} mesh) is {:.3} m from the FE outer shell \
                     (tolerance {tolerance:.3} m)",
                    density.name(),
                    nearest.distance
                )
            })?;
            used.insert(outer[projection.element]);
        }
    }
    Ok(used.into_iter().collect())
}

/// The ids of the `OUTER` S4 shells of `fe` (all, or those of `only`).
pub(crate) fn outer_shells(fe: &FeMesh, only: Option<&[u64]>) -> Result<Vec<u64>, String> {
    let set = fe
        .element_sets
        .get("OUTER")
        .ok_or("the deck has no element set OUTER")?;
    let wanted: Option<BTreeSet<u64>> = only.map(|o| o.iter().copied().collect());
    Ok(set
        .iter()
        .copied()
        .filter(|id| wanted.as_ref().is_none_or(|w| w.contains(id)))
        .filter(|&id| {
            fe.element(id)
                .is_some_and(|e| matches!(e.kind, ElementKind::Shell(ShellShape::Quad4)))
        })
        .collect())
}

/// The projection surface of the shells `ids` of `fe`.
pub(crate) fn surface(fe: &FeMesh, ids: &[u64]) -> FeSurface {
    let targets = ids
        .iter()
        .map(|&id| {
            let e = fe.element(id).expect("ids are elements of fe");
            let nodes = e
                .nodes
                .iter()
                .map(|&n| fe.position(n).expect("references are checked on reading"))
                .collect();
            Target::new(ShellShape::Quad4, nodes)
        })
        .collect();
    FeSurface::new(targets, shell_modes::MAP_TOLERANCE)
}

impl ShellData {
    /// The data of `condition` from a deck and ccx's results of it: the listed modes, the
    /// mapping's shells, and the displacements of the rigid-body and kept modes.
    pub fn extract(
        condition: Condition,
        density: ShellDensity,
        deck: &ShellDeck,
        fe: &FeMesh,
        modes: &FeModes,
    ) -> Result<ShellData, String> {
        let characters = shell_modes::characters(fe, modes);
        let listed: Vec<ListedMode> = modes
            .modes
            .iter()
            .zip(characters)
            .map(|(m, character)| ListedMode {
                number: m.number,
                frequency_hz: m.frequency_hz,
                character,
            })
            .collect();
        let elements = mapping_elements(condition, fe)?;
        let mut nodes = BTreeSet::new();
        for &id in &elements {
            nodes.extend(
                fe.element(id)
                    .expect("an element of fe")
                    .nodes
                    .iter()
                    .copied(),
            );
        }
        nodes.extend(deck.points.iter().map(|(_, id)| *id));
        let nodes: Vec<u64> = nodes.into_iter().collect();
        let stored = stored_numbers(&listed);
        let rotated =
            shell_points::with_rotations(fe, &deck.points, modes).map_err(|e| e.to_string())?;
        let mut points: Vec<PointRotations> = deck
            .points
            .iter()
            .map(|(name, id)| PointRotations {
                name: name.clone(),
                node: *id,
                patch_nodes: shell_points::patch_nodes(fe, *id).len(),
                rotations: Vec::new(),
            })
            .collect();
        let mut displacements = Vec::new();
        for mode in rotated.modes.iter().filter(|m| stored.contains(&m.number)) {
            let rotation = mode
                .rotation
                .as_ref()
                .expect("with_rotations gives every mode's");
            for point in &mut points {
                point.rotations.push(rotation[&point.node]);
            }
            let values = nodes
                .iter()
                .map(|id| {
                    mode.displacement.get(id).copied().ok_or_else(|| {
                        format!("FE mode {} has no displacement at node {id}", mode.number)
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            displacements.push((mode.number, values));
        }
        Ok(ShellData {
            file: modes.source.clone(),
            condition,
            density,
            deck_sha256: deck_sha256(&deck.text),
            modes: listed,
            elements,
            nodes,
            displacements,
            patch_radius: shell_points::PATCH_RADIUS,
            points,
        })
    }

    /// The bundled data of `condition` (of the structural mesh it names; check it against the
    /// generator's deck with [`Self::check`]).
    pub fn bundled(condition: Condition) -> Result<ShellData, ShellDataError> {
        let (bytes, file) = match condition {
            Condition::FullLoad => (FULL_LOAD, "data/shell-full-load.zip"),
            Condition::Ballast => (BALLAST, "data/shell-ballast.zip"),
        };
        let data = ShellData::from_zip(bytes, file)?;
        if data.condition != condition {
            return Err(ShellDataError::Inconsistent {
                file: file.to_string(),
                what: format!("holds the {} condition", data.condition.name()),
            });
        }
        Ok(data)
    }

    /// The bundled fingerprint of `condition`'s coarse deck ([`Self::fingerprint`]).
    pub fn bundled_fingerprint(condition: Condition) -> Result<ShellData, ShellDataError> {
        match condition {
            Condition::FullLoad => ShellData::parse(
                FULL_LOAD_FINGERPRINT,
                "data/fingerprint-full-load-coarse.txt",
            ),
            Condition::Ballast => {
                ShellData::parse(BALLAST_FINGERPRINT, "data/fingerprint-ballast-coarse.txt")
            }
        }
    }

    /// Checks that the data was computed from the deck `deck` (its SHA-256).
    pub fn check(&self, deck: &ShellDeck) -> Result<(), ShellDataError> {
        let generated = deck_sha256(&deck.text);
        if generated != self.deck_sha256 {
            return Err(ShellDataError::Stale {
                file: self.file.clone(),
                stored: self.deck_sha256.clone(),
                generated,
            });
        }
        Ok(())
    }

    /// Checks that the data's points are the generator's: `points` ((name, node id) of the deck)
    /// and their patches in `fe` (the deck read back) of [`shell_points::PATCH_RADIUS`].
    pub fn check_points(
        &self,
        fe: &FeMesh,
        points: &[(String, u64)],
    ) -> Result<(), ShellDataError> {
        let inconsistent = |what: String| ShellDataError::Inconsistent {
            file: self.file.clone(),
            what: format!("{what}: run build/regenerate-container-ship.sh"),
        };
        if self.patch_radius != shell_points::PATCH_RADIUS {
            return Err(inconsistent(format!(
                "the points' patches have a radius of {} m, the generator's {} m",
                self.patch_radius,
                shell_points::PATCH_RADIUS
            )));
        }
        let stored: Vec<(&str, u64)> = self
            .points
            .iter()
            .map(|p| (p.name.as_str(), p.node))
            .collect();
        let generated: Vec<(&str, u64)> = points.iter().map(|(n, id)| (n.as_str(), *id)).collect();
        if stored != generated {
            return Err(inconsistent(format!(
                "the points (name, node) are {stored:?}, the generator's {generated:?}"
            )));
        }
        for p in &self.points {
            let nodes = shell_points::patch_nodes(fe, p.node).len();
            if nodes != p.patch_nodes {
                return Err(inconsistent(format!(
                    "point {}'s patch has {} nodes, the generator's {nodes}",
                    p.name, p.patch_nodes
                )));
            }
        }
        Ok(())
    }

    /// The data reduced to the kept modes at the named points' nodes (no mapping shells, no
    /// rigid-body modes: ccx's basis of those is arbitrary): the small reference of the
    /// regeneration test. `points` are the deck's (name, node id).
    pub fn fingerprint(&self, points: &[(String, u64)]) -> ShellData {
        let mut nodes: Vec<u64> = points.iter().map(|(_, id)| *id).collect();
        nodes.sort_unstable();
        nodes.dedup();
        let index: HashMap<u64, usize> = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, &n)| (n, i))
            .collect();
        let kept: Vec<u32> = self
            .report(super::dry_modes::MODE_COUNT)
            .into_iter()
            .filter(|k| k.name.is_some())
            .map(|k| k.number)
            .collect();
        let keep: Vec<bool> = self
            .displacements
            .iter()
            .map(|(m, _)| kept.contains(m))
            .collect();
        ShellData {
            elements: Vec::new(),
            points: self
                .points
                .iter()
                .map(|p| PointRotations {
                    rotations: p
                        .rotations
                        .iter()
                        .zip(&keep)
                        .filter(|(_, k)| **k)
                        .map(|(r, _)| *r)
                        .collect(),
                    ..p.clone()
                })
                .collect(),
            displacements: self
                .displacements
                .iter()
                .filter(|(m, _)| kept.contains(m))
                .map(|(m, u)| (*m, nodes.iter().map(|n| u[index[n]]).collect()))
                .collect(),
            nodes,
            ..self.clone()
        }
    }

    /// The kept and left-out modes ([`shell_modes::select`] with `count`).
    pub fn report(&self, count: usize) -> Vec<KeptMode> {
        let listed: Vec<(u32, f64, Character)> = self
            .modes
            .iter()
            .map(|m| (m.number, m.frequency_hz, m.character))
            .collect();
        shell_modes::select(&listed, count)
    }

    /// The stored modes as FE modes (displacements at the stored nodes only, rotations at the
    /// points' nodes only; mass-normalized, generalized mass 1 kg·m²).
    pub fn fe_modes(&self) -> FeModes {
        let frequency: HashMap<u32, f64> = self
            .modes
            .iter()
            .map(|m| (m.number, m.frequency_hz))
            .collect();
        FeModes {
            source: self.file.clone(),
            modes: self
                .displacements
                .iter()
                .enumerate()
                .map(|(k, (number, u))| FeMode {
                    number: *number,
                    frequency_hz: frequency[number],
                    generalized_mass: 1.0,
                    displacement: self.nodes.iter().copied().zip(u.iter().copied()).collect(),
                    rotation: Some(
                        self.points
                            .iter()
                            .map(|p| (p.node, p.rotations[k]))
                            .collect(),
                    ),
                    at: Location {
                        file: self.file.clone(),
                        line: 0,
                    },
                })
                .collect(),
            other_steps: 0,
        }
    }

    /// The data as text (module documentation).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{HEADER}");
        let _ = writeln!(s, "condition {}", self.condition.name());
        let _ = writeln!(s, "structure {}", self.density.name());
        let _ = writeln!(s, "deck-sha256 {}", self.deck_sha256);
        let _ = writeln!(
            s,
            "# number Hz, then the shares of lateral, vertical, twist, distortion, axial \
             motion and the vertical nodes (shell_modes::Character)"
        );
        let _ = writeln!(s, "modes {}", self.modes.len());
        for m in &self.modes {
            let c = &m.character;
            let _ = writeln!(
                s,
                "{} {:.5e} {:.6} {:.6} {:.6} {:.6} {:.6} {}",
                m.number,
                m.frequency_hz,
                c.lateral,
                c.vertical,
                c.twist,
                c.distortion,
                c.axial,
                c.vertical_nodes
            );
        }
        let ids = |s: &mut String, ids: &[u64]| {
            for chunk in ids.chunks(16) {
                let line: Vec<String> = chunk.iter().map(u64::to_string).collect();
                let _ = writeln!(s, "{}", line.join(" "));
            }
        };
        let _ = writeln!(s, "elements {}", self.elements.len());
        ids(&mut s, &self.elements);
        let _ = writeln!(s, "nodes {}", self.nodes.len());
        ids(&mut s, &self.nodes);
        for (number, u) in &self.displacements {
            let _ = writeln!(s, "mode {number}");
            for d in u {
                let _ = writeln!(s, "{:.5e} {:.5e} {:.5e}", d[0], d[1], d[2]);
            }
        }
        let _ = writeln!(
            s,
            "# the named points' rotations (rad, about x, y, z) in the stored modes, in their \
             order: the spider of the nodes within the radius (m)"
        );
        let _ = writeln!(
            s,
            "points {} radius {}",
            self.points.len(),
            self.patch_radius
        );
        for p in &self.points {
            let _ = writeln!(s, "point {} {} {}", p.name, p.node, p.patch_nodes);
            for r in &p.rotations {
                let _ = writeln!(s, "{:.5e} {:.5e} {:.5e}", r[0], r[1], r[2]);
            }
        }
        let _ = writeln!(s, "end");
        s
    }

    /// The text in a zip archive (deflate, the fixed 1980-01-01 time stamp: the bytes depend
    /// on the data only), as bundled.
    pub fn to_zip(&self) -> Vec<u8> {
        let write = || -> zip::result::ZipResult<Vec<u8>> {
            let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
            let options = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .compression_level(Some(9))
                .last_modified_time(zip::DateTime::default())
                .unix_permissions(0o644);
            zip.start_file(ENTRY, options)?;
            zip.write_all(self.to_text().as_bytes())?;
            Ok(zip.finish()?.into_inner())
        };
        write().expect("a zip archive in memory")
    }

    /// Reads the archive `bytes` named `file`.
    pub fn from_zip(bytes: &[u8], file: &str) -> Result<ShellData, ShellDataError> {
        let archive = |what: String| ShellDataError::Archive {
            file: file.to_string(),
            what,
        };
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes))
            .map_err(|e| archive(e.to_string()))?;
        let mut entry = zip.by_name(ENTRY).map_err(|e| archive(e.to_string()))?;
        let mut text = String::new();
        entry
            .read_to_string(&mut text)
            .map_err(|e| archive(e.to_string()))?;
        ShellData::parse(&text, file)
    }

    /// Parses the text (module documentation) of `file`.
    pub fn parse(text: &str, file: &str) -> Result<ShellData, ShellDataError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.starts_with('#'))
            .peekable();
        let last = text.lines().count();
        let error = |line: usize, what: String| ShellDataError::Syntax {
            file: file.to_string(),
            line,
            what,
        };
        let mut next = |what: &str| {
            lines
                .next()
                .ok_or_else(|| error(last, format!("ends before {what}")))
        };
        let (n, header) = next("the header")?;
        if header != HEADER {
            return Err(error(
                n,
                format!("expected \"{HEADER}\", found \"{header}\""),
            ));
        }
        let keyed = |(n, line): (usize, &str), key: &str| -> Result<String, ShellDataError> {
            line.strip_prefix(key)
                .and_then(|rest| rest.strip_prefix(' '))
                .map(|rest| rest.trim().to_string())
                .ok_or_else(|| error(n, format!("expected \"{key} ...\", found \"{line}\"")))
        };
        let count = |(n, line): (usize, &str), key: &str| -> Result<usize, ShellDataError> {
            let value = keyed((n, line), key)?;
            value
                .parse()
                .map_err(|_| error(n, format!("{key}: \"{value}\" is not a count")))
        };
        let l = next("the condition")?;
        let condition = match keyed(l, "condition")?.as_str() {
            "full-load" => Condition::FullLoad,
            "ballast" => Condition::Ballast,
            other => return Err(error(l.0, format!("unknown condition \"{other}\""))),
        };
        let l = next("the structure")?;
        let density = match keyed(l, "structure")?.as_str() {
            "coarse" => ShellDensity::Coarse,
            "full" => ShellDensity::Full,
            other => return Err(error(l.0, format!("unknown structure \"{other}\""))),
        };
        let l = next("the deck's SHA-256")?;
        let deck_sha256 = keyed(l, "deck-sha256")?;
        if deck_sha256.len() != 64 || !deck_sha256.chars().all(|c| c.is_ascii_hexdigit()) {
            return Err(error(l.0, format!("\"{deck_sha256}\" is not a SHA-256")));
        }
        let number = |n: usize, word: &str, what: &str| -> Result<f64, ShellDataError> {
            word.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| error(n, format!("{what}: \"{word}\" is not a finite number")))
        };
        let l = next("the modes")?;
        let mode_count = count(l, "modes")?;
        let mut modes = Vec::with_capacity(mode_count);
        for k in 0..mode_count {
            let (n, line) = next(&format!("mode line {} of {mode_count}", k + 1))?;
            let w: Vec<&str> = line.split_whitespace().collect();
            if w.len() != 8 {
                return Err(error(
                    n,
                    format!("a mode line has 8 fields, found {}: \"{line}\"", w.len()),
                ));
            }
            let id = w[0]
                .parse()
                .map_err(|_| error(n, format!("\"{}\" is not a mode number", w[0])))?;
            let share = |i: usize, what: &str| number(n, w[i], what);
            modes.push(ListedMode {
                number: id,
                frequency_hz: share(1, "frequency")?,
                character: Character {
                    lateral: share(2, "lateral share")?,
                    vertical: share(3, "vertical share")?,
                    twist: share(4, "twist share")?,
                    distortion: share(5, "distortion share")?,
                    axial: share(6, "axial share")?,
                    vertical_nodes: w[7]
                        .parse()
                        .map_err(|_| error(n, format!("\"{}\" is not a node count", w[7])))?,
                },
            });
        }
        let mut id_list = |key: &str| -> Result<Vec<u64>, ShellDataError> {
            let l = next(key)?;
            let total = count(l, key)?;
            let mut ids = Vec::with_capacity(total);
            while ids.len() < total {
                let (n, line) = next(&format!("{} more {key} ids", total - ids.len()))?;
                for word in line.split_whitespace() {
                    let id: u64 = word
                        .parse()
                        .map_err(|_| error(n, format!("\"{word}\" is not an id of {key}")))?;
                    if ids.last().is_some_and(|&last| id <= last) {
                        return Err(error(n, format!("{key} id {id} is not ascending")));
                    }
                    ids.push(id);
                }
                if ids.len() > total {
                    return Err(error(
                        n,
                        format!("more than the {total} {key} ids announced"),
                    ));
                }
            }
            Ok(ids)
        };
        let elements = id_list("elements")?;
        let nodes = id_list("nodes")?;
        let mut displacements = Vec::new();
        let (points_line, points_header) = loop {
            let (n, line) = next("the points")?;
            if line.starts_with("points ") {
                break (n, line);
            }
            let mode: u32 = keyed((n, line), "mode")?
                .parse()
                .map_err(|_| error(n, format!("\"{line}\": not a mode number")))?;
            if !modes.iter().any(|m| m.number == mode) {
                return Err(error(
                    n,
                    format!("mode {mode} is not among the listed modes"),
                ));
            }
            let mut u = Vec::with_capacity(nodes.len());
            for &node in &nodes {
                let (n, line) = next(&format!("mode {mode}'s displacement at node {node}"))?;
                let w: Vec<&str> = line.split_whitespace().collect();
                if w.len() != 3 {
                    return Err(error(
                        n,
                        format!("node {node} of mode {mode}: 3 components, found \"{line}\""),
                    ));
                }
                let what = format!("mode {mode} at node {node}");
                u.push([
                    number(n, w[0], &what)?,
                    number(n, w[1], &what)?,
                    number(n, w[2], &what)?,
                ]);
            }
            displacements.push((mode, u));
        };
        let w: Vec<&str> = points_header.split_whitespace().collect();
        let (point_count, patch_radius) = match w[..] {
            ["points", count, "radius", radius] => (
                count.parse::<usize>().map_err(|_| {
                    error(points_line, format!("points: \"{count}\" is not a count"))
                })?,
                number(points_line, radius, "the patch radius")?,
            ),
            _ => {
                return Err(error(
                    points_line,
                    format!("expected \"points <n> radius <m>\", found \"{points_header}\""),
                ));
            }
        };
        let mut points = Vec::with_capacity(point_count);
        for k in 0..point_count {
            let (n, line) = next(&format!("point {} of {point_count}", k + 1))?;
            let w: Vec<&str> = line.split_whitespace().collect();
            let (name, node, patch_nodes) = match w[..] {
                ["point", name, node, patch] => (
                    name.to_string(),
                    node.parse::<u64>()
                        .map_err(|_| error(n, format!("\"{node}\" is not a node id")))?,
                    patch
                        .parse::<usize>()
                        .map_err(|_| error(n, format!("\"{patch}\" is not a node count")))?,
                ),
                _ => {
                    return Err(error(
                        n,
                        format!("expected \"point <name> <node> <patch nodes>\", found \"{line}\""),
                    ));
                }
            };
            let mut rotations = Vec::with_capacity(displacements.len());
            for (mode, _) in &displacements {
                let (n, line) = next(&format!("point {name}'s rotation in mode {mode}"))?;
                let w: Vec<&str> = line.split_whitespace().collect();
                if w.len() != 3 {
                    return Err(error(
                        n,
                        format!("point {name}, mode {mode}: 3 components, found \"{line}\""),
                    ));
                }
                let what = format!("point {name}'s rotation in mode {mode}");
                rotations.push([
                    number(n, w[0], &what)?,
                    number(n, w[1], &what)?,
                    number(n, w[2], &what)?,
                ]);
            }
            points.push(PointRotations {
                name,
                node,
                patch_nodes,
                rotations,
            });
        }
        let (n, line) = next("\"end\"")?;
        if line != "end" {
            return Err(error(n, format!("expected \"end\", found \"{line}\"")));
        }
        if let Some((n, line)) = lines.next() {
            return Err(error(n, format!("text after \"end\": \"{line}\"")));
        }
        let data = ShellData {
            file: file.to_string(),
            condition,
            density,
            deck_sha256,
            modes,
            elements,
            nodes,
            displacements,
            patch_radius,
            points,
        };
        // Every kept mode must be stored.
        for kept in data.report(super::dry_modes::MODE_COUNT) {
            if kept.name.is_some() && !data.displacements.iter().any(|(m, _)| *m == kept.number) {
                return Err(ShellDataError::Inconsistent {
                    file: file.to_string(),
                    what: format!("FE mode {} is kept but has no displacements", kept.number),
                });
            }
        }
        Ok(data)
    }
}

/// The FE modes whose displacements are stored: the rigid-body modes and the kept global ones.
fn stored_numbers(listed: &[ListedMode]) -> Vec<u32> {
    let as_tuples: Vec<(u32, f64, Character)> = listed
        .iter()
        .map(|m| (m.number, m.frequency_hz, m.character))
        .collect();
    shell_modes::select(&as_tuples, super::dry_modes::MODE_COUNT)
        .into_iter()
        .filter(|k| k.name.is_some() || k.frequency_hz < shell_modes::RIGID_BELOW_HZ)
        .map(|k| k.number)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> ShellData {
        let character = Character {
            lateral: 0.0,
            vertical: 0.96,
            twist: 0.0,
            distortion: 0.002,
            axial: 0.038,
            vertical_nodes: 1,
        };
        ShellData {
            file: "sample".into(),
            condition: Condition::Ballast,
            density: ShellDensity::Coarse,
            deck_sha256: "0".repeat(64),
            modes: vec![
                ListedMode {
                    number: 1,
                    frequency_hz: 0.0,
                    character,
                },
                ListedMode {
                    number: 2,
                    frequency_hz: 1.2345,
                    character,
                },
            ],
            elements: vec![3, 7],
            nodes: vec![1, 2, 5],
            displacements: vec![
                (1, vec![[1e-3, -2e-3, 3.5e-4]; 3]),
                (2, vec![[1.23456e-3, 0.0, -9.87654e-5]; 3]),
            ],
            patch_radius: 5.0,
            points: vec![PointRotations {
                name: "bow".into(),
                node: 5,
                patch_nodes: 3,
                rotations: vec![[1e-5, -2.5e-6, 0.0], [3.14159e-4, 0.0, -2.71828e-5]],
            }],
        }
    }

    #[test]
    fn the_text_and_the_archive_read_back_exactly() {
        let data = sample();
        let back = ShellData::parse(&data.to_text(), "sample").unwrap();
        assert_eq!(back, data);
        let zip = data.to_zip();
        assert_eq!(zip, data.to_zip(), "the archive's bytes are deterministic");
        assert_eq!(ShellData::from_zip(&zip, "sample").unwrap(), data);
    }

    #[test]
    fn bad_text_is_a_typed_error_naming_the_line() {
        let text = sample().to_text();
        let cases = [
            (text.replace("ballast", "harbour"), 2, "unknown condition"),
            (text.replace("1.23450e0", "fast"), 8, "frequency"),
            (text.replace("\nend\n", "\n"), 0, "ends before"),
            (text.replace("3 7", "7 3"), 10, "not ascending"),
            (
                text.replace(HEADER, "wetmodes container-ship shell modes 1"),
                1,
                "expected \"wetmodes container-ship shell modes 2\"",
            ),
            (
                text.replace("radius 5", "radius five"),
                0,
                "the patch radius",
            ),
            (
                text.replace("point bow 5 3", "point bow 5"),
                0,
                "expected \"point <name> <node> <patch nodes>\"",
            ),
            (
                text.replace("3.14159e-4", "nan"),
                0,
                "point bow's rotation in mode 2",
            ),
            (
                text.replace(" -2.71828e-5\n", "\n"),
                0,
                "point bow, mode 2: 3 components",
            ),
            (
                text.replace("mode 2", "mode 9"),
                0,
                "not among the listed modes",
            ),
        ];
        for (bad, line, what) in cases {
            let e = ShellData::parse(&bad, "bad.txt").unwrap_err();
            let message = e.to_string();
            assert!(message.starts_with("bad.txt"), "{message}");
            assert!(message.contains(what), "{message}");
            if line > 0 {
                assert!(message.contains(&format!("line {line}:")), "{message}");
            }
        }
        assert!(matches!(
            ShellData::from_zip(b"not a zip", "x.zip"),
            Err(ShellDataError::Archive { .. })
        ));
    }
}

//! Gmsh meshes (`.msh`), ASCII format 4.1 or 2.2. Quadrangles (element type 3) and triangles
//! (type 2) are the shells a surface can be made of; every other element type (points, lines,
//! second-order and volume elements) is kept with its nodes but is never a panel. Physical
//! groups are element sets: by their name from `$PhysicalNames` (upper case, like every set),
//! and a surface (2-D) group also by its tag, so `--wetted HULL` and `--wetted 1` both work.
//! In 4.1 an element belongs to the physical groups of its entity (`$Entities`); in 2.2 to the
//! group of its first tag (0: none). Other sections (`$NodeData`, `$Periodic`…) carry no mesh
//! and are skipped. Coordinates are in the file's length unit.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::str::FromStr;

use super::{ElementKind, FeElement, FeMesh, Location, ReadError, ShellShape};

/// Reads a Gmsh ASCII mesh, format 4.1 or 2.2.
pub fn read(path: &Path) -> Result<FeMesh, ReadError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        file: file.clone(),
        source,
    })?;
    // A binary file has an ASCII header; the lossy text lets us read it and say so.
    let text = String::from_utf8_lossy(&bytes);
    let mut lines = Lines {
        file: &file,
        lines: text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .collect(),
        next: 0,
    };
    let mut mesh = FeMesh::new(&file);
    let mut version: Option<Version> = None;
    // Physical group names by (dimension, tag); entity physical tags by (dimension, tag) (4.1).
    let mut names: BTreeMap<(u8, i64), String> = BTreeMap::new();
    let mut entities: HashMap<(u8, i64), Vec<i64>> = HashMap::new();
    // Each element's physical groups.
    let mut groups: Vec<(u64, Vec<Group>)> = Vec::new();
    while let Some((line, header)) = lines.peek() {
        lines.next += 1;
        let section = header.trim();
        if version.is_none() && section != "$MeshFormat" {
            return Err(lines.syntax(line, "a Gmsh mesh begins with $MeshFormat"));
        }
        match section {
            "$MeshFormat" => {
                let (at, fields) = lines.fields("the version, file type and data size")?;
                version = Some(match fields.first().copied() {
                    Some("4.1") => Version::V41,
                    Some("2.2") => Version::V22,
                    other => {
                        return Err(lines.syntax(
                            at,
                            &format!(
                                "Gmsh format version {} is not supported (4.1 or 2.2; \
                                 gmsh -format msh41 or msh22 writes one)",
                                other.unwrap_or("(none)")
                            ),
                        ));
                    }
                });
                if fields.get(1) != Some(&"0") {
                    return Err(lines.syntax(
                        at,
                        "the mesh is binary (file type 1); write it as ASCII (gmsh -bin 0, or \
                         Mesh.Binary = 0)",
                    ));
                }
            }
            "$PhysicalNames" => {
                let [count] = lines.numbers::<usize, 1>("the number of physical names")?.1;
                for _ in 0..count {
                    let (at, text) = lines.line("a physical name")?;
                    let (numbers, name) = text.split_once('"').unwrap_or((text, ""));
                    let name = name.trim_end().strip_suffix('"');
                    let numbers: Vec<i64> = numbers
                        .split_whitespace()
                        .map(|t| t.parse().ok())
                        .collect::<Option<_>>()
                        .unwrap_or_default();
                    match (numbers.as_slice(), name) {
                        (&[dim @ 0..=3, tag], Some(name)) => {
                            names.insert((dim as u8, tag), name.to_ascii_uppercase());
                        }
                        _ => {
                            return Err(lines
                                .syntax(at, "expected a physical name: dimension, tag, \"name\""));
                        }
                    }
                }
            }
            "$Entities" if version == Some(Version::V41) => {
                let [points, curves, surfaces, volumes] =
                    lines.numbers::<usize, 4>("the numbers of entities")?.1;
                for (dim, count) in [points, curves, surfaces, volumes].into_iter().enumerate() {
                    // A point has x y z, the others a bounding box, before the physical tags.
                    let skip = if dim == 0 { 4 } else { 7 };
                    for _ in 0..count {
                        let (at, fields) = lines.fields("an entity")?;
                        let entity = fields.first().and_then(|t| t.parse::<i64>().ok());
                        let tags = parse_all::<f64>(fields.get(1..skip).unwrap_or_default())
                            .and_then(|_| {
                                let n: usize = fields.get(skip)?.parse().ok()?;
                                parse_all::<i64>(fields.get(skip + 1..skip + 1 + n)?)
                            });
                        let (tag, tags) = entity.zip(tags).ok_or_else(|| {
                            lines.syntax(at, "expected an entity: tag, coordinates, physical tags")
                        })?;
                        entities.insert((dim as u8, tag), tags);
                    }
                }
            }
            "$Nodes" => match version {
                Some(Version::V41) => {
                    let [blocks, _, _, _] = lines.numbers::<u64, 4>("the node counts")?.1;
                    for _ in 0..blocks {
                        let [_, _, _, count] = lines.numbers::<u64, 4>("a node block header")?.1;
                        // Not reserved from `count`: a short file may claim any count, and
                        // the tags run out (a truncation error) long before memory would.
                        let mut tags = Vec::new();
                        for _ in 0..count {
                            tags.push(lines.numbers::<u64, 1>("a node tag")?);
                        }
                        for (_, [id]) in tags {
                            // Parametric nodes carry u (v) after x y z.
                            let (at, fields) = lines.fields("node coordinates")?;
                            let x = coordinates(&fields).ok_or_else(|| {
                                lines.syntax(at, "expected node coordinates x y z")
                            })?;
                            mesh.add_node(id, x, &lines.at(at))?;
                        }
                    }
                }
                _ => {
                    let [count] = lines.numbers::<u64, 1>("the number of nodes")?.1;
                    for _ in 0..count {
                        let (at, fields) = lines.fields("a node")?;
                        let node = fields
                            .first()
                            .and_then(|t| t.parse::<u64>().ok())
                            .zip(coordinates(fields.get(1..).unwrap_or_default()))
                            .ok_or_else(|| lines.syntax(at, "expected a node: tag x y z"))?;
                        mesh.add_node(node.0, node.1, &lines.at(at))?;
                    }
                }
            },
            "$Elements" => match version {
                Some(Version::V41) => {
                    let [blocks, _, _, _] = lines.numbers::<u64, 4>("the element counts")?.1;
                    for _ in 0..blocks {
                        let (at, [dim, entity, kind, count]) =
                            lines.numbers::<i64, 4>("an element block header")?;
                        let dim = u8::try_from(dim)
                            .ok()
                            .filter(|d| *d <= 3)
                            .ok_or_else(|| lines.syntax(at, "entity dimension is not 0 to 3"))?;
                        let physical = entities.get(&(dim, entity)).cloned().unwrap_or_default();
                        for _ in 0..count {
                            let (at, fields) = lines.fields("an element")?;
                            let element = element(&lines, at, kind, &fields)?;
                            groups.push((
                                element.id,
                                physical.iter().map(|&p| (Some(dim), p)).collect(),
                            ));
                            mesh.add_element(element)?;
                        }
                    }
                }
                _ => {
                    let [count] = lines.numbers::<u64, 1>("the number of elements")?.1;
                    for _ in 0..count {
                        let (at, fields) = lines.fields("an element")?;
                        let head = parse_all::<i64>(fields.get(..3).unwrap_or_default())
                            .filter(|h| h.len() == 3 && h[2] >= 0)
                            .ok_or_else(|| {
                                lines.syntax(at, "expected an element: tag, type, tags, nodes")
                            })?;
                        let tags = head[2] as usize;
                        let physical = fields
                            .get(3..3 + tags)
                            .and_then(parse_all::<i64>)
                            .ok_or_else(|| {
                                lines.syntax(at, &format!("expected {tags} integer tags"))
                            })?
                            .first()
                            .copied()
                            .filter(|&p| p != 0);
                        let mut rest = vec![fields[0]];
                        rest.extend(fields.get(3 + tags..).unwrap_or_default());
                        let element = element(&lines, at, head[1], &rest)?;
                        if let Some(p) = physical {
                            groups.push((element.id, vec![(dimension_22(head[1]), p)]));
                        }
                        mesh.add_element(element)?;
                    }
                }
            },
            _ if section.starts_with('$') => {
                // A section without mesh data: skipped to its end.
                let end = format!("$End{}", &section[1..]);
                while lines.line(&end)?.1.trim() != end {}
                continue;
            }
            _ => return Err(lines.syntax(line, "expected a section ($Nodes, $Elements…)")),
        }
        let end = format!("$End{}", &section[1..]);
        let (at, text) = lines.line(&end)?;
        if text.trim() != end {
            return Err(lines.syntax(at, &format!("expected {end}")));
        }
    }
    if version.is_none() {
        return Err(ReadError::Truncated {
            file,
            what: "no $MeshFormat section".to_string(),
        });
    }
    mesh.check_references()?;
    for (id, of) in groups {
        for (dim, tag) in of {
            let name = names
                .iter()
                .find(|((d, t), _)| *t == tag && dim.is_none_or(|dim| dim == *d))
                .map(|(_, name)| name.clone());
            let mut keys: Vec<String> = name.into_iter().collect();
            if dim == Some(2) {
                keys.push(tag.to_string());
            }
            for key in keys {
                mesh.element_sets.entry(key).or_default().push(id);
            }
        }
    }
    Ok(mesh)
}

/// A physical group as an element refers to it: (dimension if known, physical tag).
type Group = (Option<u8>, i64);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Version {
    V41,
    V22,
}

/// The non-empty lines of the file with their 0-based numbers, and a cursor.
struct Lines<'a> {
    file: &'a str,
    lines: Vec<(usize, &'a str)>,
    next: usize,
}

impl<'a> Lines<'a> {
    fn peek(&self) -> Option<(usize, &'a str)> {
        self.lines.get(self.next).map(|&(i, l)| (i + 1, l))
    }

    /// The next line (1-based number, text); the end of the file is a truncation.
    fn line(&mut self, what: &str) -> Result<(usize, &'a str), ReadError> {
        let line = self.peek().ok_or_else(|| ReadError::Truncated {
            file: self.file.to_string(),
            what: format!("expected {what}"),
        })?;
        self.next += 1;
        Ok(line)
    }

    fn fields(&mut self, what: &str) -> Result<(usize, Vec<&'a str>), ReadError> {
        let (at, text) = self.line(what)?;
        Ok((at, text.split_whitespace().collect()))
    }

    /// The next line as at least `N` numbers (the first `N` are returned).
    fn numbers<T: FromStr, const N: usize>(
        &mut self,
        what: &str,
    ) -> Result<(usize, [T; N]), ReadError> {
        let (at, fields) = self.fields(what)?;
        parse_all::<T>(fields.get(..N).unwrap_or_default())
            .and_then(|v| <[T; N]>::try_from(v).ok())
            .map(|v| (at, v))
            .ok_or_else(|| self.syntax(at, &format!("expected {what} ({N} integers)")))
    }

    fn at(&self, line: usize) -> Location {
        Location {
            file: self.file.to_string(),
            line,
        }
    }

    fn syntax(&self, line: usize, what: &str) -> ReadError {
        ReadError::Syntax {
            at: self.at(line),
            what: what.to_string(),
        }
    }
}

fn parse_all<T: FromStr>(fields: &[&str]) -> Option<Vec<T>> {
    fields.iter().map(|t| t.parse().ok()).collect()
}

/// x y z from the first three fields, finite.
fn coordinates(fields: &[&str]) -> Option<[f64; 3]> {
    let x = parse_all::<f64>(fields.get(..3)?)?;
    x.iter().all(|v| v.is_finite()).then(|| [x[0], x[1], x[2]])
}

/// An element from its type and fields `tag node…`.
fn element(lines: &Lines, at: usize, kind: i64, fields: &[&str]) -> Result<FeElement, ReadError> {
    let numbers = parse_all::<u64>(fields)
        .filter(|v| v.len() >= 2)
        .ok_or_else(|| lines.syntax(at, "expected an element: tag and node tags"))?;
    let (id, nodes) = (numbers[0], numbers[1..].to_vec());
    let kind = match kind {
        2 => ElementKind::Shell(ShellShape::Tri3),
        3 => ElementKind::Shell(ShellShape::Quad4),
        other => ElementKind::Other(format!("Gmsh element type {other}")),
    };
    if let ElementKind::Shell(shape) = kind
        && nodes.len() != shape.node_count()
    {
        return Err(lines.syntax(
            at,
            &format!(
                "element {id} ({kind}) has {} nodes, not {}",
                nodes.len(),
                shape.node_count()
            ),
        ));
    }
    Ok(FeElement {
        id,
        kind,
        nodes,
        at: lines.at(at),
    })
}

/// The dimension of a Gmsh 2.2 element type (1 to 31), `None` for another.
fn dimension_22(kind: i64) -> Option<u8> {
    match kind {
        15 => Some(0),
        1 | 8 | 26..=28 => Some(1),
        2 | 3 | 9 | 10 | 16 | 20..=25 => Some(2),
        4..=7 | 11..=14 | 17..=19 | 29..=31 => Some(3),
        _ => None,
    }
}

//! WAMIT panel meshes (`.gdf`): a header line, `ULEN GRAV`, `ISX ISY`, `NPAN`, then four
//! vertices (x, y, z) per panel as a stream of numbers. Lengths are multiplied by ULEN. ISX = 1
//! (ISY = 1) means the file holds half of a body symmetric about x = 0 (y = 0): the mirror
//! image is added, its vertices in reverse order so that it keeps the orientation. A panel with
//! two equal consecutive vertices is a triangle. The panels are shells of a mesh whose node ids
//! count the vertices; the wetted surface merges the coincident ones.

use std::path::Path;

use super::{ElementKind, FeElement, FeMesh, Location, ReadError, ShellShape, read_text};

/// Reads a GDF file as a mesh of panels.
pub fn read(path: &Path) -> Result<FeMesh, ReadError> {
    let file = path.display().to_string();
    let text = read_text(path)?;
    let at = |line: usize| Location {
        file: file.clone(),
        line,
    };
    let mut lines = text.lines().enumerate().skip(1);
    let mut header = |what: &str| -> Result<(usize, Vec<f64>), ReadError> {
        let (i, line) = lines.next().ok_or_else(|| ReadError::Truncated {
            file: file.clone(),
            what: format!("no {what} line"),
        })?;
        let values = line
            .split_whitespace()
            .map(|t| t.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<Vec<f64>>>()
            .filter(|v| v.len() >= 2 || what == "NPAN")
            .ok_or_else(|| ReadError::Syntax {
                at: at(i + 1),
                what: format!("expected {what}"),
            })?;
        Ok((i + 1, values))
    };
    let (_, ulen) = header("ULEN GRAV")?;
    let (sym_line, sym) = header("ISX ISY")?;
    let (npan_line, npan) = header("NPAN")?;
    let ulen = ulen[0];
    let (isx, isy) = (sym[0] != 0.0, sym[1] != 0.0);
    let count = npan
        .first()
        .filter(|n| **n >= 1.0 && n.fract() == 0.0)
        .ok_or_else(|| ReadError::Syntax {
            at: at(npan_line),
            what: "NPAN is not a positive integer".to_string(),
        })?;
    let count = *count as usize;
    let _ = sym_line;
    // The vertex stream, with the line of each number (not reserved from NPAN, which a short
    // file may give as anything).
    let mut numbers = Vec::new();
    for (i, line) in lines {
        for token in line.split_whitespace() {
            let x = token
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| ReadError::Syntax {
                    at: at(i + 1),
                    what: format!("\"{token}\" is not a finite number"),
                })?;
            numbers.push((x, i + 1));
        }
    }
    // 12 × NPAN may not fit a usize (NPAN = 2⁶² would wrap around to 0).
    let needed = count.checked_mul(12);
    if needed.is_none_or(|n| numbers.len() < n) {
        return Err(ReadError::Truncated {
            file,
            what: format!(
                "NPAN = {count} needs {} vertex coordinates, the file has {}",
                needed.map_or_else(|| format!("12 × {count}"), |n| n.to_string()),
                numbers.len()
            ),
        });
    }
    // A finite coordinate times a finite ULEN can still overflow.
    if let Some((x, line)) = numbers[..12 * count]
        .iter()
        .find(|(x, _)| !(x * ulen).is_finite())
    {
        return Err(ReadError::Syntax {
            at: at(*line),
            what: format!("coordinate {x} times ULEN = {ulen} is not a finite number"),
        });
    }
    let mut panels: Vec<([[f64; 3]; 4], usize)> = (0..count)
        .map(|p| {
            let v = |k: usize| {
                let i = 12 * p + 3 * k;
                [numbers[i].0, numbers[i + 1].0, numbers[i + 2].0].map(|x| x * ulen)
            };
            ([v(0), v(1), v(2), v(3)], numbers[12 * p].1)
        })
        .collect();

    for (mirror, axis) in [(isx, 0), (isy, 1)] {
        if mirror {
            let images: Vec<_> = panels
                .iter()
                .map(|(v, line)| {
                    let mut image = [v[3], v[2], v[1], v[0]];
                    for x in &mut image {
                        x[axis] = -x[axis];
                    }
                    (image, *line)
                })
                .collect();
            panels.extend(images);
        }
    }
    let mut mesh = FeMesh::new(&file);
    let mut next = 1u64;
    for (p, (vertices, line)) in panels.iter().enumerate() {
        let mut corners: Vec<[f64; 3]> = Vec::with_capacity(4);
        for v in vertices {
            if corners.last() != Some(v) && !(corners.len() == 3 && corners[0] == *v) {
                corners.push(*v);
            }
        }
        let shape = match corners.len() {
            3 => ShellShape::Tri3,
            4 => ShellShape::Quad4,
            _ => {
                return Err(ReadError::Syntax {
                    at: at(*line),
                    what: format!("panel {} has fewer than three distinct vertices", p + 1),
                });
            }
        };
        let mut nodes = Vec::with_capacity(4);
        for c in corners {
            mesh.add_node(next, c, &at(*line))?;
            nodes.push(next);
            next += 1;
        }
        mesh.add_element(FeElement {
            id: p as u64 + 1,
            kind: ElementKind::Shell(shape),
            nodes,
            at: at(*line),
        })?;
    }
    Ok(mesh)
}

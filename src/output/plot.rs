//! PNG pictures of a wet analysis, drawn with plotters' bitmap backend: the dry and wet
//! frequencies per mode (with the paper's values for the bundled ship), the deformed hull of a
//! wet mode, and the paper comparison table.
//!
//! Text is drawn with a font compiled into wetmodes (`src/output/font/`, a subset of DejaVu
//! Sans, Bitstream Vera licence), through plotters' `ab_glyph` renderer: no system fonts and no
//! fontconfig are needed.

use std::collections::HashMap;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::OutputError;
use crate::example::container_ship::paper::Comparison;
use crate::model::{Mesh, Model};
use crate::wet::{self, WetAnalysis};

/// The bundled font (DejaVu Sans, subset; see src/output/font/LICENSE).
const FONT: &[u8] = include_bytes!("font/DejaVuSans-subset.ttf");
/// The font family name the pictures use.
const FAMILY: &str = "sans-serif";

/// Size of every picture in pixels.
const SIZE: (u32, u32) = (1200, 720);
/// Colour of dry-frequency bars.
const DRY: RGBColor = RGBColor(70, 120, 180);
/// Colour of wet-frequency bars.
const WET: RGBColor = RGBColor(225, 110, 40);

/// Registers the bundled font with plotters, once per process.
fn register_font(path: &Path) -> Result<(), OutputError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
                .map_err(|_| "the bundled font cannot be read".to_string())
        })
        .clone()
        .map_err(|message| OutputError::Draw {
            path: path.to_path_buf(),
            message,
        })
}

/// The drawing error of plotters as ours, naming the file.
fn draw_error<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> OutputError + '_ {
    move |error| OutputError::Draw {
        path: path.to_path_buf(),
        message: error.to_string(),
    }
}

/// Runs `draw` on a white picture of [`SIZE`] and writes it to `path` as PNG.
fn picture(
    path: &Path,
    draw: impl FnOnce(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<(), OutputError> {
    register_font(path)?;
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(draw_error(path))?;
    draw(&root).map_err(draw_error(path))?;
    root.present().map_err(draw_error(path))
}

/// One wet mode's bar of the frequency chart.
struct Bar {
    label: String,
    dry_hz: f64,
    wet_hz: f64,
    /// The paper's FEM dry, FEM wet and BEM wet frequencies of the matched mode, if any.
    paper: Option<(f64, Option<f64>, f64)>,
}

/// The frequency chart: for each wet mode with more than half of its motion in flexible dry
/// modes (rigid-body share ≤ ½), in ascending wet frequency, the dry frequency of its dominant
/// dry mode beside its wet frequency, in Hz; with `paper`, the paper's FEM dry, FEM wet and BEM
/// wet frequencies of the matched modes as markers.
pub fn frequency_chart(
    path: &Path,
    model: &Model,
    wet: &WetAnalysis,
    paper: Option<&[Comparison]>,
) -> Result<(), OutputError> {
    let shares =
        wet::rigid_body_shares(&model.generalized_masses(), &model.rigid_body_modes(), wet);
    let bars: Vec<Bar> = (0..wet.frequencies_hz.len())
        .filter(|&j| shares[j] <= 0.5)
        .map(|j| {
            let r = wet.dominant[j].dry_mode;
            let matched = paper.and_then(|rows| {
                rows.iter().find(|row| {
                    row.name == model.modes[r].name && row.wet_hz == Some(wet.frequencies_hz[j])
                })
            });
            Bar {
                label: format!("{}  {}", j + 1, model.modes[r].name),
                dry_hz: model.modes[r].frequency_hz,
                wet_hz: wet.frequencies_hz[j],
                paper: matched.map(|row| {
                    (
                        row.paper.in_vacuo_fem_hz,
                        row.paper.wet_fem_hz,
                        row.paper.wet_bem_hz,
                    )
                }),
            }
        })
        .collect();
    let top = bars
        .iter()
        .map(|b| b.dry_hz.max(b.wet_hz))
        .fold(0.0_f64, f64::max)
        .max(1e-9)
        * 1.08;
    let n = bars.len() as f64;
    picture(path, |root| {
        let title = format!("{}: dry and wet frequencies", model.name);
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FAMILY, 30))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(380)
            .build_cartesian_2d(0.0..top, (n + 0.5)..0.5)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .max_light_lines(1)
            .y_labels(0)
            .x_desc("frequency (Hz)")
            .label_style((FAMILY, 18))
            .axis_desc_style((FAMILY, 20))
            .draw()
            .map_err(|e| e.to_string())?;
        let label_font = (FAMILY, 17)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Right, VPos::Center));
        for (k, bar) in bars.iter().enumerate() {
            let y = k as f64 + 1.0;
            let (px, py) = chart.backend_coord(&(0.0, y));
            root.draw(&Text::new(
                bar.label.clone(),
                (px - 10, py),
                label_font.clone(),
            ))
            .map_err(|e| e.to_string())?;
        }
        let bar_rect = |y: f64, value: f64, offset: f64, colour: RGBColor| {
            Rectangle::new(
                [(0.0, y + offset - 0.17), (value, y + offset + 0.17)],
                colour.filled(),
            )
        };
        chart
            .draw_series(
                bars.iter()
                    .enumerate()
                    .map(|(k, b)| bar_rect(k as f64 + 1.0, b.dry_hz, -0.19, DRY)),
            )
            .map_err(|e| e.to_string())?
            .label("dry (dominant dry mode)")
            .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 16, y + 6)], DRY.filled()));
        chart
            .draw_series(
                bars.iter()
                    .enumerate()
                    .map(|(k, b)| bar_rect(k as f64 + 1.0, b.wet_hz, 0.19, WET)),
            )
            .map_err(|e| e.to_string())?
            .label("wet (wetmodes BEM)")
            .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 16, y + 6)], WET.filled()));
        if bars.iter().any(|b| b.paper.is_some()) {
            let with_paper = || {
                bars.iter()
                    .enumerate()
                    .filter_map(|(k, b)| b.paper.map(|p| (k as f64 + 1.0, p)))
            };
            chart
                .draw_series(
                    with_paper().map(|(y, (dry, _, _))| {
                        Cross::new((dry, y - 0.19), 7, BLACK.stroke_width(3))
                    }),
                )
                .map_err(|e| e.to_string())?
                .label("paper: FEM dry")
                .legend(|(x, y)| Cross::new((x + 8, y), 6, BLACK.stroke_width(3)));
            chart
                .draw_series(with_paper().map(|(y, (_, _, bem))| {
                    TriangleMarker::new((bem, y + 0.19), 8, BLACK.filled())
                }))
                .map_err(|e| e.to_string())?
                .label("paper: BEM wet")
                .legend(|(x, y)| TriangleMarker::new((x + 8, y), 7, BLACK.filled()));
            chart
                .draw_series(with_paper().filter_map(|(y, (_, fem, _))| {
                    fem.map(|f| Circle::new((f, y + 0.19), 7, BLACK.stroke_width(2)))
                }))
                .map_err(|e| e.to_string())?
                .label("paper: FEM wet")
                .legend(|(x, y)| Circle::new((x + 8, y), 6, BLACK.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 18))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())
    })
}

/// A colour of the map from 0 (dark blue) through green to 1 (yellow), viridis-like.
fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The fixed view of the mode pictures: orthographic, from the starboard quarter and slightly
/// below the waterline (x forward to the right, the bottom visible).
struct View {
    right: [f64; 3],
    up: [f64; 3],
    /// Towards the viewer.
    toward: [f64; 3],
}

impl View {
    /// The view from azimuth `azimuth` (about z, from +x) and elevation `elevation`, in rad.
    fn new(azimuth: f64, elevation: f64) -> View {
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        View {
            right: [-sa, ca, 0.0],
            up: [-se * ca, -se * sa, ce],
            toward: [ce * ca, ce * sa, se],
        }
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// Screen coordinates (right, up) and depth (towards the viewer) of a point.
    fn project(&self, p: [f64; 3]) -> (f64, f64, f64) {
        (
            View::dot(p, self.right),
            View::dot(p, self.up),
            View::dot(p, self.toward),
        )
    }
}

/// The edges of the mesh that belong to one panel only (the waterline of an open hull).
fn boundary_edges(mesh: &Mesh) -> Vec<(usize, usize)> {
    let mut count: HashMap<(usize, usize), usize> = HashMap::new();
    for panel in &mesh.panels {
        let corners = if Mesh::is_triangle(panel) { 3 } else { 4 };
        for k in 0..corners {
            let (a, b) = (panel[k], panel[(k + 1) % corners]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut edges: Vec<(usize, usize)> = count
        .into_iter()
        .filter(|&(_, c)| c == 1)
        .map(|(e, _)| e)
        .collect();
    edges.sort_unstable();
    edges
}

/// The picture of wet mode `j` (0-based): the deformed wetted surface in a fixed 3D view,
/// coloured by the displacement magnitude |ū_j| relative to its largest value, over the
/// undeformed surface (light grey) and its waterline (dark line). The displacement is scaled
/// so that its largest value is 6 % of the hull's length; the title names the mode, its
/// dominant dry mode and the frequencies.
pub fn wet_mode_picture(
    path: &Path,
    model: &Model,
    wet: &WetAnalysis,
    j: usize,
) -> Result<(), OutputError> {
    let m = wet.frequencies_hz.len();
    if j >= m {
        return Err(OutputError::Sizes {
            what: "wet mode number",
            expected: m,
            found: j + 1,
        });
    }
    let shape = wet::wet_mode_shapes(&model.modes, wet).swap_remove(j);
    let mesh = &model.mesh;
    let magnitude: Vec<f64> = shape
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .collect();
    let largest = magnitude.iter().copied().fold(0.0_f64, f64::max);
    let (lo, hi) = mesh.nodes.iter().fold(
        ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        },
    );
    let length = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(hi[2] - lo[2]);
    let scale = if largest > 0.0 {
        0.06 * length / largest
    } else {
        0.0
    };
    let deformed: Vec<[f64; 3]> = mesh
        .nodes
        .iter()
        .zip(&shape)
        .map(|(p, u)| {
            [
                p[0] + scale * u[0],
                p[1] + scale * u[1],
                p[2] + scale * u[2],
            ]
        })
        .collect();
    let view = View::new((-60.0_f64).to_radians(), (-18.0_f64).to_radians());
    let before: Vec<(f64, f64, f64)> = mesh.nodes.iter().map(|&p| view.project(p)).collect();
    let after: Vec<(f64, f64, f64)> = deformed.iter().map(|&p| view.project(p)).collect();

    let dominant = wet.dominant[j];
    let dry = &model.modes[dominant.dry_mode];
    let title = format!(
        "wet mode {}: {} ({:.0} %), {:.3} Hz",
        j + 1,
        dry.name,
        100.0 * dominant.share,
        wet.frequencies_hz[j]
    );
    let subtitle = format!(
        "{}; dry mode {} at {:.3} Hz; displacement exaggerated to 6 % of the length, colour |ū| / max |ū|",
        model.name,
        dominant.dry_mode + 1,
        dry.frequency_hz
    );
    picture(path, |root| {
        root.draw(&Text::new(
            title,
            (600, 14),
            (FAMILY, 30)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;
        root.draw(&Text::new(
            subtitle,
            (600, 54),
            (FAMILY, 16)
                .into_font()
                .color(&RGBColor(80, 80, 80))
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;

        // Fit both surfaces into the picture below the titles, left of the colour bar.
        let (x0, y0, x1, y1) = (40.0, 90.0, 1060.0, 700.0);
        let (mut min_r, mut max_r, mut min_u, mut max_u) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(r, u, _) in before.iter().chain(&after) {
            min_r = min_r.min(r);
            max_r = max_r.max(r);
            min_u = min_u.min(u);
            max_u = max_u.max(u);
        }
        let pixels =
            ((x1 - x0) / (max_r - min_r).max(1e-12)).min((y1 - y0) / (max_u - min_u).max(1e-12));
        let (cr, cu) = (0.5 * (min_r + max_r), 0.5 * (min_u + max_u));
        let to_pixel = |(r, u, _): (f64, f64, f64)| -> (i32, i32) {
            (
                (0.5 * (x0 + x1) + pixels * (r - cr)).round() as i32,
                (0.5 * (y0 + y1) - pixels * (u - cu)).round() as i32,
            )
        };
        let corners = |panel: &[usize; 4]| if Mesh::is_triangle(panel) { 3 } else { 4 };
        // Painter's algorithm: the panels farthest from the viewer first.
        let order = |points: &[(f64, f64, f64)]| {
            let mut order: Vec<usize> = (0..mesh.panels.len()).collect();
            let depth = |p: usize| -> f64 {
                let panel = &mesh.panels[p];
                (0..corners(panel)).map(|k| points[panel[k]].2).sum::<f64>() / corners(panel) as f64
            };
            order.sort_by(|&a, &b| depth(a).total_cmp(&depth(b)));
            order
        };
        for p in order(&before) {
            let panel = &mesh.panels[p];
            let polygon: Vec<(i32, i32)> = (0..corners(panel))
                .map(|k| to_pixel(before[panel[k]]))
                .collect();
            root.draw(&Polygon::new(polygon, RGBColor(222, 222, 222).filled()))
                .map_err(|e| e.to_string())?;
        }
        for p in order(&after) {
            let panel = &mesh.panels[p];
            let n = corners(panel);
            let level =
                (0..n).map(|k| magnitude[panel[k]]).sum::<f64>() / n as f64 / largest.max(1e-300);
            // Lambert shading by the panel's deformed normal (diagonals' cross product).
            let q = |k: usize| deformed[panel[k % n]];
            let (d1, d2) = (sub(q(2), q(0)), sub(q(3), q(1)));
            let normal = cross(d1, d2);
            let norm = View::dot(normal, normal).sqrt().max(1e-300);
            let light = 0.55 + 0.45 * (View::dot(normal, view.toward) / norm).abs();
            let RGBColor(r, g, b) = colour_map(level);
            let shade = |c: u8| (f64::from(c) * light).round() as u8;
            let polygon: Vec<(i32, i32)> = (0..n).map(|k| to_pixel(after[panel[k]])).collect();
            root.draw(&Polygon::new(
                polygon,
                RGBColor(shade(r), shade(g), shade(b)).filled(),
            ))
            .map_err(|e| e.to_string())?;
        }
        for (a, b) in boundary_edges(mesh) {
            root.draw(&PathElement::new(
                vec![to_pixel(before[a]), to_pixel(before[b])],
                RGBColor(40, 40, 40).stroke_width(2),
            ))
            .map_err(|e| e.to_string())?;
        }

        // The colour bar.
        let (bx, by0, by1) = (1110, 160, 620);
        for y in by0..by1 {
            let t = f64::from(by1 - y) / f64::from(by1 - by0);
            root.draw(&Rectangle::new(
                [(bx, y), (bx + 24, y + 1)],
                colour_map(t).filled(),
            ))
            .map_err(|e| e.to_string())?;
        }
        root.draw(&Rectangle::new(
            [(bx, by0), (bx + 24, by1)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
        let small = (FAMILY, 16).into_font().color(&BLACK);
        for (value, y) in [("1", by0), ("0.5", (by0 + by1) / 2), ("0", by1)] {
            root.draw(&Text::new(
                value,
                (bx + 30, y),
                small.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(|e| e.to_string())?;
        }
        root.draw(&Text::new(
            "|ū| / max",
            (bx + 12, by0 - 14),
            small.clone().pos(Pos::new(HPos::Center, VPos::Bottom)),
        ))
        .map_err(|e| e.to_string())?;
        let ms = format!("max {largest:.3e} m");
        root.draw(&Text::new(
            ms,
            (bx + 12, by1 + 14),
            (FAMILY, 13)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;
        Ok(())
    })
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The paper comparison table ([`crate::example::container_ship::paper::compare`]) as a
/// picture: the paper's FEM dry, FEM wet and BEM wet frequencies beside ours, with the
/// differences in percent.
pub fn paper_table(path: &Path, title: &str, rows: &[Comparison]) -> Result<(), OutputError> {
    let percent = |ours: f64, theirs: f64| format!("{:+.1} %", 100.0 * (ours / theirs - 1.0));
    let hz = |f: Option<f64>| f.map_or("–".to_string(), |f| format!("{f:.3}"));
    let header = [
        "paper mode",
        "our dry mode",
        "FEM dry",
        "ours",
        "diff",
        "FEM wet",
        "BEM wet",
        "ours",
        "vs FEM",
        "vs BEM",
    ];
    // Left edges of the two text columns, right edges of the numbers, in pixels.
    let columns = [20, 150, 580, 660, 750, 840, 925, 1005, 1095, 1185];
    let lines: Vec<[String; 10]> = rows
        .iter()
        .map(|r| {
            let p = &r.paper;
            [
                p.label.to_string(),
                r.name.clone(),
                format!("{:.3}", p.in_vacuo_fem_hz),
                format!("{:.3}", r.dry_hz),
                percent(r.dry_hz, p.in_vacuo_fem_hz),
                hz(p.wet_fem_hz),
                format!("{:.3}", p.wet_bem_hz),
                hz(r.wet_hz),
                match (r.wet_hz, p.wet_fem_hz) {
                    (Some(w), Some(f)) => percent(w, f),
                    _ => "–".to_string(),
                },
                r.wet_hz
                    .map_or("–".to_string(), |w| percent(w, p.wet_bem_hz)),
            ]
        })
        .collect();
    picture(path, |root| {
        root.draw(&Text::new(
            title.to_string(),
            (600, 20),
            (FAMILY, 26)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;
        root.draw(&Text::new(
            "frequencies in Hz; diff = ours against the paper's",
            (600, 60),
            (FAMILY, 16)
                .into_font()
                .color(&RGBColor(80, 80, 80))
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;
        let row_height = 44;
        let top = 110;
        let cell = |k: usize| -> (i32, HPos) {
            if k < 2 {
                (columns[k], HPos::Left)
            } else {
                (columns[k], HPos::Right)
            }
        };
        root.draw(&Rectangle::new(
            [(10, top), (1190, top + row_height)],
            RGBColor(225, 232, 242).filled(),
        ))
        .map_err(|e| e.to_string())?;
        for (k, text) in header.iter().enumerate() {
            let (x, h) = cell(k);
            root.draw(&Text::new(
                text.to_string(),
                (x, top + row_height / 2),
                (FAMILY, 18)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(h, VPos::Center)),
            ))
            .map_err(|e| e.to_string())?;
        }
        for (i, line) in lines.iter().enumerate() {
            let y = top + row_height * (i as i32 + 1);
            if i % 2 == 1 {
                root.draw(&Rectangle::new(
                    [(10, y), (1190, y + row_height)],
                    RGBColor(245, 245, 245).filled(),
                ))
                .map_err(|e| e.to_string())?;
            }
            for (k, text) in line.iter().enumerate() {
                let (x, h) = cell(k);
                let colour = if k == 3 || k == 7 { WET } else { BLACK };
                root.draw(&Text::new(
                    text.clone(),
                    (x, y + row_height / 2),
                    (FAMILY, 18)
                        .into_font()
                        .color(&colour)
                        .pos(Pos::new(h, VPos::Center)),
                ))
                .map_err(|e| e.to_string())?;
            }
        }
        let bottom = top + row_height * (lines.len() as i32 + 1);
        root.draw(&PathElement::new(
            vec![(10, bottom), (1190, bottom)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
        Ok(())
    })
}

//! The reference paper's values for the container ship (Tables 2–4) and the comparison of a wet
//! analysis with them.

use std::fmt::Write as _;

use super::GenerateError;
use super::beam::Family;
use super::loading::Condition;
use crate::model::Model;
use crate::wet::WetAnalysis;

/// One row of Table 3 or 4: a global mode and its frequencies in Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperMode {
    /// The paper's label, e.g. "1. Torsion".
    pub label: &'static str,
    /// The family of the corresponding mode of our beam model: vertical bending, or horizontal
    /// bending and torsion.
    pub family: Family,
    /// Its place (1-based) among the flexible modes of that family in ascending frequency.
    pub order: usize,
    /// In vacuo (dry) frequency of the paper's FE model.
    pub in_vacuo_fem_hz: f64,
    /// Wet frequency from the paper's FE model with acoustic fluid elements (missing for the
    /// ballast condition's 2nd bending).
    pub wet_fem_hz: Option<f64>,
    /// Wet frequency from the paper's BEM.
    pub wet_bem_hz: f64,
}

const fn row(
    label: &'static str,
    (family, order): (Family, usize),
    in_vacuo_fem_hz: f64,
    wet_fem_hz: Option<f64>,
    wet_bem_hz: f64,
) -> PaperMode {
    PaperMode {
        label,
        family,
        order,
        in_vacuo_fem_hz,
        wet_fem_hz,
        wet_bem_hz,
    }
}

/// The paper's first five global modes of a condition (Table 3 full load, Table 4 ballast).
///
/// The paper shows no shapes beyond these labels, so its modes are matched with ours by family
/// and order: its two bending modes with our first two vertical modes, its "1. Torsion",
/// "Bend.&Tors." and "2. Torsion" with our first three coupled horizontal bending and torsion
/// modes. By the strain energy of our beam these have the paper's characters: the first is
/// torsion (> 99 %), the second coupled (torsion 50 % full load, 31 % ballast), the third
/// torsion again (63 % / 69 %); see the names of the generated modes.
pub fn modes(condition: Condition) -> [PaperMode; 5] {
    const T1: (Family, usize) = (Family::Lateral, 1);
    const V2: (Family, usize) = (Family::Vertical, 1);
    const HT: (Family, usize) = (Family::Lateral, 2);
    const T2: (Family, usize) = (Family::Lateral, 3);
    const V3: (Family, usize) = (Family::Vertical, 2);
    match condition {
        Condition::FullLoad => [
            row("1. Torsion", T1, 1.119, Some(0.998), 0.999),
            row("1. Bending", V2, 1.331, Some(1.015), 1.041),
            row("Bend.&Tors.", HT, 1.515, Some(1.328), 1.349),
            row("2. Torsion", T2, 2.547, Some(2.325), 2.344),
            row("2. Bending", V3, 2.676, Some(2.059), 2.072),
        ],
        Condition::Ballast => [
            row("1. Torsion", T1, 1.340, Some(1.221), 1.217),
            row("1. Bending", V2, 1.608, Some(1.290), 1.210),
            row("Bend.&Tors.", HT, 1.981, Some(1.787), 1.776),
            row("2. Torsion", T2, 3.337, Some(2.504), 2.386),
            row("2. Bending", V3, 3.455, None, 3.129),
        ],
    }
}

/// The number of hydrodynamic panels of the paper's mesh of a condition.
pub fn panel_count(condition: Condition) -> usize {
    match condition {
        Condition::FullLoad => 10_772,
        Condition::Ballast => 6_739,
    }
}

/// One row of our comparison with the paper.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    pub paper: PaperMode,
    /// The name of our dry mode matched with the paper's.
    pub name: String,
    /// Our dry frequency of the mode in Hz.
    pub dry_hz: f64,
    /// Our wet frequency in Hz: of the wet mode whose dominant dry mode is this one (None if no
    /// wet mode is dominated by it).
    pub wet_hz: Option<f64>,
}

/// The index of the model's dry mode matched with a paper's mode: among the flexible modes
/// (rigid-body modes have frequency 0), by family (told by the name: ours have "vertical
/// bending" in the names of vertical modes) and order.
pub fn matched_dry_mode(model: &Model, paper: &PaperMode) -> Result<usize, GenerateError> {
    let mut family: Vec<usize> = (0..model.modes.len())
        .filter(|&r| model.modes[r].frequency_hz > 0.0)
        .filter(|&r| {
            let vertical = model.modes[r].name.contains("vertical bending");
            vertical == (paper.family == Family::Vertical)
        })
        .collect();
    family.sort_by(|&a, &b| {
        model.modes[a]
            .frequency_hz
            .total_cmp(&model.modes[b].frequency_hz)
    });
    family
        .get(paper.order - 1)
        .copied()
        .ok_or(GenerateError::NoMatchingMode {
            order: paper.order,
            family: paper.family,
            label: paper.label,
        })
}

/// Matches the paper's modes with the model's dry modes (by family and order, the family told
/// by the name: ours have "vertical bending" in the names of vertical modes) and with the wet
/// modes (the wet mode whose dominant dry mode it is; of several, the one it dominates most).
pub fn compare(
    condition: Condition,
    model: &Model,
    wet: &WetAnalysis,
) -> Result<Vec<Comparison>, GenerateError> {
    modes(condition)
        .into_iter()
        .map(|paper| {
            let r = matched_dry_mode(model, &paper)?;
            let wet_hz = wet
                .dominant
                .iter()
                .enumerate()
                .filter(|(_, d)| d.dry_mode == r)
                .max_by(|a, b| a.1.share.total_cmp(&b.1.share))
                .map(|(j, _)| wet.frequencies_hz[j]);
            Ok(Comparison {
                paper,
                name: model.modes[r].name.clone(),
                dry_hz: model.modes[r].frequency_hz,
                wet_hz,
            })
        })
        .collect()
}

/// The comparison as a text table: our dry and wet frequencies beside the paper's columns, the
/// differences in percent and the wet/dry ratios. The columns line up whatever the names' lengths
/// (the label and name columns are as wide as their longest entry).
pub fn format_table(title: &str, rows: &[Comparison]) -> String {
    let percent = |ours: f64, theirs: f64| format!("{:+.1}", 100.0 * (ours / theirs - 1.0));
    let hz = |f: Option<f64>| f.map_or("-".to_string(), |f| format!("{f:.3}"));
    let width = |header: &str, entries: &mut dyn Iterator<Item = &str>| {
        entries
            .map(|e| e.chars().count())
            .chain([header.chars().count()])
            .max()
            .unwrap_or(0)
    };
    let label = width("paper mode", &mut rows.iter().map(|r| r.paper.label));
    let name = width("our dry mode", &mut rows.iter().map(|r| r.name.as_str()));
    let mut out = String::new();
    let _ = writeln!(out, "{title}");
    let _ = writeln!(
        out,
        "frequencies in Hz; diff% = ours vs the paper's; w/d = wet/dry frequency ratio (ours, \
         the paper's BEM wet over FEM dry)"
    );
    let _ = writeln!(
        out,
        "{:<label$} {:<name$} {:>7} {:>7} {:>6} | {:>7} {:>7} {:>7} {:>7} {:>7} | {:>6} {:>6}",
        "paper mode",
        "our dry mode",
        "FEM dry",
        "ours",
        "diff%",
        "FEM wet",
        "BEM wet",
        "ours",
        "vs FEM%",
        "vs BEM%",
        "w/d",
        "paper"
    );
    for r in rows {
        let p = &r.paper;
        let (vs_fem, vs_bem, ratio) = match r.wet_hz {
            Some(w) => (
                p.wet_fem_hz.map_or("-".to_string(), |f| percent(w, f)),
                percent(w, p.wet_bem_hz),
                format!("{:.3}", w / r.dry_hz),
            ),
            None => ("-".to_string(), "-".to_string(), "-".to_string()),
        };
        let _ = writeln!(
            out,
            "{:<label$} {:<name$} {:>7.3} {:>7.3} {:>6} | {:>7} {:>7.3} {:>7} {:>7} {:>7} | {:>6} \
             {:>6.3}",
            p.label,
            r.name,
            p.in_vacuo_fem_hz,
            r.dry_hz,
            percent(r.dry_hz, p.in_vacuo_fem_hz),
            hz(p.wet_fem_hz),
            p.wet_bem_hz,
            hz(r.wet_hz),
            vs_fem,
            vs_bem,
            ratio,
            p.wet_bem_hz / p.in_vacuo_fem_hz
        );
    }
    out
}

/// The shell FE model's comparison `shell` beside the beam's `beam` (the same paper modes, in
/// the same order) as a text table: dry frequencies against the paper's FEM, wet/dry ratios
/// against the paper's BEM wet over FEM dry, so a reader sees what the 3-D structure changes.
pub fn format_beside(title: &str, shell: &[Comparison], beam: &[Comparison]) -> String {
    let percent = |ours: f64, theirs: f64| format!("{:+.1}", 100.0 * (ours / theirs - 1.0));
    let ratio = |r: &Comparison| {
        r.wet_hz
            .map_or("-".to_string(), |w| format!("{:.3}", w / r.dry_hz))
    };
    let mut out = String::new();
    let _ = writeln!(out, "{title}");
    let _ = writeln!(
        out,
        "{:<12} {:>7} | {:>7} {:>6} | {:>7} {:>6} | {:>6} {:>6} {:>6}",
        "paper mode", "FEM dry", "shell", "diff%", "beam", "diff%", "w/d", "shell", "beam"
    );
    for (s, b) in shell.iter().zip(beam) {
        let p = &s.paper;
        let _ = writeln!(
            out,
            "{:<12} {:>7.3} | {:>7.3} {:>6} | {:>7.3} {:>6} | {:>6.3} {:>6} {:>6}",
            p.label,
            p.in_vacuo_fem_hz,
            s.dry_hz,
            percent(s.dry_hz, p.in_vacuo_fem_hz),
            b.dry_hz,
            percent(b.dry_hz, p.in_vacuo_fem_hz),
            p.wet_bem_hz / p.in_vacuo_fem_hz,
            ratio(s),
            ratio(b)
        );
    }
    out
}

/// The rigid-body dominated wet modes of a floating model (more than half of their motion in
/// the rigid-body dry modes) as text lines: frequency, period and the two largest dry modes in
/// it. The zero-frequency wet modes are not named one by one (they share the eigenvalue 0, so
/// any basis of their space is as good, and naming each by its dominant dry mode could name one
/// twice); instead the line "no restoring" names the rigid-body motions without hydrostatic
/// restoring by their dry modes `unrestored` ((mode, share of it without restoring) from
/// [`crate::hydrostatics::unrestored_rigid_body_modes`]: surge, sway and yaw for a floating
/// ship; a share below 99.95 % is printed), with the number of zero-frequency wet modes.
pub fn format_rigid_body(model: &Model, wet: &WetAnalysis, unrestored: &[(usize, f64)]) -> String {
    let masses = model.generalized_masses();
    let shares = crate::wet::rigid_body_shares(&masses, &model.rigid_body_modes(), wet);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "rigid-body wet modes (hydrostatic restoring; the wet mode's share in rigid-body motion):"
    );
    for (j, &share) in shares.iter().enumerate() {
        let f = wet.frequencies_hz[j];
        if share <= 0.5 || f == 0.0 {
            continue;
        }
        // The two largest contributions, to show heave–pitch coupling.
        let mut parts: Vec<(usize, f64)> = (0..masses.len())
            .map(|r| (r, masses[r] * wet.modes[(r, j)].powi(2)))
            .collect();
        let total: f64 = parts.iter().map(|p| p.1).sum();
        parts.sort_by(|a, b| b.1.total_cmp(&a.1));
        let _ = writeln!(
            out,
            "  {f:.4} Hz, period {:6.2} s: {} {:.0} %, {} {:.0} % (rigid-body share {:.1} %)",
            1.0 / f,
            model.modes[parts[0].0].name,
            100.0 * parts[0].1 / total,
            model.modes[parts[1].0].name,
            100.0 * parts[1].1 / total,
            100.0 * share
        );
    }
    if !unrestored.is_empty() {
        let names: Vec<String> = unrestored
            .iter()
            .map(|&(r, share)| {
                let name = &model.modes[r].name;
                if share < 0.9995 {
                    format!("{name} ({:.1} %)", 100.0 * share)
                } else {
                    name.clone()
                }
            })
            .collect();
        let free = wet.frequencies_hz.iter().filter(|&&f| f == 0.0).count();
        let _ = writeln!(
            out,
            "  no restoring: {} ({free} wet modes of frequency 0)",
            names.join(", ")
        );
    }
    out
}

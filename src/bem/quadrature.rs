//! The Duffy rules for the element that holds the collocation node; the Gauss rules are in
//! [`crate::bilinear`].

pub(crate) use crate::bilinear::{Point, gauss_legendre, gauss_square};

/// A Duffy rule for an integrand with a 1/r singularity at the corner (0, 0) of the square: the
/// square is split along its diagonal into two triangles, each mapped from a square (u, v) that
/// collapses u = 0 onto the corner; the Jacobian u cancels the singularity. n × n points per
/// triangle.
pub(crate) fn duffy_corner(n: usize) -> Vec<Point> {
    let line = gauss_legendre(n);
    let mut rule = Vec::with_capacity(2 * n * n);
    for &(u, wu) in &line {
        for &(v, wv) in &line {
            let weight = wu * wv * u;
            // Triangle s ≥ t: s = u, t = u v.
            rule.push(Point {
                s: u,
                t: u * v,
                weight,
            });
            // Triangle t ≥ s: s = u v, t = u.
            rule.push(Point {
                s: u * v,
                t: u,
                weight,
            });
        }
    }
    rule
}

/// The Duffy rule moved to corner `corner` of the square (0: (0,0), 1: (1,0), 2: (1,1),
/// 3: (0,1), the order of the panel's nodes).
pub(crate) fn duffy_at(corner: usize, rule: &[Point]) -> Vec<Point> {
    rule.iter()
        .map(|p| {
            let (s, t) = match corner {
                0 => (p.s, p.t),
                1 => (1.0 - p.s, p.t),
                2 => (1.0 - p.s, 1.0 - p.t),
                _ => (p.s, 1.0 - p.t),
            };
            Point {
                s,
                t,
                weight: p.weight,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duffy_integrates_inverse_distance_from_a_corner() {
        // ∫∫_[0,1]² 1/√(s²+t²) = 2 ln(1 + √2). After the Duffy map the integrand is the smooth
        // 1/√(1 + v²): 8 points per direction leave 1e-11 (6 points: 4e-9).
        let exact = 2.0 * (1.0 + 2f64.sqrt()).ln();
        let rule = duffy_at(2, &duffy_corner(8));
        let integral: f64 = rule
            .iter()
            .map(|p| p.weight / ((1.0 - p.s).powi(2) + (1.0 - p.t).powi(2)).sqrt())
            .sum();
        assert!((integral - exact).abs() < 1e-10, "{integral} vs {exact}");
    }
}

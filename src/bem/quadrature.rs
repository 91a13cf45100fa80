//! Quadrature rules on the parameter square [0, 1]² of an element.

/// One quadrature point in the parameter square: (s, t) and its weight.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Point {
    pub s: f64,
    pub t: f64,
    pub weight: f64,
}

/// The n-point Gauss–Legendre rule on [0, 1] as (abscissa, weight) pairs, exact for polynomials
/// of degree 2n − 1. Abscissae from Newton's method on P_n (converged to round-off).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut rule = Vec::with_capacity(n);
    for k in 0..n {
        // Chebyshev-like first guess of the k-th root of P_n on [−1, 1].
        let mut x = (std::f64::consts::PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut derivative = 1.0;
        for _ in 0..100 {
            let (p, dp) = legendre_with_derivative(n, x);
            derivative = dp;
            let step = p / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre_with_derivative(n, x);
        derivative = if dp != 0.0 { dp } else { derivative };
        let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
        rule.push((0.5 * (1.0 - x), 0.5 * weight));
    }
    rule
}

fn legendre_with_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 1..n {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

/// The tensor-product n × n Gauss rule on the square.
pub(crate) fn gauss_square(n: usize) -> Vec<Point> {
    let line = gauss_legendre(n);
    let mut rule = Vec::with_capacity(n * n);
    for &(t, wt) in &line {
        for &(s, ws) in &line {
            rule.push(Point {
                s,
                t,
                weight: ws * wt,
            });
        }
    }
    rule
}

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
    fn gauss_is_exact_to_degree_2n_minus_1() {
        for n in 1..=10 {
            let rule = gauss_legendre(n);
            for degree in 0..2 * n {
                let integral: f64 = rule.iter().map(|&(x, w)| w * x.powi(degree as i32)).sum();
                let exact = 1.0 / (degree as f64 + 1.0);
                assert!((integral - exact).abs() < 1e-14, "n {n} degree {degree}");
            }
        }
    }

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

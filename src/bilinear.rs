//! The linear isoparametric (bilinear) quadrilateral on the parameter square [0, 1]² (the
//! paper's eq. 10–11), the one definition that the model validation, the BEM assembly and its
//! far field use:
//!
//!   N1 = (1−s)(1−t), N2 = s(1−t), N3 = s t, N4 = (1−s) t,   x(s, t) = Σ N_a x_a,
//!
//! for geometry and potential alike, with the tangents ∂x/∂s, ∂x/∂t and the area-scaled normal
//! ∂x/∂s × ∂x/∂t (out of the body for a panel numbered as the model format asks). A triangle
//! (n4 == n3) is the quad with its edge t = 1 collapsed onto node 3: its shape functions are
//! then exactly the linear ones of the flat triangle, and its Jacobian vanishes on that edge.
//! Also the Gauss–Legendre rules on the square that integrate over it.

use crate::geometry::cross;

/// The four shape functions N_a at (s, t), in panel order.
pub(crate) fn shape(s: f64, t: f64) -> [f64; 4] {
    [(1.0 - s) * (1.0 - t), s * (1.0 - t), s * t, (1.0 - s) * t]
}

/// The point x(s, t) = Σ N_a x_a of the panel with corners `x` and shape functions `n`.
pub(crate) fn position(x: &[[f64; 3]; 4], n: &[f64; 4]) -> [f64; 3] {
    std::array::from_fn(|k| n[0] * x[0][k] + n[1] * x[1][k] + n[2] * x[2][k] + n[3] * x[3][k])
}

/// The tangents (∂x/∂s, ∂x/∂t) at (s, t) of the panel with corners `x`.
pub(crate) fn tangents(x: &[[f64; 3]; 4], s: f64, t: f64) -> ([f64; 3], [f64; 3]) {
    let [p1, p2, p3, p4] = x;
    let xs = std::array::from_fn(|k| (1.0 - t) * (p2[k] - p1[k]) + t * (p3[k] - p4[k]));
    let xt = std::array::from_fn(|k| (1.0 - s) * (p4[k] - p1[k]) + s * (p3[k] - p2[k]));
    (xs, xt)
}

/// The area-scaled normal ∂x/∂s × ∂x/∂t at (s, t), in m² per unit parameter area.
pub(crate) fn normal(x: &[[f64; 3]; 4], s: f64, t: f64) -> [f64; 3] {
    let (xs, xt) = tangents(x, s, t);
    cross(xs, xt)
}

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

#[cfg(test)]
mod tests {
    use super::*;

    /// A warped quad: corners off a plane.
    const QUAD: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.1],
        [2.5, 1.5, -0.2],
        [0.0, 1.0, 0.3],
    ];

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

    /// The shape functions interpolate (N_a = 1 at corner a, 0 at the others) and sum to 1.
    #[test]
    fn shape_functions_interpolate_the_corners_and_sum_to_one() {
        let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        for (a, &(s, t)) in corners.iter().enumerate() {
            let n = shape(s, t);
            for (b, &nb) in n.iter().enumerate() {
                assert_eq!(nb, if a == b { 1.0 } else { 0.0 });
            }
            assert_eq!(position(&QUAD, &n), QUAD[a]);
        }
        let n = shape(0.3, 0.8);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }

    /// The tangents are the derivatives of x(s, t): against central differences (the map is
    /// bilinear, so the difference quotient is exact up to round-off).
    #[test]
    fn tangents_are_the_derivatives_of_the_map() {
        let (s, t, h) = (0.37, 0.61, 1e-4);
        let x = |s, t| position(&QUAD, &shape(s, t));
        let (xs, xt) = tangents(&QUAD, s, t);
        for k in 0..3 {
            let ds = (x(s + h, t)[k] - x(s - h, t)[k]) / (2.0 * h);
            let dt = (x(s, t + h)[k] - x(s, t - h)[k]) / (2.0 * h);
            assert!((ds - xs[k]).abs() < 1e-10 && (dt - xt[k]).abs() < 1e-10);
        }
    }

    /// The 2 × 2 rule integrates the normal of a bilinear panel exactly: its integral is the
    /// vector area ½ (x3 − x1) × (x4 − x2), true of any quad, warped or not.
    #[test]
    fn the_integrated_normal_is_the_vector_area() {
        let mut area = [0.0; 3];
        for p in gauss_square(2) {
            let n = normal(&QUAD, p.s, p.t);
            for k in 0..3 {
                area[k] += p.weight * n[k];
            }
        }
        let d1 = crate::geometry::sub(QUAD[2], QUAD[0]);
        let d2 = crate::geometry::sub(QUAD[3], QUAD[1]);
        let exact = cross(d1, d2).map(|v| 0.5 * v);
        for k in 0..3 {
            assert!((area[k] - exact[k]).abs() < 1e-14, "{area:?} vs {exact:?}");
        }
    }
}

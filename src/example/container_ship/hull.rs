//! The parametric hull form of the 171 m container ship (Table 1 of the reference paper).
//!
//! Hull coordinates: x in m forward from the aft perpendicular (AP, x = 0) to the forward
//! perpendicular (FP, x = Lbp = 171 m), y in m to port, ζ in m up from the base line (the flat
//! keel). The meshes shift ζ to z = ζ − T so that the free surface of a loading condition with
//! draught T is z = 0.
//!
//! The immersed body runs from a vertical sternpost at the AP to a vertical stem at the FP (no
//! overhangs below the waterline, no bulb), so the waterline length is Lbp. Every transverse
//! section, port half, is
//! - a flat bottom from the centreline to the half-width f (at ζ = 0),
//! - a bilge corner: a quarter of the superellipse ((y − f)/a)ⁿ + ((h − ζ)/h)ⁿ = 1 with
//!   horizontal half-axis a = b − f and vertical half-axis h, running from (f, 0) to (b, h),
//! - a vertical side y = b above ζ = h.
//!
//! In the parallel midbody f = B/2 − R, a = h = R and n = 2: a flat bottom, a circular bilge of
//! radius R, a wall side. Towards the ends (fineness t from 0 at the midbody to 1 at the
//! perpendiculars) the waterline half-breadth b falls as (B/2)(1 − tᵖ), the flat of bottom
//! vanishes, the bilge corner grows to the full section depth and the exponent n falls towards
//! V-shaped sections, so the ends are fine and the sections close onto the centreline plane at
//! the stem and the sternpost.

/// Length between perpendiculars Lbp in m (Table 1).
pub const LENGTH: f64 = 171.0;
/// Moulded breadth B in m (Table 1).
pub const BREADTH: f64 = 28.0;
/// Moulded depth D in m (Table 1).
pub const DEPTH: f64 = 16.1;
/// Design (full-load) draught T in m (Table 1).
pub const DESIGN_DRAUGHT: f64 = 10.0;

/// Bilge radius R of the midship section in m.
pub const BILGE_RADIUS: f64 = 2.5;
/// Aft end of the parallel midbody as a fraction of Lbp from the AP.
pub const MIDBODY_AFT: f64 = 0.36;
/// Forward end of the parallel midbody as a fraction of Lbp from the AP.
pub const MIDBODY_FORWARD: f64 = 0.56;
/// Exponent p of the waterline half-breadth (B/2)(1 − tᵖ) in the run (aft body).
/// Tuned with [`ENTRANCE_EXPONENT`] so that the displacement at the design draught is the
/// full-load weight (see `hydrostatics`).
pub const RUN_EXPONENT: f64 = 1.568;
/// Exponent p of the waterline half-breadth (B/2)(1 − tᵖ) in the entrance (fore body).
pub const ENTRANCE_EXPONENT: f64 = 1.568;
/// Height in m of the bilge corner (its vertical half-axis h) at the perpendiculars.
const END_CORNER_HEIGHT: f64 = 9.0;
/// Superellipse exponent n of the bilge corner at the perpendiculars (2 = elliptic, 1 = straight).
const END_CORNER_EXPONENT: f64 = 1.5;

/// One transverse section of the hull (port half), dimensions in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Half-breadth b of the wall side (and of every waterline above the bilge corner).
    pub half_breadth: f64,
    /// Half-width f of the flat of bottom.
    pub flat_half_width: f64,
    /// Vertical half-axis h of the bilge corner: the height above the keel where the side
    /// becomes vertical.
    pub corner_height: f64,
    /// Superellipse exponent n of the bilge corner (2: elliptic; a circle when a = h).
    pub corner_exponent: f64,
}

/// The fineness t at x: 0 in the parallel midbody, rising linearly to 1 at the AP and the FP.
pub fn fineness(x: f64) -> f64 {
    let xi = x / LENGTH;
    if xi < MIDBODY_AFT {
        ((MIDBODY_AFT - xi) / MIDBODY_AFT).min(1.0)
    } else if xi > MIDBODY_FORWARD {
        ((xi - MIDBODY_FORWARD) / (1.0 - MIDBODY_FORWARD)).min(1.0)
    } else {
        0.0
    }
}

/// The section at x (m from the AP, 0 ≤ x ≤ Lbp).
pub fn section(x: f64) -> Section {
    let t = fineness(x);
    let exponent = if x / LENGTH < MIDBODY_AFT {
        RUN_EXPONENT
    } else {
        ENTRANCE_EXPONENT
    };
    let half_breadth = 0.5 * BREADTH * (1.0 - t.powf(exponent));
    let midship_flat_fraction = 1.0 - BILGE_RADIUS / (0.5 * BREADTH);
    let flat_half_width = half_breadth * midship_flat_fraction * (1.0 - t).powi(2);
    let blend = t * t * (3.0 - 2.0 * t);
    Section {
        half_breadth,
        flat_half_width,
        corner_height: BILGE_RADIUS + (END_CORNER_HEIGHT - BILGE_RADIUS) * blend,
        corner_exponent: 2.0 - (2.0 - END_CORNER_EXPONENT) * blend,
    }
}

impl Section {
    /// Horizontal half-axis a = b − f of the bilge corner in m.
    pub fn corner_width(&self) -> f64 {
        self.half_breadth - self.flat_half_width
    }

    /// The point (y, ζ) of the bilge corner at the angle parameter φ ∈ [0, π/2]:
    /// y = f + a sin^(2/n) φ, ζ = h (1 − cos^(2/n) φ); φ = 0 at the flat, π/2 at the side.
    pub fn corner_point(&self, phi: f64) -> (f64, f64) {
        let e = 2.0 / self.corner_exponent;
        let (s, c) = phi.sin_cos();
        (
            self.flat_half_width + self.corner_width() * s.max(0.0).powf(e),
            self.corner_height * (1.0 - c.max(0.0).powf(e)),
        )
    }

    /// The corner angle parameter φ at which the corner reaches height ζ (0 ≤ ζ ≤ h).
    pub fn corner_angle_at(&self, zeta: f64) -> f64 {
        let ratio = ((self.corner_height - zeta) / self.corner_height).clamp(0.0, 1.0);
        ratio.powf(self.corner_exponent / 2.0).acos()
    }

    /// The half-breadth in m at height ζ above the keel (0 ≤ ζ).
    pub fn half_breadth_at(&self, zeta: f64) -> f64 {
        if zeta >= self.corner_height {
            return self.half_breadth;
        }
        let r = ((self.corner_height - zeta) / self.corner_height).clamp(0.0, 1.0);
        let n = self.corner_exponent;
        self.flat_half_width + self.corner_width() * (1.0 - r.powf(n)).max(0.0).powf(1.0 / n)
    }

    /// The immersed area of the whole (both halves) section in m² up to the draught T.
    ///
    /// Integrated over the corner in the angle parameter φ (where the integrand is smooth) with
    /// 8-point Gauss–Legendre on 16 sub-intervals, the flat-bottomed rectangle and the wall side
    /// exactly.
    pub fn area(&self, draught: f64) -> f64 {
        let corner_top = draught.min(self.corner_height);
        let phi_top = self.corner_angle_at(corner_top);
        // ∫ y dζ over the corner, with ζ(φ) = h(1 − cos^(2/n) φ).
        let e = 2.0 / self.corner_exponent;
        let corner = gauss_legendre(0.0, phi_top, 16, |phi| {
            let (s, c) = phi.sin_cos();
            let y = self.flat_half_width + self.corner_width() * s.max(0.0).powf(e);
            let dzeta = self.corner_height * e * c.max(0.0).powf(e - 1.0) * s;
            y * dzeta
        });
        let side = (draught - self.corner_height).max(0.0) * self.half_breadth;
        2.0 * (corner + side)
    }
}

/// ∫ₐᵇ f by composite 8-point Gauss–Legendre on `intervals` equal sub-intervals.
pub(crate) fn gauss_legendre(a: f64, b: f64, intervals: usize, f: impl Fn(f64) -> f64) -> f64 {
    const NODES: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const WEIGHTS: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let h = (b - a) / intervals as f64;
    let mut sum = 0.0;
    for k in 0..intervals {
        let mid = a + (k as f64 + 0.5) * h;
        for (x, w) in NODES.iter().zip(WEIGHTS) {
            sum += w * (f(mid - 0.5 * h * x) + f(mid + 0.5 * h * x));
        }
    }
    0.5 * h * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn midship_section_is_a_box_with_a_circular_bilge() {
        let s = section(0.5 * LENGTH);
        assert_eq!(s.half_breadth, 0.5 * BREADTH);
        assert!((s.corner_width() - BILGE_RADIUS).abs() < 1e-12);
        // Area of a B×T box less the two bilge corners (1 − π/4) R² each.
        let exact =
            BREADTH * 10.0 - 2.0 * (1.0 - std::f64::consts::FRAC_PI_4) * BILGE_RADIUS.powi(2);
        assert!((s.area(10.0) - exact).abs() < 1e-9 * exact);
    }

    #[test]
    fn area_is_the_integral_of_the_half_breadth() {
        let s = section(0.9 * LENGTH);
        let by_height = 2.0 * gauss_legendre(0.0, 7.0, 400, |z| s.half_breadth_at(z));
        // The corner has a (ζ)^(1/n) singularity at the keel, which Gauss in ζ resolves poorly:
        // 400 intervals agree with the φ-integration to ~1e-5 relative.
        assert!((s.area(7.0) - by_height).abs() < 1e-4 * by_height);
    }

    #[test]
    fn sections_close_at_the_perpendiculars() {
        for x in [0.0, LENGTH] {
            let s = section(x);
            assert_eq!(s.half_breadth, 0.0);
            assert_eq!(s.flat_half_width, 0.0);
        }
    }
}

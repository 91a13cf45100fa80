//! The Green function as a sum of image terms: G(x, ξ) = Σ_k σ_k G0(x, R_k ξ), with
//! G0(x, y) = 1/(4π|x − y|) the free-space function (−∇²G0 = δ) and R_k a reflection.
//!
//! In unbounded fluid the list is the identity alone. With the free surface z = z_fs at infinite
//! frequency (φ = 0 there) it adds the mirror ξ̄ = (ξx, ξy, 2 z_fs − ξz) with σ = −1, so that G
//! vanishes on the plane. Further planes (a symmetry plane y = 0, a sea bed) are further images.

/// One image term: the source point is mapped by y = scale ⊙ ξ + offset and weighted by `sign`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Image {
    pub scale: [f64; 3],
    pub offset: [f64; 3],
    pub sign: f64,
}

impl Image {
    /// The free-space term itself.
    pub const DIRECT: Image = Image {
        scale: [1.0; 3],
        offset: [0.0; 3],
        sign: 1.0,
    };

    /// The antisymmetric image in the free surface z = `z`.
    pub fn free_surface(z: f64) -> Image {
        Image {
            scale: [1.0, 1.0, -1.0],
            offset: [0.0, 0.0, 2.0 * z],
            sign: -1.0,
        }
    }

    /// The image of the source point ξ.
    pub fn source(&self, xi: [f64; 3]) -> [f64; 3] {
        [
            self.scale[0] * xi[0] + self.offset[0],
            self.scale[1] * xi[1] + self.offset[1],
            self.scale[2] * xi[2] + self.offset[2],
        ]
    }
}

/// The image terms of a fluid, the direct term first.
fn images(free_surface_z: Option<f64>) -> Vec<Image> {
    let mut list = vec![Image::DIRECT];
    if let Some(z) = free_surface_z {
        list.push(Image::free_surface(z));
    }
    list
}

/// The mirror images in the plane y = 0 of `images`, with their signs: for a problem posed on
/// the half y > 0 of a surface symmetric in y, they enter with +1 for the part of the solution
/// symmetric in y and −1 for the antisymmetric part.
fn mirrored(images: &[Image]) -> Vec<Image> {
    images
        .iter()
        .map(|image| Image {
            scale: [image.scale[0], -image.scale[1], image.scale[2]],
            offset: image.offset,
            sign: image.sign,
        })
        .collect()
}

const INV_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;

/// The free-space function and its normal derivative at a field point x for the source y, with
/// d = x − y and `normal` the (area-scaled) normal at x: (G0, ∂G0/∂n) = (1/(4π r),
/// −(d·n)/(4π r³)). The one place G0 is written; inlined into the assembly's loops.
#[inline(always)]
pub(crate) fn free_space(d: [f64; 3], normal: [f64; 3]) -> (f64, f64) {
    let inv_r = 1.0 / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let g = INV_4PI * inv_r;
    let dn = d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2];
    (g, -g * inv_r * inv_r * dn)
}

/// The kernel the assembly integrates: groups of image terms of G0. The first group is the
/// fluid's Green function (the direct term and its free-surface image). On the half y > 0 of a
/// surface symmetric in y a second group, the mirrors of the first in y = 0, enters each system
/// with its parity (+1 for the part symmetric in y, −1 for the antisymmetric part). More images
/// (a sea bed for finite depth) are more terms of a group; the assembly does not change.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Kernel {
    pub groups: Vec<Vec<Image>>,
}

impl Kernel {
    /// The Green function of a fluid with the free surface z = `free_surface_z` (φ = 0 there)
    /// or unbounded.
    pub fn of_fluid(free_surface_z: Option<f64>) -> Kernel {
        Kernel {
            groups: vec![images(free_surface_z)],
        }
    }

    /// The kernel on the half y > 0 of a surface symmetric in y: its mirror images added as a
    /// second group.
    pub fn on_half_symmetric_in_y(self) -> Kernel {
        let mirror = mirrored(&self.groups[0]);
        let mut groups = self.groups;
        groups.push(mirror);
        Kernel { groups }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// G0 against its definition and its normal derivative against a central difference.
    #[test]
    fn free_space_function_and_its_normal_derivative() {
        let (x, y, n) = ([1.0, 2.0, -0.5], [0.2, -0.3, 0.4], [0.3, -0.4, 1.2]);
        let d = [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
        let (g, dg) = free_space(d, n);
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        assert!((g - 1.0 / (4.0 * std::f64::consts::PI * r)).abs() < 1e-16);
        let h = 1e-5;
        let moved = |t: f64| free_space([d[0] + t * n[0], d[1] + t * n[1], d[2] + t * n[2]], n).0;
        let fd = (moved(h) - moved(-h)) / (2.0 * h);
        assert!((dg - fd).abs() < 1e-9 * dg.abs(), "{dg} vs {fd}");
    }

    /// With the free surface the Green function vanishes on it: G0(x, ξ) − G0(x, ξ̄) = 0 for x
    /// on z = z_fs; unbounded fluid has the direct term only.
    #[test]
    fn the_free_surface_image_makes_g_vanish_on_the_plane() {
        let kernel = Kernel::of_fluid(Some(0.5));
        assert_eq!(kernel.groups.len(), 1);
        let xi = [0.3, -0.2, -1.0];
        for x in [[0.0, 0.0, 0.5], [2.0, -1.0, 0.5], [0.3, -0.2, 0.5]] {
            let g: f64 = kernel.groups[0]
                .iter()
                .map(|image| {
                    let y = image.source(xi);
                    image.sign * free_space([x[0] - y[0], x[1] - y[1], x[2] - y[2]], [0.0; 3]).0
                })
                .sum();
            assert!(g.abs() < 1e-16, "G = {g} on the free surface");
        }
        assert_eq!(Kernel::of_fluid(None).groups, vec![vec![Image::DIRECT]]);
    }

    /// The symmetric half adds the mirrors in y = 0 of every term, with their own signs.
    #[test]
    fn the_symmetric_half_adds_the_mirror_images() {
        let kernel = Kernel::of_fluid(Some(0.0)).on_half_symmetric_in_y();
        assert_eq!(kernel.groups.len(), 2);
        let xi = [1.0, 2.0, -3.0];
        let sources: Vec<([f64; 3], f64)> = kernel.groups[1]
            .iter()
            .map(|image| (image.source(xi), image.sign))
            .collect();
        assert_eq!(
            sources,
            vec![([1.0, -2.0, -3.0], 1.0), ([1.0, -2.0, 3.0], -1.0)]
        );
    }
}

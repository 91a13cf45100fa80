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
pub(crate) fn images(free_surface_z: Option<f64>) -> Vec<Image> {
    let mut list = vec![Image::DIRECT];
    if let Some(z) = free_surface_z {
        list.push(Image::free_surface(z));
    }
    list
}

/// The mirror images in the plane y = 0 of `images`, with their signs: for a problem posed on
/// the half y > 0 of a surface symmetric in y, they enter with +1 for the part of the solution
/// symmetric in y and −1 for the antisymmetric part.
pub(crate) fn mirrored(images: &[Image]) -> Vec<Image> {
    images
        .iter()
        .map(|image| Image {
            scale: [image.scale[0], -image.scale[1], image.scale[2]],
            offset: image.offset,
            sign: image.sign,
        })
        .collect()
}

pub(crate) const INV_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;

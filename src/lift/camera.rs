//! The known camera of a figure: its rotation and its projection.
//!
//! Conventions (bench/README.md, "Lifting"): the direction from the pelvis to
//! the camera is d = (cos e · sin a, sin e, cos e · cos a) with Y up; the
//! camera looks along z = −d, its image right is x = normalise(z × Y) and its
//! image down is y = z × x. Lifting works in camera coordinates (x right,
//! y down, z forward).

use nalgebra::{Matrix3, Vector2, Vector3};

/// How camera coordinates become image points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Image point = `scale` · (x, y); depth is lost.
    Orthographic {
        /// Image units per metre.
        scale: f64,
    },
    /// Image point = `focal` · (x / z, y / z), the camera at the origin.
    Pinhole {
        /// Focal length in image units (1 for normalised image points).
        focal: f64,
        /// Depth (camera z) of the pelvis, metres: the storyboard's stage
        /// positions give it.
        pelvis_depth: f64,
    },
}

/// A camera with known rotation and projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftCamera {
    /// World-to-camera rotation; its rows are the camera's x, y, z axes in
    /// world coordinates.
    pub rotation: Matrix3<f64>,
    /// The projection.
    pub projection: Projection,
}

impl LiftCamera {
    /// A camera at azimuth `a` and elevation `e` (radians) around the
    /// pelvis, looking at it (bench conventions).
    pub fn orbit(azimuth: f64, elevation: f64, projection: Projection) -> LiftCamera {
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        let d = Vector3::new(ce * sa, se, ce * ca);
        let z = -d;
        let x = z.cross(&Vector3::y()).normalize();
        let y = z.cross(&x);
        LiftCamera {
            rotation: Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()]),
            projection,
        }
    }

    /// World up (+Y) in camera coordinates.
    pub fn up(&self) -> Vector3<f64> {
        self.rotation.column(1).into_owned()
    }

    /// The image point of camera-frame point `p`.
    pub fn project(&self, p: &Vector3<f64>) -> Vector2<f64> {
        match self.projection {
            Projection::Orthographic { scale } => Vector2::new(p.x, p.y) * scale,
            Projection::Pinhole { focal, .. } => Vector2::new(p.x / p.z, p.y / p.z) * focal,
        }
    }

    /// Derivative of [`LiftCamera::project`] at `p` (2 × 3, row-major).
    pub fn project_jacobian(&self, p: &Vector3<f64>) -> [[f64; 3]; 2] {
        match self.projection {
            Projection::Orthographic { scale } => [[scale, 0.0, 0.0], [0.0, scale, 0.0]],
            Projection::Pinhole { focal, .. } => {
                let iz = 1.0 / p.z;
                [
                    [focal * iz, 0.0, -focal * p.x * iz * iz],
                    [0.0, focal * iz, -focal * p.y * iz * iz],
                ]
            }
        }
    }

    /// Metres at the pelvis per image unit: turns image residuals into
    /// lengths comparable across cameras.
    pub fn metres_per_unit(&self) -> f64 {
        match self.projection {
            Projection::Orthographic { scale } => 1.0 / scale,
            Projection::Pinhole {
                focal,
                pelvis_depth,
            } => pelvis_depth / focal,
        }
    }

    /// The camera-frame point seen at image point `uv` at depth `z`
    /// (orthographic: `z` is the depth itself, relative to any plane).
    pub fn unproject(&self, uv: &Vector2<f64>, z: f64) -> Vector3<f64> {
        match self.projection {
            Projection::Orthographic { scale } => Vector3::new(uv.x / scale, uv.y / scale, z),
            Projection::Pinhole { focal, .. } => {
                Vector3::new(uv.x / focal * z, uv.y / focal * z, z)
            }
        }
    }

    /// The pelvis depth: the pinhole's known depth, 0 for orthography.
    pub fn pelvis_depth(&self) -> f64 {
        match self.projection {
            Projection::Orthographic { .. } => 0.0,
            Projection::Pinhole { pelvis_depth, .. } => pelvis_depth,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_camera_sees_left_on_the_right() {
        let c = LiftCamera::orbit(0.0, 0.0, Projection::Orthographic { scale: 1.0 });
        let p = c.rotation * Vector3::new(1.0, 2.0, 0.0);
        assert!((c.project(&p) - Vector2::new(1.0, -2.0)).norm() < 1e-12);
        assert!((c.rotation.determinant() - 1.0).abs() < 1e-12);
        assert!((c.up() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn pinhole_round_trip() {
        let c = LiftCamera::orbit(
            0.3,
            0.2,
            Projection::Pinhole {
                focal: 1.0,
                pelvis_depth: 4.0,
            },
        );
        let p = Vector3::new(0.2, -0.4, 3.7);
        let uv = c.project(&p);
        assert!((c.unproject(&uv, p.z) - p).norm() < 1e-12);
    }
}

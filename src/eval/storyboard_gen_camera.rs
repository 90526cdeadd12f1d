//! The benchmark's panel cameras (`bench/storyboard-dev/README.md`,
//! "Camera"): placement from an azimuth and an elevation, framing for a
//! 290 px standing figure, the push-back when a joint comes too near, and
//! the projection to panel pixels.
//!
//! Where the README is silent: the push-back distance is the smallest one on
//! a 1 cm grid above 5 m that keeps every joint of every frame (fixed camera)
//! at least 2 m (pinhole) or 1 m (orthographic) deep, which is what the
//! shipped `distance_m` values (5.05, 5.2, 5.49, …) and their
//! `min_joint_depth_m` (2.003–2.008, 1.003) show; the tracking camera is
//! never pushed back. The camera is rounded as it is written (eye and target
//! to 4 decimals, `vfov_deg` and `ortho_height_m` to 4, the film back to 3,
//! from the rounded `vfov_deg`)
//! before anything is projected through it, so the JSON fields alone
//! reproduce every exact point to the written 3 decimals, as in the shipped
//! files.

use super::storyboard_gen_json::round;

/// Panel width and height, pixels.
pub const PANEL_PX: [f64; 2] = [480.0, 360.0];

/// The drawn height of a standing figure of the cast height at the target.
pub const FIGURE_PX: f64 = 290.0;

/// The eye's distance from the target before any push-back, metres.
pub const DISTANCE_M: f64 = 5.0;

/// The pinhole lens, mm.
pub const FOCAL_MM: f64 = 35.0;

/// The nearest a joint may come to a pinhole eye, metres.
pub const NEAR_PINHOLE_M: f64 = 2.0;

/// The nearest a joint may come to an orthographic eye, metres.
pub const NEAR_ORTHO_M: f64 = 1.0;

/// The kind of projection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// Parallel projection of a fixed height.
    Orthographic,
    /// Perspective projection through a pinhole.
    Pinhole,
}

impl Projection {
    /// The name written in the case files.
    pub fn name(self) -> &'static str {
        match self {
            Projection::Orthographic => "orthographic",
            Projection::Pinhole => "pinhole",
        }
    }

    fn near(self) -> f64 {
        match self {
            Projection::Orthographic => NEAR_ORTHO_M,
            Projection::Pinhole => NEAR_PINHOLE_M,
        }
    }
}

/// A panel camera, rounded as written.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelCamera {
    /// The kind of projection.
    pub projection: Projection,
    /// The eye, metres.
    pub eye: [f64; 3],
    /// The point looked at, metres.
    pub target: [f64; 3],
    /// Height seen by the orthographic camera, metres.
    pub ortho_height_m: Option<f64>,
    /// Vertical field of view of the pinhole camera, degrees.
    pub vfov_deg: Option<f64>,
    /// The pinhole's film back (width, height), mm, for a 35 mm lens.
    pub film_back_mm: Option<[f64; 2]>,
    /// Rows x (panel right), y (panel down), f (forward) of the rotation.
    axes: [[f64; 3]; 3],
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalise(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    a.map(|v| v / n)
}

/// The unit direction target → eye for azimuth `a_deg` from `facing_deg`
/// and elevation `e_deg`: (cos e sin A, sin e, cos e cos A), A = facing + a.
pub fn eye_direction(facing_deg: f64, a_deg: f64, e_deg: f64) -> [f64; 3] {
    let (big_a, e) = ((facing_deg + a_deg).to_radians(), e_deg.to_radians());
    [e.cos() * big_a.sin(), e.sin(), e.cos() * big_a.cos()]
}

impl PanelCamera {
    /// The camera at `target + distance · dir`, framed for a standing figure
    /// of `height_m`, rounded as written.
    pub fn new(
        projection: Projection,
        target: [f64; 3],
        dir: [f64; 3],
        distance: f64,
        height_m: f64,
    ) -> PanelCamera {
        let eye = [0, 1, 2].map(|c| round(target[c] + distance * dir[c], 4));
        let target = target.map(|v| round(v, 4));
        let f = normalise(sub(target, eye));
        let x = normalise(cross(f, [0.0, 1.0, 0.0]));
        let y = cross(f, x);
        let (mut ortho_height_m, mut vfov_deg, mut film_back_mm) = (None, None, None);
        match projection {
            Projection::Orthographic => {
                ortho_height_m = Some(round(height_m * PANEL_PX[1] / FIGURE_PX, 4));
            }
            Projection::Pinhole => {
                let half = (PANEL_PX[1] / 2.0) * height_m / (FIGURE_PX * distance);
                let vfov = round(2.0 * half.atan().to_degrees(), 4);
                vfov_deg = Some(vfov);
                // From the written vfov, so that the two fields agree.
                let film_h = 2.0 * FOCAL_MM * (vfov.to_radians() / 2.0).tan();
                film_back_mm = Some([
                    round(film_h * PANEL_PX[0] / PANEL_PX[1], 3),
                    round(film_h, 3),
                ]);
            }
        }
        PanelCamera {
            projection,
            eye,
            target,
            ortho_height_m,
            vfov_deg,
            film_back_mm,
            axes: [x, y, f],
        }
    }

    /// Camera coordinates of a world point: R (X − eye).
    pub fn camera_coords(&self, p: [f64; 3]) -> [f64; 3] {
        let d = sub(p, self.eye);
        self.axes.map(|row| dot(row, d))
    }

    /// The depth of a world point along the camera's axis, metres.
    pub fn depth(&self, p: [f64; 3]) -> f64 {
        self.camera_coords(p)[2]
    }

    /// A world point in panel pixels (x right, y down, origin top-left).
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let c = self.camera_coords(p);
        let centre = [PANEL_PX[0] / 2.0, PANEL_PX[1] / 2.0];
        match (self.vfov_deg, self.ortho_height_m) {
            (Some(vfov), _) => {
                let s = centre[1] / (vfov.to_radians() / 2.0).tan();
                [centre[0] + s * c[0] / c[2], centre[1] + s * c[1] / c[2]]
            }
            (None, Some(h)) => {
                let s = PANEL_PX[1] / h;
                [centre[0] + s * c[0], centre[1] + s * c[1]]
            }
            (None, None) => centre,
        }
    }
}

/// A fixed camera and how it was placed.
#[derive(Debug, Clone)]
pub struct FixedCamera {
    /// The camera.
    pub camera: PanelCamera,
    /// The eye's distance from the target, metres (2 decimals).
    pub distance_m: f64,
    /// Whether it was moved back from [`DISTANCE_M`].
    pub pushed_back: bool,
    /// The nearest any joint of any frame comes, along the axis, metres.
    pub min_joint_depth_m: f64,
}

/// The fixed camera aimed at `target` from `dir`, pushed back until every
/// point of `points` lies at least the projection's near distance deep.
pub fn fixed_camera(
    projection: Projection,
    target: [f64; 3],
    dir: [f64; 3],
    height_m: f64,
    points: &[[f64; 3]],
) -> FixedCamera {
    let min_depth = |cam: &PanelCamera| {
        points
            .iter()
            .map(|&p| cam.depth(p))
            .fold(f64::INFINITY, f64::min)
    };
    let mut distance = DISTANCE_M;
    let mut camera = PanelCamera::new(projection, target, dir, distance, height_m);
    let mut depth = min_depth(&camera);
    let near = projection.near();
    if depth < near {
        // Moving the eye back along its axis deepens every point equally.
        let steps = ((near - depth) * 100.0).ceil().max(1.0);
        distance = round(DISTANCE_M + steps / 100.0, 2);
        loop {
            camera = PanelCamera::new(projection, target, dir, distance, height_m);
            depth = min_depth(&camera);
            if depth >= near || distance > 1000.0 {
                break;
            }
            distance = round(distance + 0.01, 2);
        }
    }
    FixedCamera {
        camera,
        distance_m: distance,
        pushed_back: distance > DISTANCE_M,
        min_joint_depth_m: depth,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_lands_on_the_centre_and_the_height_is_290_px() {
        for projection in [Projection::Orthographic, Projection::Pinhole] {
            let dir = eye_direction(0.0, 0.0, 0.0);
            let cam = PanelCamera::new(projection, [0.0, 1.0, 0.0], dir, 5.0, 1.5);
            let c = cam.project([0.0, 1.0, 0.0]);
            assert!((c[0] - 240.0).abs() < 1e-9 && (c[1] - 180.0).abs() < 1e-9);
            let top = cam.project([0.0, 1.75, 0.0]);
            let bottom = cam.project([0.0, 0.25, 0.0]);
            assert!(
                ((bottom[1] - top[1]) - 290.0).abs() < 0.1,
                "{top:?} {bottom:?}"
            );
            // a = 0 is in front of an actor facing +Z: the eye is on +Z.
            assert!(cam.eye[2] > 4.9);
        }
    }

    #[test]
    fn a_near_joint_pushes_the_eye_back_on_a_centimetre_grid() {
        let dir = eye_direction(0.0, 0.0, 0.0);
        let points = [[0.0, 1.0, 3.5], [0.0, 1.0, 0.0]];
        let fixed = fixed_camera(Projection::Pinhole, [0.0, 1.0, 0.0], dir, 1.5, &points);
        assert!(fixed.pushed_back);
        assert!(
            (fixed.distance_m - 5.5).abs() < 1e-9,
            "{}",
            fixed.distance_m
        );
        assert!(fixed.min_joint_depth_m >= 2.0);
    }
}

//! Lifting projections of known poses of the stdlib humanoid, under known
//! orthographic and pinhole cameras, comes back within a few centimetres.

use ekonte::lift::pose::PoseState;
use ekonte::lift::{
    lift, LiftCamera, LiftInput, LiftOptions, LiftSkeleton, PosePrior, PriorOptions, Projection,
};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

/// World positions of the humanoid with local rotations given as Euler
/// angles (X, Y, Z, radians) for some joints, the pelvis turned by `heading`.
fn pose(skeleton: &LiftSkeleton, angles: &[(&str, [f64; 3])], heading: f64) -> Vec<Vector3<f64>> {
    let mut global: Vec<UnitQuaternion<f64>> = Vec::new();
    for j in 0..skeleton.len() {
        let [x, y, z] = angles
            .iter()
            .find(|(n, _)| *n == skeleton.names[j])
            .map_or([0.0; 3], |(_, a)| *a);
        let local = UnitQuaternion::from_euler_angles(0.0, 0.0, z)
            * UnitQuaternion::from_euler_angles(0.0, y, 0.0)
            * UnitQuaternion::from_euler_angles(x, 0.0, 0.0);
        let g = match skeleton.parents[j] {
            None => UnitQuaternion::from_euler_angles(0.0, heading, 0.0) * local,
            Some(p) => global[p] * local,
        };
        global.push(g);
    }
    PoseState {
        root: Vector3::new(0.0, 0.95, 0.0),
        global,
    }
    .positions(skeleton)
}

/// A relaxed stance: arms down and bent, one knee bent, a little lean.
fn stance(t: f64) -> Vec<(&'static str, [f64; 3])> {
    vec![
        ("spine", [0.1 + 0.1 * t, 0.0, 0.0]),
        ("upper_arm.l", [0.2 * t, -0.3, -1.2]),
        ("forearm.l", [0.0, -0.8 - 0.3 * t, 0.0]),
        ("upper_arm.r", [-0.2 * t, 0.4, 1.1]),
        ("forearm.r", [0.0, 0.6, 0.0]),
        ("thigh.l", [-0.5 - 0.4 * t, 0.0, 0.05]),
        ("shin.l", [0.7 + 0.3 * t, 0.0, 0.0]),
        ("thigh.r", [0.2 * t, 0.0, -0.05]),
        ("shin.r", [0.2, 0.0, 0.0]),
    ]
}

fn prior(skeleton: &LiftSkeleton) -> PosePrior {
    let poses: Vec<Vec<Vector3<f64>>> = (0..40)
        .map(|i| pose(skeleton, &stance(i as f64 / 20.0 - 1.0), 0.3 * i as f64))
        .collect();
    PosePrior::fit(skeleton, &poses, &PriorOptions::default())
}

/// Camera-frame truth and its image under `camera`.
fn view(
    world: &[Vector3<f64>],
    camera: &LiftCamera,
) -> (Vec<Vector3<f64>>, Vec<Option<Vector2<f64>>>) {
    let truth: Vec<Vector3<f64>> = world
        .iter()
        .map(|x| camera.rotation * (x - world[0]) + Vector3::z() * camera.pelvis_depth())
        .collect();
    let points = truth.iter().map(|p| Some(camera.project(p))).collect();
    (truth, points)
}

fn mpjpe(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
    let shift = b[0] - a[0];
    a.iter()
        .zip(b)
        .map(|(p, t)| (p + shift - t).norm())
        .sum::<f64>()
        / a.len() as f64
}

fn cameras() -> Vec<LiftCamera> {
    let mut out = Vec::new();
    for (i, a) in [0.4f64, 1.9, 3.3, 5.0].iter().enumerate() {
        let e = [0.05, 0.3, -0.1, 0.2][i];
        out.push(LiftCamera::orbit(
            *a,
            e,
            Projection::Orthographic { scale: 1.0 },
        ));
        out.push(LiftCamera::orbit(
            *a,
            e,
            Projection::Pinhole {
                focal: 1.0,
                pelvis_depth: 4.0,
            },
        ));
    }
    out
}

#[test]
fn known_poses_come_back_within_a_few_centimetres() {
    let skeleton = LiftSkeleton::from_skeleton(ekonte::stdlib::humanoid(), 1.75);
    let prior = prior(&skeleton);
    let world = pose(&skeleton, &stance(0.25), 0.7);
    for camera in cameras() {
        let (truth, points) = view(&world, &camera);
        let input = LiftInput {
            skeleton: &skeleton,
            camera: &camera,
            points: &points,
            marked: &[],
            prior: Some(&prior),
            neighbours: &[],
            facing: None,
        };
        let out = lift(&input, &LiftOptions::default());
        let err = mpjpe(&out.positions, &truth);
        assert!(err < 0.03, "{:?}: MPJPE {err} m", camera.projection);
        assert!(
            out.clamped.is_empty(),
            "clamped {:?} under {:?}",
            out.clamped,
            camera.projection
        );
        assert!(out.confidence > 0.0 && out.confidence <= 1.0);
        // Bone lengths are fixed by construction.
        for (l, j) in skeleton.lengths().iter().zip(0..) {
            if let Some(p) = skeleton.parents[j] {
                assert!(((out.positions[j] - out.positions[p]).norm() - l).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn without_a_prior_the_reprojection_is_still_exact() {
    let skeleton = LiftSkeleton::from_skeleton(ekonte::stdlib::humanoid(), 1.6);
    let world = pose(&skeleton, &stance(-0.5), -1.2);
    let camera = LiftCamera::orbit(
        2.2,
        0.15,
        Projection::Pinhole {
            focal: 1.0,
            pelvis_depth: 4.0,
        },
    );
    let (_, points) = view(&world, &camera);
    let input = LiftInput {
        skeleton: &skeleton,
        camera: &camera,
        points: &points,
        marked: &[],
        prior: None,
        neighbours: &[],
        facing: None,
    };
    let out = lift(&input, &LiftOptions::default());
    for (p, o) in out.positions.iter().zip(&points) {
        assert!(
            (camera.project(p) - o.unwrap()).norm() < 2e-3,
            "{p} vs {o:?}"
        );
    }
}

#[test]
fn bones_drawn_too_long_are_reported() {
    let skeleton = LiftSkeleton::from_skeleton(ekonte::stdlib::humanoid(), 1.75);
    let world = pose(&skeleton, &stance(0.0), 0.0);
    let camera = LiftCamera::orbit(0.0, 0.0, Projection::Orthographic { scale: 1.0 });
    let (_, mut points) = view(&world, &camera);
    let hand = skeleton.names.iter().position(|n| n == "hand.l").unwrap();
    let elbow = skeleton.parents[hand].unwrap();
    let (h, e) = (points[hand].unwrap(), points[elbow].unwrap());
    points[hand] = Some(e + (h - e) * 2.0);
    let input = LiftInput {
        skeleton: &skeleton,
        camera: &camera,
        points: &points,
        marked: &[],
        prior: None,
        neighbours: &[],
        facing: None,
    };
    let out = lift(&input, &LiftOptions::default());
    assert!(out.clamped.contains(&hand), "{:?}", out.clamped);
}

#[test]
fn neighbouring_keys_pull_an_ambiguous_limb_their_way() {
    // Seen from the side, the left forearm's depth sign is ambiguous; the
    // neighbouring keys say which way it goes.
    let skeleton = LiftSkeleton::from_skeleton(ekonte::stdlib::humanoid(), 1.75);
    let world = pose(&skeleton, &stance(0.5), 0.0);
    let camera = LiftCamera::orbit(0.0, 0.0, Projection::Orthographic { scale: 1.0 });
    let (truth, points) = view(&world, &camera);
    let input = LiftInput {
        skeleton: &skeleton,
        camera: &camera,
        points: &points,
        marked: &[],
        prior: None,
        neighbours: std::slice::from_ref(&world),
        facing: None,
    };
    let out = lift(&input, &LiftOptions::default());
    assert!(mpjpe(&out.positions, &truth) < 0.01);
}

#[test]
fn approximate_lengths_are_fitted_to_the_drawing() {
    // The character's proportions differ from the humanoid's the lifter is
    // given: shorter collar bones, a longer lower spine, a shorter chest.
    let given = LiftSkeleton::from_skeleton(ekonte::stdlib::humanoid(), 1.75);
    let mut lengths = given.lengths();
    for (name, factor) in [
        ("upper_arm.l", 0.4),
        ("upper_arm.r", 0.4),
        ("spine", 1.6),
        ("chest", 0.7),
    ] {
        let j = given.names.iter().position(|n| n == name).unwrap();
        lengths[j] *= factor;
    }
    let actual = given.with_lengths(&lengths);
    let prior = prior(&actual);
    let world = pose(&actual, &stance(0.25), 0.7);
    let (mut fixed, mut fitted) = (0.0, 0.0);
    for camera in cameras() {
        let (truth, points) = view(&world, &camera);
        let input = LiftInput {
            skeleton: &given,
            camera: &camera,
            points: &points,
            marked: &[],
            prior: Some(&prior),
            neighbours: &[],
            facing: None,
        };
        fixed += mpjpe(&lift(&input, &LiftOptions::default()).positions, &truth);
        let out = lift(&input, &LiftOptions::default().with_approximate_lengths());
        fitted += mpjpe(&out.positions, &truth);
        let arm = given.names.iter().position(|n| n == "upper_arm.l").unwrap();
        let twin = given.names.iter().position(|n| n == "upper_arm.r").unwrap();
        assert!((out.lengths[arm] - out.lengths[twin]).abs() < 1e-9);
    }
    let n = cameras().len() as f64;
    assert!(
        fitted < 0.8 * fixed && fitted / n < 0.05,
        "fitted {} m, fixed {} m",
        fitted / n,
        fixed / n
    );
}

//! BVH output read back through the mocap stage's reader: same frames, same
//! frame time, and joint world positions equal to the synthesised ones.

mod emit_common;

use ekonte::emit::bvh_path;
use ekonte::mocap::parse_bvh;
use ekonte::source::FileId;
use emit_common::{board, build, examples, scratch, stem};

#[test]
fn bvh_round_trips_through_the_mocap_reader() {
    let dir = scratch("emit_bvh");
    for file in examples() {
        let board = board(&file);
        let anim = ekonte::pipeline::animate(&board).unwrap();
        let out = dir.join(format!("{}.bvh", stem(&file)));
        build(
            &file,
            &[
                "-o",
                dir.join("x.glb").to_str().unwrap(),
                "--bvh",
                out.to_str().unwrap(),
            ],
        );
        let several = board.cast.len() > 1;
        for track in &anim.tracks {
            let character = &board.cast[track.character];
            let path = bvh_path(&out, &character.name, several);
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let clip = parse_bvh(&text, FileId(0)).unwrap();
            assert_eq!(clip.frames() as u64, board.frames);
            assert!((clip.frame_time - 1.0 / f64::from(board.fps)).abs() < 1e-9);
            let frames = clip.frames();
            for k in [0, frames / 4, frames / 2, frames - 1] {
                let pose = clip.global_pose(k);
                let want = track.world_positions(&character.skeleton, character.height, k);
                let mut compared = 0;
                for (j, joint) in character.skeleton.joints.iter().enumerate() {
                    let Some(ci) = clip.skeleton.joint(&joint.name) else {
                        continue;
                    };
                    let d = (pose.positions[ci] - nalgebra::Vector3::from(want[j])).norm();
                    assert!(
                        d < 1e-5,
                        "{} {} frame {k}: off by {d}",
                        path.display(),
                        joint.name
                    );
                    compared += 1;
                }
                // Every joint with children is a BVH joint; the rest are End Sites.
                assert_eq!(compared, clip.skeleton.joints.len());
                let ends: usize = clip.skeleton.joints.iter().map(|j| j.end_sites.len()).sum();
                assert_eq!(compared + ends, character.skeleton.joints.len());
            }
        }
    }
}

//! The standard library: skeletons, camera presets, poses and styles, written
//! in the storyboard language in `stdlib/` and compiled into the binary. Every
//! compilation reads them first, with the same parser and checker as the
//! user's files.

pub use crate::prelude::{display_path, FILES};
use crate::skeleton::Skeleton;
use std::sync::OnceLock;

/// The default motion library, `stdlib/motions/*.bvh` (synthetic clips made
/// by [`crate::motions`]): file name and text, in file-name order.
pub const MOTIONS: [(&str, &str); 22] = [
    (
        "ekonte_arabesque_classical_001.bvh",
        include_str!("../stdlib/motions/ekonte_arabesque_classical_001.bvh"),
    ),
    (
        "ekonte_bow_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_bow_normal_001.bvh"),
    ),
    (
        "ekonte_conduct_four-four_001.bvh",
        include_str!("../stdlib/motions/ekonte_conduct_four-four_001.bvh"),
    ),
    (
        "ekonte_conduct_three-four_001.bvh",
        include_str!("../stdlib/motions/ekonte_conduct_three-four_001.bvh"),
    ),
    (
        "ekonte_conduct_two-four_001.bvh",
        include_str!("../stdlib/motions/ekonte_conduct_two-four_001.bvh"),
    ),
    (
        "ekonte_idle_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_idle_normal_001.bvh"),
    ),
    (
        "ekonte_jump_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_jump_normal_001.bvh"),
    ),
    (
        "ekonte_pirouette_classical_001.bvh",
        include_str!("../stdlib/motions/ekonte_pirouette_classical_001.bvh"),
    ),
    (
        "ekonte_plie_classical_001.bvh",
        include_str!("../stdlib/motions/ekonte_plie_classical_001.bvh"),
    ),
    (
        "ekonte_reach_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_reach_normal_001.bvh"),
    ),
    (
        "ekonte_releve_classical_001.bvh",
        include_str!("../stdlib/motions/ekonte_releve_classical_001.bvh"),
    ),
    (
        "ekonte_run_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_run_normal_001.bvh"),
    ),
    (
        "ekonte_sit_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_sit_normal_001.bvh"),
    ),
    (
        "ekonte_stand_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_stand_normal_001.bvh"),
    ),
    (
        "ekonte_turn_around_001.bvh",
        include_str!("../stdlib/motions/ekonte_turn_around_001.bvh"),
    ),
    (
        "ekonte_turn_left_001.bvh",
        include_str!("../stdlib/motions/ekonte_turn_left_001.bvh"),
    ),
    (
        "ekonte_turn_right_001.bvh",
        include_str!("../stdlib/motions/ekonte_turn_right_001.bvh"),
    ),
    (
        "ekonte_walk_energetic_001.bvh",
        include_str!("../stdlib/motions/ekonte_walk_energetic_001.bvh"),
    ),
    (
        "ekonte_walk_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_walk_normal_001.bvh"),
    ),
    (
        "ekonte_walk_proud_001.bvh",
        include_str!("../stdlib/motions/ekonte_walk_proud_001.bvh"),
    ),
    (
        "ekonte_walk_tired_001.bvh",
        include_str!("../stdlib/motions/ekonte_walk_tired_001.bvh"),
    ),
    (
        "ekonte_wave_normal_001.bvh",
        include_str!("../stdlib/motions/ekonte_wave_normal_001.bvh"),
    ),
];

/// The stdlib `humanoid` skeleton (offsets in units of height).
pub fn humanoid() -> &'static Skeleton {
    static HUMANOID: OnceLock<Skeleton> = OnceLock::new();
    HUMANOID.get_or_init(|| {
        crate::check::stdlib_skeleton("humanoid")
            .expect("the stdlib humanoid checks clean (tested)")
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_motions_are_exactly_the_files_of_stdlib_motions() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/motions");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .expect("stdlib/motions exists")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".bvh"))
            .collect();
        on_disk.sort();
        let embedded: Vec<String> = super::MOTIONS.iter().map(|(n, _)| n.to_string()).collect();
        assert_eq!(
            embedded, on_disk,
            "add or remove the file in stdlib::MOTIONS"
        );
        for (name, text) in super::MOTIONS {
            assert_eq!(std::fs::read_to_string(dir.join(name)).unwrap(), text);
        }
    }
}

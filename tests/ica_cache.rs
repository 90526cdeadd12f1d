//! The feature-space cache: bit-exact round trip, misses on any change.

#[path = "ica_common/mod.rs"]
mod common;

use ekonte::ica::cache::Lookup;
use ekonte::ica::{Cache, CacheKey, ComponentRule, FeatureSpace, IcaSettings};
use std::path::PathBuf;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ekonte-ica-cache-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn data() -> ndarray::Array2<f64> {
    common::gaussian(2000, 7, 41)
        .mapv(|v| v.powi(3))
        .dot(&common::gaussian(7, 7, 42))
        + 0.5
}

#[test]
fn round_trip_is_bit_exact() {
    let dir = temp_dir("rt");
    let cache = Cache::new(&dir);
    let data = data();
    let settings = IcaSettings::default();
    let space = FeatureSpace::fit(data.view(), &settings).unwrap().value;
    let key = CacheKey::new(data.view(), &settings);
    assert_eq!(cache.load(&key).unwrap(), None);
    cache.store(&key, &space).unwrap();
    let back = cache.load(&key).unwrap().expect("stored");
    for (fitted, loaded) in [
        (space.mixing(), back.mixing()),
        (space.unmixing(), back.unmixing()),
    ] {
        assert_eq!(
            fitted.strides(),
            loaded.strides(),
            "same memory layout, same arithmetic"
        );
    }
    let json = |s: &FeatureSpace| serde_json::to_string(s).unwrap();
    assert_eq!(json(&back), json(&space));
    let y1 = space.project_all(data.view());
    let y2 = back.project_all(data.view());
    assert!(y1
        .iter()
        .zip(y2.iter())
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(space
        .mixing()
        .iter()
        .zip(back.mixing().iter())
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        leftovers.len(),
        1,
        "only the entry, no temporary files: {leftovers:?}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn changed_settings_or_input_miss() {
    let dir = temp_dir("miss");
    let cache = Cache::new(&dir);
    let data = data();
    let settings = IcaSettings::default();
    let first = cache.fit(data.view(), &settings).unwrap();
    assert_eq!(first.value.1, Lookup::Miss);
    let again = cache.fit(data.view(), &settings).unwrap();
    assert_eq!(again.value.1, Lookup::Hit);
    assert_eq!(again.value.0, first.value.0);
    let other_settings = IcaSettings {
        components: ComponentRule::Variance(0.95),
        ..settings
    };
    assert_eq!(
        cache.fit(data.view(), &other_settings).unwrap().value.1,
        Lookup::Miss
    );
    let mut other_data = data.clone();
    other_data[[5, 3]] += 1e-9;
    assert_eq!(
        cache.fit(other_data.view(), &settings).unwrap().value.1,
        Lookup::Miss
    );
    assert_eq!(
        cache.fit(data.view(), &settings).unwrap().value.1,
        Lookup::Hit
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_forged_entry_with_mismatched_shapes_is_refused() {
    let dir = temp_dir("forged");
    let cache = Cache::new(&dir);
    let data = data();
    let settings = IcaSettings::default();
    let key = CacheKey::new(data.view(), &settings);
    let space = FeatureSpace::fit(data.view(), &settings).unwrap().value;
    cache.store(&key, &space).unwrap();
    let path = dir.join(format!("{}.json", key.0));
    let mut entry: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    entry["space"]["mean"] = serde_json::json!({"v": 1, "dim": [2], "data": [0.0, 1.0]});
    std::fs::write(&path, entry.to_string()).unwrap();
    assert_eq!(cache.load(&key).unwrap_err().code, "W0620");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_corrupt_entry_is_a_warning_and_refitted() {
    let dir = temp_dir("corrupt");
    let cache = Cache::new(&dir);
    let data = data();
    let settings = IcaSettings::default();
    let key = CacheKey::new(data.view(), &settings);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("{}.json", key.0)), b"{ not json").unwrap();
    let fitted = cache.fit(data.view(), &settings).unwrap();
    assert_eq!(fitted.value.1, Lookup::Miss);
    assert_eq!(fitted.warnings[0].code, "W0620");
    assert_eq!(
        cache.fit(data.view(), &settings).unwrap().value.1,
        Lookup::Hit,
        "the refit replaced the bad entry"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// Issue 15, defect 12: an entry that is `/dev/zero` grew to 4.3 GB, a FIFO
/// blocked. Both are now a warning and a refit, at once.
#[cfg(unix)]
#[test]
fn an_entry_that_is_not_a_regular_file_is_a_miss_without_reading_it() {
    let dir = temp_dir("special");
    let cache = Cache::new(&dir);
    let data = data();
    let settings = IcaSettings::default();
    let key = CacheKey::new(data.view(), &settings);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{}.json", key.0));
    for make in ["zero", "fifo"] {
        let _ = std::fs::remove_file(&path);
        match make {
            "zero" => std::os::unix::fs::symlink("/dev/zero", &path).unwrap(),
            _ => assert!(std::process::Command::new("mkfifo")
                .arg(&path)
                .status()
                .unwrap()
                .success()),
        }
        let start = std::time::Instant::now();
        let err = cache.load(&key).unwrap_err();
        assert_eq!(err.code, "W0620", "{make}");
        assert!(
            start.elapsed().as_secs() < 5,
            "{make} took {:?}",
            start.elapsed()
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// Issue 15, defect 12: a cached value of 1e308 silently changed the output.
/// Any single forged value is now noticed, and the space refitted.
#[test]
fn a_forged_value_is_a_warning_and_refitted() {
    let dir = temp_dir("value");
    let cache = Cache::new(&dir);
    let data = data();
    let settings = IcaSettings::default();
    let key = CacheKey::new(data.view(), &settings);
    let space = FeatureSpace::fit(data.view(), &settings).unwrap().value;
    assert!(space.fits(data.view()), "a fitted space fits its data");
    let path = dir.join(format!("{}.json", key.0));
    for field in [
        "mean",
        "eigenvalues",
        "basis",
        "whitening",
        "unmixing",
        "mixing",
        "separating",
    ] {
        for value in [1e308, -1e-3] {
            cache.store(&key, &space).unwrap();
            let mut entry: serde_json::Value =
                serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
            let old = entry["space"][field]["data"][1].as_f64().unwrap();
            entry["space"][field]["data"][1] = serde_json::json!(old + value);
            std::fs::write(&path, entry.to_string()).unwrap();
            let fitted = cache.fit(data.view(), &settings).unwrap();
            assert_eq!(fitted.value.1, Lookup::Miss, "{field} + {value}");
            assert_eq!(fitted.warnings[0].code, "W0620", "{field} + {value}");
            assert_eq!(
                fitted.value.0.project_all(data.view()),
                space.project_all(data.view()),
                "{field} + {value}: the output is the fitted one"
            );
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

//! Style edits of component curves (paper section 3.4): identity edits
//! change nothing, Hermite edits pass through their points, learned styles
//! recover known changes.

use ekonte::board::{HermitePoint, StyleEdit};
use ekonte::ica::{FeatureSpace, IcaSettings};
use ekonte::synth::hermite::HermiteCurve;
use ekonte::synth::style::{
    apply_style, dominant_frequency, edit_curve, learn_style, render_style,
};
use ndarray::Array2;

/// A T×5 posture matrix mixing three cyclic sources (deterministic).
fn postures(t: usize, freq: f64, amp: f64) -> Array2<f64> {
    Array2::from_shape_fn((t, 5), |(i, c)| {
        let x = i as f64 * freq * std::f64::consts::TAU;
        let s = [
            amp * x.sin(),
            (2.0 * x).cos().powi(3),
            (0.37 * i as f64).sin().signum() * 0.5,
        ];
        let mix = [
            [1.0, 0.2, 0.1],
            [0.3, 1.0, -0.2],
            [0.1, -0.4, 1.0],
            [0.5, 0.5, 0.5],
            [-0.2, 0.1, 0.3],
        ];
        (0..3).map(|k| mix[c][k] * s[k]).sum::<f64>() + 0.01 * c as f64
    })
}

fn space() -> FeatureSpace {
    let data = postures(600, 1.0 / 40.0, 1.0);
    let settings = IcaSettings {
        components: ekonte::ica::ComponentRule::Fixed(3),
        ..IcaSettings::default()
    };
    FeatureSpace::fit(data.view(), &settings)
        .expect("fit")
        .value
}

#[test]
fn identity_edits_change_nothing() {
    let space = space();
    let theta = postures(200, 1.0 / 40.0, 1.0);
    let edits = [
        StyleEdit::Gain { ic: 1, gain: 1.0 },
        StyleEdit::Offset { ic: 2, offset: 0.0 },
        StyleEdit::Speed { ic: 3, speed: 1.0 },
    ];
    let out = apply_style(&space, theta.view(), &edits);
    let diff = (&out - &theta).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(diff < 1e-12, "{diff}");
    // An edit of a component the space lacks is ignored.
    let out = apply_style(
        &space,
        theta.view(),
        &[StyleEdit::Gain { ic: 9, gain: 3.0 }],
    );
    assert_eq!(out, theta);
}

#[test]
fn edits_change_the_edited_component_only() {
    let space = space();
    let theta = postures(200, 1.0 / 40.0, 1.0);
    let out = apply_style(
        &space,
        theta.view(),
        &[StyleEdit::Offset { ic: 2, offset: 0.5 }],
    );
    let (y0, y1) = (
        space.project_all(theta.view()),
        space.project_all(out.view()),
    );
    for i in 0..200 {
        assert!((y1[[i, 1]] - y0[[i, 1]] - 0.5).abs() < 1e-9);
        assert!((y1[[i, 0]] - y0[[i, 0]]).abs() < 1e-9);
    }
}

#[test]
fn hermite_edit_passes_through_its_points() {
    let y: Vec<f64> = (0..101).map(|i| (i as f64 * 0.2).sin()).collect();
    let points = vec![
        HermitePoint {
            phase: 0.0,
            value: 0.0,
            tangent: 0.0,
            weight: 1.0,
        },
        HermitePoint {
            phase: 0.5,
            value: 0.6,
            tangent: 15f64.to_radians(),
            weight: 1.4,
        },
        HermitePoint {
            phase: 1.0,
            value: -0.2,
            tangent: 0.0,
            weight: 1.0,
        },
    ];
    let out = edit_curve(
        &y,
        &StyleEdit::Hermite {
            ic: 1,
            points: points.clone(),
        },
    );
    for p in &points {
        let i = (p.phase * 100.0).round() as usize;
        assert!(
            (out[i] - p.value).abs() < 1e-12,
            "phase {}: {}",
            p.phase,
            out[i]
        );
    }
    // Between the points the curve's own detail survives.
    assert!((out[10] - y[10]).abs() > 1e-6);
}

#[test]
fn hermite_curve_of_equation_16_interpolates_its_samples() {
    let samples: Vec<f64> = (0..50).map(|i| (i as f64 * 0.3).cos()).collect();
    let curve = HermiteCurve::fit(&samples, 5);
    for (k, q) in curve.points.iter().enumerate() {
        assert!((curve.eval(k as f64) - q).abs() < 1e-12);
    }
}

#[test]
fn learned_style_recovers_gain_offset_and_speed() {
    let space = space();
    let normal = space.project_all(postures(400, 1.0 / 40.0, 1.0).view());
    let mut styled = normal.clone();
    // Component 1 scaled and shifted, played 1.25 times as fast.
    let fast = space.project_all(postures(400, 1.25 / 40.0, 1.0).view());
    styled.column_mut(0).assign(&fast.column(0));
    let mean = styled.column(0).mean().unwrap();
    styled
        .column_mut(0)
        .mapv_inplace(|v| mean + 0.7 * (v - mean) + 0.3);
    let edits = learn_style(&[(normal.clone(), styled.clone())], 0.05);
    let find = |f: &dyn Fn(&StyleEdit) -> Option<f64>| edits.iter().find_map(f);
    let gain = find(&|e| match e {
        StyleEdit::Gain { ic: 1, gain } => Some(*gain),
        _ => None,
    });
    let offset = find(&|e| match e {
        StyleEdit::Offset { ic: 1, offset } => Some(*offset),
        _ => None,
    });
    let speed = find(&|e| match e {
        StyleEdit::Speed { ic: 1, speed } => Some(*speed),
        _ => None,
    });
    assert!((gain.expect("gain") - 0.7).abs() < 0.05, "{edits:?}");
    assert!((speed.expect("speed") - 1.25).abs() < 0.06, "{edits:?}");
    assert!(offset.is_some(), "{edits:?}");
    let text = render_style("tired", &edits);
    assert!(text.starts_with("style tired {\n  ic 1 gain 0."), "{text}");
    assert!((dominant_frequency(&normal.column(0).to_vec()) - 1.0 / 40.0).abs() < 0.003);
}

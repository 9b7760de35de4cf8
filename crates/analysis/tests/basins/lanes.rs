use super::*;

#[test]
fn the_lane_capture_pass_is_the_scalar_map_with_attractors_and_escapes() {
    // the escape equation near its cliff: a periodic attractor, escapes at
    // every time, late points; 25 × 25 leaves a short last group of lanes
    let (slice, opts) = (escape_slice(25, 0.3), escape_options());
    let map = lanes_match_scalar(Escape { f: 0.08 }, &slice, &opts);
    let escaped = map
        .labels()
        .iter()
        .filter(|l| **l == BasinLabel::Escaped)
        .count();
    assert!(escaped > 0 && escaped < slice.len(), "{escaped}");
    assert!(!map.attractors.is_empty());
    // the forced two-well Duffing: two periodic attractors
    let duffing = duffing_options();
    let map = lanes_match_scalar(Duffing { gamma: 0.1 }, &square(11, 2.0), &duffing);
    assert!(map.attractors.len() >= 2);
}

#[test]
fn the_lane_capture_pass_where_everything_escapes() {
    let map = lanes_match_scalar(Runaway, &square(10, 1.0), &autonomous());
    assert!(map.attractors.is_empty());
    // and a slice whose corner points start out of bounds (escape at t0)
    let opts = BasinOptions {
        escape: analysis::EscapeBound::new(1.2),
        ..autonomous()
    };
    let map = lanes_match_scalar(Runaway, &square(7, 1.0), &opts);
    assert!(map.points[0] == BasinPoint::Escaped { t: 0.0 });
}

#[test]
fn the_lane_capture_pass_with_feature_matching() {
    let slice = square(9, 1.5);
    for features in [None, Some(FeatureMatching { tolerance: 0.25 })] {
        lanes_match_scalar(
            Duffing { gamma: 0.3 },
            &slice,
            &chaotic_options_short(features),
        );
    }
}

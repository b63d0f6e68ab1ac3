//! The CdS direction x: light straight ahead reads 2.5 (±0.01), light on the right reads below
//! 2.5 (on the left above), light behind or too far is out of view; Table I and II bin as printed.

use snakelab::env::light_snake::{LIGHT_BINS, light_bin, state_index};
use snakelab::physics::Vec2;
use snakelab::sensors::light::{CdsArray, CdsConfig};

/// Six modules on a straight body along +x whose head is at the origin, links 0.1 m apart.
fn straight_body() -> Vec<(Vec2, f32)> {
    (0..6).map(|i| (Vec2::new(-0.05 - 0.1 * i as f32, 0.0), 0.0)).collect()
}

/// The reading with the light at `distance` from `from` (a point on the body's axis) at
/// `bearing_deg` from the heading.
fn read_from(from: f32, bearing_deg: f32, distance: f32) -> Option<f32> {
    let sensor = CdsArray::new(CdsConfig::default(), 6).unwrap();
    let b = bearing_deg.to_radians();
    sensor
        .read(
            straight_body(),
            Vec2::new(from, 0.0) + Vec2::new(libm::cosf(b), libm::sinf(b)) * distance,
        )
        .x
}

/// Seen from the head.
fn read_at(bearing_deg: f32, distance: f32) -> Option<f32> {
    read_from(0.0, bearing_deg, distance)
}

const MIDDLE: f32 = -0.3;
const TAIL_END: f32 = -0.6;

const AHEAD_TOLERANCE: f32 = 0.01;

#[test]
fn light_ahead_reads_two_and_a_half() {
    for d in [0.3, 1.0, 2.5] {
        let x = read_at(0.0, d).expect("in view");
        assert!((x - 2.5).abs() <= AHEAD_TOLERANCE, "ahead at {d} m reads {x}");
    }
}

#[test]
fn light_on_the_right_reads_below_and_on_the_left_above() {
    for b in [-10.0, -45.0, -90.0, -120.0] {
        let x = read_at(b, 1.0).expect("in view");
        assert!(x < 2.5, "bearing {b}° reads {x}");
        let mirrored = read_at(-b, 1.0).expect("in view");
        assert!((x + mirrored - 5.0).abs() < 1e-3, "not mirror-symmetric: {x} vs {mirrored}");
    }
    // Abeam of the body's middle on the right falls in Table I's state 1, the circle preset's
    // rewarded bin.
    assert_eq!(light_bin(read_from(MIDDLE, -90.0, 0.5).unwrap()), 1);
    // x falls as the light moves right.
    let xs: Vec<f32> =
        [0.0, -30.0, -60.0, -90.0, -120.0].iter().map(|&b| read_at(b, 1.0).unwrap()).collect();
    assert!(xs.windows(2).all(|w| w[1] < w[0]), "{xs:?}");
}

#[test]
fn light_behind_or_beyond_range_is_out_of_view() {
    for d in [0.1, 0.3, 1.0, 2.0] {
        assert_eq!(read_from(TAIL_END, 180.0, d), None, "behind the tail at {d} m");
        assert_eq!(read_from(TAIL_END, -160.0, d), None, "behind-right of the tail at {d} m");
    }
    assert_eq!(read_at(0.0, 3.5), None, "ahead beyond the 3 m range");
}

#[test]
fn table_one_and_two_bins_are_the_papers() {
    assert_eq!(LIGHT_BINS, [1.19, 1.45, 2.05, 2.95, 3.55, 3.80]);
    let cases = [
        (0.0, 0),
        (1.19, 0),
        (1.2, 1),
        (1.45, 1),
        (1.46, 2),
        (2.5, 3),
        (2.95, 3),
        (3.0, 4),
        (3.6, 5),
        (3.8, 5),
        (3.81, 6),
        (5.0, 6),
    ];
    for (x, bin) in cases {
        assert_eq!(light_bin(x), bin, "x = {x}");
    }
    assert_eq!(state_index(1, 1), 6);
    assert_eq!(state_index(6, 4), 34);
}

//! The statistics of repeated runs (`snakelab::stats`) against values computed by hand, and the
//! bootstrap interval's coverage of a known mean.

use snakelab::rng::Rng;
use snakelab::stats::{
    correlation_p, interquartile_mean, mean, median, pearson, permutation_p, pooled_difference,
    quantile, sample_sd, stratified_bootstrap,
};

#[test]
fn aggregates_equal_hand_computed_values() {
    assert_eq!(mean(&[1.0, 2.0, 3.0, 4.0]), 2.5);
    assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
    assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
    // NumPy: np.quantile([1, 2, 3, 4], 0.25) = 1.75 (position 0.75 between 1 and 2).
    assert_eq!(quantile(&[4.0, 3.0, 2.0, 1.0], 0.25), 1.75);
    // sd of 2, 4, 4, 4, 5, 5, 7, 9 with n - 1: sqrt(32 / 7).
    let sd = sample_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
    assert!((sd - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
    assert!(mean(&[]).is_nan() && median(&[]).is_nan());
}

#[test]
fn the_interquartile_mean_cuts_a_quarter_from_each_end() {
    // 1..=8: cut 2 each side, mean of 3, 4, 5, 6.
    let one_to_eight: Vec<f64> = (1..=8).map(f64::from).collect();
    assert_eq!(interquartile_mean(&one_to_eight), 4.5);
    // n = 5: scipy's trim_mean(x, 0.25) cuts int(1.25) = 1 each side: mean of 2, 3, 4; the
    // outlier is gone.
    assert_eq!(interquartile_mean(&[100.0, 1.0, 3.0, 2.0, 4.0]), 3.0);
    // Skewed, n = 12: cut 3 each side, mean of sorted[3..9] = 0, 0, 0, 0, 0, 10.
    let skewed = [0.0, 40.0, 0.0, 0.0, 30.0, 0.0, 0.0, 20.0, 0.0, 0.0, 10.0, 0.0];
    assert_eq!(interquartile_mean(&skewed), 10.0 / 6.0);
    // n = 3 cuts nothing.
    assert_eq!(interquartile_mean(&[1.0, 2.0, 6.0]), 3.0);
}

#[test]
fn the_bootstrap_is_seeded_and_degenerate_data_give_a_point() {
    let data = [1.0, 5.0, 2.0, 8.0, 3.0, 3.5];
    let ci =
        |seed| stratified_bootstrap(&[&data], |s| mean(&s[0]), 2000, 0.95, &mut Rng::seed(seed));
    assert_eq!(ci(7), ci(7));
    assert_ne!(ci(7), ci(8));
    let (low, high) = (ci(7).low, ci(7).high);
    assert!(low < mean(&data) && mean(&data) < high, "{low} {high}");
    let same = [4.0; 5];
    let point = stratified_bootstrap(&[&same], |s| mean(&s[0]), 100, 0.95, &mut Rng::seed(1));
    assert_eq!((point.low, point.high), (4.0, 4.0));
}

#[test]
fn the_bootstrap_keeps_each_stratum_to_its_own_values() {
    // Two strata of constant values: any resample of each keeps its constant, so the
    // difference of their means has no spread at all.
    let (a, b) = ([10.0; 3], [1.0; 7]);
    let ci =
        stratified_bootstrap(&[&a, &b], |s| mean(&s[0]) - mean(&s[1]), 200, 0.9, &mut Rng::seed(3));
    assert_eq!((ci.low, ci.high), (9.0, 9.0));
}

/// The share of `trials` samples of 30 uniform values (true mean 0.5) whose `level` percentile
/// interval of the mean contains 0.5.
fn coverage(level: f64, trials: usize, data_rng: &mut Rng, boot_rng: &mut Rng) -> f64 {
    let mut covered = 0;
    for _ in 0..trials {
        let sample: Vec<f64> = (0..30).map(|_| data_rng.unit_f64()).collect();
        let ci = stratified_bootstrap(&[&sample], |s| mean(&s[0]), 1000, level, boot_rng);
        if ci.low <= 0.5 && 0.5 <= ci.high {
            covered += 1;
        }
    }
    covered as f64 / trials as f64
}

#[test]
fn the_bootstrap_interval_covers_the_true_mean_at_about_its_nominal_rate() {
    // 400 samples each; the 95 % interval should contain the mean in about 95 % of them (the
    // percentile bootstrap runs a little short at small n; 400 draws: the rate's own sd is about
    // 1.1 points), and an 80 % interval less often: the rate follows the nominal level.
    let (mut data_rng, mut boot_rng) = (Rng::seed(2024), Rng::seed(99));
    let rate95 = coverage(0.95, 400, &mut data_rng, &mut boot_rng);
    assert!((0.91..=0.98).contains(&rate95), "coverage at 95 %: {rate95}");
    let rate80 = coverage(0.8, 400, &mut data_rng, &mut boot_rng);
    assert!((0.73..=0.86).contains(&rate80), "coverage at 80 %: {rate80}");
}

#[test]
fn the_permutation_test_matches_the_exact_p_of_a_small_case() {
    // a = 10..13 against b = 0..3: of the C(8, 4) = 70 splits only the observed one and its
    // mirror reach |difference| 10, so the exact two-sided p is 2/70.
    let (a, b) = ([10.0, 11.0, 12.0, 13.0], [0.0, 1.0, 2.0, 3.0]);
    assert_eq!(pooled_difference(&[(&a, &b)]), 10.0);
    let p = permutation_p(&[(&a, &b)], 20_000, &mut Rng::seed(5));
    assert!((p - 2.0 / 70.0).abs() < 0.005, "p {p}");
    // The same values on both sides: every permutation is at least as extreme.
    assert_eq!(permutation_p(&[(&a, &a)], 500, &mut Rng::seed(5)), 1.0);
}

#[test]
fn the_permutation_test_shuffles_within_strata_only() {
    // Stratum one sits at 100, stratum two at 0, a and b alike inside each: unstratified
    // shuffling would mix the levels and find differences; within strata there is none.
    let (a1, b1) = ([100.0, 101.0], [101.0, 100.0]);
    let (a2, b2) = ([0.0, 1.0, 0.5], [1.0, 0.0]);
    let pairs: [(&[f64], &[f64]); 2] = [(&a1, &b1), (&a2, &b2)];
    let p = permutation_p(&pairs, 2000, &mut Rng::seed(11));
    assert!(p > 0.5, "p {p}");
}

#[test]
fn pearson_and_its_permutation_p_match_hand_values() {
    let xs = [1.0, 2.0, 3.0, 4.0, 5.0];
    assert!((pearson(&xs, &[2.0, 4.0, 6.0, 8.0, 10.0]) - 1.0).abs() < 1e-12);
    assert!((pearson(&xs, &[5.0, 4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
    // 1, 2, 3 against 1, 3, 2: covariance 1/2 over sd products 1 => rho = 0.5.
    assert!((pearson(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0]) - 0.5).abs() < 1e-12);
    // A perfect ranking of 5: of 120 orders, 2 reach |rho| = 1 (exact p = 1/60).
    let p = correlation_p(&xs, &xs, 20_000, &mut Rng::seed(2));
    assert!((p - 1.0 / 60.0).abs() < 0.004, "p {p}");
}

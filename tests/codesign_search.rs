//! The design searches work: particle swarm raises the surrogate above the best of its starting
//! designs (and finds a toy optimum; with a trust region it stays near the best finished design),
//! and CMA-ES converges on toy functions in the box, including
//! an ill-conditioned rotated one that needs its covariance adaptation.

use snakelab::Error;
use snakelab::codesign::cmaes::{Cmaes, CmaesConfig};
use snakelab::codesign::pso::{self, PsoConfig};
use snakelab::codesign::run::{CodesignRun, run_jobs};
use snakelab::codesign::{CodesignConfig, DesignKind, ProposerKind};
use snakelab::env::serpent::{MAX_VARIABLE_LENGTH, SEGMENTS, SerpentConfig, check_design};
use snakelab::rng::Rng;

/// A tiny FEAR run (2 initial + 2 designs of 2 episodes of 20 steps) with its first round of
/// experience submitted, so the population critic has learnt something.
fn after_the_first_round(trust_region: Option<f64>) -> CodesignRun {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![16, 16];
    sac.batch_size = 16;
    sac.learning_starts = 10;
    let config = CodesignConfig {
        proposer: ProposerKind::Fear,
        initial_designs: 2,
        designs: 2,
        episodes: 2,
        env: SerpentConfig { episode_steps: 20, ..SerpentConfig::default() },
        sac,
        trust_region,
        ..CodesignConfig::default()
    };
    let mut run = CodesignRun::new(config).expect("run");
    for r in run_jobs(&run.next_jobs().expect("jobs"), 2).expect("jobs") {
        run.submit(r).expect("submit");
    }
    run
}

#[test]
fn pso_raises_the_surrogate_above_its_starting_designs() {
    let mut run = after_the_first_round(None);
    run.train(usize::MAX).expect("train");
    let (low, high) = ([0.0; SEGMENTS], [MAX_VARIABLE_LENGTH; SEGMENTS]);
    let pso_config = PsoConfig { particles: 16, iterations: 20, ..PsoConfig::default() };
    let found = pso::maximise(&pso_config, &low, &high, &mut Rng::seed(5), |rows| {
        rows.chunks(SEGMENTS).map(|d| run.surrogate(d)).collect()
    })
    .expect("pso");
    println!(
        "surrogate: best start {:.4}, after PSO {:.4}",
        found.start_best_value, found.best_value
    );
    assert!(
        found.best_value > found.start_best_value,
        "PSO did not improve on its starting designs: {found:?}"
    );
    check_design(&found.best).expect("the proposal lies in the box");
    assert_eq!(run.surrogate(&found.best).expect("value"), found.best_value);
}

/// The optimised proposal of the second round: its largest distance (per segment) from the
/// best design of the first round.
fn distance_of_the_swarm_proposal_from_the_best(trust_region: Option<f64>) -> f64 {
    let mut run = after_the_first_round(trust_region);
    let best = run
        .designs()
        .iter()
        .max_by(|a, b| a.max_return.total_cmp(&b.max_return))
        .expect("a design")
        .design
        .clone();
    let jobs = run.next_jobs().expect("jobs");
    let proposal =
        jobs.iter().find(|j| j.kind == DesignKind::Optimised).expect("an optimised design");
    proposal.design.iter().zip(&best).map(|(p, b)| (p - b).abs()).fold(0.0, f64::max)
}

#[test]
fn trust_region_keeps_the_swarm_near_the_best_design() {
    let whole_box = distance_of_the_swarm_proposal_from_the_best(None);
    let near = distance_of_the_swarm_proposal_from_the_best(Some(0.02));
    println!(
        "largest segment change from the best design: whole box {whole_box:.4} m, trust region 0.02 m {near:.4} m"
    );
    assert!(near <= 0.02 + 1e-12, "the proposal left the trust region: {near}");
    assert!(
        whole_box > 0.02,
        "without a trust region the swarm should range further (else this test shows nothing): {whole_box}"
    );
}

#[test]
fn pso_finds_a_toy_optimum() {
    let target = [0.3, 0.7, 0.1, 0.9];
    let found =
        pso::maximise(&PsoConfig::default(), &[0.0; 4], &[1.0; 4], &mut Rng::seed(1), |rows| {
            Ok(rows
                .chunks(4)
                .map(|x| -x.iter().zip(&target).map(|(a, b)| (a - b) * (a - b)).sum::<f64>())
                .collect())
        })
        .expect("pso");
    for (x, t) in found.best.iter().zip(&target) {
        assert!((x - t).abs() < 1e-3, "{:?}", found.best);
    }
    let corner =
        pso::maximise(&PsoConfig::default(), &[0.0; 2], &[1.0; 2], &mut Rng::seed(1), |rows| {
            Ok(rows.chunks(2).map(|x| x[0] + x[1]).collect())
        })
        .expect("pso");
    assert_eq!(corner.best, vec![1.0, 1.0], "an optimum on the boundary is reached and never left");
}

/// Runs CMA-ES for `generations` on `f` (maximised) from the box centre; returns the final mean.
fn cmaes_run(n: usize, generations: usize, f: impl Fn(&[f64]) -> f64) -> (Vec<f64>, f64) {
    let mut es = Cmaes::new(&CmaesConfig::default(), &vec![0.5; n]).expect("cmaes");
    let mut rng = Rng::seed(3);
    for _ in 0..generations {
        let points = es.ask(&mut rng);
        assert!(
            points.iter().flatten().all(|x| (0.0..=1.0).contains(x)),
            "samples stay in the box"
        );
        let values: Vec<f64> = points.iter().map(|p| f(p)).collect();
        es.tell(&points, &values).expect("tell");
    }
    (es.mean().to_vec(), es.sigma())
}

#[test]
fn cmaes_converges_on_a_sphere_and_a_rotated_ill_conditioned_ellipsoid() {
    let c: Vec<f64> = (0..8).map(|i| 0.2 + 0.08 * i as f64).collect();
    let sphere = |x: &[f64]| -x.iter().zip(&c).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
    let (mean, sigma) = cmaes_run(8, 150, sphere);
    assert!(-sphere(&mean) < 1e-8, "sphere: {mean:?}");
    assert!(sigma < 1e-3, "the step size shrinks as it converges: {sigma}");
    // f = Σ 10^(4 i/(n-1)) z_i², z = (x - c) rotated by 45° in each coordinate pair: condition 10⁴.
    let ellipsoid = |x: &[f64]| {
        let d: Vec<f64> = x.iter().zip(&c).map(|(a, b)| a - b).collect();
        let mut sum = 0.0;
        for i in (0..8).step_by(2) {
            let (u, v) = ((d[i] + d[i + 1]) / 2f64.sqrt(), (d[i] - d[i + 1]) / 2f64.sqrt());
            sum += 10f64.powf(4.0 * i as f64 / 7.0) * u * u
                + 10f64.powf(4.0 * (i + 1) as f64 / 7.0) * v * v;
        }
        -sum
    };
    let (mean, _) = cmaes_run(8, 400, ellipsoid);
    assert!(-ellipsoid(&mean) < 1e-8, "ellipsoid: f = {} at {mean:?}", -ellipsoid(&mean));
    let bad = CmaesConfig { sigma: 0.0, ..CmaesConfig::default() };
    let err = Cmaes::new(&bad, &[0.5; 8]).expect_err("a zero step size is refused");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "cmaes.sigma"), "{err}");
    let err = Cmaes::new(&CmaesConfig::default(), &[1.5; 8])
        .expect_err("a mean outside the box is refused");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "cmaes mean"), "{err}");
}

//! A seeded co-design run (FEAR with its surrogate-PSO proposals, and the CMA-ES baseline) on a
//! tiny schedule proposes the same designs, gets the same returns and ends with the same
//! population networks, natively and in wasm.

use snakelab::codesign::job::DesignJob;
use snakelab::codesign::run::CodesignRun;
use snakelab::codesign::{CmaesConfig, CodesignConfig, ProposerKind, PsoConfig};
use snakelab::env::serpent::SerpentConfig;

fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

fn tiny_run(proposer: ProposerKind) -> String {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![16, 16];
    sac.batch_size = 16;
    sac.learning_starts = 10;
    let config = CodesignConfig {
        seed: 4,
        proposer,
        initial_designs: 2,
        designs: 4,
        episodes: 2,
        env: SerpentConfig { episode_steps: 25, ..SerpentConfig::default() },
        sac,
        // Each proposer gets only its own settings (another's are refused).
        pso: match proposer {
            ProposerKind::Fear => PsoConfig { particles: 8, iterations: 5, ..PsoConfig::default() },
            _ => PsoConfig::default(),
        },
        cmaes: match proposer {
            ProposerKind::Cmaes => CmaesConfig { population: 4, ..CmaesConfig::default() },
            _ => CmaesConfig::default(),
        },
        ..CodesignConfig::default()
    };
    let mut run = CodesignRun::new(config).expect("run");
    // Jobs one after the other, as one wasm worker would run them.
    loop {
        let jobs = run.next_jobs().expect("jobs");
        if jobs.is_empty() {
            break;
        }
        for spec in &jobs {
            run.submit(DesignJob::new(spec).and_then(DesignJob::run).expect("job"))
                .expect("submit");
        }
    }
    let mut out: Vec<String> = run
        .designs()
        .iter()
        .map(|r| {
            let design: Vec<String> =
                r.design.iter().map(|x| format!("{:016x}", x.to_bits())).collect();
            let returns: Vec<String> =
                r.returns.iter().map(|x| format!("{:016x}", x.to_bits())).collect();
            format!(
                "design {} {:?} {} returns {}",
                r.index,
                r.kind,
                design.join(" "),
                returns.join(" ")
            )
        })
        .collect();
    let nets = serde_json::to_string(&run.population().nets()).expect("nets");
    out.push(format!("population {} bytes fnv {:016x}", nets.len(), fnv(&nets)));
    out.push(format!("surrogate {:016x}", run.surrogate(&[0.05; 8]).expect("surrogate").to_bits()));
    out.join("\n") + "\n"
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn codesign_fear_run_matches_golden() {
    super::golden::check(
        "codesign_fear_seed4.txt",
        include_str!("../fixtures/codesign_fear_seed4.txt"),
        &tiny_run(ProposerKind::Fear),
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn codesign_cmaes_run_matches_golden() {
    super::golden::check(
        "codesign_cmaes_seed4.txt",
        include_str!("../fixtures/codesign_cmaes_seed4.txt"),
        &tiny_run(ProposerKind::Cmaes),
    );
}

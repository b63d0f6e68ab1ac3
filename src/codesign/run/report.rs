//! A run's finished designs and what is reported of them: the paper's Fig. 2 summary, and the
//! JSON and CSV exports.

use serde::{Deserialize, Serialize};

use crate::codesign::run::CodesignRun;
use crate::codesign::save::SAVE_TASK;
use crate::codesign::{CodesignConfig, DesignKind, length_spread, pearson};
use crate::env::serpent::SEGMENTS;

/// A finished design.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignRecord {
    /// The design's place in the run (its job's id).
    pub index: usize,
    /// Which proposer it came from.
    pub kind: DesignKind,
    /// Variable lengths, m.
    pub design: Vec<f64>,
    /// The same lengths, mm.
    pub lengths_mm: Vec<f64>,
    /// Sum of the variable lengths, m (the body is this plus 8 connectors).
    pub total_length: f64,
    /// The design's score: its largest episodic return during training.
    pub max_return: f64,
    /// Every training episode's return, in order.
    pub returns: Vec<f64>,
}

/// The paper's Fig. 2 in numbers.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Max returns by kind, in design order.
    pub initial: Vec<f64>,
    /// FEAR's surrogate-optimised designs'.
    pub optimised: Vec<f64>,
    /// Uniformly random designs' after the initial ones.
    pub random: Vec<f64>,
    /// CMA-ES's designs'.
    pub cmaes: Vec<f64>,
    /// Indices of the (up to) 10 best designs, best first.
    pub top: Vec<usize>,
    /// Pearson ρ between total length and within-design length spread among `top`.
    pub rho: f64,
}

impl CodesignRun {
    /// The run's results as the paper's Fig. 2 reports them.
    pub fn summary(&self) -> Summary {
        let of =
            |kind| self.records.iter().filter(|r| r.kind == kind).map(|r| r.max_return).collect();
        let mut order: Vec<&DesignRecord> = self.records.iter().collect();
        order.sort_by(|a, b| b.max_return.total_cmp(&a.max_return).then(a.index.cmp(&b.index)));
        order.truncate(10);
        let totals: Vec<f64> = order.iter().map(|r| r.total_length).collect();
        let spreads: Vec<f64> = order.iter().map(|r| length_spread(&r.design)).collect();
        Summary {
            initial: of(DesignKind::Initial),
            optimised: of(DesignKind::Optimised),
            random: of(DesignKind::Random),
            cmaes: of(DesignKind::Cmaes),
            top: order.iter().map(|r| r.index).collect(),
            rho: pearson(&totals, &spreads),
        }
    }

    /// Every finished design with its returns, and the configuration, as JSON.
    pub fn export_json(&self) -> String {
        #[derive(Serialize)]
        struct Export<'a> {
            task: &'a str,
            config: &'a CodesignConfig,
            designs: &'a [DesignRecord],
            summary: Summary,
        }
        serde_json::to_string(&Export {
            task: SAVE_TASK,
            config: &self.config,
            designs: &self.records,
            summary: self.summary(),
        })
        .unwrap_or_default()
    }

    /// One row per design and training episode: `index,kind,l0_mm..l7_mm,total_length_m,max_return,episode,return`.
    pub fn export_csv(&self) -> String {
        let mut out = String::from("index,kind");
        for i in 0..SEGMENTS {
            out.push_str(&format!(",l{i}_mm"));
        }
        out.push_str(",total_length_m,max_return,episode,return\n");
        for r in &self.records {
            let kind = serde_json::to_string(&r.kind).unwrap_or_default().replace('"', "");
            let lengths: Vec<String> = r.lengths_mm.iter().map(|l| format!("{l:.3}")).collect();
            for (e, ret) in r.returns.iter().enumerate() {
                out.push_str(&format!(
                    "{},{kind},{},{:.6},{},{e},{ret}\n",
                    r.index,
                    lengths.join(","),
                    r.total_length,
                    r.max_return
                ));
            }
        }
        out
    }
}

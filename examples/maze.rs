//! Trains the maze robot natively and prints its learning curve as JSON lines, the same numbers
//! the browser shows for the same config.
//!
//! cargo run --release --example maze -- [--seed N] [--episodes N] [--encoding sensors|position]
//!     [--preset paper|paper-explore-first] [--generated ROWSxCOLS] [--c-header]

use snakelab::agent::q_table::QLearningConfig;
use snakelab::env::maze::Encoding;
use snakelab::lab::maze::{MazeChoice, MazeLab, MazeLabConfig};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut config = MazeLabConfig::default();
    let mut episodes = 100;
    let mut c_header = false;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--seed" => config.seed = value()?.parse()?,
            "--episodes" => episodes = value()?.parse()?,
            "--encoding" => {
                config.env.encoding = match value()?.as_str() {
                    "sensors" => Encoding::Sensors,
                    "position" => Encoding::Position,
                    other => return Err(format!("unknown encoding {other}").into()),
                }
            }
            "--preset" => config.learning = QLearningConfig::preset(&value()?)?,
            "--alpha" => config.learning.learning_rate = value()?.parse()?,
            "--gamma" => config.learning.discount = value()?.parse()?,
            "--eps" => {
                let v = value()?;
                let parts: Vec<f64> = v.split(',').map(str::parse).collect::<Result<_, _>>()?;
                let [start, decay, min] = parts[..] else {
                    return Err("use --eps START,DECAY,MIN".into());
                };
                config.learning.epsilon =
                    snakelab::agent::q_table::EpsilonSchedule { start, decay, min };
            }
            "--printed" => config.maze = MazeChoice::PaperPrinted,
            "--generated" => {
                let v = value()?;
                let (rows, cols) = v.split_once('x').ok_or("use ROWSxCOLS")?;
                config.maze = MazeChoice::Generated {
                    rows: rows.parse()?,
                    cols: cols.parse()?,
                    loops: 0.1,
                    seed: config.seed,
                };
            }
            "--c-header" => c_header = true,
            other => return Err(format!("unknown flag {other}").into()),
        }
    }
    let mut lab = MazeLab::new(config)?;
    for record in lab.train_episodes(episodes)? {
        println!("{}", serde_json::to_string(&record)?);
    }
    let shortest = lab.shortest()?;
    eprintln!(
        "shortest: {} cell moves, {} actions; greedy policy: {:?} steps",
        shortest.cell_moves,
        shortest.actions,
        lab.greedy_steps_to_goal()?
    );
    if c_header {
        println!("{}", lab.export_c());
    }
    Ok(())
}

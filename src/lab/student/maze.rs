//! The maze with a student's agent: the maze lab's maze and task, stepped as an [`Env`](crate::env::Env) (the lab
//! itself steps a compiled model of the same maze), with the lab's episode records.

use crate::agent::{EpisodeStats, Mode};
use crate::env::TimeLimit;
use crate::env::maze::{MazeEnv, Pose};
use crate::error::Result;
use crate::lab::History;
use crate::lab::maze::{EpisodeRecord, MazeLabConfig};

use super::{Episodes, StudentAgent};

/// The maze lab's config run by a student's agent `A` (learning settings unused).
pub struct StudentMaze<A> {
    config: MazeLabConfig,
    env: TimeLimit<MazeEnv>,
    agent: A,
    episodes: Episodes<usize>,
    /// ε the running training episode started with.
    episode_epsilon: f64,
    /// Cells (`row * cols + col`) entered so far in the running episode.
    trail: Vec<usize>,
    history: History<EpisodeRecord>,
    last_greedy: Option<EpisodeStats>,
}

impl<A: StudentAgent<Obs = usize, Action = usize>> StudentMaze<A> {
    /// The lab's maze and task from `config`, checked as the lab checks them, run by `agent`.
    pub fn new(config: MazeLabConfig, agent: A) -> Result<Self> {
        crate::env::check_max_steps(config.max_steps)?;
        config.env.validate().map_err(|e| e.within("env"))?;
        let env = MazeEnv::new(config.maze.build()?, config.env.clone())?;
        Ok(StudentMaze {
            env: TimeLimit::new(env, config.max_steps)?,
            config,
            agent,
            episodes: Episodes::default(),
            episode_epsilon: 0.0,
            trail: Vec::new(),
            history: History::default(),
            last_greedy: None,
        })
    }

    /// Runs `steps` steps, training, or with `greedy` watching the agent act greedily
    /// (switching abandons the running episode). Returns the steps taken.
    pub fn advance(&mut self, steps: usize, greedy: bool) -> Result<usize> {
        let mode = if greedy { Mode::Greedy } else { Mode::Train };
        for _ in 0..steps {
            if self.episodes.start(&mut self.agent, mode)? {
                self.trail.clear();
                if mode == Mode::Train {
                    self.episode_epsilon = self.agent.epsilon()?;
                }
            }
            let ended = self.episodes.step(&mut self.env, &mut self.agent, mode, None)?;
            match ended {
                None => self.trail.push(self.cell()),
                Some(stats) => {
                    self.trail.clear();
                    if greedy {
                        self.last_greedy = Some(stats);
                    } else {
                        self.history.push(EpisodeRecord {
                            episode: self.history.total() + 1,
                            steps: stats.steps,
                            total_reward: stats.total_reward,
                            reached_goal: stats.terminated,
                            epsilon: self.episode_epsilon,
                        });
                    }
                }
            }
        }
        Ok(steps)
    }

    fn cell(&self) -> usize {
        let Pose { cell: (row, col), .. } = self.env.inner.pose();
        row * self.env.inner.maze().cols() + col
    }

    /// The config it runs.
    pub fn config(&self) -> &MazeLabConfig {
        &self.config
    }

    /// The maze and task.
    pub fn env(&self) -> &MazeEnv {
        &self.env.inner
    }

    /// The agent.
    pub fn agent_mut(&mut self) -> &mut A {
        &mut self.agent
    }

    /// The robot's pose.
    pub fn pose(&self) -> Pose {
        self.env.inner.pose()
    }

    /// The running episode so far.
    pub fn current(&self) -> &EpisodeStats {
        self.episodes.current()
    }

    /// True while the running episode is a watched (greedy) one.
    pub fn watching(&self) -> bool {
        self.episodes.mode() == Mode::Greedy
    }

    /// Cells of the running episode, start first.
    pub fn trail_cells(&self) -> impl Iterator<Item = usize> + '_ {
        let (row, col) = self.env.inner.maze().start();
        std::iter::once(row * self.env.inner.maze().cols() + col).chain(self.trail.iter().copied())
    }

    /// Finished training episodes, as the maze lab records them.
    pub fn history(&self) -> &History<EpisodeRecord> {
        &self.history
    }

    /// The last watched episode that ended.
    pub fn last_greedy(&self) -> Option<&EpisodeStats> {
        self.last_greedy.as_ref()
    }
}

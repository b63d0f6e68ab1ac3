
// ---- Environments (hand-written: src/wasm/envs/envs.d.ts) ----

/** The robots `Env` and `EnvBatch` are made of. */
export type EnvName =
  | 'maze' | 'light-snake' | 'snake' | 'crawler' | 'serpent' | 'cartpole' | 'pendulum';

/** A nested setting read by the robot's Rust config (its docs list the fields). */
export type EnvSetting = string | number | boolean | null | EnvSetting[] | { [field: string]: EnvSetting };

/** Each robot's config; every field is optional (omitted: the default). */
export interface EnvConfigs {
  /** The grid maze and the paper's sensor robot. */
  maze: {
    /** `'paper-repaired'` (default), `'paper-printed'`, `{generated: {rows, cols, loops, seed}}` or `{custom: {grid, start, heading, goal}}`. */
    maze?: 'paper-repaired' | 'paper-printed' | { generated: { rows?: number; cols?: number; loops?: number; seed?: number } } | { custom: { grid: number[][]; start: [number, number]; heading: string; goal: [number, number] } };
    /** Encoding (`'sensors'` 8 states, default; `'position'`), moves (`'relative'` default, `'absolute'`), rewards. */
    env?: { encoding?: 'sensors' | 'position'; moves?: 'relative' | 'absolute'; rewards?: { goal?: number; step?: number; bump?: number } };
    /** Steps before truncation. Default 1000. */
    max_steps?: number;
  };
  /** The wire-driven light snake. */
  'light-snake': {
    /** The LightSnakeConfig: `arena` (`'empty'` default, `'pegs'`), `reward` (`'circle-the-light'` default, `'approach-the-light'`), physics. */
    env?: { arena?: 'empty' | 'pegs'; reward?: 'circle-the-light' | 'approach-the-light'; [field: string]: EnvSetting | undefined };
    /** Decisions before truncation. Default 50 s of decisions (20). */
    max_steps?: number;
  };
  /** The Snake game. */
  snake: {
    /** `{board: {rows, cols, ...}}` (default 10×10) or `{endless: {...}}`. */
    map?: { board: { [field: string]: EnvSetting } } | { endless: { [field: string]: EnvSetting } };
    /** Float observations, one of `SnakeGameLab.dqnFeatures()` (`'state-features'`: 11 floats, `'grid'`: the board's planes, `'safe-moves'`: each move's outlook, 17 floats); default none (the 11-bit state index). */
    features?: Features | null;
    /** Steps before truncation. Default 1,000,000 (the game's own limits cut first). */
    max_steps?: number;
  };
  /** The modular crawler. */
  crawler: {
    /** The CrawlerConfig: `modules`, `reward` (`'paper'`, `'forward'`), `observe_rates`, physics. */
    crawler?: { modules?: number; reward?: 'paper' | 'forward'; observe_rates?: boolean; [field: string]: EnvSetting | undefined };
    /** Steps before truncation. Default 200. */
    max_steps?: number;
  };
  /** The co-design serpent with one body. */
  serpent: {
    /** The SerpentConfig. */
    env?: { [field: string]: EnvSetting };
    /** 8 segment lengths, head to tail, m, each in [0, 0.149]. Default all 0.0745 (half the maximum). */
    design?: number[];
    /** Steps before truncation. Default `env.episode_steps` (200). */
    max_steps?: number;
  };
  /** Gymnasium's CartPole-v1. */
  cartpole: { /** Default 500. */ max_steps?: number };
  /** Gymnasium's Pendulum-v1. */
  pendulum: { /** Default 200. */ max_steps?: number };
}

/** Any robot's config. */
export type EnvConfig = EnvConfigs[EnvName];

/** The integers `0..n`. */
export interface EnvDiscreteSpace { type: 'Discrete'; n: number; dtype: 'int64' }
/** A box of floats; ±Infinity where unbounded. */
export interface EnvBoxSpace { type: 'Box'; shape: [number]; low: Float32Array; high: Float32Array; dtype: 'float32' }
/** An observation or action space. */
export type EnvSpace = EnvDiscreteSpace | EnvBoxSpace;

/** A Discrete observation is an integer, a Box one a Float32Array. */
export type EnvObservation = number | Float32Array;
/** A Discrete action is an integer, a Box one numbers. */
export type EnvAction = number | Float32Array | Float64Array | number[];

/** What every reset and step reports besides the observation. */
export interface EnvInfo {
  /** Steps taken in the running episode. */
  elapsed: number;
}

/** `reset`'s options. */
export interface EnvResetOptions { seed?: number }
/** What `reset` returns. */
export interface EnvResetResult { obs: EnvObservation; info: EnvInfo }
/** What `step` returns. */
export interface EnvStepResult {
  obs: EnvObservation;
  reward: number;
  /** The task ended (goal reached, robot died): do not bootstrap. */
  terminated: boolean;
  /** The time limit (or a divergence) cut the episode. */
  truncated: boolean;
  info: EnvInfo;
}

/** What `EnvBatch.step` returns, environment `i` at `i * obsLength`. */
export interface EnvBatchStepResult {
  obs: Float32Array;
  rewards: Float64Array;
  /** 1 where the episode ended inside the task. */
  terminated: Uint8Array;
  /** 1 where the time limit cut the episode. */
  truncated: Uint8Array;
}

/** A flat record's fields: name → offset, and the record's length. */
export interface EnvRecordLayout { fields: { [name: string]: number }; length: number }

/** `reset()` without options: the env's generator goes on (merged into the class above). */
export interface Env {
  reset(): EnvResetResult;
}

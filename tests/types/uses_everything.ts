// A TypeScript program that uses every class of the npm package and every event of the
// <snake-lab> element with their generated types. It is only compiled (`tsc --strict --noEmit
// -p tests/types`, in scripts/test.sh), never run: it fails when a declaration goes missing or
// turns into `any`-shaped nonsense the program could not have been written against.
import init, {
  CodesignRun,
  DeepLab,
  DesignJob,
  Env,
  EnvBatch,
  Experiment,
  LightSnakeLab,
  MazeLab,
  SnakeGameLab,
  StudentLab,
  TaskLab,
  version,
} from '../../pkg/snakelab.js';
import type {
  CodesignConfig,
  EnvAction,
  EnvBatchStepResult,
  EnvConfigs,
  EnvObservation,
  EnvRecordLayout,
  EnvResetResult,
  EnvSpace,
  EnvStepResult,
  ExperimentConfig,
  ExperimentSummary,
  LabRecords,
  PlannedRun,
  RecordedRun,
  DeepLabConfig,
  DesignJobResult,
  JobSpec,
  LightSnakeLabConfig,
  MazeAdvance,
  MazeLabConfig,
  RecordLayout,
  SnakeGameLabConfig,
  SnakelabError,
  SnakelabErrorKind,
  StudentAgentObject,
  StudentLabInfo,
  MazeStudentFrame,
  TaskHistoryFile,
  TaskLabInfo,
} from '../../pkg/snakelab.js';
import type { SnakeLab } from '../../pkg/element.js';
import { EVENT_NAMES, on } from '../../www/events.js';
import type { SnakeLabEventMap } from '../../www/events.js';

/** One named number of record `index` of a flat array, by its layout. */
function field<F extends string>(values: ArrayLike<number>, layout: RecordLayout<F>, name: F, index = 0): number {
  return values[index * layout.length + layout.fields[name]];
}

/** What a refused call says: its kind and field, typed (`kind` is the union, `field` nullable). */
export function refusal(call: () => void): [SnakelabErrorKind, string] | undefined {
  try {
    call();
  } catch (e) {
    const error = e as SnakelabError;
    const kind: SnakelabErrorKind = error.kind;
    const field: string = error.field ?? '(none)';
    return [kind, `${error.message} (${field})`];
  }
  return undefined;
}

export async function maze(): Promise<string> {
  await init();
  const config: MazeLabConfig = {
    seed: 3,
    maze: { generated: { rows: 9, cols: 9, loops: 0.1, seed: 1 } },
    env: { encoding: 'sensors', moves: 'relative' },
    learning: { learning_rate: 0.1, epsilon: { start: 1, decay: 0.95 } },
  };
  const lab = new MazeLab(config);
  const advance: MazeAdvance = lab.advance(1000, false);
  const greedySteps: number | undefined = advance.greedy_episode?.steps;
  const layout = MazeLab.layout();
  const row = field(lab.pose(), layout.pose, 'row');
  const reached = field(lab.historySince(0), layout.history, 'reached_goal', advance.episodes_finished - 1);
  const defaults: MazeLabConfig = MazeLab.defaultConfig();
  lab.setMaze('paper-repaired');
  lab.setMaze({ custom: lab.maze() });
  const route = lab.shortest().cell_moves;
  const robot = lab.deployPhysics(50);
  return `${version()} ${greedySteps} ${row} ${reached} ${defaults.max_steps} ${route} ${robot.reached_goal} ${robot.cells.length}`;
}

export function lightSnake(): number {
  const config: LightSnakeLabConfig = { seed: 5, env: { arena: 'pegs', reward: 'approach-the-light' }, learning: { learning_rate: 0.2 } };
  const lab = new LightSnakeLab(config);
  const step = lab.advanceDecisions(4, 'train');
  const trials = lab.trainTrials(1);
  const layout = LightSnakeLab.layout();
  const links = field(lab.pose(), layout.header, 'links');
  const firstLink = field(lab.pose(), layout.link, 'angle');
  const payoff = layout.state_payoffs['circle-the-light'];
  return step.trials_finished + trials[0].total_reward + links + firstLink + lab.historySince(0).length + (payoff?.length ?? 0);
}

export function snakeGame(): number {
  const config: SnakeGameLabConfig = { seed: 3, map: { board: { rows: 8, cols: 8 } }, racers: ['tabular-q', 'hamiltonian'] };
  const lab = new SnakeGameLab(config);
  const trained = lab.train(500, 'tabular-q');
  const evaluation = lab.evaluate('tabular-q');
  const race = lab.raceStep(10);
  const standings = lab.raceStandings();
  lab.leaderboardStart({ games: 10 });
  lab.leaderboardPlay(10);
  const board = lab.leaderboard();
  const layout = SnakeGameLab.layout();
  const length = field(lab.boards(), layout.board, 'length');
  const note: string = lab.trainingNote('tabular-q');
  // Every name dqnFeatures() gives is a `dqn_features` the config type accepts.
  const features: string[] = SnakeGameLab.dqnFeatures();
  const dqn = new SnakeGameLab({ map: { board: { rows: 8, cols: 8 } }, racers: ['dqn'], dqn_features: 'safe-moves' });
  return trained.episodes_finished + evaluation.length.mean + race.ticks + standings[0].won + (board?.games_played ?? 0) + length
    + note.length + features.length + dqn.episodes('dqn');
}

export function deep(): number {
  const config: DeepLabConfig = { task: 'crawler', algo: 'sac', seed: 9, sac: { ...DeepLab.sacPreset('crawler'), batch_size: 64 } };
  const lab = new DeepLab(config);
  const advance = lab.advance(100, false);
  const stats = lab.stats();
  const trace = lab.crawlerTrace(20);
  const layout = DeepLab.layout();
  const steps = field(lab.episode(), layout.episode, 'steps');
  return advance.total_steps + (stats.alpha ?? 0) + trace.distance + steps + lab.config().seed!;
}

export function codesign(): number {
  const config: CodesignConfig = { seed: 1, proposer: 'cmaes', designs: 3, episodes: 2 };
  const run = new CodesignRun(config);
  new CodesignRun({ preset: 'paper' });
  const jobs: JobSpec[] = run.nextJobs();
  const job = new DesignJob(jobs[0]);
  const progress = job.advance(100);
  const result: DesignJobResult = job.result();
  run.submit(result);
  const summary = run.summary();
  const layout = CodesignRun.layout();
  return progress.episodes_done + run.progress().designs_done + summary.top_spreads_mm.length + layout.segments + run.designs()[0].max_return;
}

/** A teaching page's handlers for every event, each reading its own detail's figures. */
export function listen(element: HTMLElement): string[] {
  const seen: string[] = [];
  const handlers: { [K in keyof SnakeLabEventMap]: (event: SnakeLabEventMap[K]) => void } = {
    ready: (e) => seen.push(`${e.detail.task} ready`),
    episode: (e) => seen.push(`episode ${e.detail.episode}: ${e.detail.steps} steps, return ${e.detail.reward}`),
    trial: (e) => seen.push(`trial ${e.detail.trial} in ${e.detail.arena}: ${e.detail.reward}`),
    goal: (e) => seen.push(`found the exit after ${e.detail.episode} episodes`),
    budgetdone: (e) => seen.push(`budget done at ${e.detail.steps}`),
    design: (e) => seen.push(`design ${e.detail.id} (${e.detail.kind}): ${e.detail.maxReturn}`),
    error: (e) => seen.push(`${e.detail.fatal ? 'stopped' : 'error'}: ${e.detail.message}`),
  };
  on(element, 'ready', handlers.ready);
  on(element, 'episode', handlers.episode);
  on(element, 'trial', handlers.trial);
  on(element, 'goal', handlers.goal, { once: true });
  on(element, 'budgetdone', handlers.budgetdone);
  on(element, 'design', handlers.design);
  const stop = on(element, 'error', handlers.error);
  stop();
  return [...seen, ...EVENT_NAMES];
}

/** The element from the package: its methods, and listeners typed by the event's name. */
export async function element(): Promise<SnakeLab> {
  const lab = document.createElement('snake-lab');
  lab.setAttribute('task', 'maze');
  lab.addEventListener('goal', (e) => console.log(`found the exit after ${e.detail.episode} episodes`), { once: true });
  lab.addEventListener('design', (e) => console.log(e.detail.designsDone));
  const built: boolean = await lab.start();
  if (built) lab.play();
  lab.pause();
  await lab.step();
  await lab.reset();
  return lab;
}

// The environments on their own (issue 14 part 2): every name, both space kinds, one step and a batch.
export function envs(): number {
  let total = 0;
  for (const name of Env.names()) {
    const env = new Env(name, { max_steps: 5 });
    const space: EnvSpace = env.actionSpace;
    const action: EnvAction = space.type === 'Discrete' ? 0 : new Float32Array(space.shape[0]);
    const first: EnvResetResult = env.reset({ seed: 1 });
    env.reset();
    const step: EnvStepResult = env.step(action);
    const obs: EnvObservation = step.obs;
    const layout: Record<string, EnvRecordLayout> = env.renderLayout();
    const frame: Float32Array = env.render();
    total += step.reward + first.info.elapsed + (step.terminated || step.truncated ? 1 : 0)
      + (typeof obs === 'number' ? obs : obs.length) + Object.keys(layout).length + frame.length;
  }
  const crawler: EnvConfigs['crawler'] = { crawler: { reward: 'forward' }, max_steps: 200 };
  const batch = new EnvBatch('crawler', crawler, 4);
  const snake: EnvConfigs['snake'] = { features: 'safe-moves', max_steps: 100 };
  total += new Env('snake', snake).observationSpace.type === 'Box' ? 1 : 0;
  batch.reset(0);
  const result: EnvBatchStepResult = batch.step(new Float32Array(batch.numEnvs * batch.actionLength));
  return total + result.obs.length + result.rewards[0] + result.terminated[0] + result.truncated[0];
}

// Experiments (issue 25): a sweep on a few seeds, its summary's comparison, and the same summary
// of runs recorded in their own labs.
export function experiment(): string {
  const config: ExperimentConfig = {
    lab: 'maze',
    config: { max_steps: 200 },
    seeds: [1, 2],
    metric: 'steps',
    sweep: { path: 'learning.learning_rate', values: [0.1, 0.5] },
    threshold: { value: 100, goal: 'at-most' },
  };
  const experiment = new Experiment(config);
  experiment.advance(1000);
  const summary: ExperimentSummary = experiment.summary();
  const [comparison] = summary.comparisons;
  const iqm: number = summary.settings[0].curve.points[0].iqm;
  const records: LabRecords = new MazeLab({ seed: 1 }).recordsSince(0);
  const runs: RecordedRun[] = experiment.recorded();
  const again: ExperimentSummary = Experiment.summarizeRuns(config, runs);
  const planned: PlannedRun[] = Experiment.runConfigs(config);
  const value: string = JSON.stringify([planned[0].value, planned[0].config]);
  return `${planned[0].setting} ${planned[0].seed} ${value} ${comparison.finals.p} ${comparison.finals.interval.low} ${iqm} ${records.fields.length} `
    + `${again.steps} ${experiment.historyCsv().length} ${experiment.runCount()} ${experiment.steps()}`;
}

// A student's own agent in a lab (issue 24): the agent object, the lab, its info and a frame.
export function student(): number {
  const agent: StudentAgentObject = {
    name: 'always-left.js',
    act: (_obs, info) => (info.greedy ? 0 : 1),
    reset: ({ greedy }) => greedy,
    values: () => new Float64Array(24),
  };
  const lab = new StudentLab('maze', { seed: 2, max_steps: 50 }, agent);
  const info: StudentLabInfo = lab.info();
  const done: number = lab.advance(lab.chunk, false);
  const frame = lab.frame() as MazeStudentFrame;
  const defaults = StudentLab.defaultConfig('snake-game');
  return done + frame.pose.length + frame.trail.length + Object.keys(info).length + (defaults ? 1 : 0);
}

// Any page lab by task name (the page's worker runs every lab this way): its clock, commands
// (which of them run in pieces), frames and history files.
export function taskLab(): number {
  const lab = new TaskLab('snake-game', { racers: ['tabular-q', 'bfs'] });
  const info: TaskLabInfo = lab.info();
  const sliced: string[] = info.commands.filter((c) => c.sliced).map((c) => c.name);
  const steps: number = lab.advance(info.clock.chunk, false, false);
  const files: TaskHistoryFile[] = lab.historyFiles();
  return steps + sliced.length + files[0].records.length + files[0].file.length + Object.keys(lab.frame()).length;
}

// Guided activities: short lessons per lab, as data (teaching content, not code, so they stay out
// of the wasm). Each names its lab (`task`), a question to predict before trying, the lab config
// to try (a share link's config: fields the lab's Rust config knows, checked by
// tests/node/activities.test.mjs, which builds every one through the package), what to do and
// look at, and why it comes out as it does. The "Try this" panel (try-this.js) opens them as
// links; the teacher page (teach.html) lists them with their papers and embed codes.

/**
 * The labs the activities are for: what the teacher page calls each robot, its paper, and the
 * page (under www/) of that robot an activity's link opens.
 */
export const LABS = [
  { task: 'maze', page: 'embed-example.html', robot: 'Maze robot with three distance sensors', paper: 'A. P. Giri, A. Manandhar, I. Pokhrel, Y. Nepal, "Autonomous Agent Using Reinforcement Learning", project report, Sagarmatha Engineering College, Tribhuvan University (the maze, Figs. 5.2–5.3)' },
  { task: 'light-snake', page: 'embed-light-snake.html', robot: 'Light-seeking passive snake', paper: 'The light-seeking snake-like robot with a passive mechanism: a conference paper on abstracting the state-action space for reinforcement learning and on changing the task by changing only the reward (our copy names neither title nor authors)' },
  { task: 'crawler', page: 'embed-crawler.html', robot: 'Modular chain crawler (Arm-Z-like)', paper: 'J. Szklarski, E. Zawidzka, M. Zawidzki, "Reinforced Learning for Ground Movement of the Hyperredundant Modular Robot"' },
  { task: 'snake-game', page: 'embed-snake-game.html', robot: 'Snake game agents', paper: 'A. P. Giri, A. Manandhar, I. Pokhrel, Y. Nepal, "Autonomous Agent Using Reinforcement Learning", sections 4.3–4.4 (the Snake game)' },
  { task: 'codesign', page: 'embed-codesign.html', robot: 'Co-designed serpent: body and behaviour', paper: '"Investigation into Bio-inspired Snake Robot Designs with Co-Adaptation of Morphology and Behaviour" (FEAR-style co-adaptation after Luck et al. 2019)' },
];

/**
 * Every activity: `{id, task, title, predict, config, action, look, why}`.
 * @type {ReadonlyArray<{id: string, task: string, title: string, predict: string, config: object, action: string, look: string, why: string}>}
 */
export const ACTIVITIES = Object.freeze([
  {
    id: 'maze-gamma-zero', task: 'maze', title: 'γ = 0: does the maze robot still find the goal?',
    predict: 'With a discount of 0 the robot only counts the reward of its very next move. Will its path length still fall episode by episode?',
    config: { learning: { discount: 0 } },
    action: 'Train at 10k steps/s for about 100 episodes, then tick "watch greedy policy".',
    look: 'The path-length curve (Fig. 5.2) and the Q-table: are the rows still different from each other?',
    why: 'The target r + γ max Q(s′, ·) loses its second term, so every move is worth its own −1 and only the last one +100: the goal\'s value never travels back along the route, and the robot wanders.',
  },
  {
    id: 'maze-explore-first', task: 'maze', title: 'Explore first: ε starts at 1.0',
    predict: 'The paper also starts with ε = 1.0 (always random) and decays it by 0.9 per episode. Is learning faster or slower than with ε = 0.1?',
    config: { learning: { epsilon: { start: 1 } } },
    action: 'Train for 100 episodes; then press Copy link on the default lab and compare the two curves.',
    look: 'The first ten episodes of the path-length curve, and ε in the status line.',
    why: 'Random early moves visit more of the 24 state-action pairs, so bad first guesses are corrected sooner; ε falls to 0.35 after ten episodes, so exploration ends quickly.',
  },
  {
    id: 'maze-position-state', task: 'maze', title: 'Why does the 8-state robot loop where the position robot does not?',
    predict: 'Give the robot its position and heading as its state instead of three wall sensors. Will the greedy route be shorter, longer or the same?',
    config: { env: { encoding: 'position' } },
    action: 'Train for 300 episodes, then watch the greedy policy and compare its steps with the shortest route.',
    look: 'The value map drawn on the maze, and "last greedy run" against "shortest route".',
    why: 'With three sensors many corridors look the same (state aliasing): one row of the table must serve them all, so the greedy robot can loop. One state per cell and heading tells them apart, at the cost of a far bigger table to fill.',
  },
  {
    id: 'maze-no-step-cost', task: 'maze', title: 'No cost per step: does the robot still hurry?',
    predict: 'Each move costs −1 in the paper. Make moves free (step reward 0): will the routes still get shorter?',
    config: { env: { rewards: { step: 0 } } },
    action: 'Train for 200 episodes.',
    look: 'The path-length curve beside the cumulative-reward curve.',
    why: 'With γ = 0.9 a goal reached sooner is still worth more (0.9ⁿ × 100), so the robot still learns to hurry, only more slowly: the step cost was a second, more direct push.',
  },
  {
    id: 'maze-you-play', task: 'maze', title: 'You against the learner',
    predict: 'With only the three sensors\' moves (turn left, turn right, forward), will you beat the learner\'s greedy route?',
    config: {},
    action: 'Open "You play", press Start and drive to the goal with the arrow keys or the buttons.',
    look: 'Your steps beside the shortest route and the learner\'s last greedy run.',
    why: 'You see the whole maze; the robot sees three bits. The learner\'s route is the best its 8 states allow, not the best route.',
  },
  {
    id: 'light-snake-approach', task: 'light-snake', title: 'Change only the reward: approach instead of circle',
    predict: 'Same body, same states, same learner; only the reward changes to "approach the light". Will the snake still circle?',
    config: { env: { reward: 'approach-the-light' } },
    action: 'Train for 30 trials.',
    look: 'The path in the arena and the state-transition graph.',
    why: 'The paper\'s point: the task lives in the reward. The learner keeps the same 35 states and 3 tail moves; what it is paid for decides what it does.',
  },
  {
    id: 'light-snake-pegs-direct', task: 'light-snake', title: 'Train among pegs directly: is the table the same?',
    predict: 'The paper learns in an empty arena and then runs the table among pegs. Train among the pegs from the start: same table or a different one?',
    config: { env: { arena: 'pegs' } },
    action: 'Train for 50 trials.',
    look: 'The Q-table and the state graph, beside a default lab trained in the empty arena.',
    why: 'The passive body absorbs the pegs\' pushes, so the light direction and tail angle, the robot\'s states, hardly change: the table is much the same. That is the mechanism the paper credits.',
  },
  {
    id: 'light-snake-greedy-only', task: 'light-snake', title: 'ε = 0: a learner that never explores',
    predict: 'With no random moves at all, will the snake ever find the rewarded state?',
    config: { learning: { epsilon: { start: 0 } } },
    action: 'Train for 30 trials.',
    look: 'The reward per trial and how many table cells ever leave zero.',
    why: 'A greedy learner only tries what already looks best; with all values at 0 ties are broken the same way, so much of the table is never visited.',
  },
  {
    id: 'light-snake-far-sighted', task: 'light-snake', title: 'γ 0.5 → 0.9: a far-sighted snake',
    predict: 'The paper uses γ = 0.5. With 0.9, does the snake learn to circle sooner or later?',
    config: { learning: { discount: 0.9 } },
    action: 'Train for 50 trials.',
    look: 'The reward per trial and the values in the table.',
    why: 'A larger γ carries the +100 further back through the 2.5 s decisions, but the values also grow and take longer to settle.',
  },
  {
    id: 'crawler-paper', task: 'crawler', title: 'The paper\'s SAC settings',
    predict: 'The paper uses (256, 256) networks and batch 256; the browser default is smaller. Will the paper\'s settings crawl further within the same budget?',
    config: { preset: 'paper' },
    action: 'Train for the budget and watch the distance per episode.',
    look: 'The return curve and the path of module 6 (Fig. 4).',
    why: 'Bigger networks fit the dynamics better but take more steps and far more time per step: in a browser budget the small ones often win.',
  },
  {
    id: 'crawler-crossq', task: 'crawler', title: 'CrossQ: SAC without target networks',
    predict: 'CrossQ drops the target critics and batch-renormalises the critics instead; its paper says it needs fewer steps. Will it find a gait sooner than the browser default on the same seed?',
    config: { algo: 'crossq', preset: 'crawler' },
    action: 'Train for the budget; then pick the browser default in the learner menu (same seed) and train again.',
    look: 'The distance per episode, and the step count at which the greedy run (Fig. 4) starts to travel.',
    why: 'Here it usually does not: within this budget the critics\' renormalisation never leaves its warm-up (it runs as plain batch norm), and natively 4 of 10 seeds reach the gait against SAC\'s 9 of 10.',
  },
  {
    id: 'crawler-forward', task: 'crawler', title: 'Reward only forward motion',
    predict: 'The paper pays the summed distance of the modules from the start, in any direction. Paying only forward motion: will the crawler still move?',
    config: { crawler: { reward: 'forward' } },
    action: 'Train for the budget.',
    look: 'The path of module 6: does it go one way now?',
    why: 'Distance in any direction can be earned by rolling back and forth; a forward reward says which way is wanted.',
  },
  {
    id: 'crawler-slippery', task: 'crawler', title: 'A slippery floor: friction 1.0 → 0.2',
    predict: 'With less grip, does the crawler learn another gait, or fail to move?',
    config: { crawler: { ground_friction: 0.2 } },
    action: 'Train for the budget.',
    look: 'The joint angles over time (Fig. 4) beside a default lab\'s.',
    why: 'A crawler pushes against the ground: less friction means less push per stroke, so the learned gait leans on lifting and rolling instead.',
  },
  {
    id: 'crawler-three-modules', task: 'crawler', title: 'Three modules instead of six',
    predict: 'A shorter chain has two joints instead of five. Easier or harder to learn to crawl?',
    config: { crawler: { modules: 3 } },
    action: 'Train for the budget.',
    look: 'The return curve and the path.',
    why: 'Fewer joints make a smaller action space to search, but fewer ways to lift and roll the body.',
  },
  {
    id: 'snake-game-short-sighted', task: 'snake-game', title: 'A short-sighted snake: γ = 0.1',
    predict: 'The table learner uses γ 0.9. With 0.1, will it still eat, and will it still avoid its own body?',
    config: { learning: { discount: 0.1 } },
    action: 'Train for 100k steps, then run the leaderboard with 100 games.',
    look: 'The learner\'s curve and its leaderboard row beside the planners.',
    why: 'Food is +10 right away, so it still eats; dying later because of a move now barely counts, so it traps itself more often.',
  },
  {
    id: 'snake-game-dqn', task: 'snake-game', title: 'DQN against the table',
    predict: 'DQN sees the same 11 bits as the table but through a network. Will it beat the table in the same steps?',
    config: { racers: ['tabular-q', 'dqn', 'bfs'] },
    action: 'Train for 100k steps and run the leaderboard.',
    look: 'The two learners\' curves and rows.',
    why: 'With 2048 states the table already covers everything; the network must learn what the table writes down, and pays for it in steps.',
  },
  {
    id: 'snake-game-small-board', task: 'snake-game', title: 'The public record\'s board: 8×8',
    predict: 'On 8×8 the Hamiltonian cycle fills the whole board (record 63.93). How close will the learner get?',
    config: { map: { board: { rows: 8, cols: 8 } }, racers: ['tabular-q', 'hamiltonian', 'flood-fill', 'bfs'] },
    action: 'Train for 200k steps; set the leaderboard to an 8 board and run it.',
    look: 'The mean lengths: learner, greedy BFS (record 60.15) and Hamiltonian.',
    why: 'The 11-bit view sees only danger one cell away, so the learner cannot plan around its own tail as the cycle does.',
  },
  {
    id: 'snake-game-no-decay', task: 'snake-game', title: 'Exploration that never ends',
    predict: 'Keep ε at 0.1 for ever (no decay). Will the training curve reach the greedy evaluation\'s line?',
    config: { learning: { epsilon: { start: 0.1, decay: 1 } } },
    action: 'Train for 100k steps.',
    look: 'The training curve against the greedy evaluation mean.',
    why: 'One move in ten is random: on a long body that is often fatal, so training games stay shorter than the greedy policy\'s.',
  },
  {
    id: 'snake-game-you-play', task: 'snake-game', title: 'You on the leaderboard',
    predict: 'You can see the whole board; the table learner sees 11 bits. Will you beat it?',
    config: {},
    action: 'Open "You play", press Start and steer with the arrow keys or the buttons until the game ends.',
    look: 'Your row "you" in the leaderboard beside the agents, on the same first game.',
    why: 'You plan ahead with the whole board in view; the planners do that exactly, the learner not at all.',
  },
  {
    id: 'codesign-random', task: 'codesign', title: 'Random bodies instead of the surrogate',
    predict: 'FEAR proposes bodies the population critic rates best. Random proposals: how much worse is the best design?',
    config: { run: { proposer: 'random' } },
    action: 'Run the search to the end.',
    look: 'The return per design (Fig. 2) and the top designs\' segment bars.',
    why: 'The critic has seen every design trained so far and steers the search; random search ignores it, so it needs luck to find long, even bodies.',
  },
  {
    id: 'codesign-cmaes', task: 'codesign', title: 'CMA-ES on the simulated return',
    predict: 'CMA-ES asks the simulation, not the critic, how good a body is. Better or worse than FEAR in the same designs?',
    config: { run: { proposer: 'cmaes' } },
    action: 'Run the search to the end.',
    look: 'The return per design and the best design found.',
    why: 'CMA-ES needs many evaluations to adapt its search distribution; with few designs the critic\'s guesses are cheaper.',
  },
  {
    id: 'codesign-longer-training', task: 'codesign', title: 'Train each body longer',
    predict: 'Twice the episodes per design: do the returns rise, and does the ranking of the designs change?',
    config: { run: { episodes: 120 } },
    action: 'Run the search to the end.',
    look: 'The return per design and the total length against length variation (Pearson ρ).',
    why: 'A body\'s return is measured through a policy still learning: more training makes the measure fairer, so the ranking says more about the body.',
  },
  {
    id: 'codesign-more-designs', task: 'codesign', title: 'More designs in the search',
    predict: '25 designs instead of 15: will the best body be longer, shorter or the same?',
    config: { run: { designs: 25 } },
    action: 'Run the search to the end.',
    look: 'The top designs\' segment bars.',
    why: 'More proposals give the surrogate more data and more chances; the best designs in the paper are long with even segments.',
  },
]);

/** The activity called `id`; an unknown one is an Error naming the argument and the known ids. */
export function findActivity(id) {
  const found = ACTIVITIES.find((a) => a.id === id);
  if (!found) throw new Error(`activity: unknown activity '${id}' (known: ${ACTIVITIES.map((a) => a.id).join(', ')})`);
  return found;
}

/** The activities of `task`'s lab, in order. */
export const activitiesFor = (task) => ACTIVITIES.filter((a) => a.task === task);

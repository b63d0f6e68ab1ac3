// "You play": the student drives the robot by keyboard (arrow keys or WASD) or by the buttons of
// the agent's own actions, in the same environment and on the same seed as the agents. The game
// runs in the lab's worker in the package's Rust `Env` (`playStart` / `playMove`, play-env.js),
// so this module only turns a key into one of the env's actions and draws what the env renders.
// The maze's result is shown beside the shortest route and the learner's last greedy run; the
// Snake game's enters the leaderboard as a row of its own (the Rust command `leaderboardPlayer`,
// which replays the moves on the leaderboard's first game).
import { el } from './ui.js';
import { readRecord } from './layout.js';
import { canvasTheme } from '../theme.js';
import { drawBoard, readBoards } from './snake-game/board.js';

// A key's compass direction (0 up, 1 right, 2 down, 3 left: the envs' heading order); the
// race's board of yours reads the same keys (snake-game/race-player.js).
export const KEY_DIRECTIONS = { ArrowUp: 0, w: 0, W: 0, ArrowRight: 1, d: 1, D: 1, ArrowDown: 2, s: 2, S: 2, ArrowLeft: 3, a: 3, A: 3 };

// The panel both tasks share: a canvas that takes the keys, a button per action, Start, a line
// of text. `game` says what differs: `setup()` → {env, config, seed}; `action(dir, state)` → the
// action for a key's direction (or null); `draw(canvas, state)`; `ended(state, moves)`.
class PlayPanel {
  constructor(lab, game, { title, hint }) {
    this.lab = lab;
    this.game = game;
    this.state = null;
    this.moves = [];
    // Empty (0 × 0) until a game starts: the game's first draw sizes it, in the lab's colours
    // as read then, so no blank canvas of the page's light background sits in a themed lab.
    this.canvas = el('canvas', { class: 'play-board', width: '0', height: '0', tabindex: '0', 'data-label': 'your game' });
    this.canvas.addEventListener('keydown', (e) => this.onKey(e));
    this.buttons = el('div', { class: 'row play-actions' });
    this.result = el('p', { class: 'play-result', role: 'status' });
    this.startButton = el('button', { type: 'button', class: 'primary', onclick: () => this.start() }, 'Start your game');
    this.element = el('details', { class: 'settings-box play' }, el('summary', {}, title),
      el('p', { class: 'hint' }, hint),
      el('div', { class: 'row' }, this.startButton),
      this.canvas, this.buttons, this.result);
  }

  // The action buttons, named by the env's own labels (Rust's, from the lab's info).
  setActions(labels) {
    if (JSON.stringify(labels) === this.labels) return;
    this.labels = JSON.stringify(labels);
    this.buttons.replaceChildren(...labels.map((label, action) =>
      el('button', { type: 'button', 'data-action': String(action), onclick: () => this.move(action) }, label)));
  }

  async start() {
    this.moves = [];
    this.result.textContent = '';
    this.state = await this.lab.command('playStart', this.game.setup()).catch(() => null);
    if (!this.state) return;
    this.game.draw(this.canvas, this.state);
    this.canvas.focus();
  }

  onKey(e) {
    const dir = KEY_DIRECTIONS[e.key];
    if (dir === undefined || !this.state) return;
    e.preventDefault();
    const action = this.game.action(dir, this.state);
    if (action !== null) this.move(action);
  }

  // One move at a time: a key pressed while the last move is in flight waits for it.
  move(action) {
    this.pending = (this.pending ?? Promise.resolve()).then(() => this.moveNow(action));
    return this.pending;
  }

  async moveNow(action) {
    if (!this.state || this.state.terminated || this.state.truncated) return;
    const state = await this.lab.command('playMove', { action }).catch(() => null);
    if (!state) return;
    this.state = state;
    this.moves.push(action);
    this.game.draw(this.canvas, state);
    if (state.terminated || state.truncated) await this.game.ended(state, this.moves, this.result);
    else this.result.textContent = this.game.progress?.(state) ?? `${state.steps} steps`;
  }
}

/** The maze's "You play": the lab's maze, moves and start; the result beside the learner's. */
export function mazePlay(view) {
  let trail = [];
  const game = {
    setup() {
      trail = [];
      const { maze, env, max_steps: maxSteps, seed } = view.info.config;
      return { env: 'maze', config: { maze, env, max_steps: maxSteps }, seed };
    },
    // Relative moves: up is forward, left and right turn; absolute moves: the key's direction.
    action(dir, state) {
      const labels = view.info.actionLabels;
      const wanted = labels.length === 4 ? labels[dir] : ['forward', 'turn right', null, 'turn left'][dir];
      const action = labels.indexOf(wanted);
      return action < 0 ? null : action;
    },
    draw(canvas, state) {
      const pose = readRecord(state.render, 0, state.layout.pose);
      trail.push([pose.row, pose.col]);
      drawMaze(view, canvas, trail, pose);
    },
    progress: (state) => `${state.steps} step${state.steps === 1 ? '' : 's'}`,
    async ended(state, moves, line) {
      const shortest = view.info.shortest;
      const greedy = view.frame?.lastGreedy;
      const learner = greedy
        ? (greedy.terminated ? `the learner's last greedy run: ${greedy.steps} steps` : `the learner's last greedy run did not reach the goal in ${greedy.steps} steps`)
        : 'the learner has no greedy run yet (tick "watch greedy policy")';
      const you = state.terminated ? `you reached the goal in ${state.steps} steps` : `you did not reach the goal in ${state.steps} steps`;
      line.textContent = `${you} · shortest route: ${shortest.actions} actions · ${learner}`;
    },
  };
  return new PlayPanel(view.lab, game, {
    title: 'You play: drive the robot yourself',
    hint: 'Start, then use the arrow keys (or W A S D) on the maze below, or the buttons: the same moves, maze and rewards as the learner.',
  });
}

// The maze, your trail and your robot.
function drawMaze(view, canvas, trail, pose) {
  const { grid, goal } = view.info.maze;
  const s = Math.max(6, Math.floor(240 / Math.max(grid.length, grid[0].length)));
  canvas.width = grid[0].length * s;
  canvas.height = grid.length * s;
  const ctx = canvas.getContext('2d');
  const theme = canvasTheme(canvas);
  ctx.fillStyle = theme.bg ?? '#fdfdfb';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = theme.wall ?? '#34383f';
  grid.forEach((row, r) => row.forEach((wall, c) => wall && ctx.fillRect(c * s, r * s, s, s)));
  ctx.fillStyle = 'rgba(58, 155, 92, 0.85)';
  ctx.fillRect(goal[1] * s + 1, goal[0] * s + 1, s - 2, s - 2);
  ctx.fillStyle = 'rgba(160, 95, 208, 0.45)';
  for (const [r, c] of trail) ctx.fillRect(c * s + s * 0.3, r * s + s * 0.3, s * 0.4, s * 0.4);
  view.drawRobot(ctx, pose.row, pose.col, pose.heading, s);
}

/**
 * The Snake game's "You play": the leaderboard's first game (its board and seed, the game every
 * agent plays first); at its end the moves enter the leaderboard as the row "you".
 */
export function snakePlay(view) {
  const game = {
    config: null,
    setup() {
      this.config = view.leaderboardConfig();
      return { env: 'snake', config: { map: this.config.map }, seed: this.config.seed };
    },
    // The snake's actions are relative (straight, left, right): a key is turned into one by the
    // board's heading; the way back is no move.
    action(dir, state) {
      const { heading } = boardOf(state);
      return [0, 2, null, 1][(dir - heading + 4) % 4];
    },
    draw(canvas, state) {
      drawBoard(canvas, boardOf(state), 240);
    },
    progress: (state) => `length ${boardOf(state).length} · ${state.steps} steps`,
    async ended(state, moves, line) {
      const board = boardOf(state);
      line.textContent = `you: length ${board.length} in ${state.steps} steps (${view.info.ends[board.end] ?? 'over'})`;
      await view.enterPlayer(this.config, moves.join(''));
    },
  };
  return new PlayPanel(view.lab, game, {
    title: 'You play: a game beside the agents',
    hint: 'Start, then steer with the arrow keys (or W A S D) on the board, or the buttons (the agents\' three actions). You play the leaderboard\'s first game, on its board and seed; your length enters the leaderboard as "you".',
  });
}

const boardOf = (state) => readBoards(state.render, state.layout.board)[0];

// A game played by hand ("You play", tasks/play.js), in the lab's worker: the package's own
// `Env` (the environment the agents learn and race in), so every rule, reward and end is Rust's;
// this only keeps the env between the person's moves and hands back what to draw.

export class HandGame {
  constructor(wasm) {
    this.wasm = wasm;
    this.env = null;
  }

  // `playStart {env, config, seed}`: a new game of the env called `env` ('maze', 'snake') built
  // from `config`, reset on `seed` (the agents' game's).
  start({ env, config = null, seed } = {}) {
    if (typeof env !== 'string') throw new Error('playStart: `env` must be an environment name');
    const made = new this.wasm.Env(env, config);
    const { info } = made.reset(seed === undefined || seed === null ? undefined : { seed });
    this.env?.free();
    this.env = made;
    this.game = { steps: 0, reward: 0, terminated: false, truncated: false, info };
    return this.state();
  }

  // `playMove {action}`: one move, an action of the env's action space.
  move({ action } = {}) {
    if (!this.env) throw new Error('playMove: no game: run playStart first');
    if (this.game.terminated || this.game.truncated) throw new Error('playMove: the game is over: run playStart for another');
    const step = this.env.step(action);
    this.game = {
      steps: this.game.steps + 1,
      reward: this.game.reward + step.reward,
      terminated: step.terminated,
      truncated: step.truncated,
      info: step.info,
    };
    return this.state();
  }

  state() {
    return { ...this.game, render: this.env.render(), layout: this.env.renderLayout() };
  }
}

// "You" in the Snake game's race: Join the race puts a board of yours first among the agents'
// boards, on the round's seed, and you steer it with the arrow keys (or W A S D) on it or with
// the buttons of the agents' three actions, as in the hand game (tasks/play.js). Rust plays
// your board in the lab's worker, in the same env as the agents' (src/lab/snake_game/player.rs):
// `raceJoin`, `raceLeave`, `raceMove {action}` for a button, `raceMoveTo {heading}` for a key
// (Rust turns the key's direction into the action by your snake's heading as it is when the
// move is made, so keys pressed quickly one after another turn as they should). The race waits
// for your move while your game runs (player.rs says why): each move is one tick of every live
// board, and the race's own clock runs on after your game has ended. This module only sends
// the moves and asks the race to draw what comes back.
import { el } from '../ui.js';
import { KEY_DIRECTIONS } from '../play.js';

export class RacePlayer {
  // `race`: the Race (race.js) whose boards and frame this plays in.
  constructor(lab, race) {
    this.lab = lab;
    this.race = race;
    this.joinButton = el('button', { type: 'button', onclick: () => (this.joined() ? this.leave() : this.join()) }, 'Join the race');
    this.buttons = el('div', { class: 'row play-actions', hidden: '' });
    this.hint = el('span', { class: 'hint' }, 'play the same round as the agents: the race waits for each of your moves');
    this.element = el('div', { class: 'row race-player' }, this.joinButton, this.buttons, this.hint);
  }

  // Whether the lab races you now (your board is among its racers).
  joined(info = this.race.info) {
    return Boolean(info?.player && info.racers.includes(info.player));
  }

  // The controls for the lab's `info`: hidden where the lab has no such commands (a student's
  // agent racing), the action buttons named by Rust's labels while you race.
  update(info) {
    const offered = (info.commands ?? []).some((c) => c.name === 'raceJoin');
    this.element.hidden = !offered;
    const joined = this.joined(info);
    this.joinButton.textContent = joined ? 'Leave the race' : 'Join the race';
    this.joinButton.classList.toggle('primary', !joined);
    this.hint.textContent = joined
      ? 'your board is first: arrow keys or W A S D on it, or these buttons; one move of yours is one tick of the race'
      : 'play the same round as the agents: the race waits for each of your moves';
    this.buttons.hidden = !joined;
    const labels = JSON.stringify(info.actionLabels);
    if (labels !== this.labels) {
      this.labels = labels;
      this.buttons.replaceChildren(...info.actionLabels.map((label, action) =>
        el('button', { type: 'button', 'data-race-action': String(action), onclick: () => this.send('raceMove', { action }) }, label)));
    }
  }

  // Your board's canvas (race.js builds it): it takes the keys.
  attach(canvas) {
    canvas.tabIndex = 0;
    canvas.addEventListener('keydown', (e) => {
      const heading = KEY_DIRECTIONS[e.key];
      if (heading === undefined) return;
      e.preventDefault();
      this.send('raceMoveTo', { heading });
    });
  }

  // One move at a time, each sent once the last has come back, and only while the race waits
  // for you (Rust's `raceWaits` in the newest frame): a key pressed after your game has ended
  // is no move.
  send(name, args) {
    this.pending = (this.pending ?? Promise.resolve()).then(() => {
      if (!this.race.frame?.raceWaits) return null;
      return this.lab.command(name, args).catch(() => null);
    });
    return this.pending;
  }

  async join() {
    await this.lab.command('raceJoin', {}).catch(() => {});
    // The race plays on at its own clock once your game has ended.
    this.race.play();
    this.race.playerCanvas()?.focus();
  }

  async leave() {
    await this.lab.command('raceLeave', {}).catch(() => {});
  }
}

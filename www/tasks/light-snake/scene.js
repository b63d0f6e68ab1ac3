// Reading the light-snake lab's numbers by the layout its Rust facade hands
// (`LightSnakeLab.layout()`, in the worker's `info`): the pose's header, links and pegs by name,
// and the 35 states' labels (Table I's light bins × Table II's tail angles).
import { readRecord as record } from '../layout.js';
import { signed } from './canvas.js';

// The sensor's light direction x runs from 0 (far right) to 5 (far left); the light bins split it.
export const SENSOR_RANGE = [0, 5];

// `{header, links, pegs}` of a pose: the header's fields by name (`links`, `pegs` are the
// counts), each link `{x, y, angle, length, width, wedge}`, each peg `{x, y, r, movable}`.
export function readPose(pose, layout) {
  const header = record(pose, 0, layout.header);
  const links = [];
  for (let i = 0; i < header.links; i++) {
    const l = record(pose, layout.header.length + i * layout.link.length, layout.link);
    links.push({ x: l.x, y: l.y, angle: l.angle, length: l.length, width: l.width, wedge: l.shape === 1 });
  }
  const pegs = [];
  const pegsAt = layout.header.length + header.links * layout.link.length;
  for (let i = 0; i < header.pegs; i++) {
    const g = record(pose, pegsAt + i * layout.peg.length, layout.peg);
    pegs.push({ x: g.x, y: g.y, r: g.radius, movable: g.movable === 1 });
  }
  return { header, links, pegs };
}

// The state space's labels: state = light bin × tails + tail bin, then the out-of-view node.
export class StateSpace {
  constructor(layout) {
    const edges = [SENSOR_RANGE[0], ...layout.light_bins, SENSOR_RANGE[1]];
    // Each light bin as [lo, hi] of x (Table I).
    this.lightBins = edges.slice(1).map((hi, bin) => [edges[bin], hi]);
    // Each tail bin's angle in degrees (Table II).
    this.tailDeg = layout.tail_angles_deg;
    this.tails = this.tailDeg.length;
    this.outOfView = layout.out_of_view;
    this.stateAt = layout.header.fields.state;
    this.payoffs = layout.state_payoffs;
  }

  // The state in a pose (−1 when the light is out of view).
  stateOf(pose) {
    return pose[this.stateAt];
  }

  // What the current preset pays in each state: 'reward', 'penalty' (the trial ends) or '';
  // read from Rust's `RewardPreset::payoff`, the rule the environment pays by.
  kind(preset, state) {
    const payoff = this.payoffs[preset]?.[state];
    return payoff === 'reward' || payoff === 'penalty' ? payoff : '';
  }

  name(state) {
    if (state < 0 || state === this.outOfView) return 'light out of view';
    const light = Math.floor(state / this.tails);
    return `state ${state} = light bin ${light} × tail ${signed(this.tailDeg[state % this.tails])}°`;
  }
}

// Must NOT compile (tests/types/tsc.test.mjs checks tsc's exit code and these errors): a
// misspelled config field, a result field that does not exist, a wrong field name for a layout,
// a wrong event detail field (through `on` and through the element's own listener) and a
// misspelled mode (a Rust enum, so a string-literal union).
import { LightSnakeLab, MazeLab } from '../../pkg/snakelab.js';
import { on } from '../../www/events.js';
import '../../pkg/element.js';

const lab = new MazeLab({ sed: 3 });
const advance = lab.advance(100, false);
export const finished: number = advance.episodes_finishd;
export const offset: number = MazeLab.layout().pose.fields.collumn;
export function listen(element: HTMLElement): void {
  on(element, 'goal', (e) => console.log(e.detail.episodes));
  document.createElement('snake-lab').addEventListener('episode', (e) => console.log(e.detail.stepz));
}
export const greedy = new LightSnakeLab({}).advanceDecisions(1, 'greedyy');

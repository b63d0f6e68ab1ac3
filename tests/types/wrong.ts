// Must NOT compile (tests/types/tsc.test.mjs checks tsc's exit code and these errors): a
// misspelled config field, a missing result field, a wrong layout field name, a wrong event
// detail field (through `on` and the element's own listener), a misspelled mode (a Rust enum: a
// string union), a config field of the wrong type, a misspelled env config field.
import { LightSnakeLab, MazeLab, type EnvConfigs } from '../../pkg/snakelab.js';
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
export const steps = new MazeLab({ max_steps: '1000' });
export const crawler: EnvConfigs['crawler'] = { crawler: { rewrad: 'forward' } };

// `import 'snakelab/element'` or <script type="module" src=".../snakelab/element.js">: defines
// the <snake-lab> custom element (its worker, task modules and chart library are the files in
// www/ beside this one).
export { SnakeLab } from './www/snake-lab.js';

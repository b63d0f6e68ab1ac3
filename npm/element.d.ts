/**
 * `snakelab/element`: the `<snake-lab>` custom element ({@link SnakeLab}) and the events it
 * dispatches, each with the shape of its `detail` ({@link SnakeLabEventMap}).
 * @module
 */
import type { SnakeLabEventMap } from './www/events.js';

export type * from './www/events.js';

/**
 * The `<snake-lab task="maze">` custom element, defined on import. `SnakeLab.assets` is the URL
 * of the package's `www/` folder when a bundler moved the element's module away from it.
 *
 * It dispatches the events of {@link SnakeLabEventMap} (bubbling, composed `CustomEvent`s; their
 * details are documented in `www/events.js`), and `addEventListener` types each listener's event
 * by its name.
 */
export declare class SnakeLab extends HTMLElement {
  static assets: string | null;
  /**
   * Starts the lab's worker and builds its lab now instead of when it comes on screen (lazy
   * start); resolves to whether the lab was built (false while the element is still loading its
   * view: wait for `lab.view` after inserting it).
   */
  start(): Promise<boolean>;
  /** Starts the clock (the Train button). */
  play(): void;
  /** Stops the clock (the Pause button). */
  pause(): void;
  /** Pauses and runs one step of the Step button's size; resolves when it has run. */
  step(): Promise<void>;
  /** Rebuilds the lab from its settings form (the Reset button); resolves when it is built. */
  reset(): Promise<void>;
  addEventListener<K extends keyof SnakeLabEventMap>(
    type: K,
    listener: (this: SnakeLab, event: SnakeLabEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof SnakeLabEventMap>(
    type: K,
    listener: (this: SnakeLab, event: SnakeLabEventMap[K]) => unknown,
    options?: boolean | EventListenerOptions,
  ): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'snake-lab': SnakeLab;
  }
}

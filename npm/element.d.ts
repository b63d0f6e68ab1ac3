/**
 * The `<snake-lab task="maze">` custom element, defined on import. `SnakeLab.assets` is the URL
 * of the package's `www/` folder when a bundler moved the element's module away from it.
 */
export declare class SnakeLab extends HTMLElement {
  static assets: string | null;
}

declare global {
  interface HTMLElementTagNameMap {
    'snake-lab': SnakeLab;
  }
}

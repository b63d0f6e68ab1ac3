// The colours the robot canvases and charts draw with, read in one place from the element's CSS
// custom properties (style.css): `--snakelab-canvas-bg` (a canvas's background),
// `--snakelab-canvas-ink` (text and outlines), `--snakelab-canvas-muted` (labels),
// `--snakelab-canvas-grid` (grid and guide lines), `--snakelab-canvas-wall` (walls, obstacles)
// and `--snakelab-fg` (chart axes). style.css sets the canvas ones only for
// `prefers-color-scheme: dark`; unset, each canvas keeps its own light colour (the fallback its
// drawing code names), so the light look is unchanged unless a page sets them.
//
// Reading computed style forces a style recalculation, so the palette is read once per lab and
// read again only when the colour scheme changes (the element then redraws: `onSchemeChange`).

const ROLES = { bg: 'canvas-bg', ink: 'canvas-ink', muted: 'canvas-muted', grid: 'canvas-grid', wall: 'canvas-wall', fg: 'fg' };

const palettes = new WeakMap();
const dark = globalThis.matchMedia?.('(prefers-color-scheme: dark)');

/**
 * The palette of the lab `node` is drawn in (a canvas or any node of its shadow root): each
 * role's colour, or null where no custom property sets it (the caller's light default applies).
 */
export function canvasTheme(node) {
  const host = node.getRootNode?.().host ?? node;
  let palette = palettes.get(host);
  if (!palette) {
    const style = getComputedStyle(host);
    palette = Object.fromEntries(Object.entries(ROLES).map(([role, name]) => [role, style.getPropertyValue(`--snakelab-${name}`).trim() || null]));
    palettes.set(host, palette);
  }
  return palette;
}

/** Fills a canvas the light theme leaves transparent with the theme's background, if one is set. */
export function fillThemeBackground(ctx) {
  const { bg } = canvasTheme(ctx.canvas);
  if (!bg) return;
  ctx.fillStyle = bg;
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
}

/** Reads the lab's palette again at its next draw (a page changed its custom properties). */
export function forgetTheme(host) {
  palettes.delete(host);
}

/** Calls `redraw` after the colour scheme changes, with the lab's palette read afresh; returns a function that stops. */
export function onSchemeChange(host, redraw) {
  if (!dark) return () => {};
  const listener = () => {
    forgetTheme(host);
    redraw();
  };
  dark.addEventListener('change', listener);
  return () => dark.removeEventListener('change', listener);
}

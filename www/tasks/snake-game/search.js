// The Snake planners' search in words: what a race board's planner searched for its newest move
// (the frame's `searches` entry, Rust's SearchTrace: src/planner/snake/trace.rs), as the caption
// under its board and the sentence for a screen reader. Counts only: every cell is Rust's.
import { el } from '../ui.js';
import { SEARCH_COLOURS, drawSearch } from './board.js';

const SEARCH_NAMES = { bfs: 'BFS', 'a-star': 'A*', dfs: 'DFS' };
const plural = (n, one, many = `${one}s`) => `${n} ${n === 1 ? one : many}`;

// One board's search in a sentence, e.g. "A* expanded 37 cells (12 waiting); path of 9 to the
// food; flood fill reached 52 of 60 free cells: safe".
export function searchSentence(name, t) {
  if (!t) return `${name}: no search this move.`;
  const parts = [];
  if (t.cycle.length) parts.push(`follows a Hamiltonian cycle of ${t.cycle.length} cells`);
  if (t.search) {
    const search = SEARCH_NAMES[t.search] ?? t.search;
    // Whether that search reached the food: its path is followed, or checked (flood fill), or
    // the Hamiltonian planner looked for a shortcut.
    const found = t.rule === 'path' || t.rule === 'shortcut' || t.check;
    const outcome = found ? '' : t.cycle.length ? ': no safe shortcut' : ': no path to the food';
    parts.push(`${t.fresh ? '' : 'kept the plan from its last '}${search} ${t.fresh ? 'expanded' : 'search, which expanded'} ${plural(t.expanded.length, 'cell')}`
      + (t.frontier.length ? ` (${t.frontier.length} waiting)` : '') + outcome);
  }
  if (t.check) {
    const c = t.check;
    parts.push(c.survived
      ? `after eating, the tail search reached ${c.reached.length} of ${c.free} free cells: ${c.safe ? 'safe' : 'unsafe'}`
      : 'a copy following that path would die: unsafe');
  }
  const rule = {
    path: `path of ${t.path.length} to the food`,
    shortcut: `shortcut of ${t.path.length} toward the food`,
    cycle: 'next cell of the cycle',
    tail: `follows its tail (path of ${t.path.length})`,
    roomiest: 'the move with the most room',
  }[t.rule] ?? t.rule;
  parts.push(`move: ${rule}`);
  return `${name}: ${parts.join('; ')}.`;
}

// What the drawing's colours mean, shown with the boards while the search is drawn.
export function searchLegend() {
  const swatch = (colour, text, outline = false) => el('span', { class: 'swatch-item' },
    el('span', { class: 'swatch', style: outline ? `border: 2px solid ${colour}` : `background: ${colour}` }), text);
  return el('p', { class: 'search-legend' }, 'Drawn: ',
    swatch(SEARCH_COLOURS.expanded, 'cells the search expanded'), swatch(SEARCH_COLOURS.frontier, 'its frontier', true),
    swatch(SEARCH_COLOURS.path, 'the path taken'), swatch(SEARCH_COLOURS.cycle, 'the Hamiltonian cycle'),
    swatch(SEARCH_COLOURS.reached, 'the safety check’s reach (dots)'), ' — Step race moves every board once.');
}

// The race boards' searches while they are shown (the explanation on and the race paused): each
// drawn over its board (board.js drawSearch) with its sentence under it, the cells drawn written
// on the canvas (`data-expanded`, `data-frontier`, `data-path`, `data-cycle`, `data-reached`:
// cell indices), and the sentences said through the live region (`say`) when a move changed them.
export class SearchView {
  constructor({ announce }) {
    this.announce = announce;
    this.legend = searchLegend();
    this.legend.hidden = true;
    this.said = null;
    this.pending = null;
  }

  // `views[i]`: a board's `{canvas, search}` (its caption line); `boards`: as readBoards gives
  // them, already drawn; `searches`: the frame's; `names`: the racers.
  draw(views, boards, searches, names, shown) {
    this.legend.hidden = !shown;
    const sentences = [];
    boards.forEach((board, i) => {
      const view = views[i];
      if (!view) return;
      const trace = shown ? searches?.[i] ?? null : null;
      const drawn = drawSearch(view.canvas, board, trace);
      for (const [kind, cells] of Object.entries(drawn)) {
        if (trace) view.canvas.setAttribute(`data-${kind}`, cells.join(' '));
        else view.canvas.removeAttribute(`data-${kind}`);
      }
      const text = trace ? searchSentence(names[i], trace) : '';
      view.search.textContent = text;
      view.search.hidden = !text;
      if (text) sentences.push(text);
    });
    this.pending = shown && sentences.length ? { key: JSON.stringify(searches), text: sentences.join(' ') } : null;
  }

  // Says the drawn searches through the live region once per move (the view calls it after its
  // status line, which the live region would otherwise say instead).
  say() {
    if (this.pending && this.pending.key !== this.said) this.announce(this.pending.text);
    this.said = this.pending?.key ?? null;
  }

  // A board's sentence for its canvas's text alternative, or '' when none is shown.
  static describe(view) {
    return view?.search?.hidden === false ? view.search.textContent : '';
  }
}

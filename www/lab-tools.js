// The <snake-lab> element's toolbar and text alternatives: share (copy link, embed code, a link
// followed in the same tab), export (CSV, PNG) and the canvases' descriptions.
// Mixed into SnakeLab's prototype by snake-lab.js (`this` is the element).
import { describeCanvases } from './a11y.js';
import { mountExportControls, namedCanvases } from './export.js';
import { configFromHash, mountShareControls } from './share.js';
import { openedActivity } from './tasks/try-this.js';

// How often the canvases' text alternatives are brought up to date while frames arrive.
const DESCRIBE_MS = 1000;

export const toolMethods = {
  // Share and export: the copy-link and embed-code buttons, CSV and PNG downloads. A link opened
  // in the same tab changes only the hash: the lab is rebuilt from it as on a fresh load.
  mountTools(row) {
    this.scriptUrl = this.asset('./snake-lab.js');
    this.onHashChange = () => this.followHash();
    window.addEventListener('hashchange', this.onHashChange);
    mountExportControls(row, this);
    row.append(mountShareControls(row, this));
  },

  followHash() {
    let shared;
    try {
      shared = configFromHash(this.task);
      // An activity's link (the "Try this" panel's) names the activity beside its config.
      this.tryThis.show(openedActivity(this));
    } catch (err) {
      this.showError(err.message);
      return;
    }
    if (shared && JSON.stringify(shared) !== JSON.stringify(this.config)) this.rebuild(() => shared);
  },

  // The canvases' text alternatives and part names, at most every DESCRIBE_MS.
  describeCanvases() {
    const now = performance.now();
    if (now - (this.describedAt ?? -Infinity) < DESCRIBE_MS) return;
    this.describedAt = now;
    const canvases = namedCanvases(this.viewRoot);
    for (const { canvas, name } of canvases) {
      canvas.dataset.label ??= name;
      if (!canvas.closest('.uplot')) canvas.setAttribute('part', 'canvas');
    }
    describeCanvases(canvases, this.view, this.statusEl.textContent);
  },
};

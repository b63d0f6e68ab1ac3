// Page side of "long work is never lost": the line that says when the lab was last saved in this
// browser ("saved 4 s ago, 2.1 MB"), a failed save (a full quota) as an alert, a restore that
// fell back to the previous save (the newest was refused) said once as an error and kept in the
// line, and the "Forget saved run" button. The worker side is autosave.js; a view appends `element` and hands every
// frame's `saved` status to `update`.

import { el } from './ui.js';

/** The IndexedDB key of the `index`-th lab of `task` on this page: one saved run per lab. */
export function storeKey(host, task) {
  const index = [...document.querySelectorAll(`snake-lab[task=${task}]`)].indexOf(host);
  return `${task}:${location.pathname}:${index}`;
}

const megabytes = (bytes) => `${(bytes / 1e6).toFixed(bytes < 1e7 ? 1 : 0)} MB`;

/** What a restore from the previous save says: the newest was refused, and why. */
export function restoredFrom({ refused, savedAt }) {
  const when = savedAt ? ` (saved ${new Date(savedAt).toLocaleTimeString('en-GB')})` : '';
  return `Continued from the save before the newest${when}: the newest save in this browser was refused (${refused}). `;
}

export class SavedRun {
  /** `lab` is the view's host object (its `command` and `error`). */
  constructor(lab) {
    this.lab = lab;
    this.status = null;
    this.shownError = null;
    this.shownFallback = false;
    this.text = el('span', { class: 'saved-at' });
    this.fallback = el('span', { class: 'saved-fallback' });
    this.alert = el('span', { class: 'saved-error', role: 'alert' });
    this.button = el('button', { type: 'button', 'data-act': 'forget-saved', onclick: () => this.forget() }, 'Forget saved run');
    this.element = el('div', { class: 'row saved-run' }, this.text, this.fallback, this.button, this.alert);
    // "N s ago" goes on counting while the lab is paused and sends no frames.
    this.timer = setInterval(() => this.render(), 1000);
    this.render();
  }

  update(status) {
    this.status = status ?? null;
    this.render();
  }

  render() {
    const s = this.status;
    this.element.hidden = !s?.enabled;
    if (!s?.enabled) return;
    this.button.disabled = s.forgotten || !s.savedAt;
    if (s.forgotten) {
      this.text.textContent = 'Saved run forgotten: this run is no longer kept in this browser (Reset starts one that is). ';
    } else if (s.savedAt) {
      const ago = Math.max(0, Math.round((Date.now() - s.savedAt) / 1000));
      const steps = s.totalSteps == null ? '' : ` at step ${s.totalSteps.toLocaleString('en-US')}`;
      this.text.textContent = `Saved in this browser ${ago} s ago${steps} (${megabytes(s.bytes)}); a reload continues from there. `;
    } else {
      // A refused first save says so in the alert beside this.
      this.text.textContent = s.error ? '' : 'Not saved yet: the lab is saved every few seconds while it trains. ';
    }
    // Continued from the previous save: said once, and kept in the line until forgotten.
    const fallback = s.fallback && !s.forgotten ? restoredFrom(s.fallback) : '';
    this.fallback.textContent = fallback;
    if (fallback && !this.shownFallback) this.lab.error(fallback);
    this.shownFallback ||= Boolean(fallback);
    // A failed save is an alert once, and stays in the line until a save succeeds.
    this.alert.textContent = s.error ?? '';
    if (s.error && s.error !== this.shownError) this.lab.error(`The lab could not be saved in this browser: ${s.error}`);
    this.shownError = s.error;
  }

  async forget() {
    try {
      await this.lab.command('forgetSaved', {});
    } catch (err) {
      this.lab.error(err.message);
    }
  }
}

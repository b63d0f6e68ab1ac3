// Worker side of "long work is never lost": a lab's snapshot saved every few seconds into
// IndexedDB (store.js, atomically, the previous save kept beside the newest), and its status for
// the view ("saved N s ago", a full quota, a restore that fell back to the previous save).
// The task decides when a snapshot can be taken (the deep lab only between episodes) and asks
// `due()` first; the write runs while the lab trains on.

import { forgetSaved, loadSaves, saveAtomic } from './store.js';

// Seconds between saves at least; longer when encoding takes long (encoding blocks the worker,
// so it is held under a tenth of the time).
const EVERY_MS = 5000;

/** The message a failed save shows: a full quota says so and what to do. */
export function saveFailure(err) {
  if (err?.name === 'QuotaExceededError') {
    return 'not saved: the browser\'s storage for this site is full (QuotaExceededError); free some space or forget other saved runs — training goes on, but a reload would lose it';
  }
  return `not saved: ${err?.message ?? String(err)} — training goes on, but a reload would lose it`;
}

// The autosave of each key in this worker: a new lab's stops the old one's, and clearing a key
// waits for the old one's write, so a reset's old lab is never saved over the new one.
const active = new Map();

export class Autosave {
  /**
   * `key` null: saving is off (the page did not ask for it). `take()` returns what to save, `{value,
   * totalSteps}`, where `value.snapshot` holds the lab's bytes; the task calls `save()` only where
   * a snapshot can be taken.
   */
  constructor(key, take) {
    this.key = key;
    this.take = take;
    this.savedAt = null;
    this.bytes = 0;
    this.totalSteps = null;
    this.error = null;
    this.forgotten = false; // shown once the saved run is deleted
    this.stopped = false; // no more saves: forgotten, or another lab took the key
    this.writing = false;
    this.last = -Infinity;
    this.encodeMs = 0;
    this.inflight = Promise.resolve();
    this.again = false;
    this.keep = null; // the save this lab was restored from, kept as the previous by the next save
    this.fallback = null; // {refused, savedAt}: the newest save was refused, the previous one restored
    if (key) {
      const old = active.get(key);
      old?.stop();
      // Clearing waits for the old lab's last write (see `clear`).
      if (old) this.inflight = old.inflight;
      active.set(key, this);
    }
  }

  /** No more saves from this lab (another lab took its key). */
  stop() {
    this.stopped = true;
    clearTimeout(this.soonTimer);
  }

  /** The saves kept for `key`, newest first (`[{record, savedAt, value}]`), for `restore`. */
  static async load(key) {
    if (!key) return [];
    return loadSaves(key).catch(() => []);
  }

  /**
   * The lab `restore(value)` builds from the newest of `saves` (what `load` gave) that task
   * `task` saved and that it does not refuse (it throws: damaged, another version), with that
   * value: `{lab, value, error}`. Past a refused newest save it takes the previous one, which
   * the status then reports (`fallback`) and the next save keeps. `lab` null: nothing to
   * restore, and `error` says why the saves could not be continued (null: none of this task).
   */
  restore(saves, task, restore) {
    let refused = null;
    for (const { record, savedAt, value } of saves ?? []) {
      if (value?.task !== task) continue;
      try {
        const lab = restore(value);
        if (refused !== null) [this.keep, this.fallback] = [record, { refused, savedAt }];
        return { lab, value, error: null };
      } catch (err) {
        refused ??= err?.message ?? String(err);
      }
    }
    return { lab: null, value: null, error: refused };
  }

  /** Whether a save is due now. */
  due() {
    if (!this.key || this.stopped || this.writing) return false;
    return performance.now() - this.last >= Math.max(EVERY_MS, 10 * this.encodeMs);
  }

  /** Takes a snapshot and writes it; the promise never rejects (a failure is kept in the status). */
  save() {
    if (!this.key || this.stopped) return Promise.resolve();
    // One write at a time: a save asked for during one follows it.
    if (this.writing) {
      this.again = true;
      return this.inflight;
    }
    const start = performance.now();
    let value;
    let totalSteps;
    try {
      ({ value, totalSteps } = this.take());
    } catch (err) {
      this.error = saveFailure(err);
      return Promise.resolve();
    }
    this.encodeMs = performance.now() - start;
    this.last = performance.now();
    this.writing = true;
    const bytes = value.snapshot?.byteLength ?? 0;
    this.inflight = saveAtomic(this.key, value, bytes, this.keep).then(
      (pointer) => {
        Object.assign(this, { savedAt: pointer.savedAt, bytes, totalSteps, error: null, keep: null });
      },
      (err) => { this.error = saveFailure(err); },
    ).finally(() => {
      this.writing = false;
      if (this.again) {
        this.again = false;
        this.save();
      }
    });
    return this.inflight;
  }

  /** A save as soon as the worker is free (after an edit, which may come while paused). */
  soon() {
    if (!this.key || this.stopped) return;
    clearTimeout(this.soonTimer);
    this.soonTimer = setTimeout(() => this.save(), 0);
  }

  /**
   * The status once no write is in flight (the one running, and one asked for during it, have
   * landed or failed): what a task's `savedStatus` command answers, so that a page (or test)
   * paused after a frame can wait for the save that frame started instead of for time. A save
   * `soon()` has not started yet is not waited for.
   */
  async settled() {
    do {
      await this.inflight;
    } while (this.writing);
    return this.status();
  }

  /** Deletes the saved run and stops saving this lab (a new lab saves again). */
  async forget() {
    this.stop();
    await this.inflight;
    await forgetSaved(this.key);
    Object.assign(this, { savedAt: null, bytes: 0, totalSteps: null, error: null, forgotten: true });
  }

  /** Forgets a saved run without stopping (a new lab replaces the old one's save). */
  static async clear(key) {
    if (!key) return;
    await active.get(key)?.inflight;
    await forgetSaved(key).catch(() => {});
  }

  /**
   * For the frame: `{enabled, savedAt (ms since the epoch), bytes, totalSteps, error, forgotten,
   * fallback}`.
   */
  status() {
    const { savedAt, bytes, totalSteps, error, forgotten, fallback } = this;
    return { enabled: Boolean(this.key), savedAt, bytes, totalSteps, error, forgotten, fallback };
  }
}

/**
 * A task's `create` with saving: reads `store` and `restore` off the config, loads the saves if
 * asked to (for the task's `autosave.restore`), builds the task with `build(config, store,
 * saves)` and, when the task runs
 * a new lab (`task.restored` false), forgets the old save, only once the new lab exists (a bad
 * config keeps both).
 */
export async function createSaved({ store = null, restore = false, ...config } = {}, build) {
  const saves = restore ? await Autosave.load(store) : [];
  const task = build(config, store, saves);
  if (!task.restored) await Autosave.clear(store);
  return task;
}

/** The config without the fields only createSaved reads (`store`, `restore`). */
export function withoutSave({ store: _store, restore: _restore, ...config } = {}) {
  return config;
}

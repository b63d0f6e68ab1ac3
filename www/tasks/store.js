// A tiny key-value store over IndexedDB (available in workers, unlike localStorage, and without
// its few-MB limit): a lab's saved state survives a page reload. Co-design keeps its run under
// one key (load/save/forget); the other labs save atomically (loadSaves/saveAtomic/forgetSaved):
// the snapshot goes to a record of its own first, then one transaction points the lab's key at
// it, keeps the save it replaces as the previous one and deletes the one before, so a tab killed
// mid-write (or a write refused for quota) leaves the previous save whole and loadable, and a
// newest save refused on restore still has one to fall back to.

const DB = 'snakelab';
const STORE = 'saved';

// Runs `action(store)` in one transaction; resolves with the result of the request it returns
// (if any) once the transaction has committed, rejects with the transaction's error (a
// QuotaExceededError among them) if it aborts.
function transact(mode, action) {
  return new Promise((resolve, reject) => {
    const open = indexedDB.open(DB, 1);
    open.onupgradeneeded = () => open.result.createObjectStore(STORE);
    open.onerror = () => reject(open.error);
    open.onsuccess = () => {
      const db = open.result;
      let tx;
      try {
        tx = db.transaction(STORE, mode);
      } catch (err) {
        db.close();
        reject(err);
        return;
      }
      let request = null;
      try {
        request = action(tx.objectStore(STORE));
      } catch (err) {
        // A value IndexedDB cannot store, or a put refused at once.
        tx.abort();
        db.close();
        reject(err);
        return;
      }
      tx.oncomplete = () => { db.close(); resolve(request?.result); };
      tx.onabort = () => { db.close(); reject(tx.error ?? new DOMException('the save was aborted', 'AbortError')); };
    };
  });
}

export const load = (key) => transact('readonly', (s) => s.get(key));
export const save = (key, value) => transact('readwrite', (s) => s.put(value, key));
export const forget = (key) => transact('readwrite', (s) => s.delete(key));

// A saved lab's pointer: `{record, generation, savedAt, bytes, previous}`, where `previous` is
// the save before the newest (`{record, savedAt, bytes}`, or null), kept whole beside it: if the
// newest is refused when restored (damaged, or from another version), the lab continues from
// the previous one instead of starting afresh.

/**
 * The saves kept under `key` by saveAtomic, newest first: `[{record, savedAt, value}]` (one or
 * two; empty when nothing is saved). A record that cannot be read is left out.
 */
export async function loadSaves(key) {
  const pointer = await load(key);
  const saves = [];
  for (const save of [pointer, pointer?.previous]) {
    if (!save?.record) continue;
    const value = await load(save.record).catch(() => undefined);
    if (value !== undefined) saves.push({ record: save.record, savedAt: save.savedAt ?? null, value });
  }
  return saves;
}

/**
 * Saves `value` under `key` atomically (see the top of the file); `bytes` is its size, kept in
 * the pointer. The save it replaces is kept as the previous one, or, with `keep` (a record
 * loadSaves gave), that one is (a lab restored from its previous save keeps that, not the newest
 * it refused); any other is deleted. Resolves with the new pointer.
 */
export async function saveAtomic(key, value, bytes = 0, keep = null) {
  const old = await load(key);
  const generation = (old?.generation ?? 0) + 1;
  const record = `${key}#${generation}`;
  await transact('readwrite', (s) => s.put(value, record));
  const kept = [old, old?.previous].find((save) => save?.record && save.record === (keep ?? old?.record));
  const previous = kept ? { record: kept.record, savedAt: kept.savedAt ?? null, bytes: kept.bytes ?? 0 } : null;
  const pointer = { record, generation, savedAt: Date.now(), bytes, previous };
  await transact('readwrite', (s) => {
    s.put(pointer, key);
    for (const save of [old, old?.previous]) {
      if (save?.record && save.record !== record && save.record !== previous?.record) s.delete(save.record);
    }
  });
  return pointer;
}

/** Forgets what saveAtomic saved under `key`: the pointer and its records, in one transaction. */
export async function forgetSaved(key) {
  const old = await load(key);
  await transact('readwrite', (s) => {
    s.delete(key);
    for (const save of [old, old?.previous]) if (save?.record) s.delete(save.record);
  });
}

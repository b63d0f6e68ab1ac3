// A tiny key-value store over IndexedDB (available in workers, unlike localStorage, and without
// its few-MB limit): a lab's saved state survives a page reload. Co-design keeps its run under
// one key (load/save/forget); the other labs save atomically (loadSaved/saveAtomic/forgetSaved):
// the snapshot goes to a record of its own first, then one transaction points the lab's key at
// it and deletes the record it replaces, so a tab killed mid-write (or a write refused for
// quota) leaves the previous save whole and loadable.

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

/**
 * The value last saved under `key` by saveAtomic, with its pointer `{record, generation, savedAt,
 * bytes}`; null when nothing is saved.
 */
export async function loadSaved(key) {
  const pointer = await load(key);
  if (!pointer?.record) return null;
  const value = await load(pointer.record);
  return value === undefined ? null : { pointer, value };
}

/**
 * Saves `value` under `key` atomically (see the top of the file); `bytes` is its size, kept in
 * the pointer. Resolves with the new pointer.
 */
export async function saveAtomic(key, value, bytes = 0) {
  const old = await load(key);
  const generation = (old?.generation ?? 0) + 1;
  const record = `${key}#${generation}`;
  await transact('readwrite', (s) => s.put(value, record));
  const pointer = { record, generation, savedAt: Date.now(), bytes };
  await transact('readwrite', (s) => {
    s.put(pointer, key);
    if (old?.record && old.record !== record) s.delete(old.record);
  });
  return pointer;
}

/** Forgets what saveAtomic saved under `key`: the pointer and its record, in one transaction. */
export async function forgetSaved(key) {
  const old = await load(key);
  await transact('readwrite', (s) => {
    s.delete(key);
    if (old?.record) s.delete(old.record);
  });
}

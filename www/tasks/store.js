// A tiny key-value store over IndexedDB (available in workers, unlike localStorage, and without
// its few-MB limit): a co-design run's saved state survives a page reload.

const DB = 'snakelab';
const STORE = 'saved';

function transact(mode, action) {
  return new Promise((resolve, reject) => {
    const open = indexedDB.open(DB, 1);
    open.onupgradeneeded = () => open.result.createObjectStore(STORE);
    open.onerror = () => reject(open.error);
    open.onsuccess = () => {
      const db = open.result;
      const tx = db.transaction(STORE, mode);
      const request = action(tx.objectStore(STORE));
      tx.oncomplete = () => { db.close(); resolve(request.result); };
      tx.onerror = () => { db.close(); reject(tx.error); };
    };
  });
}

export const load = (key) => transact('readonly', (s) => s.get(key));
export const save = (key, value) => transact('readwrite', (s) => s.put(value, key));
export const forget = (key) => transact('readwrite', (s) => s.delete(key));

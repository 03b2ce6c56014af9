// SessionStore: sessions in IndexedDB. One record per session (its meta and recording state) and
// its samples in chunks (typed-array columns, keyed [session id, chunk index]), so a recorder
// writes one small chunk per transaction and never rewrites what is saved. The schema is declared
// below as a TypeScript interface; migrations are keyed on the version they upgrade to (idb style).
// Uses indexedDB and navigator.storage/locks only: runs in a page or a worker, no DOM.
import { SESSION_VERSION, type Session, type SessionMeta, type SessionSamples } from './schema.ts';

/** Version of the IndexedDB schema (the stores and indexes), not of the session record. */
export const DB_VERSION = 1;

/** A session's record in the `sessions` store. */
export interface SessionRecord {
  meta: SessionMeta;
  /** 'recording' while a recorder writes it (or was, when a page died mid-recording), else 'saved'. */
  state: 'recording' | 'saved';
  /** Chunks written; the next chunk's index. */
  chunks: number;
  /** Session time of the last stored sample, s (NaN before any): where a resumed recording goes on. */
  lastT_s: number;
  /** Date.now() of the last write. */
  updatedAt_ms: number;
  /** Date.now() of a delete that can still be undone; 0 when not deleted. */
  deletedAt_ms: number;
}

/** A run of consecutive samples of one session, as columns (the SessionSamples layout). */
export interface ChunkRecord extends SessionSamples {
  session: string;
  index: number;
}

/** The database, declared as a type (store name: key and value), as idb's DBSchema does. */
export interface PitattoDB {
  sessions: { key: string; value: SessionRecord };
  chunks: { key: [string, number]; value: ChunkRecord };
}

/** What list() returns: the meta, and whether a recorder is writing it now. */
export interface StoredSessionMeta extends SessionMeta {
  /** True while some tab's recorder holds the session (its lock is held). */
  recording: boolean;
}

/** The storage estimate, bytes, and whether the browser granted persistent storage. */
export interface StorageInfo {
  usage_B: number;
  quota_B: number;
  persisted: boolean;
}

/** A store failure; `quota` when the browser refused the write for lack of space. */
export class SessionStoreError extends Error {
  readonly quota: boolean;
  constructor(message: string, quota = false) {
    super(message);
    this.name = 'SessionStoreError';
    this.quota = quota;
  }
}

type Migration = (db: IDBDatabase, tx: IDBTransaction) => void;

/** Each step upgrades the schema from version k-1 to k; open() runs those above the stored version. */
const MIGRATIONS: Record<number, Migration> = {
  1: (db) => {
    db.createObjectStore('sessions', { keyPath: 'meta.id' });
    db.createObjectStore('chunks', { keyPath: ['session', 'index'] });
  },
};

/** Samples per chunk when a whole session is saved at once (an import). */
const SAVE_CHUNK = 1024;
/** A recording whose tab shows no sign of life for this long is taken as ended (browsers without Web Locks). */
const STALE_MS = 5000;
/** BroadcastChannel on which every change to the library is announced (to this page and other tabs). */
export const LIBRARY_CHANNEL = 'pitatto-library';
/** Lock name prefix: a recorder holds `pitatto-recording:<id>` while it writes (Web Locks). */
export const RECORDING_LOCK_PREFIX = 'pitatto-recording:';

interface LockManagerLike {
  request(name: string, options: { mode?: 'exclusive'; ifAvailable?: boolean }, cb: (lock: unknown) => Promise<void>): Promise<void>;
  query(): Promise<{ held?: { name?: string }[] }>;
}

/** navigator.locks where the browser has it (Chromium, Firefox, Safari 15.4+), else null. */
export function webLocks(): LockManagerLike | null {
  const nav = (globalThis as { navigator?: { locks?: LockManagerLike } }).navigator;
  return nav?.locks ?? null;
}

let _channel: BroadcastChannel | null = null;

/** Tells every listener on LIBRARY_CHANNEL (a library panel, here or in another tab) that sessions changed. */
export function announceChange(): void {
  if (typeof BroadcastChannel !== 'function') return;
  _channel ??= new BroadcastChannel(LIBRARY_CHANNEL);
  _channel.postMessage({ type: 'changed' });
}

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

/** Resolves when `tx` commits; rejects with a SessionStoreError (quota flagged) when it aborts. */
export function committed(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onabort = () => reject(storeError(tx.error));
    tx.onerror = (ev) => ev.preventDefault(); // reported once, by onabort
  });
}

/** An IndexedDB failure in plain words. */
export function storeError(err: DOMException | Error | null | undefined): SessionStoreError {
  const quota = err?.name === 'QuotaExceededError';
  if (quota) return new SessionStoreError('the browser has no more storage for this page', true);
  return new SessionStoreError(`storage failed: ${err?.message || err?.name || 'unknown error'}`);
}

/** A fresh id: a random UUID where the browser has one. */
export function newSessionId(): string {
  const c = (globalThis as { crypto?: { randomUUID?: () => string } }).crypto;
  if (c?.randomUUID) return c.randomUUID();
  return `s${Date.now().toString(36)}${Math.random().toString(36).slice(2, 10)}`;
}

function chunkRange(id: string): IDBKeyRange {
  return IDBKeyRange.bound([id, 0], [id, Number.MAX_SAFE_INTEGER]);
}

function chunkBytes(c: SessionSamples): number {
  return c.t_s.byteLength + c.e123.byteLength + (c.gyro_rads?.byteLength ?? 0) + (c.accel_ms2?.byteLength ?? 0) + c.status.byteLength;
}

/** Sessions in IndexedDB. open() once per page; every method is one transaction. */
export class SessionStore {
  /** The open database; exposed for the recorder in this folder. */
  readonly db: IDBDatabase;

  private constructor(db: IDBDatabase) {
    this.db = db;
    // another tab upgrades the schema: let it (this page's store stops working until reload)
    db.onversionchange = () => db.close();
  }

  /** Opens (creating or upgrading) the database `name`. */
  static open(name = 'pitatto'): Promise<SessionStore> {
    if (typeof indexedDB === 'undefined') return Promise.reject(new SessionStoreError('this browser has no IndexedDB'));
    return new Promise((resolve, reject) => {
      let req: IDBOpenDBRequest;
      try {
        req = indexedDB.open(name, DB_VERSION);
      } catch (err) {
        reject(storeError(err as Error));
        return;
      }
      req.onupgradeneeded = (ev) => {
        const db = req.result;
        const tx = req.transaction!;
        for (let v = ev.oldVersion + 1; v <= DB_VERSION; v++) MIGRATIONS[v]!(db, tx);
      };
      req.onsuccess = () => resolve(new SessionStore(req.result));
      req.onerror = () => reject(storeError(req.error));
      req.onblocked = () => reject(new SessionStoreError('another tab holds an older version of the library open: close it and reload'));
    });
  }

  /** The sessions not deleted, newest first. */
  async list(): Promise<StoredSessionMeta[]> {
    const tx = this.db.transaction('sessions', 'readonly');
    const records = await request(tx.objectStore('sessions').getAll() as IDBRequest<SessionRecord[]>);
    const live = await liveRecordings();
    const now = Date.now();
    return records
      .filter((r) => r.deletedAt_ms === 0)
      .map((r) => ({
        ...r.meta,
        recording: r.state === 'recording' && (live ? live.has(r.meta.id) : now - r.updatedAt_ms < STALE_MS),
      }))
      .sort((a, b) => b.createdAt_ms - a.createdAt_ms);
  }

  /** The record of `id` (deleted ones too), or null. */
  async record(id: string): Promise<SessionRecord | null> {
    const tx = this.db.transaction('sessions', 'readonly');
    return (await request(tx.objectStore('sessions').get(id) as IDBRequest<SessionRecord | undefined>)) ?? null;
  }

  /** The whole session: meta and its chunks joined into one set of columns. */
  async load(id: string): Promise<Session> {
    const tx = this.db.transaction(['sessions', 'chunks'], 'readonly');
    const rec = await request(tx.objectStore('sessions').get(id) as IDBRequest<SessionRecord | undefined>);
    if (!rec || rec.deletedAt_ms !== 0) throw new SessionStoreError('this session is not in the library (deleted?)');
    const chunks = await request(tx.objectStore('chunks').getAll(chunkRange(id)) as IDBRequest<ChunkRecord[]>);
    return { meta: structuredClone(rec.meta), samples: joinChunks(chunks) };
  }

  /**
   * Saves a whole session in one transaction (an import): all of it or, on failure, nothing.
   * A session whose id is taken gets a new one. Returns the id it was saved under.
   */
  async save(session: Session): Promise<string> {
    const taken = await this.record(session.meta.id);
    const id = taken || !session.meta.id ? newSessionId() : session.meta.id;
    const s = session.samples;
    const tx = this.db.transaction(['sessions', 'chunks'], 'readwrite');
    const done = committed(tx);
    const chunks = tx.objectStore('chunks');
    let index = 0;
    let bytes = 0;
    for (let from = 0; from < s.count; from += SAVE_CHUNK, index++) {
      const to = Math.min(s.count, from + SAVE_CHUNK);
      const c: ChunkRecord = {
        session: id,
        index,
        count: to - from,
        t_s: s.t_s.slice(from, to),
        e123: s.e123.slice(9 * from, 9 * to),
        gyro_rads: s.gyro_rads ? s.gyro_rads.slice(3 * from, 3 * to) : null,
        accel_ms2: s.accel_ms2 ? s.accel_ms2.slice(3 * from, 3 * to) : null,
        status: s.status.slice(from, to),
      };
      bytes += chunkBytes(c);
      chunks.put(c);
    }
    const meta: SessionMeta = { ...structuredClone(session.meta), id, sampleCount: s.count, bytes, version: SESSION_VERSION };
    const rec: SessionRecord = {
      meta, state: 'saved', chunks: index, lastT_s: s.count > 0 ? s.t_s[s.count - 1]! : Number.NaN,
      updatedAt_ms: Date.now(), deletedAt_ms: 0,
    };
    tx.objectStore('sessions').put(rec);
    await done;
    announceChange();
    return id;
  }

  /** Renames a session (a recording in progress too: the recorder keeps the new name). */
  rename(id: string, name: string): Promise<void> {
    return this.update(id, (r) => {
      r.meta.name = name;
    });
  }

  /** Deletes a session so that restore() can bring it back until purge() runs. */
  remove(id: string): Promise<void> {
    return this.update(id, (r) => {
      r.deletedAt_ms = Date.now();
    });
  }

  /** Undoes remove(). */
  restore(id: string): Promise<void> {
    return this.update(id, (r) => {
      r.deletedAt_ms = 0;
    });
  }

  /** Erases the sessions deleted at least `age_ms` ago (and their chunks); returns how many. */
  async purge(age_ms = 0): Promise<number> {
    const tx = this.db.transaction(['sessions', 'chunks'], 'readwrite');
    const done = committed(tx);
    const sessions = tx.objectStore('sessions');
    const records = await request(sessions.getAll() as IDBRequest<SessionRecord[]>);
    const now = Date.now();
    let n = 0;
    for (const r of records) {
      if (r.deletedAt_ms === 0 || now - r.deletedAt_ms < age_ms) continue;
      sessions.delete(r.meta.id);
      tx.objectStore('chunks').delete(chunkRange(r.meta.id));
      n++;
    }
    await done;
    if (n > 0) announceChange();
    return n;
  }

  /**
   * Marks recordings that no tab holds any more (a reload or a crash mid-recording) as saved:
   * their chunks are all there, up to the last one written. Returns their ids.
   */
  async recover(): Promise<string[]> {
    const live = await liveRecordings();
    const tx = this.db.transaction('sessions', 'readwrite');
    const done = committed(tx);
    const sessions = tx.objectStore('sessions');
    const records = await request(sessions.getAll() as IDBRequest<SessionRecord[]>);
    const now = Date.now();
    const ids: string[] = [];
    for (const r of records) {
      if (r.state !== 'recording') continue;
      if (live ? live.has(r.meta.id) : now - r.updatedAt_ms < STALE_MS) continue;
      r.state = 'saved';
      sessions.put(r);
      ids.push(r.meta.id);
    }
    await done;
    return ids;
  }

  /** Usage and quota of this origin (navigator.storage.estimate), and whether storage is persistent. */
  static async storageInfo(): Promise<StorageInfo | null> {
    const storage = (globalThis as { navigator?: { storage?: StorageManager } }).navigator?.storage;
    if (!storage?.estimate) return null;
    const e = await storage.estimate();
    const persisted = storage.persisted ? await storage.persisted() : false;
    return { usage_B: e.usage ?? 0, quota_B: e.quota ?? 0, persisted };
  }

  /** Asks the browser to keep this origin's storage under pressure (navigator.storage.persist). */
  static async requestPersistence(): Promise<boolean> {
    // persist() is Window-only, so the worker lib's StorageManager type lacks it
    const storage = (globalThis as { navigator?: { storage?: { persist?: () => Promise<boolean> } } }).navigator?.storage;
    if (!storage?.persist) return false;
    try {
      return await storage.persist();
    } catch {
      return false;
    }
  }

  close(): void {
    this.db.close();
  }

  /** Read-modify-write of one record in one transaction. */
  private async update(id: string, change: (r: SessionRecord) => void): Promise<void> {
    const tx = this.db.transaction('sessions', 'readwrite');
    const done = committed(tx);
    const sessions = tx.objectStore('sessions');
    const rec = await request(sessions.get(id) as IDBRequest<SessionRecord | undefined>);
    if (!rec) {
      tx.abort();
      await done.catch(() => undefined);
      throw new SessionStoreError('this session is not in the library');
    }
    change(rec);
    sessions.put(rec);
    await done;
    announceChange();
  }
}

/** Ids of the sessions whose recorder lock some tab holds, or null without Web Locks. */
async function liveRecordings(): Promise<Set<string> | null> {
  const locks = webLocks();
  if (!locks) return null;
  try {
    const q = await locks.query();
    const ids = new Set<string>();
    for (const l of q.held ?? []) if (l.name?.startsWith(RECORDING_LOCK_PREFIX)) ids.add(l.name.slice(RECORDING_LOCK_PREFIX.length));
    return ids;
  } catch {
    return null;
  }
}

/** Chunks (in index order) joined into one set of columns; a chunk without gyro or accel reads NaN there. */
export function joinChunks(chunks: ChunkRecord[]): SessionSamples {
  chunks.sort((a, b) => a.index - b.index);
  let n = 0;
  let gyro = false;
  let accel = false;
  for (const c of chunks) {
    n += c.count;
    gyro ||= c.gyro_rads !== null;
    accel ||= c.accel_ms2 !== null;
  }
  const out: SessionSamples = {
    count: n,
    t_s: new Float64Array(n),
    e123: new Float32Array(9 * n),
    gyro_rads: gyro ? new Float32Array(3 * n).fill(Number.NaN) : null,
    accel_ms2: accel ? new Float32Array(3 * n).fill(Number.NaN) : null,
    status: new Uint8Array(n),
  };
  let at = 0;
  for (const c of chunks) {
    out.t_s.set(c.t_s.subarray(0, c.count), at);
    out.e123.set(c.e123.subarray(0, 9 * c.count), 9 * at);
    if (c.gyro_rads && out.gyro_rads) out.gyro_rads.set(c.gyro_rads.subarray(0, 3 * c.count), 3 * at);
    if (c.accel_ms2 && out.accel_ms2) out.accel_ms2.set(c.accel_ms2.subarray(0, 3 * c.count), 3 * at);
    out.status.set(c.status.subarray(0, c.count), at);
    at += c.count;
  }
  return out;
}

// Autosave: every change's `.gelenk` bytes go to IndexedDB (shortly after the change, at
// once when a gesture ends, and when the page is hidden), so a crash or a closed tab never
// loses work. Opening the editor with unsaved work there offers to restore it.

const DB_NAME = "gelenk-editor";
const STORE = "autosave";
const KEY = "current";
/** A burst of changes (a drag) is written once it pauses this long. */
const DEBOUNCE_MS = 200;

/** What one autosave holds. */
export interface SavedWork {
  bytes: Uint8Array;
  name: string;
  /** `Date.now()` of the write. */
  savedAt: number;
  /** False once the work was saved to a file (then there is nothing to restore). */
  unsaved: boolean;
}

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error("IndexedDB request failed"));
  });
}

function openDb(): Promise<IDBDatabase> {
  const req = indexedDB.open(DB_NAME, 1);
  req.onupgradeneeded = () => req.result.createObjectStore(STORE);
  return request(req);
}

function isSavedWork(value: unknown): value is SavedWork {
  if (typeof value !== "object" || value === null) return false;
  const v = value as Record<string, unknown>;
  return v.bytes instanceof Uint8Array && typeof v.name === "string" && typeof v.savedAt === "number";
}

/** The document to write: its bytes, name and version. */
export interface Snapshot {
  bytes: Uint8Array;
  name: string;
  version: number;
}

export class Autosave {
  private timer: ReturnType<typeof setTimeout> | undefined;
  private source: (() => Snapshot) | undefined;
  private saved = -1;
  private writes = 0;
  private armed = false;

  private constructor(private readonly db: IDBDatabase) {}

  static async open(): Promise<Autosave> {
    const saver = new Autosave(await openDb());
    window.addEventListener("pagehide", () => saver.flush());
    document.addEventListener("visibilitychange", () => {
      if (document.visibilityState === "hidden") saver.flush();
    });
    return saver;
  }

  /** Completed writes so far. */
  get written(): number {
    return this.writes;
  }

  /** The document version of the last completed write (tests wait on it). */
  get savedVersion(): number {
    return this.saved;
  }

  /** The unsaved work from an earlier session, if any. */
  async pending(): Promise<SavedWork | undefined> {
    const store = this.db.transaction(STORE, "readonly").objectStore(STORE);
    const value: unknown = await request(store.get(KEY));
    return isSavedWork(value) && value.unsaved ? value : undefined;
  }

  /** Starts saving (until then, a pending restore is never overwritten). */
  arm(): void {
    this.armed = true;
  }

  /** Notes a change; its bytes are read and written shortly (or now with `flush`). */
  changed(source: () => Snapshot): void {
    if (!this.armed) return;
    this.source = source;
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.flush(), DEBOUNCE_MS);
  }

  /** Writes the last change now. */
  flush(): Promise<void> {
    clearTimeout(this.timer);
    const source = this.source;
    this.source = undefined;
    if (!source) return Promise.resolve();
    const { bytes, name, version } = source();
    return this.put({ bytes, name, savedAt: Date.now(), unsaved: true }).then(() => {
      this.saved = version;
    });
  }

  /** The work was saved to a file: nothing to restore any more. */
  async markSaved(bytes: Uint8Array, name: string): Promise<void> {
    clearTimeout(this.timer);
    this.source = undefined;
    await this.put({ bytes, name, savedAt: Date.now(), unsaved: false });
  }

  async discard(): Promise<void> {
    const tx = this.db.transaction(STORE, "readwrite");
    await request(tx.objectStore(STORE).delete(KEY));
  }

  private async put(work: SavedWork): Promise<void> {
    const tx = this.db.transaction(STORE, "readwrite");
    await request(tx.objectStore(STORE).put(work, KEY));
    this.writes++;
  }
}

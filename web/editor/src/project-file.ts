// Projects as files: New, Open (a file picker, or a .gelenk dropped on the viewport) and
// Save (to the file it came from through the File System Access API where the browser
// has it, otherwise a download). Replacing a project with unsaved changes asks first.
import type { Editor } from "@gelenk/core";
import type { StatusBar } from "./assets.js";
import { ask } from "./dialog.js";
import { el } from "./dom.js";
import { createExport } from "./export/index.js";
import { OPEN_KEYS, SAVE_KEYS } from "./help.js";
import type { EditSession } from "./session.js";

/** The parts of the File System Access API used here (not in TypeScript's DOM types yet). */
interface WritableFile {
  write(data: Uint8Array<ArrayBuffer>): Promise<void>;
  close(): Promise<void>;
}
interface FileHandle {
  readonly name: string;
  getFile(): Promise<File>;
  createWritable(): Promise<WritableFile>;
}
interface PickerOptions {
  types?: { description: string; accept: Record<string, string[]> }[];
  suggestedName?: string;
}
interface FileAccess {
  showOpenFilePicker?(options?: PickerOptions): Promise<FileHandle[]>;
  showSaveFilePicker?(options?: PickerOptions): Promise<FileHandle>;
}

const TYPES = [{ description: "Gelenk project", accept: { "application/octet-stream": [".gelenk"] } }];

export interface ProjectFiles {
  /** Opens `file` in place of the current project (asking first when there are unsaved changes). */
  open(file: File): Promise<void>;
  /**
   * Opens `.gelenk` bytes made here (an import) as a new, unsaved project, asking first when
   * there are unsaved changes; resolves with whether it was opened.
   */
  openBytes(bytes: Uint8Array, name: string): Promise<boolean>;
  /** Whether the document changed since it was opened or saved. */
  readonly dirty: boolean;
}

export interface ProjectFileOptions {
  session: EditSession;
  status: StatusBar;
  load(bytes: Uint8Array): Editor;
  create(): Editor;
  /** The name to save under. */
  name(): string;
  /** A new document is open (fit the camera). */
  opened(): void;
  /** The bytes were written to a file (autosave then holds nothing to restore). */
  saved(bytes: Uint8Array, name: string): void;
}

export function isProjectFile(file: File): boolean {
  return file.name.toLowerCase().endsWith(".gelenk");
}

function download(bytes: Uint8Array, name: string): void {
  const url = URL.createObjectURL(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: "application/octet-stream" }));
  const link = el("a", { href: url, download: name });
  link.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

function aborted(error: unknown): boolean {
  return error instanceof DOMException && error.name === "AbortError";
}

/** Adds the File menu (New, Open, Save) to `host`; Ctrl/Cmd+O and Ctrl/Cmd+S. */
export function createProjectFiles(host: HTMLElement, options: ProjectFileOptions): ProjectFiles {
  const { session, status } = options;
  const access = window as unknown as FileAccess;
  let handle: FileHandle | undefined;
  let savedVersion = session.editor.version;
  const isDirty = () => session.editor.version !== savedVersion;

  const confirmDiscard = async (): Promise<boolean> => {
    if (!isDirty()) return true;
    const answer = await ask(
      "Replace the project?",
      `“${options.name()}” has changes that were not saved to a file. They stay in the autosave until the next change.`,
      [
        { value: "cancel", label: "Cancel" },
        { value: "replace", label: "Discard changes", primary: true },
      ],
    );
    return answer === "replace";
  };
  const replace = (editor: Editor, from: FileHandle | undefined) => {
    session.replace(editor);
    handle = from;
    savedVersion = session.editor.version;
    options.opened();
  };

  const openBytes = async (file: File, from: FileHandle | undefined) => {
    if (!isProjectFile(file)) {
      status.error(`“${file.name}” is not a .gelenk project`);
      return;
    }
    if (!(await confirmDiscard())) return;
    status.info(`Opening ${file.name}…`);
    let editor: Editor;
    try {
      editor = options.load(new Uint8Array(await file.arrayBuffer()));
    } catch (error) {
      status.error(`Could not open “${file.name}”: ${error instanceof Error ? error.message : String(error)}`);
      return;
    }
    replace(editor, from);
    status.info(`Opened ${file.name}`);
  };

  const input = el("input", { type: "file", accept: ".gelenk", hidden: true, id: "open-input" });
  input.addEventListener("change", () => {
    const file = input.files?.[0];
    input.value = "";
    if (file) void openBytes(file, undefined);
  });
  const openPicker = async () => {
    if (!access.showOpenFilePicker) {
      input.click();
      return;
    }
    try {
      const [picked] = await access.showOpenFilePicker({ types: TYPES });
      if (picked) await openBytes(await picked.getFile(), picked);
    } catch (error) {
      if (!aborted(error)) status.error(`Could not open: ${String(error)}`);
    }
  };

  const save = async () => {
    const bytes = session.editor.toGelenk();
    const version = session.editor.version;
    const fileName = `${options.name() || "project"}.gelenk`;
    try {
      if (!handle && access.showSaveFilePicker) {
        handle = await access.showSaveFilePicker({ types: TYPES, suggestedName: fileName });
      }
      if (handle) {
        const writable = await handle.createWritable();
        await writable.write(bytes as Uint8Array<ArrayBuffer>);
        await writable.close();
      } else {
        download(bytes, fileName);
      }
    } catch (error) {
      if (!aborted(error)) status.error(`Could not save: ${String(error)}`);
      return;
    }
    savedVersion = version;
    options.saved(bytes, options.name());
    status.info(`Saved ${handle?.name ?? fileName}`);
  };

  const newProject = async () => {
    if (!(await confirmDiscard())) return;
    replace(options.create(), undefined);
    status.info("New project");
  };

  const exporter = createExport({ editor: () => session.editor, name: options.name, status });
  // A File menu keeps the toolbar narrow: New, Open, Save and Export with their keys.
  const list = el("div", { id: "file-menu-list", class: "menu", popover: "", role: "menu" });
  const item = (id: string, label: string, keys: string, title: string, action: () => Promise<void>) => {
    const b = el(
      "button",
      { type: "button", id, title, role: "menuitem" },
      el("span", {}, label),
      el("span", { class: "menu-keys" }, keys),
    );
    b.addEventListener("click", () => {
      list.hidePopover();
      void action();
    });
    return b;
  };
  list.append(
    item("new", "New", "", "Start an empty project", newProject),
    item("open", "Open…", OPEN_KEYS, `Open a .gelenk project (${OPEN_KEYS}, or drop it on the viewport)`, openPicker),
    item("save", "Save", SAVE_KEYS, `Save the project (${SAVE_KEYS})`, save),
    item("export", "Export…", "", "Export the runtime file for the player, PNG frames, a sprite sheet or a video", () =>
      exporter.open(),
    ),
  );
  const menuButton = el(
    "button",
    { type: "button", id: "file-menu", popovertarget: list.id, "aria-haspopup": "menu", title: "New, open, save" },
    "File",
  );
  list.addEventListener("beforetoggle", () => {
    const r = menuButton.getBoundingClientRect();
    list.style.left = `${r.left}px`;
    list.style.top = `${r.bottom + 4}px`;
  });
  host.append(menuButton, list, input);
  window.addEventListener("keydown", (event) => {
    if (!(event.ctrlKey || event.metaKey) || event.altKey || event.shiftKey) return;
    const key = event.key.toLowerCase();
    if (key === "s") {
      event.preventDefault();
      void save();
    } else if (key === "o") {
      event.preventDefault();
      void openPicker();
    }
  });
  return {
    open: (file) => openBytes(file, undefined),
    openBytes: async (bytes, name) => {
      if (!(await confirmDiscard())) return false;
      let editor: Editor;
      try {
        editor = options.load(bytes);
      } catch (error) {
        status.error(`Could not open “${name}”: ${error instanceof Error ? error.message : String(error)}`);
        return false;
      }
      replace(editor, undefined);
      return true;
    },
    get dirty() {
      return isDirty();
    },
  };
}

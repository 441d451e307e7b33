// The edited document in the editor: the wasm `Editor` (document and undo history, in
// Rust) and what follows each change in TypeScript: the viewport's project and character
// are pointed at the new document, the preview plays again, the selection follows its
// bones by id, and the panels and autosave hear about it.
import type { CanvasRenderer, Character, Editor, EditorBone, EditorChange, Project } from "@gelenk/core";
import type { OverlayView } from "./overlays.js";

/** What a change is for listeners: the change set, or "reset" after a whole new document. */
export type SessionChange = EditorChange | "reset";

/** The viewport parts a document change updates (the player's, reached into by main.ts). */
export interface Stage {
  readonly project: Project;
  readonly character: Character;
  readonly renderer: CanvasRenderer;
  /** Plays again whatever the preview played (after the character was reset to its setup pose). */
  replay(): void;
}

export class EditSession {
  private readonly listeners: ((change: SessionChange) => void)[] = [];
  private readonly errorListeners: ((message: string) => void)[] = [];
  private bonesCache: EditorBone[] | undefined;
  /** Show the setup pose (rigging) instead of the preview's animation. */
  private setup = false;
  /** The selected slot's id (a slot row picked in the hierarchy), for the mesh tools. */
  private slot: number | undefined;
  private readonly slotListeners: (() => void)[] = [];

  constructor(
    private current: Editor,
    private readonly stage: Stage,
    private readonly view: OverlayView,
  ) {
    view.setBoneNames(this.bones().map((b) => b.name));
  }

  get editor(): Editor {
    return this.current;
  }

  get setupMode(): boolean {
    return this.setup;
  }

  /** Shows the setup pose (true) or the preview's animation again (false). */
  setSetupMode(on: boolean): void {
    this.setup = on;
    this.refreshStage(false);
  }

  /** The bones of the current document (cached until the next change). */
  bones(): EditorBone[] {
    this.bonesCache ??= this.current.bones();
    return this.bonesCache;
  }

  boneById(id: number): EditorBone | undefined {
    return this.bones().find((b) => b.id === id);
  }

  /** The primary selected bone (the last selected), if any. */
  selectedBone(): EditorBone | undefined {
    const index = this.view.selection.at(-1);
    return index === undefined ? undefined : this.bones()[index];
  }

  selectBone(id: number | undefined, additive = false): void {
    const bone = id === undefined ? undefined : this.boneById(id);
    this.view.select(bone?.index, additive);
  }

  /** The selected slot's id, if any (kept while bones are picked, e.g. to paint their weights). */
  get selectedSlot(): number | undefined {
    return this.slot;
  }

  selectSlot(id: number | undefined): void {
    if (id === this.slot) return;
    this.slot = id;
    for (const listener of this.slotListeners) listener();
  }

  /** Calls `listener` when another slot (or none) is selected. */
  onSlotSelect(listener: () => void): void {
    this.slotListeners.push(listener);
  }

  onChange(listener: (change: SessionChange) => void): void {
    this.listeners.push(listener);
  }

  onError(listener: (message: string) => void): void {
    this.errorListeners.push(listener);
  }

  /**
   * Runs one editor call (a command, undo, redo, cancel) and applies its change. A refused
   * command throws in wasm; here it becomes a message for the status bar and `undefined`.
   */
  run(call: (editor: Editor) => EditorChange): EditorChange | undefined {
    const selected = this.view.selection.map((i) => this.bones()[i]?.id);
    let change: EditorChange;
    try {
      change = call(this.current);
    } catch (error) {
      const message = error instanceof Error ? error.message : String(error);
      for (const listener of this.errorListeners) listener(message);
      return undefined;
    }
    if (change.sections.length > 0) this.applied(change, selected);
    return change;
  }

  /** Opens a transaction (one undo step for a whole gesture). */
  begin(label: string): void {
    try {
      this.current.begin(label);
    } catch {
      // A transaction left open (a lost pointerup) is closed first: never lose the edit.
      this.current.commit();
      this.current.begin(label);
    }
  }

  /** Closes the transaction; listeners hear "commit" through a change with no sections. */
  commit(): void {
    try {
      this.current.commit();
    } catch {
      return;
    }
    for (const listener of this.listeners) listener({ version: this.current.version, sections: [] });
  }

  cancel(): void {
    this.run((e) => e.cancel());
  }

  /** Replaces the whole document (a restored autosave, an opened file). */
  replace(editor: Editor): void {
    this.current.free();
    this.current = editor;
    this.bonesCache = undefined;
    this.view.setBoneNames(
      this.bones().map((b) => b.name),
      [],
    );
    this.refreshStage(true);
    this.selectSlot(undefined);
    for (const listener of this.listeners) listener("reset");
  }

  private applied(change: EditorChange, selected: (number | undefined)[]): void {
    this.bonesCache = undefined;
    if (change.sections.includes("bones")) {
      // Indices move when bones come and go; the selection follows the bones' ids.
      const bones = this.bones();
      const indices = selected.flatMap((id) => bones.find((b) => b.id === id)?.index ?? []);
      this.view.setBoneNames(
        bones.map((b) => b.name),
        indices,
      );
    }
    this.refreshStage(change.sections.includes("images"));
    // A slot that went away (deleted with its bone, undone) is no longer selected.
    if (this.slot !== undefined && change.sections.includes("slots")) {
      if (!this.current.slots().some((s) => s.id === this.slot)) this.selectSlot(undefined);
    }
    for (const listener of this.listeners) listener(change);
  }

  /** Puts the viewport on the current document, at the same playhead. */
  private refreshStage(images: boolean): void {
    this.current.updateProject(this.stage.project);
    // The renderer keeps the images it uploaded; only new images need a new upload.
    if (images) this.stage.renderer.setProject(this.stage.project);
    const character = this.stage.character;
    const time = character.time;
    this.current.updateCharacter(character);
    if (!this.setup) {
      this.stage.replay();
      character.setTime(time);
    }
    character.update();
    // Cloth starts at rest on the pose shown, so the same document always looks the same.
    character.resetCloth();
  }
}

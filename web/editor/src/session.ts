// The edited document in the editor: the wasm `Editor` (document and undo history, in
// Rust) and what follows each change in TypeScript: the viewport's project and character
// are pointed at the new document, the preview plays again, the selection follows its
// bones by id, and the panels and autosave hear about it.
import type { CanvasRenderer, Character, Editor, EditorBone, EditorChange, EditorSlot, Project } from "@gelenk/core";
import type { OverlayView } from "./overlays.js";

/** The rows the tree's hide and lock toggles are on (view state: never in the document or its history). */
export type ViewKind = "bones" | "slots";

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
  /** Animate mode: poses the character at the timeline's playhead instead of the preview. */
  private poser: ((character: Character) => void) | undefined;
  /** Changes the viewport's throwaway copy of the document (the pending pose of animate mode). */
  private viewEdit: ((copy: Editor) => boolean) | undefined;
  private shownSkin: string | undefined;
  /** The selected slot's id (a slot row picked in the hierarchy), for the mesh tools. */
  private slot: number | undefined;
  private readonly slotListeners: (() => void)[] = [];
  /** The eye and lock toggles of the tree (as Spine's): view state by id, no undo. */
  private readonly hiddenIds = { bones: new Set<number>(), slots: new Set<number>() };
  private readonly lockedIds = { bones: new Set<number>(), slots: new Set<number>() };
  private readonly viewStateListeners: (() => void)[] = [];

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

  /** What the viewport shows: the preview's mixer, the setup pose, or the timeline (animate). */
  get mode(): "preview" | "setup" | "animate" {
    return this.setup ? "setup" : this.poser ? "animate" : "preview";
  }

  /**
   * Animate mode: after every change `pose` puts the character (reset to the setup pose)
   * at the timeline's playhead; undefined goes back to the preview.
   */
  setAnimateMode(pose: ((character: Character) => void) | undefined): void {
    this.poser = pose;
    this.refreshStage(false);
  }

  /**
   * Draws the viewport from a copy of the document that `edit` changed (true: it changed
   * something); the document and its history never see it. Undefined: the document again.
   */
  setViewEdit(edit: ((copy: Editor) => boolean) | undefined): void {
    this.viewEdit = edit;
    this.refreshStage(false);
  }

  /** Puts the viewport on the document again (after the animate mode moved the playhead or its pending pose). */
  refreshView(): void {
    this.refreshStage(false);
  }

  /** The viewport's character (its pose is what the viewport shows). */
  get character(): Character {
    return this.stage.character;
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

  /** Whether the eye toggle of this bone or slot is off (its own toggle, not inherited). */
  isHidden(kind: ViewKind, id: number): boolean {
    return this.hiddenIds[kind].has(id);
  }

  isLocked(kind: ViewKind, id: number): boolean {
    return this.lockedIds[kind].has(id);
  }

  /** Hides or shows a bone (its slots and every bone below it with theirs) or a slot in the viewport. */
  setHidden(kind: ViewKind, id: number, on: boolean): void {
    if (on) this.hiddenIds[kind].add(id);
    else this.hiddenIds[kind].delete(id);
    this.refreshStage(false);
    for (const listener of this.viewStateListeners) listener();
  }

  /** Locks a bone (and the bones below it) or a slot: the viewport no longer picks it. */
  setLocked(kind: ViewKind, id: number, on: boolean): void {
    if (on) this.lockedIds[kind].add(id);
    else this.lockedIds[kind].delete(id);
    for (const listener of this.viewStateListeners) listener();
  }

  /** Calls `listener` when a hide or lock toggle changes. */
  onViewStateChange(listener: () => void): void {
    this.viewStateListeners.push(listener);
  }

  /** Whether the bone or one above it is in `ids` (the hidden or the locked bones). */
  private inherited(ids: Set<number>, bone: number | undefined): boolean {
    for (let b = bone === undefined ? undefined : this.boneById(bone); b; ) {
      if (ids.has(b.id)) return true;
      b = b.parent === undefined ? undefined : this.boneById(b.parent);
    }
    return false;
  }

  /** Whether the bone is hidden in the viewport (its own toggle or a parent's). */
  boneHidden(id: number): boolean {
    return this.inherited(this.hiddenIds.bones, id);
  }

  /** Whether the bone is locked (its own toggle or a parent's): the viewport does not pick it. */
  boneLocked(id: number): boolean {
    return this.inherited(this.lockedIds.bones, id);
  }

  /** Whether the slot is hidden: its own toggle, or its bone is. */
  slotHidden(slot: EditorSlot): boolean {
    return this.hiddenIds.slots.has(slot.id) || this.inherited(this.hiddenIds.bones, slot.bone);
  }

  slotLocked(slot: EditorSlot): boolean {
    return this.lockedIds.slots.has(slot.id) || this.inherited(this.lockedIds.bones, slot.bone);
  }

  /** The document's animations (as the viewport's project has them after each change). */
  animationNames(): string[] {
    return this.stage.project.animationNames();
  }

  /** The document's skins and the one the viewport shows (undefined: the default skin). */
  skinNames(): string[] {
    return this.stage.project.skinNames();
  }

  get skin(): string | undefined {
    return this.shownSkin;
  }

  /** Shows another skin in the viewport (view state, like the player's `setSkin`; the document keeps none). */
  setSkin(name: string | undefined): void {
    this.stage.character.setSkin(name);
    this.shownSkin = name;
    this.stage.character.update();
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
    // Ids belong to the old document: its hide and lock toggles and skin go with it.
    for (const set of [this.hiddenIds.bones, this.hiddenIds.slots, this.lockedIds.bones, this.lockedIds.slots]) {
      set.clear();
    }
    this.stage.character.setSkin(undefined);
    this.shownSkin = undefined;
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
    // With slots hidden, the viewport shows a copy of the document without them.
    const shown = this.viewDocument();
    const source = shown ?? this.current;
    source.updateProject(this.stage.project);
    // The renderer keeps the images it uploaded; only new images need a new upload.
    if (images) this.stage.renderer.setProject(this.stage.project);
    const character = this.stage.character;
    const time = character.time;
    source.updateCharacter(character);
    shown?.free();
    if (this.setup) {
      // The setup pose: the character stays as updateCharacter left it.
    } else if (this.poser) this.poser(character);
    else {
      this.stage.replay();
      character.setTime(time);
    }
    character.update();
    // Cloth starts at rest on the pose shown, so the same document always looks the same.
    character.resetCloth();
  }

  /**
   * A throwaway copy of the document whose hidden slots show no attachment, or undefined
   * when nothing is hidden. The character has no per-slot hide of its own, so the viewport
   * draws this copy; the document and its history never see it.
   */
  private viewDocument(): Editor | undefined {
    const hidden = this.hiddenIds.bones.size + this.hiddenIds.slots.size > 0;
    const hide = new Set(
      hidden
        ? this.current
            .slots()
            .filter((s) => s.attachment !== undefined && this.slotHidden(s))
            .map((s) => s.name)
        : [],
    );
    const edit = this.setup ? undefined : this.viewEdit;
    if (hide.size === 0 && !edit) return undefined;
    // The same wasm class as the document's editor (the session has no other handle on it).
    const editor = this.current.constructor as unknown as { load(bytes: Uint8Array): Editor };
    const copy = editor.load(this.current.toGelenk());
    for (const slot of copy.slots()) if (hide.has(slot.name)) copy.setSlotAttachment(slot.id, undefined);
    if (edit && !edit(copy) && hide.size === 0) {
      copy.free();
      return undefined;
    }
    return copy;
  }
}

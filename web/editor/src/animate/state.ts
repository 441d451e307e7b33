// The timeline's state (session state, never in the document or its history): whether
// the editor is in animate mode, the animation on the timeline, the playhead, playback,
// auto-key, the selected keys and the pending pose. Other panels (the onion skin) read it
// through `animateState` and `onChange`; its shape stays as it is.
import type { KeyRef } from "./model.js";

/** A bone's local transform, as the inspector names its fields. */
export type PoseProperty = "x" | "y" | "rotation" | "scaleX" | "scaleY" | "shearX" | "shearY";
export type Pose = Record<PoseProperty, number>;

export class AnimateState {
  private readonly listeners: (() => void)[] = [];
  private on = false;
  private name: string | undefined;
  private seconds = 0;
  private framesPerSecond = 30;
  /** Whether the timeline plays (in animate mode). */
  playing = false;
  /** Playback loops (view state, as Spine's loop toggle). */
  loop = true;
  /** Edits in animate mode write keys at once; off: they wait as the pending pose until K. */
  autoKey = true;
  /** The selected keys of the dopesheet. */
  selection: KeyRef[] = [];
  /** The selected event key (its marker on the events row). */
  selectedEvent: { name: string; time: number } | undefined;
  /** Playback speed of the timeline (view state). */
  speed = 1;
  /** The play range in frames (undefined: from the start, to the end). */
  rangeIn: number | undefined;
  rangeOut: number | undefined;
  /** Bones whose row is opened into per-property rows. */
  readonly expanded = new Set<string>();
  /** Edits not keyed yet (auto-key off): bone name → posed local values. */
  readonly pending = new Map<string, Partial<Pose>>();

  /** Whether the editor is in animate mode (the viewport shows the timeline's animation). */
  get active(): boolean {
    return this.on;
  }

  /** The timeline's animation (undefined: none chosen, or the document has none). */
  get animation(): string | undefined {
    return this.name;
  }

  /** The playhead, in seconds. */
  get time(): number {
    return this.seconds;
  }

  /** The timeline's frame rate (the animation's `fps`, default 30). */
  get fps(): number {
    return this.framesPerSecond;
  }

  /** The playhead's frame (rounded). */
  get frame(): number {
    return Math.round(this.seconds * this.framesPerSecond);
  }

  /** Calls `listener` after any change of the state (mode, animation, playhead, selection, playback). */
  onChange(listener: () => void): () => void {
    this.listeners.push(listener);
    return () => {
      const at = this.listeners.indexOf(listener);
      if (at >= 0) this.listeners.splice(at, 1);
    };
  }

  /** For the animate mode's modules: set fields, then `changed()`. */
  set(fields: { active?: boolean; animation?: string | undefined; time?: number; fps?: number }): void {
    if (fields.active !== undefined) this.on = fields.active;
    if ("animation" in fields) {
      if (fields.animation !== this.name) this.selection = [];
      this.name = fields.animation;
    }
    if (fields.time !== undefined) this.seconds = Math.max(0, fields.time);
    if (fields.fps !== undefined) this.framesPerSecond = fields.fps;
  }

  changed(): void {
    for (const listener of [...this.listeners]) listener();
  }
}

export const animateState = new AnimateState();

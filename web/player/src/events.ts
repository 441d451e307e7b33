// What a player reports, and the small typed emitter behind `Player.on`.

/** A keyed event an animation crossed (`event` in the file's animation, e.g. the demo's "step"). */
export interface AnimationEvent {
  /** The mixer layer whose animation fired it. */
  layer: number;
  animation: string;
  /** The event's name as the file defines it (untrusted text: show it with `textContent`). */
  name: string;
  int: number;
  float: number;
  string: string;
}

/** An animation (or blend space) that finished a play-through on a layer (every loop, too). */
export interface CompleteEvent {
  layer: number;
  animation: string;
}

/** What a player reports, by `on(type, handler)` type. */
export interface PlayerEvents {
  /** Keyed events crossed by the last frame's advance. */
  event: AnimationEvent;
  /** A play-through ended. */
  complete: CompleteEvent;
  /** The first frame is drawn (once per player). */
  loaded: undefined;
  /**
   * Something went wrong: an unknown name passed to a method or an option, or a failed
   * frame (which stops the loop). Nothing is thrown from a frame.
   */
  error: Error;
}

export type PlayerEventType = keyof PlayerEvents;

/** Calls handlers by type; a throwing handler is logged, never breaks the frame loop. */
export class Emitter {
  private readonly handlers: { [K in PlayerEventType]: Set<(event: PlayerEvents[K]) => void> } = {
    event: new Set(),
    complete: new Set(),
    loaded: new Set(),
    error: new Set(),
  };

  on<K extends PlayerEventType>(type: K, handler: (event: PlayerEvents[K]) => void): () => void {
    const set = this.handlers[type] as Set<(event: PlayerEvents[K]) => void>;
    set.add(handler);
    return () => {
      set.delete(handler);
    };
  }

  emit<K extends PlayerEventType>(type: K, event: PlayerEvents[K]): void {
    const set = this.handlers[type] as Set<(event: PlayerEvents[K]) => void>;
    // An error nobody listens to must still be seen.
    if (type === "error" && set.size === 0) console.error("gelenk player:", event);
    for (const handler of [...set]) {
      try {
        handler(event);
      } catch (error) {
        console.error("gelenk player: an event handler threw:", error);
      }
    }
  }

  clear(): void {
    for (const set of Object.values(this.handlers)) set.clear();
  }
}

/** One entry of the wasm `takeEvents()` array, checked field by field (it is typed `any`). */
export function parseMixerEvent(
  value: unknown,
): { type: "event"; event: AnimationEvent } | { type: "complete"; event: CompleteEvent } | undefined {
  if (typeof value !== "object" || value === null) return undefined;
  const v = value as Record<string, unknown>;
  const num = (x: unknown) => (typeof x === "number" ? x : 0);
  const str = (x: unknown) => (typeof x === "string" ? x : "");
  const layer = num(v.layer);
  const animation = str(v.animation);
  if (v.type === "complete") return { type: "complete", event: { layer, animation } };
  if (v.type !== "event") return undefined;
  return {
    type: "event",
    event: { layer, animation, name: str(v.name), int: num(v.int), float: num(v.float), string: str(v.string) },
  };
}

/** An `Error` from whatever was thrown (wasm throws `Error`s; anything else is wrapped). */
export function toError(error: unknown): Error {
  return error instanceof Error ? error : new Error(String(error));
}

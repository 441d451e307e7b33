// The pin brush: while it is on, a drag in the viewport pins (or, in unpin mode or with
// Alt held, unpins) the selected slot's cloth vertices under the brush, in the pose shown
// (the setup pose: the brush turns it on, with the cloth overlay showing the pins in red).
// Each dab sends the vertices within the brush's radius to the core; a whole stroke is one
// undo step (Escape cancels it). A circle shows the brush's size under the pointer. The
// stroke mechanics are brush.ts's.
import type { Player } from "@gelenk/player";
import { attachBrush, type Brush, slotScreenVertices, type ViewportToolOptions } from "./brush.js";
import type { EditSession } from "./session.js";

export type PinMode = "pin" | "unpin";

export interface PinBrushSettings {
  mode: PinMode;
  /** Diameter in CSS pixels. */
  size: number;
}

export type PinBrush = Brush<PinBrushSettings>;

/** `onActivate`: main.ts shows the setup pose and the cloth overlay. */
export type PinBrushOptions = ViewportToolOptions;

export function attachPinBrush(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  options: PinBrushOptions,
): PinBrush {
  const settings: PinBrushSettings = { mode: "pin", size: 40 };
  return attachBrush<PinBrushSettings, { slot: number; pin: boolean }>(stage, canvas, session, options, {
    settings,
    cursorClasses: ["pin-cursor"],
    canvasClass: "pin-brush",
    start(event) {
      const slot = session.selectedSlot;
      const cloth = slot === undefined ? undefined : session.editor.slotCloth(slot);
      if (slot === undefined || !cloth) {
        options.error("Select a slot whose mesh is cloth (Add cloth) to paint its pins");
        return undefined;
      }
      const pin = (settings.mode === "pin") !== event.altKey;
      return { stroke: { slot, pin }, label: `${pin ? "Pin" : "Unpin"} vertices of ${cloth.name}` };
    },
    dab({ slot, pin }, x, y) {
      const vertices = slotScreenVertices(session, player, slot);
      if (!vertices) return;
      const r = settings.size / 2;
      const picked: number[] = [];
      vertices.forEach(([sx, sy], i) => {
        if (Math.hypot(sx - x, sy - y) <= r) picked.push(i);
      });
      if (picked.length === 0) return;
      session.run((e) => e.pinVertices(slot, Uint32Array.from(picked), pin));
    },
  });
}

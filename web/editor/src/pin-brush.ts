// The pin brush: while it is on, a drag in the viewport pins (or, in unpin mode or with
// Alt held, unpins) the selected slot's cloth vertices under the brush, in the pose shown
// (the setup pose: the brush turns it on, with the cloth overlay showing the pins in red).
// Each dab sends the vertices within the brush's radius to the core; a whole stroke is one
// undo step (Escape cancels it). A circle shows the brush's size under the pointer.
import type { Player } from "@gelenk/player";
import type { EditSession } from "./session.js";

export type PinMode = "pin" | "unpin";

export interface PinBrushSettings {
  mode: PinMode;
  /** Diameter in CSS pixels. */
  size: number;
}

export interface PinBrush {
  readonly settings: PinBrushSettings;
  readonly active: boolean;
  setActive(on: boolean): void;
  onToggle(listener: (on: boolean) => void): void;
}

export interface PinBrushOptions {
  /** The Space key pans: the brush leaves that drag alone. */
  spaceHeld(): boolean;
  /** The brush was turned on (main.ts shows the setup pose and the cloth overlay). */
  onActivate(): void;
  error(message: string): void;
}

const SVG = "http://www.w3.org/2000/svg";

export function attachPinBrush(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  options: PinBrushOptions,
): PinBrush {
  const settings: PinBrushSettings = { mode: "pin", size: 40 };
  const toggles: ((on: boolean) => void)[] = [];
  let active = false;

  const cursor = document.createElementNS(SVG, "svg");
  cursor.classList.add("brush-cursor", "pin-cursor");
  cursor.setAttribute("aria-hidden", "true");
  const ring = document.createElementNS(SVG, "circle");
  cursor.append(ring);
  cursor.style.display = "none";
  (canvas.parentElement ?? stage).append(cursor);

  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const showCursor = (x: number, y: number) => {
    cursor.style.display = "";
    ring.setAttribute("cx", String(x));
    ring.setAttribute("cy", String(y));
    ring.setAttribute("r", String(settings.size / 2));
  };

  let stroke: { pointer: number; slot: number; pin: boolean; x: number; y: number } | undefined;
  const dab = (x: number, y: number) => {
    if (!stroke) return;
    const slotName = session.editor.slots().find((s) => s.id === stroke?.slot)?.name;
    const vertices = slotName === undefined ? undefined : player.character.slotVertices(slotName);
    if (!vertices) return;
    const r = settings.size / 2;
    const picked: number[] = [];
    for (let i = 0; i + 1 < vertices.length; i += 2) {
      const [sx, sy] = player.toScreen(vertices[i] ?? 0, vertices[i + 1] ?? 0);
      if (Math.hypot(sx - x, sy - y) <= r) picked.push(i / 2);
    }
    if (picked.length === 0) return;
    const { slot, pin } = stroke;
    session.run((e) => e.pinVertices(slot, Uint32Array.from(picked), pin));
  };

  stage.addEventListener(
    "pointerdown",
    (event) => {
      if (!active || event.target !== canvas || event.button !== 0 || options.spaceHeld()) return;
      event.stopImmediatePropagation();
      event.preventDefault();
      const slot = session.selectedSlot;
      const cloth = slot === undefined ? undefined : session.editor.slotCloth(slot);
      if (slot === undefined || !cloth) {
        options.error("Select a slot whose mesh is cloth (Add cloth) to paint its pins");
        return;
      }
      const [x, y] = local(event);
      const pin = (settings.mode === "pin") !== event.altKey;
      stroke = { pointer: event.pointerId, slot, pin, x, y };
      canvas.setPointerCapture(event.pointerId);
      session.begin(`${pin ? "Pin" : "Unpin"} vertices of ${cloth.name}`);
      dab(x, y);
    },
    { capture: true },
  );
  stage.addEventListener(
    "pointermove",
    (event) => {
      if (!active) return;
      const [x, y] = local(event);
      if (event.target === canvas || stroke) showCursor(x, y);
      if (!stroke || event.pointerId !== stroke.pointer) return;
      event.stopImmediatePropagation();
      if (Math.hypot(x - stroke.x, y - stroke.y) < Math.max(settings.size * 0.1, 2)) return;
      stroke.x = x;
      stroke.y = y;
      dab(x, y);
    },
    { capture: true },
  );
  const finish = (event: PointerEvent | undefined, cancelled: boolean) => {
    if (!stroke || (event && event.pointerId !== stroke.pointer)) return;
    event?.stopImmediatePropagation();
    stroke = undefined;
    if (cancelled) session.cancel();
    else session.commit();
  };
  stage.addEventListener("pointerup", (event) => finish(event, false), { capture: true });
  stage.addEventListener("pointercancel", (event) => finish(event, false), { capture: true });
  canvas.addEventListener("pointerleave", () => {
    if (!stroke) cursor.style.display = "none";
  });
  window.addEventListener("keydown", (event) => {
    if (stroke && event.key === "Escape") finish(undefined, true);
  });

  return {
    settings,
    get active() {
      return active;
    },
    setActive(on: boolean) {
      if (on === active) return;
      if (!on) finish(undefined, false);
      active = on;
      canvas.classList.toggle("pin-brush", on);
      if (!on) cursor.style.display = "none";
      if (on) options.onActivate();
      for (const listener of toggles) listener(on);
    },
    onToggle(listener) {
      toggles.push(listener);
    },
  };
}

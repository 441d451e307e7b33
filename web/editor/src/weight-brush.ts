// The weight brush: while it is on, a drag in the viewport paints the selected bone's
// weight on the selected slot's mesh. Each dab sends the vertices under the brush (in the
// pose shown) with their falloff to the core, which adds, subtracts, smooths or replaces
// and keeps every vertex normalized; a whole stroke is one undo step (Escape cancels it).
// A circle shows the brush's size under the pointer.
import type { Player } from "@gelenk/player";
import type { EditSession } from "./session.js";

export type BrushMode = "add" | "subtract" | "smooth" | "replace";

export interface BrushSettings {
  mode: BrushMode;
  /** Diameter in CSS pixels. */
  size: number;
  /** 0–1: how much one dab changes a weight at the brush's centre. */
  strength: number;
  /** 0–1: the share of the radius over which the brush fades out (0: a hard edge). */
  falloff: number;
}

export interface WeightBrush {
  readonly settings: BrushSettings;
  readonly active: boolean;
  setActive(on: boolean): void;
  /** Calls `listener` when the brush is turned on or off. */
  onToggle(listener: (on: boolean) => void): void;
}

export interface WeightBrushOptions {
  /** The Space key pans: the brush leaves that drag alone. */
  spaceHeld(): boolean;
  /** The brush was turned on (main.ts shows the setup pose and the weights). */
  onActivate(): void;
  /** Says why nothing was painted. */
  error(message: string): void;
}

const SVG = "http://www.w3.org/2000/svg";

/** The falloff factor at distance `d` from the centre of a brush of radius `r`. */
export function brushFactor(d: number, r: number, falloff: number): number {
  if (d > r) return 0;
  const inner = r * (1 - Math.min(Math.max(falloff, 0), 1));
  if (d <= inner) return 1;
  const t = (d - inner) / (r - inner);
  return 1 - t * t * (3 - 2 * t);
}

export function attachWeightBrush(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  options: WeightBrushOptions,
): WeightBrush {
  const settings: BrushSettings = { mode: "add", size: 60, strength: 0.5, falloff: 0.5 };
  const toggles: ((on: boolean) => void)[] = [];
  let active = false;

  const cursor = document.createElementNS(SVG, "svg");
  cursor.classList.add("brush-cursor");
  cursor.setAttribute("aria-hidden", "true");
  const ring = document.createElementNS(SVG, "circle");
  const core = document.createElementNS(SVG, "circle");
  core.classList.add("brush-core");
  cursor.append(ring, core);
  cursor.style.display = "none";
  (canvas.parentElement ?? stage).append(cursor);

  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const showCursor = (x: number, y: number) => {
    const r = settings.size / 2;
    cursor.style.display = "";
    for (const c of [ring, core]) {
      c.setAttribute("cx", String(x));
      c.setAttribute("cy", String(y));
    }
    ring.setAttribute("r", String(r));
    core.setAttribute("r", String(Math.max(r * (1 - settings.falloff), 0)));
  };

  let stroke: { pointer: number; slot: number; bone: number; x: number; y: number } | undefined;
  const dab = (x: number, y: number) => {
    if (!stroke) return;
    const slotName = session.editor.slots().find((s) => s.id === stroke?.slot)?.name;
    const vertices = slotName === undefined ? undefined : player.character.slotVertices(slotName);
    if (!vertices) return;
    const r = settings.size / 2;
    const picked: number[] = [];
    const factors: number[] = [];
    for (let i = 0; i + 1 < vertices.length; i += 2) {
      const [sx, sy] = player.toScreen(vertices[i] ?? 0, vertices[i + 1] ?? 0);
      const f = brushFactor(Math.hypot(sx - x, sy - y), r, settings.falloff);
      if (f > 0) {
        picked.push(i / 2);
        factors.push(f);
      }
    }
    if (picked.length === 0) return;
    const { slot, bone } = stroke;
    session.run((e) =>
      e.paintWeights(
        slot,
        bone,
        settings.mode,
        settings.strength,
        Uint32Array.from(picked),
        Float32Array.from(factors),
      ),
    );
  };

  stage.addEventListener(
    "pointerdown",
    (event) => {
      if (!active || event.target !== canvas || event.button !== 0 || options.spaceHeld()) return;
      event.stopImmediatePropagation();
      event.preventDefault();
      const slot = session.selectedSlot;
      const bone = session.selectedBone();
      if (slot === undefined || !session.editor.slotMesh(slot)) {
        options.error("Select a slot with a mesh in the hierarchy to paint its weights");
        return;
      }
      if (!bone) {
        options.error("Select the bone whose weights to paint");
        return;
      }
      const [x, y] = local(event);
      stroke = { pointer: event.pointerId, slot, bone: bone.id, x, y };
      canvas.setPointerCapture(event.pointerId);
      session.begin(`Paint weights of ${bone.name}`);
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
      // A dab every few pixels along the stroke, not at every event.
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
      canvas.classList.toggle("weight-brush", on);
      if (!on) cursor.style.display = "none";
      if (on) options.onActivate();
      for (const listener of toggles) listener(on);
    },
    onToggle(listener) {
      toggles.push(listener);
    },
  };
}

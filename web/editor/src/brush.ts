// What the viewport's brushes (weights, pins) and the vertex tool share: the options they
// take, the pointer's place on the canvas, a slot's vertices on screen, and a brush's
// stroke mechanics. While a brush is on, a drag in the viewport is a stroke: a dab at the
// press and every few pixels after, the whole stroke one undo step (Escape cancels it). A
// circle shows the brush's size under the pointer.
import type { Player } from "@gelenk/player";
import type { EditSession } from "./session.js";

export const SVG = "http://www.w3.org/2000/svg";

export interface ViewportToolOptions {
  /** The Space key pans: the tool leaves that drag alone. */
  spaceHeld(): boolean;
  /** The tool was turned on (main.ts shows the setup pose and the overlay it needs). */
  onActivate(): void;
  /** Says why nothing was done. */
  error(message: string): void;
}

/** The pointer's place on the canvas, in CSS pixels. */
export function canvasPoint(canvas: HTMLCanvasElement, event: PointerEvent): [number, number] {
  const rect = canvas.getBoundingClientRect();
  return [event.clientX - rect.left, event.clientY - rect.top];
}

/** The slot's vertices on screen (in the pose shown), or undefined when it has none. */
export function slotScreenVertices(session: EditSession, player: Player, slot: number): [number, number][] | undefined {
  const name = session.editor.slots().find((s) => s.id === slot)?.name;
  const vertices = name === undefined ? undefined : player.character.slotVertices(name);
  if (!vertices) return undefined;
  const out: [number, number][] = [];
  for (let i = 0; i + 1 < vertices.length; i += 2) out.push(player.toScreen(vertices[i] ?? 0, vertices[i + 1] ?? 0));
  return out;
}

/**
 * Calls `press` for a primary-button press on the canvas while `active()` (not while Space
 * pans), before the viewport's own handlers, which it keeps from seeing the press.
 */
export function onCanvasPress(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  options: ViewportToolOptions,
  active: () => boolean,
  press: (event: PointerEvent) => void,
): void {
  stage.addEventListener(
    "pointerdown",
    (event) => {
      if (!active() || event.target !== canvas || event.button !== 0 || options.spaceHeld()) return;
      event.stopImmediatePropagation();
      event.preventDefault();
      press(event);
    },
    { capture: true },
  );
}

export interface Brush<S> {
  readonly settings: S;
  readonly active: boolean;
  setActive(on: boolean): void;
  /** Calls `listener` when the brush is turned on or off. */
  onToggle(listener: (on: boolean) => void): void;
}

/** What one brush adds to the shared mechanics; `S` is its settings, `T` what a stroke keeps. */
export interface BrushKind<S extends { size: number }, T> {
  /** The settings (`size`: the diameter in CSS pixels); the panels change them. */
  settings: S;
  /** The cursor's classes after `brush-cursor`. */
  cursorClasses: string[];
  /** The canvas's class while the brush is on. */
  canvasClass: string;
  /** Marks drawn in the cursor after its ring, placed at each move (radius `r`). */
  marks?: { element: SVGElement; place(x: number, y: number, r: number): void }[];
  /** A press starts a stroke: what it keeps and its undo step's label, or undefined (it said why). */
  start(event: PointerEvent): { stroke: T; label: string } | undefined;
  /** One dab at (x, y) on the canvas. */
  dab(stroke: T, x: number, y: number): void;
}

export function attachBrush<S extends { size: number }, T>(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  session: EditSession,
  options: ViewportToolOptions,
  kind: BrushKind<S, T>,
): Brush<S> {
  const settings = kind.settings;
  const toggles: ((on: boolean) => void)[] = [];
  let active = false;
  const marks = kind.marks ?? [];

  const cursor = document.createElementNS(SVG, "svg");
  cursor.classList.add("brush-cursor", ...kind.cursorClasses);
  cursor.setAttribute("aria-hidden", "true");
  const ring = document.createElementNS(SVG, "circle");
  cursor.append(ring, ...marks.map((m) => m.element));
  cursor.style.display = "none";
  (canvas.parentElement ?? stage).append(cursor);

  const showCursor = (x: number, y: number) => {
    const r = settings.size / 2;
    cursor.style.display = "";
    ring.setAttribute("cx", String(x));
    ring.setAttribute("cy", String(y));
    ring.setAttribute("r", String(r));
    for (const mark of marks) mark.place(x, y, r);
  };

  let stroke: { pointer: number; data: T; x: number; y: number } | undefined;

  const press = (event: PointerEvent) => {
    const started = kind.start(event);
    if (!started) return;
    const [x, y] = canvasPoint(canvas, event);
    stroke = { pointer: event.pointerId, data: started.stroke, x, y };
    canvas.setPointerCapture(event.pointerId);
    session.begin(started.label);
    kind.dab(started.stroke, x, y);
  };
  onCanvasPress(stage, canvas, options, () => active, press);
  stage.addEventListener(
    "pointermove",
    (event) => {
      if (!active) return;
      const [x, y] = canvasPoint(canvas, event);
      if (event.target === canvas || stroke) showCursor(x, y);
      if (!stroke || event.pointerId !== stroke.pointer) return;
      event.stopImmediatePropagation();
      // A dab every few pixels along the stroke, not at every event.
      if (Math.hypot(x - stroke.x, y - stroke.y) < Math.max(settings.size * 0.1, 2)) return;
      stroke.x = x;
      stroke.y = y;
      kind.dab(stroke.data, x, y);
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
      canvas.classList.toggle(kind.canvasClass, on);
      if (!on) cursor.style.display = "none";
      if (on) options.onActivate();
      for (const listener of toggles) listener(on);
    },
    onToggle(listener) {
      toggles.push(listener);
    },
  };
}

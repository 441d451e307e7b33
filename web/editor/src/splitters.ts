// Resizable sidebars: a splitter (role="separator") on the inner edge of each sidebar.
// Drag it, or focus it and press the arrows (Shift: bigger steps; Home/End: narrowest and
// widest), to change the sidebar's width; the viewport takes the rest (its canvas
// re-lays out: the player follows its element's size). Widths are remembered in
// localStorage.
import { el } from "./dom.js";

const STORAGE_KEY = "gelenk.panels";
const MIN = 160;
const MAX = 520;
/** The viewport keeps at least this much width (CSS px). */
const MIN_STAGE = 240;
const STEP = 10;
const BIG_STEP = 50;

export type Side = "left" | "right";
const DEFAULTS: Record<Side, number> = { left: 220, right: 260 };

export interface Splitters {
  width(side: Side): number;
  setWidth(side: Side, width: number): void;
}

function stored(): Partial<Record<Side, number>> {
  try {
    const raw = JSON.parse(localStorage.getItem(STORAGE_KEY) ?? "{}") as Record<string, unknown>;
    const out: Partial<Record<Side, number>> = {};
    for (const side of ["left", "right"] as const) {
      const w = raw[side];
      if (typeof w === "number" && Number.isFinite(w)) out[side] = w;
    }
    return out;
  } catch {
    return {};
  }
}

export function attachSplitters(workspace: HTMLElement): Splitters {
  const widths: Record<Side, number> = { ...DEFAULTS, ...stored() };
  const handles = {} as Record<Side, HTMLElement>;
  const clamp = (side: Side, w: number) => {
    const other = side === "left" ? widths.right : widths.left;
    const room = workspace.clientWidth > 0 ? workspace.clientWidth - other - MIN_STAGE : MAX;
    return Math.round(Math.max(MIN, Math.min(MAX, room, w)));
  };
  const apply = () => {
    workspace.style.setProperty("--left-width", `${widths.left}px`);
    workspace.style.setProperty("--right-width", `${widths.right}px`);
    for (const side of ["left", "right"] as const) {
      handles[side]?.setAttribute("aria-valuenow", String(widths[side]));
    }
  };
  const setWidth = (side: Side, w: number) => {
    widths[side] = clamp(side, w);
    apply();
    try {
      localStorage.setItem(STORAGE_KEY, JSON.stringify(widths));
    } catch {
      // Private modes may refuse storage; the width still applies now.
    }
  };
  for (const side of ["left", "right"] as const) {
    const handle = el("div", {
      class: `splitter ${side}`,
      id: `splitter-${side}`,
      role: "separator",
      tabindex: "0",
      "aria-orientation": "vertical",
      "aria-valuemin": String(MIN),
      "aria-valuemax": String(MAX),
      "aria-label": side === "left" ? "Width of the document sidebar" : "Width of the properties sidebar",
      title: "Drag to resize (or focus and press ← →; Shift: bigger steps)",
    });
    handles[side] = handle;
    // Moving the splitter right widens the left sidebar and narrows the right one.
    const sign = side === "left" ? 1 : -1;
    let drag: { x: number; width: number; id: number } | undefined;
    handle.addEventListener("pointerdown", (event) => {
      if (event.button !== 0) return;
      event.preventDefault();
      drag = { x: event.clientX, width: widths[side], id: event.pointerId };
      handle.setPointerCapture(event.pointerId);
      handle.classList.add("dragging");
    });
    handle.addEventListener("pointermove", (event) => {
      if (!drag || event.pointerId !== drag.id) return;
      setWidth(side, drag.width + sign * (event.clientX - drag.x));
    });
    const end = (event: PointerEvent) => {
      if (!drag || event.pointerId !== drag.id) return;
      drag = undefined;
      handle.classList.remove("dragging");
    };
    handle.addEventListener("pointerup", end);
    handle.addEventListener("pointercancel", end);
    handle.addEventListener("keydown", (event) => {
      const step = event.shiftKey ? BIG_STEP : STEP;
      const by: Record<string, number> = { ArrowLeft: -step * sign, ArrowRight: step * sign };
      if (event.key in by) setWidth(side, widths[side] + (by[event.key] ?? 0));
      else if (event.key === "Home") setWidth(side, MIN);
      else if (event.key === "End") setWidth(side, MAX);
      else return;
      event.preventDefault();
      event.stopPropagation();
    });
    workspace.append(handle);
  }
  // Stored widths may not fit a smaller window: clamp them once laid out.
  apply();
  requestAnimationFrame(() => {
    for (const side of ["left", "right"] as const) widths[side] = clamp(side, widths[side]);
    apply();
  });
  return { width: (side) => widths[side], setWidth };
}

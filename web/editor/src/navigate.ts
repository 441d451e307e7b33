// Viewport navigation: the wheel zooms to the pointer, the middle button or Space + drag
// pans, F fits the character. Presses that pan never reach the tools (the listeners run
// on the stage in the capture phase, before the canvas's own). A tap of Space that did
// not pan still plays or pauses (`onSpaceTap`). Space belongs to the viewport while the
// pointer is over it, even when a toolbar button has the focus.
import type { Camera } from "./camera.js";
import { typing } from "./keys.js";

export interface Navigation {
  /** Whether Space is held (the next press pans). */
  readonly spaceHeld: boolean;
}

/** Wheel pixels per doubling of the zoom. */
const WHEEL_PER_DOUBLING = 500;

export function attachNavigation(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  camera: Camera,
  onSpaceTap: () => void,
): Navigation {
  const state = { spaceHeld: false };
  let panned = false;
  let drag: { x: number; y: number; id: number } | undefined;
  const local = (event: MouseEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const cursor = () => {
    canvas.classList.toggle("panning", drag !== undefined);
    canvas.classList.toggle("pan-ready", state.spaceHeld && drag === undefined);
  };

  let overCanvas = false;
  canvas.addEventListener("pointerenter", () => {
    overCanvas = true;
  });
  canvas.addEventListener("pointerleave", () => {
    overCanvas = false;
  });
  canvas.addEventListener(
    "wheel",
    (event) => {
      event.preventDefault();
      // Lines (Firefox) and pages are far coarser than pixels.
      const unit = event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1;
      const [x, y] = local(event);
      camera.zoomAt(x, y, 2 ** (-(event.deltaY * unit) / WHEEL_PER_DOUBLING));
    },
    { passive: false },
  );
  stage.addEventListener(
    "pointerdown",
    (event) => {
      if (event.target !== canvas) return;
      if (!(event.button === 1 || (event.button === 0 && state.spaceHeld))) return;
      event.preventDefault();
      event.stopImmediatePropagation();
      drag = { x: event.clientX, y: event.clientY, id: event.pointerId };
      panned = true;
      canvas.setPointerCapture(event.pointerId);
      cursor();
    },
    { capture: true },
  );
  stage.addEventListener(
    "pointermove",
    (event) => {
      if (!drag || event.pointerId !== drag.id) return;
      event.stopImmediatePropagation();
      camera.pan(event.clientX - drag.x, event.clientY - drag.y);
      drag = { ...drag, x: event.clientX, y: event.clientY };
    },
    { capture: true },
  );
  const end = (event: PointerEvent) => {
    if (!drag || event.pointerId !== drag.id) return;
    event.stopImmediatePropagation();
    drag = undefined;
    cursor();
  };
  stage.addEventListener("pointerup", end, { capture: true });
  stage.addEventListener("pointercancel", end, { capture: true });
  // Linux pastes and Windows autoscrolls on a middle click; a pan is neither.
  canvas.addEventListener("mousedown", (event) => {
    if (event.button === 1) event.preventDefault();
  });
  canvas.addEventListener("auxclick", (event) => event.preventDefault());

  window.addEventListener("keydown", (event) => {
    if (typing(event.target) || event.ctrlKey || event.metaKey || event.altKey) return;
    const here = event.target === document.body || event.target === canvas;
    if (event.code === "Space" && (here || overCanvas)) {
      event.preventDefault();
      // With the pointer on the viewport, Space is for the viewport, not a focused button.
      if (!here && document.activeElement instanceof HTMLElement) document.activeElement.blur();
      if (!event.repeat) {
        state.spaceHeld = true;
        panned = false;
        cursor();
      }
    } else if (event.key === "f" || event.key === "F") {
      event.preventDefault();
      camera.fit();
    }
  });
  window.addEventListener("keyup", (event) => {
    if (event.code !== "Space" || !state.spaceHeld) return;
    state.spaceHeld = false;
    cursor();
    if (!panned) onSpaceTap();
  });
  window.addEventListener("blur", () => {
    state.spaceHeld = false;
    cursor();
  });
  return state;
}

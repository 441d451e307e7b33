// The bone tool (B): a drag in the viewport draws a new bone from the press to the release
// point, a child of the selected bone (or of the root); the new bone is selected, so the
// next drag continues the chain. One command, one undo step. A click without a drag
// selects the bone under the pointer (to choose the next parent). While dragging, a
// rubber band shows the bone to be; the document changes only on release.
import type { Player } from "@gelenk/player";
import type { Navigation } from "./navigate.js";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";

const CLICK_SLOP = 4;
const PICK_RADIUS = 8;
const SVG = "http://www.w3.org/2000/svg";

export interface BoneTool {
  active: boolean;
}

/** "bone", "bone2", … the first name no bone has. */
export function freeName(base: string, taken: readonly string[]): string {
  const names = new Set(taken);
  if (!names.has(base)) return base;
  let n = 2;
  while (names.has(`${base}${n}`)) n++;
  return `${base}${n}`;
}

export function attachBoneTool(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  view: OverlayView,
  nav: Navigation,
): BoneTool {
  const tool: BoneTool = { active: false };
  const band = document.createElementNS(SVG, "svg");
  band.classList.add("bone-band");
  band.setAttribute("aria-hidden", "true");
  const line = document.createElementNS(SVG, "line");
  const head = document.createElementNS(SVG, "circle");
  head.setAttribute("r", "4");
  band.append(line, head);
  band.style.display = "none";
  // Over the canvas, in its coordinates.
  (canvas.parentElement ?? stage).append(band);

  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  let press: { x: number; y: number; id: number } | undefined;
  const show = (x: number, y: number) => {
    if (!press) return;
    band.style.display = "";
    line.setAttribute("x1", String(press.x));
    line.setAttribute("y1", String(press.y));
    line.setAttribute("x2", String(x));
    line.setAttribute("y2", String(y));
    head.setAttribute("cx", String(press.x));
    head.setAttribute("cy", String(press.y));
  };

  stage.addEventListener(
    "pointerdown",
    (event) => {
      if (!tool.active || event.target !== canvas || event.button !== 0 || nav.spaceHeld) return;
      event.stopImmediatePropagation();
      const [x, y] = local(event);
      press = { x, y, id: event.pointerId };
      canvas.setPointerCapture(event.pointerId);
    },
    { capture: true },
  );
  stage.addEventListener(
    "pointermove",
    (event) => {
      if (!tool.active) return;
      if (press && event.pointerId === press.id) {
        event.stopImmediatePropagation();
        show(...local(event));
      }
    },
    { capture: true },
  );
  const finish = (event: PointerEvent, cancelled: boolean) => {
    if (!press || event.pointerId !== press.id) return;
    event.stopImmediatePropagation();
    const start = press;
    press = undefined;
    band.style.display = "none";
    if (cancelled) return;
    const [x, y] = local(event);
    if (Math.hypot(x - start.x, y - start.y) <= CLICK_SLOP) {
      view.select(pick(x, y), event.shiftKey);
      return;
    }
    const [x0, y0] = player.toWorld(start.x, start.y);
    const [x1, y1] = player.toWorld(x, y);
    const bones = session.bones();
    const parent = session.selectedBone() ?? bones.find((b) => b.parent === undefined);
    const name = freeName(
      "bone",
      bones.map((b) => b.name),
    );
    const rotation = (Math.atan2(y1 - y0, x1 - x0) * 180) / Math.PI;
    const length = Math.hypot(x1 - x0, y1 - y0);
    const change = session.run((e) => e.addBone(parent?.id, name, x0, y0, true, rotation, length));
    if (change?.created !== undefined) session.selectBone(change.created);
  };
  stage.addEventListener("pointerup", (event) => finish(event, false), { capture: true });
  stage.addEventListener("pointercancel", (event) => finish(event, true), { capture: true });

  const pick = (x: number, y: number): number | undefined => {
    const [wx, wy] = player.toWorld(x, y);
    const [ex] = player.toWorld(x + PICK_RADIUS, y);
    const name = player.character.pickBone(wx, wy, Math.abs(ex - wx));
    const index = name === undefined ? -1 : view.boneNames.indexOf(name);
    return index < 0 ? undefined : index;
  };
  return tool;
}

// Box select (the Select tool, bones shown): a drag that starts on empty space draws a
// rectangle and, on release, selects every bone whose line (origin to tip, as the bones
// overlay draws it) touches the rectangle; Shift adds them to the selection. Presses on a
// bone are the Select tool's click (or, on a selected bone, the transform tool's drag), and
// presses the reach tool takes (the right hand in the preview) are its own. Escape drops
// the box. Locked bones are left out.
import { worldTransforms } from "@gelenk/core";
import type { Player } from "@gelenk/player";
import type { OverlayView } from "./overlays.js";
import type { ReachTool } from "./reach-tool.js";
import type { EditSession } from "./session.js";

const PICK_RADIUS = 8;
const CLICK_SLOP = 4;

export interface BoxSelectOptions {
  /** Whether a press on empty space may start a box (Select tool on, bones shown). */
  enabled(): boolean;
}

type Rect = { left: number; top: number; right: number; bottom: number };

/** Whether the segment (x0, y0)–(x1, y1) touches the rectangle (Liang–Barsky clipping). */
export function segmentInRect(x0: number, y0: number, x1: number, y1: number, r: Rect): boolean {
  let t0 = 0;
  let t1 = 1;
  const dx = x1 - x0;
  const dy = y1 - y0;
  const edges: [number, number][] = [
    [-dx, x0 - r.left],
    [dx, r.right - x0],
    [-dy, y0 - r.top],
    [dy, r.bottom - y0],
  ];
  for (const [p, q] of edges) {
    if (p === 0) {
      if (q < 0) return false;
    } else {
      const t = q / p;
      if (p < 0) t0 = Math.max(t0, t);
      else t1 = Math.min(t1, t);
      if (t0 > t1) return false;
    }
  }
  return true;
}

export function attachBoxSelect(
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  view: OverlayView,
  reach: ReachTool,
  options: BoxSelectOptions,
): void {
  const box = document.createElement("div");
  box.className = "select-box";
  box.id = "select-box";
  box.setAttribute("aria-hidden", "true");
  box.hidden = true;
  canvas.after(box);

  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const onBone = (x: number, y: number): boolean => {
    const [wx, wy] = player.toWorld(x, y);
    const [ex] = player.toWorld(x + PICK_RADIUS, y);
    return player.character.pickBone(wx, wy, Math.abs(ex - wx)) !== undefined;
  };
  let press: { x: number; y: number; id: number; shown: boolean } | undefined;
  const rectOf = (p: { x: number; y: number }, x: number, y: number): Rect => {
    return { left: Math.min(p.x, x), top: Math.min(p.y, y), right: Math.max(p.x, x), bottom: Math.max(p.y, y) };
  };

  /** The bones (indices) whose line touches `r` (CSS px on the canvas). */
  const bonesIn = (r: Rect): number[] => {
    const bones = session.bones();
    const m = worldTransforms(player.core, player.character).slice();
    const found: number[] = [];
    for (const bone of bones) {
      if (session.boneLocked(bone.id)) continue;
      const i = bone.index * 6;
      if (i + 6 > m.length) continue;
      const [a, c, x, y] = [m[i], m[i + 2], m[i + 4], m[i + 5]];
      const [x0, y0] = player.toScreen(x, y);
      const [x1, y1] = player.toScreen(x + a * bone.length, y + c * bone.length);
      if (segmentInRect(x0, y0, x1, y1, r)) found.push(bone.index);
    }
    return found;
  };

  canvas.addEventListener("pointerdown", (event) => {
    // The reach tool listens first: when it took the press, this is its drag.
    press = undefined;
    if (event.button !== 0 || reach.active || !options.enabled() || !view.isShown("bones")) return;
    const [x, y] = local(event);
    if (onBone(x, y)) return;
    press = { x, y, id: event.pointerId, shown: false };
  });
  canvas.addEventListener("pointermove", (event) => {
    if (!press || event.pointerId !== press.id) return;
    const [x, y] = local(event);
    if (!press.shown) {
      if (Math.hypot(x - press.x, y - press.y) <= CLICK_SLOP) return;
      press.shown = true;
      canvas.setPointerCapture(event.pointerId);
      box.hidden = false;
    }
    const r = rectOf(press, x, y);
    box.style.left = `${r.left}px`;
    box.style.top = `${r.top}px`;
    box.style.width = `${r.right - r.left}px`;
    box.style.height = `${r.bottom - r.top}px`;
  });
  const finish = (event: PointerEvent, cancelled: boolean) => {
    const p = press;
    if (!p || event.pointerId !== p.id) return;
    press = undefined;
    box.hidden = true;
    if (cancelled || !p.shown) return;
    const found = bonesIn(rectOf(p, ...local(event)));
    if (!event.shiftKey) view.select(undefined);
    for (const bone of found) {
      if (!view.selection.includes(bone)) view.select(bone, true);
    }
  };
  canvas.addEventListener("pointerup", (event) => finish(event, false));
  canvas.addEventListener("pointercancel", (event) => finish(event, true));
  window.addEventListener("keydown", (event) => {
    if (event.key !== "Escape" || !press) return;
    press = undefined;
    box.hidden = true;
  });
}

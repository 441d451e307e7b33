// Hovering and clicking bones in the viewport: while the Bones overlay shows, the bone
// under the pointer is highlighted and a click selects it (Shift adds or removes it; a
// click on nothing clears). A press the reach tool takes (on the right hand) is a drag,
// never a selection. Bones locked in the hierarchy are neither hovered nor picked.
import type { Player } from "@gelenk/player";
import type { OverlayView } from "./overlays.js";
import type { ReachTool } from "./reach-tool.js";

/** How near a bone the pointer must be to pick it, and how far a click may wander (CSS px). */
const PICK_RADIUS = 8;
const CLICK_SLOP = 4;

export function attachSelectTool(
  canvas: HTMLCanvasElement,
  player: Player,
  view: OverlayView,
  reach: ReachTool,
  /** Whether a bone (an index into `view.boneNames`) is locked. */
  locked: (bone: number) => boolean = () => false,
): void {
  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const pick = (event: PointerEvent): number | undefined => {
    const [x, y] = local(event);
    const [wx, wy] = player.toWorld(x, y);
    const [ex] = player.toWorld(x + PICK_RADIUS, y);
    const name = player.character.pickBone(wx, wy, Math.abs(ex - wx));
    const index = name === undefined ? -1 : view.boneNames.indexOf(name);
    return index < 0 || locked(index) ? undefined : index;
  };
  const hover = (bone: number | undefined) => {
    view.setHover(bone);
    canvas.style.cursor = bone === undefined ? "" : "pointer";
  };
  let press: { x: number; y: number } | undefined;
  canvas.addEventListener("pointermove", (event) => {
    hover(view.isShown("bones") && !reach.active ? pick(event) : undefined);
  });
  canvas.addEventListener("pointerleave", () => hover(undefined));
  canvas.addEventListener("pointerdown", (event) => {
    // The reach tool listens first: when it took the press, this is its drag.
    press = reach.active || event.button !== 0 ? undefined : { x: event.clientX, y: event.clientY };
  });
  canvas.addEventListener("pointerup", (event) => {
    const start = press;
    press = undefined;
    if (!start || !view.isShown("bones")) return;
    if (Math.hypot(event.clientX - start.x, event.clientY - start.y) > CLICK_SLOP) return;
    view.select(pick(event), event.shiftKey);
  });
}

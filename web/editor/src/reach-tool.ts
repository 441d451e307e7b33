// Dragging the character's hand: while the pointer is down on the viewport, the right
// arm's IK ("reach_right") reaches for it; on release the arm goes back to its animation.
// The first of the editor's tools; later ones follow the same pointer-down/move/up shape.
import type { Player } from "@gelenk/player";

/** The IK constraint the drag drives, and how near the hand a press must be (CSS px). */
const CONSTRAINT = "reach_right";
const GRAB_RADIUS = 40;

export interface ReachTool {
  /** Whether the hand is being dragged. */
  readonly active: boolean;
}

export function attachReachTool(canvas: HTMLCanvasElement, player: Player): ReachTool {
  const tool = { active: false };
  if (!player.project.ikNames().includes(CONSTRAINT)) return tool;
  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const reach = (event: PointerEvent) => {
    const [x, y] = player.toWorld(...local(event));
    player.character.setIkTarget(CONSTRAINT, x, y);
  };
  canvas.addEventListener("pointerdown", (event) => {
    const hand = player.character.boneWorldPosition("hand_right");
    if (!hand) return;
    const [hx, hy] = player.toScreen(hand[0], hand[1]);
    const [px, py] = local(event);
    if (Math.hypot(px - hx, py - hy) > GRAB_RADIUS) return;
    tool.active = true;
    canvas.setPointerCapture(event.pointerId);
    player.character.setIkMix(CONSTRAINT, 1);
    reach(event);
  });
  canvas.addEventListener("pointermove", (event) => {
    if (tool.active) reach(event);
  });
  const release = () => {
    if (!tool.active) return;
    tool.active = false;
    player.character.setIkMix(CONSTRAINT, undefined);
    player.character.clearIkTarget(CONSTRAINT);
  };
  canvas.addEventListener("pointerup", release);
  canvas.addEventListener("pointercancel", release);
  return tool;
}

// Moving and rotating bones in the viewport (the Select tool, on the setup pose with the
// bones shown): press on a selected bone and drag. A plain drag moves the bone (its
// origin follows the pointer), Ctrl (⌘ on a Mac) at the press rotates it about its origin
// instead, and Shift snaps (whole units for a move, 15° steps for a rotation). The whole
// drag is one undo step; Escape puts the bone back. Dragging an IK target moves it and
// the chain follows, since the setup pose is solved. A press without a drag is a click and
// selects as the Select tool does; a press on a bone not selected is the Select tool's.
import { boneWorld } from "@gelenk/core";
import type { Player } from "@gelenk/player";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";

/** How near a bone the pointer must be to grab it, and how far a click may wander (CSS px). */
const PICK_RADIUS = 8;
const CLICK_SLOP = 4;
/** Shift while rotating snaps to this many degrees. */
const ROTATE_SNAP = 15;

export interface TransformTool {
  /** Whether a bone is being dragged. */
  readonly active: boolean;
}

export interface TransformOptions {
  /** Whether presses may move bones now (the Select tool is on, in setup mode, bones shown). */
  enabled(): boolean;
  /** Space is held (a drag then pans). */
  spaceHeld(): boolean;
}

interface Drag {
  pointer: number;
  /** Where the press was, in CSS px from the canvas's top left, and in the world. */
  x: number;
  y: number;
  world: [number, number];
  bone: number;
  name: string;
  index: number;
  rotate: boolean;
  started: boolean;
  /** Set when the drag starts: the bone's setup values and the parent's world basis. */
  x0: number;
  y0: number;
  rotation0: number;
  /** The inverse of the parent's world 2×2 matrix (world delta → parent-space delta). */
  inverse: [number, number, number, number];
  /** +1, or −1 when the parent mirrors (a world turn is then the opposite local turn). */
  turn: number;
  origin: [number, number];
  /** The pointer's angle about the origin last time, and the turn accumulated (degrees). */
  angle: number;
  turned: number;
}

export function attachTransformTool(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  view: OverlayView,
  options: TransformOptions,
): TransformTool {
  let drag: Drag | undefined;
  const tool = {
    get active() {
      return drag?.started ?? false;
    },
  };
  const local = (event: PointerEvent): [number, number] => {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  };
  const pick = (x: number, y: number): number | undefined => {
    const [wx, wy] = player.toWorld(x, y);
    const [ex] = player.toWorld(x + PICK_RADIUS, y);
    const name = player.character.pickBone(wx, wy, Math.abs(ex - wx));
    const index = name === undefined ? -1 : view.boneNames.indexOf(name);
    return index < 0 ? undefined : index;
  };
  const world = (name: string) => boneWorld(player.core, player.project, player.character, name);

  /** Reads the bone's setup values and its parent's world basis, and opens the transaction. */
  const start = (d: Drag): boolean => {
    const bone = session.boneById(d.bone);
    const own = world(d.name);
    if (!bone || !own) return false;
    const parent = bone.parent === undefined ? undefined : session.boneById(bone.parent);
    const basis = parent ? world(parent.name) : undefined;
    const [a, b, c, dd] = basis ? [basis.a, basis.b, basis.c, basis.d] : [1, 0, 0, 1];
    const det = a * dd - b * c;
    if (Math.abs(det) < 1e-9) return false;
    d.inverse = [dd / det, -b / det, -c / det, a / det];
    d.turn = bone.inherit === "normal" && det < 0 ? -1 : 1;
    d.x0 = bone.x;
    d.y0 = bone.y;
    d.rotation0 = bone.rotation;
    d.origin = [own.x, own.y];
    d.angle = Math.atan2(d.world[1] - own.y, d.world[0] - own.x);
    d.turned = 0;
    d.started = true;
    session.begin(`${d.rotate ? "Rotate" : "Move"} ${d.name}`);
    return true;
  };

  const round = (value: number, snap: number | undefined) =>
    snap === undefined ? Number(value.toFixed(2)) : Math.round(value / snap) * snap;

  const set = (d: Drag, property: "x" | "y" | "rotation", value: number) => {
    const bone = session.boneById(d.bone);
    if (bone && bone[property] !== value) session.run((e) => e.setBone(d.bone, property, value));
  };

  const follow = (d: Drag, event: PointerEvent) => {
    const [wx, wy] = player.toWorld(...local(event));
    if (d.rotate) {
      const angle = Math.atan2(wy - d.origin[1], wx - d.origin[0]);
      let delta = angle - d.angle;
      if (delta > Math.PI) delta -= 2 * Math.PI;
      if (delta < -Math.PI) delta += 2 * Math.PI;
      d.angle = angle;
      d.turned += (delta * 180) / Math.PI;
      const rotation = d.rotation0 + d.turn * d.turned;
      set(d, "rotation", round(rotation, event.shiftKey ? ROTATE_SNAP : undefined));
      return;
    }
    const dx = wx - d.world[0];
    const dy = wy - d.world[1];
    const [ia, ib, ic, id] = d.inverse;
    const snap = event.shiftKey ? 1 : undefined;
    set(d, "x", round(d.x0 + ia * dx + ib * dy, snap));
    set(d, "y", round(d.y0 + ic * dx + id * dy, snap));
  };

  stage.addEventListener(
    "pointerdown",
    (event) => {
      if (drag || event.target !== canvas || event.button !== 0 || options.spaceHeld() || !options.enabled()) return;
      const [x, y] = local(event);
      const index = pick(x, y);
      // Only a selected bone is grabbed; a press elsewhere is the Select tool's (or the reach tool's).
      if (index === undefined || !view.selection.includes(index)) return;
      const bone = session.bones()[index];
      if (!bone) return;
      event.stopImmediatePropagation();
      canvas.setPointerCapture(event.pointerId);
      drag = {
        pointer: event.pointerId,
        x,
        y,
        world: player.toWorld(x, y),
        bone: bone.id,
        name: bone.name,
        index,
        rotate: event.ctrlKey || event.metaKey,
        started: false,
        x0: 0,
        y0: 0,
        rotation0: 0,
        inverse: [1, 0, 0, 1],
        turn: 1,
        origin: [0, 0],
        angle: 0,
        turned: 0,
      };
    },
    { capture: true },
  );
  stage.addEventListener(
    "pointermove",
    (event) => {
      const d = drag;
      if (!d || event.pointerId !== d.pointer) return;
      event.stopImmediatePropagation();
      if (!d.started) {
        const [x, y] = local(event);
        if (Math.hypot(x - d.x, y - d.y) <= CLICK_SLOP) return;
        if (!start(d)) {
          drag = undefined;
          return;
        }
      }
      follow(d, event);
    },
    { capture: true },
  );
  const finish = (event: PointerEvent, cancelled: boolean) => {
    const d = drag;
    if (!d || event.pointerId !== d.pointer) return;
    event.stopImmediatePropagation();
    drag = undefined;
    if (d.started) {
      if (cancelled) session.cancel();
      else session.commit();
    } else if (!cancelled) {
      // A click on a selected bone: what the Select tool does with it.
      view.select(d.index, event.shiftKey);
    }
  };
  stage.addEventListener("pointerup", (event) => finish(event, false), { capture: true });
  stage.addEventListener("pointercancel", (event) => finish(event, true), { capture: true });
  window.addEventListener("keydown", (event) => {
    if (event.key !== "Escape" || !drag) return;
    const d = drag;
    drag = undefined;
    if (d.started) session.cancel();
  });

  // A selected bone under the pointer can be dragged: show it (after the Select tool's hover).
  canvas.addEventListener("pointermove", (event) => {
    if (drag || !options.enabled()) return;
    const index = pick(...local(event));
    if (index !== undefined && view.selection.includes(index)) {
      canvas.style.cursor = event.ctrlKey || event.metaKey ? "alias" : "move";
    }
  });
  return tool;
}

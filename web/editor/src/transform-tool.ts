// Moving and rotating bones in the viewport (the Select tool, on the setup pose with the
// bones shown): press on a selected bone and drag. A plain drag moves the bone (its
// origin follows the pointer), Ctrl (⌘ on a Mac) at the press rotates it about its origin
// instead, and Shift snaps (whole units for a move, 15° steps for a rotation). The whole
// drag is one undo step; Escape puts the bone back. Dragging an IK target moves it and
// the chain follows, since the setup pose is solved. A press without a drag is a click and
// selects as the Select tool does; a press on a bone not selected is the Select tool's.
// A bone locked in the hierarchy is never grabbed. In animate mode the same drags start
// from the posed bone and write keys at the playhead (animate/bone-edit.ts).
//
// The gizmo's handles (gizmo.ts) come first: its square moves, its ring rotates, its
// squares on the ring scale along the bone's x or y axis (Shift: steps of 0.1) or, with
// Alt, shear that axis (Shift: 15°). Each drag is one undo step; Escape cancels it.
import { boneWorld } from "@gelenk/core";
import type { Player } from "@gelenk/player";
import { boneValues, setBoneValue } from "./animate/bone-edit.js";
import type { Gizmo, GizmoHandle } from "./gizmo.js";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";

/** How near a bone the pointer must be to grab it, and how far a click may wander (CSS px). */
const PICK_RADIUS = 8;
const CLICK_SLOP = 4;
/** Shift while rotating (or shearing) snaps to this many degrees, while scaling to this step. */
const ROTATE_SNAP = 15;
const SCALE_SNAP = 0.1;

/** What a drag changes. */
export type DragMode = "move" | "rotate" | "scaleX" | "scaleY" | "shearX" | "shearY";
const LABELS: Record<DragMode, string> = {
  move: "Move",
  rotate: "Rotate",
  scaleX: "Scale",
  scaleY: "Scale",
  shearX: "Shear",
  shearY: "Shear",
};

export interface TransformTool {
  /** Whether a bone is being dragged. */
  readonly active: boolean;
}

export interface TransformOptions {
  /** Whether presses may move bones now (the Select tool is on, in setup mode, bones shown). */
  enabled(): boolean;
  /** Space is held (a drag then pans). */
  spaceHeld(): boolean;
  /** The primary selected bone's handles, tried before the bones. */
  gizmo?: Gizmo;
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
  mode: DragMode;
  /** The gizmo handle pressed (undefined: the bone itself). */
  handle: GizmoHandle | undefined;
  started: boolean;
  /** Set when the drag starts: the bone's setup values and the parent's world basis. */
  x0: number;
  y0: number;
  rotation0: number;
  /** The value a scale or shear drag starts from, and the press's distance along the axis (CSS px). */
  value0: number;
  along0: number;
  /** The axis scaled, on screen (unit). */
  axis: [number, number];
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
    const bone = index < 0 ? undefined : session.bones()[index];
    return bone === undefined || session.boneLocked(bone.id) ? undefined : index;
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
    const values = boneValues(session, bone);
    d.x0 = values.x;
    d.y0 = values.y;
    d.rotation0 = values.rotation;
    d.origin = [own.x, own.y];
    d.angle = Math.atan2(d.world[1] - own.y, d.world[0] - own.x);
    d.turned = 0;
    if (d.mode !== "move" && d.mode !== "rotate") {
      d.value0 = values[d.mode];
      const [axisX, axisY] = d.mode === "scaleX" || d.mode === "shearX" ? [own.a, own.c] : [own.b, own.d];
      const l = Math.hypot(axisX, axisY) || 1;
      d.axis = [axisX / l, -axisY / l];
      const [sx, sy] = player.toScreen(own.x, own.y);
      d.along0 = (d.x - sx) * d.axis[0] + (d.y - sy) * d.axis[1];
      if (Math.abs(d.along0) < 4) return false;
    }
    d.started = true;
    options.gizmo?.setActive(d.handle);
    session.begin(`${LABELS[d.mode]} ${d.name}`);
    return true;
  };

  const round = (value: number, snap: number | undefined) =>
    snap === undefined ? Number(value.toFixed(2)) : Math.round(value / snap) * snap;

  const set = (
    d: Drag,
    property: "x" | "y" | "rotation" | "scaleX" | "scaleY" | "shearX" | "shearY",
    value: number,
  ) => {
    const bone = session.boneById(d.bone);
    if (bone && boneValues(session, bone)[property] !== value) setBoneValue(session, bone, property, value);
  };

  const follow = (d: Drag, event: PointerEvent) => {
    const [px, py] = local(event);
    const [wx, wy] = player.toWorld(px, py);
    if (d.mode === "rotate" || d.mode === "shearX" || d.mode === "shearY") {
      const angle = Math.atan2(wy - d.origin[1], wx - d.origin[0]);
      let delta = angle - d.angle;
      if (delta > Math.PI) delta -= 2 * Math.PI;
      if (delta < -Math.PI) delta += 2 * Math.PI;
      d.angle = angle;
      d.turned += (delta * 180) / Math.PI;
      const snap = event.shiftKey ? ROTATE_SNAP : undefined;
      if (d.mode === "rotate") set(d, "rotation", round(d.rotation0 + d.turn * d.turned, snap));
      else set(d, d.mode, round(d.value0 + d.turn * d.turned, snap));
      return;
    }
    if (d.mode === "scaleX" || d.mode === "scaleY") {
      const [sx, sy] = player.toScreen(d.origin[0], d.origin[1]);
      const along = (px - sx) * d.axis[0] + (py - sy) * d.axis[1];
      let value = (d.value0 * along) / d.along0;
      value = event.shiftKey ? Math.round(value / SCALE_SNAP) * SCALE_SNAP : Number(value.toFixed(3));
      // A zero scale collapses the bone (and cannot be scaled back by dragging).
      if (Math.abs(value) < 0.01) value = (Math.sign(value) || 1) * (event.shiftKey ? SCALE_SNAP : 0.01);
      set(d, d.mode, Number(value.toFixed(6)));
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
      const rotate = event.ctrlKey || event.metaKey;
      // The gizmo's handles first (Ctrl+drag always turns the bone under the pointer).
      const handle = rotate ? undefined : options.gizmo?.hit(x, y);
      const frame = handle ? options.gizmo?.frame() : undefined;
      const index = frame ? session.boneById(frame.bone)?.index : pick(x, y);
      // Only a selected bone is grabbed; a press elsewhere is the Select tool's (or the reach tool's).
      if (index === undefined || !view.selection.includes(index)) return;
      const bone = session.bones()[index];
      if (!bone) return;
      const mode: DragMode =
        handle === undefined
          ? rotate
            ? "rotate"
            : "move"
          : handle === "scaleX" || handle === "scaleY"
            ? event.altKey
              ? handle === "scaleX"
                ? "shearX"
                : "shearY"
              : handle
            : handle;
      event.preventDefault();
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
        mode,
        handle,
        started: false,
        x0: 0,
        y0: 0,
        rotation0: 0,
        value0: 0,
        along0: 1,
        axis: [1, 0],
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
    options.gizmo?.setActive(undefined);
    if (d.started) {
      if (cancelled) session.cancel();
      else session.commit();
    } else if (!cancelled) {
      // A click on a selected bone: what the Select tool does with it; on a handle, a
      // click selects a bone under it (and keeps the selection where there is none).
      if (d.handle === undefined) view.select(d.index, event.shiftKey);
      else {
        const under = pick(d.x, d.y);
        if (under !== undefined) view.select(under, event.shiftKey);
      }
    }
  };
  stage.addEventListener("pointerup", (event) => finish(event, false), { capture: true });
  stage.addEventListener("pointercancel", (event) => finish(event, true), { capture: true });
  window.addEventListener("keydown", (event) => {
    if (event.key !== "Escape" || !drag) return;
    const d = drag;
    drag = undefined;
    options.gizmo?.setActive(undefined);
    if (d.started) session.cancel();
  });

  // A selected bone under the pointer can be dragged: show it (after the Select tool's hover).
  canvas.addEventListener("pointermove", (event) => {
    if (drag || !options.enabled()) return;
    const [x, y] = local(event);
    const handle = event.ctrlKey || event.metaKey ? undefined : options.gizmo?.hit(x, y);
    if (handle !== undefined) {
      canvas.style.cursor =
        handle === "move" ? "move" : handle === "rotate" ? "alias" : event.altKey ? "ew-resize" : "nwse-resize";
      return;
    }
    const index = pick(x, y);
    if (index !== undefined && view.selection.includes(index)) {
      canvas.style.cursor = event.ctrlKey || event.metaKey ? "alias" : "move";
    }
  });
  return tool;
}

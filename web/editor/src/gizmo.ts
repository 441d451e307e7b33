// The transform gizmo of the primary selected bone (the Select tool on the setup pose, or
// in animate mode on the posed bone, with the bones shown): a 2D canvas over the viewport, redrawn every frame so it follows the
// camera and the pose. At the bone's origin four arrows (drag there: move; they stay clear
// of the origin itself, so what is attached there stays visible), around it a ring (drag:
// rotate), and on the ring two squares: one on the bone's axis (drag: scale X, Alt: shear
// X) and one across it, on the bone's y axis (scale Y, Alt: shear Y). The drags themselves
// are the transform tool's (transform-tool.ts); this draws and hit-tests the handles.
import { boneWorld } from "@gelenk/core";
import type { Player } from "@gelenk/player";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";

export type GizmoHandle = "move" | "rotate" | "scaleX" | "scaleY";

/** The ring's radius and the handles' half sizes (CSS px). */
export const RING_RADIUS = 80;
const RING_SLOP = 6;
const MOVE_HALF = 8;
/** The move arrows run from this far from the origin to `ARROW_OUT` (CSS px). */
const ARROW_IN = 11;
const ARROW_OUT = 20;
const SCALE_HALF = 6;

/** The gizmo on the canvas (CSS px from its top left): the origin and the bone's unit axes. */
export interface GizmoFrame {
  bone: number;
  origin: [number, number];
  /** The bone's x axis on screen (unit). */
  u: [number, number];
  /** The bone's y axis on screen (unit). */
  v: [number, number];
}

export interface Gizmo {
  /** The gizmo as drawn now, or undefined when none shows. */
  frame(): GizmoFrame | undefined;
  /** The handle under CSS pixel (x, y), if any. */
  hit(x: number, y: number): GizmoHandle | undefined;
  /** Highlights the handle being dragged (undefined: none). */
  setActive(handle: GizmoHandle | undefined): void;
}

export interface GizmoOptions {
  /** Whether the gizmo shows now (Select tool, setup pose or animate mode, bones shown, no brush). */
  enabled(): boolean;
}

const COLORS = {
  ring: "rgb(110 200 255)",
  move: "rgb(240 240 240)",
  scaleX: "rgb(235 110 215)",
  scaleY: "rgb(150 235 150)",
  active: "rgb(255 255 255)",
};

export function attachGizmo(
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  view: OverlayView,
  options: GizmoOptions,
): Gizmo {
  const layer = document.createElement("canvas");
  layer.className = "gizmo-layer";
  layer.setAttribute("aria-hidden", "true");
  canvas.after(layer);
  const ctx = layer.getContext("2d");
  let active: GizmoHandle | undefined;
  let current: GizmoFrame | undefined;
  let drawn = "";

  const compute = (): GizmoFrame | undefined => {
    if (!options.enabled()) return undefined;
    const index = view.selection.at(-1);
    const bone = index === undefined ? undefined : session.bones()[index];
    if (!bone || session.boneLocked(bone.id)) return undefined;
    const name = view.boneNames[bone.index];
    const m = name === undefined ? undefined : boneWorld(player.core, player.project, player.character, name);
    if (!m) return undefined;
    const unit = (x: number, y: number): [number, number] => {
      const l = Math.hypot(x, y);
      return l < 1e-9 ? [1, 0] : [x / l, y / l];
    };
    // Screen y points down: world (x, y) directions are (x, −y) on screen.
    return { bone: bone.id, origin: player.toScreen(m.x, m.y), u: unit(m.a, -m.c), v: unit(m.b, -m.d) };
  };

  const handleAt = (f: GizmoFrame, handle: "scaleX" | "scaleY"): [number, number] => {
    const axis = handle === "scaleX" ? f.u : f.v;
    return [f.origin[0] + axis[0] * RING_RADIUS, f.origin[1] + axis[1] * RING_RADIUS];
  };

  const draw = () => {
    const f = compute();
    current = f;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.round(canvas.clientWidth * dpr);
    const h = Math.round(canvas.clientHeight * dpr);
    const key = f ? `${w} ${h} ${f.origin} ${f.u} ${f.v} ${active}` : `${w} ${h}`;
    if (key === drawn || !ctx) return;
    drawn = key;
    if (layer.width !== w || layer.height !== h) {
      layer.width = w;
      layer.height = h;
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, h);
    if (!f) return;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const [ox, oy] = f.origin;
    const stroke = (color: string, width: number) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.stroke();
    };
    ctx.beginPath();
    ctx.arc(ox, oy, RING_RADIUS, 0, 2 * Math.PI);
    stroke(active === "rotate" ? COLORS.active : COLORS.ring, active === "rotate" ? 3 : 2);
    for (const handle of ["scaleX", "scaleY"] as const) {
      const [hx, hy] = handleAt(f, handle);
      const axis = handle === "scaleX" ? f.u : f.v;
      ctx.beginPath();
      ctx.moveTo(ox + axis[0] * ARROW_OUT, oy + axis[1] * ARROW_OUT);
      ctx.lineTo(hx, hy);
      ctx.setLineDash([3, 3]);
      stroke(COLORS[handle], 1);
      ctx.setLineDash([]);
      ctx.fillStyle = active === handle ? COLORS.active : COLORS[handle];
      ctx.fillRect(hx - SCALE_HALF, hy - SCALE_HALF, 2 * SCALE_HALF, 2 * SCALE_HALF);
    }
    ctx.beginPath();
    for (const [dx, dy] of [f.u, f.v, [-f.u[0], -f.u[1]], [-f.v[0], -f.v[1]]]) {
      const [tx, ty] = [ox + dx * ARROW_OUT, oy + dy * ARROW_OUT];
      ctx.moveTo(ox + dx * ARROW_IN, oy + dy * ARROW_IN);
      ctx.lineTo(tx, ty);
      // The head: two strokes back from the tip.
      ctx.moveTo(tx - dx * 4 - dy * 3, ty - dy * 4 + dx * 3);
      ctx.lineTo(tx, ty);
      ctx.lineTo(tx - dx * 4 + dy * 3, ty - dy * 4 - dx * 3);
    }
    stroke(active === "move" ? COLORS.active : COLORS.move, active === "move" ? 2 : 1.5);
  };
  const loop = () => {
    draw();
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);

  return {
    frame: () => {
      current = compute();
      return current;
    },
    hit(x, y) {
      const f = compute();
      if (!f) return undefined;
      const [ox, oy] = f.origin;
      if (Math.abs(x - ox) <= MOVE_HALF && Math.abs(y - oy) <= MOVE_HALF) return "move";
      for (const handle of ["scaleX", "scaleY"] as const) {
        const [hx, hy] = handleAt(f, handle);
        if (Math.abs(x - hx) <= SCALE_HALF + 1 && Math.abs(y - hy) <= SCALE_HALF + 1) return handle;
      }
      if (Math.abs(Math.hypot(x - ox, y - oy) - RING_RADIUS) <= RING_SLOP) return "rotate";
      return undefined;
    },
    setActive(handle) {
      active = handle;
      draw();
    },
  };
}

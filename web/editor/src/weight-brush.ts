// The weight brush: while it is on, a drag in the viewport paints the selected bone's
// weight on the selected slot's mesh. Each dab sends the vertices under the brush (in the
// pose shown) with their falloff to the core, which adds, subtracts, smooths or replaces
// and keeps every vertex normalized; a whole stroke is one undo step (Escape cancels it).
// A circle shows the brush's size under the pointer. The stroke mechanics are brush.ts's.
import type { Player } from "@gelenk/player";
import { attachBrush, type Brush, SVG, slotScreenVertices, type ViewportToolOptions } from "./brush.js";
import type { EditSession } from "./session.js";

export type BrushMode = "add" | "subtract" | "smooth" | "replace";

export interface BrushSettings {
  mode: BrushMode;
  /** Diameter in CSS pixels. */
  size: number;
  /** 0–1: how much one dab changes a weight at the brush's centre. */
  strength: number;
  /** 0–1: the share of the radius over which the brush fades out (0: a hard edge). */
  falloff: number;
}

export type WeightBrush = Brush<BrushSettings>;

/** `onActivate`: main.ts shows the setup pose and the weights. */
export type WeightBrushOptions = ViewportToolOptions;

/** The falloff factor at distance `d` from the centre of a brush of radius `r`. */
export function brushFactor(d: number, r: number, falloff: number): number {
  if (d > r) return 0;
  const inner = r * (1 - Math.min(Math.max(falloff, 0), 1));
  if (d <= inner) return 1;
  const t = (d - inner) / (r - inner);
  return 1 - t * t * (3 - 2 * t);
}

export function attachWeightBrush(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  options: WeightBrushOptions,
): WeightBrush {
  const settings: BrushSettings = { mode: "add", size: 60, strength: 0.5, falloff: 0.5 };
  // The inner circle: where the brush is at full strength.
  const core = document.createElementNS(SVG, "circle");
  core.classList.add("brush-core");
  return attachBrush<BrushSettings, { slot: number; bone: number }>(stage, canvas, session, options, {
    settings,
    cursorClasses: [],
    canvasClass: "weight-brush",
    marks: [
      {
        element: core,
        place(x, y, r) {
          core.setAttribute("cx", String(x));
          core.setAttribute("cy", String(y));
          core.setAttribute("r", String(Math.max(r * (1 - settings.falloff), 0)));
        },
      },
    ],
    start() {
      const slot = session.selectedSlot;
      const bone = session.selectedBone();
      if (slot === undefined || !session.editor.slotMesh(slot)) {
        options.error("Select a slot with a mesh in the hierarchy to paint its weights");
        return undefined;
      }
      if (!bone) {
        options.error("Select the bone whose weights to paint");
        return undefined;
      }
      return { stroke: { slot, bone: bone.id }, label: `Paint weights of ${bone.name}` };
    },
    dab({ slot, bone }, x, y) {
      const vertices = slotScreenVertices(session, player, slot);
      if (!vertices) return;
      const r = settings.size / 2;
      const picked: number[] = [];
      const factors: number[] = [];
      vertices.forEach(([sx, sy], i) => {
        const f = brushFactor(Math.hypot(sx - x, sy - y), r, settings.falloff);
        if (f > 0) {
          picked.push(i);
          factors.push(f);
        }
      });
      if (picked.length === 0) return;
      session.run((e) =>
        e.paintWeights(
          slot,
          bone,
          settings.mode,
          settings.strength,
          Uint32Array.from(picked),
          Float32Array.from(factors),
        ),
      );
    },
  });
}

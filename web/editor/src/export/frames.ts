// Frames of an animation drawn by the core's renderer, off screen: a character of its
// own on a snapshot of the document (edits made while exporting do not leak in), a
// renderer on the page's GPU, and a 2D canvas each frame is copied into in the task it
// was drawn (a WebGPU canvas's picture is only readable until the task ends). The 2D
// canvas un-premultiplies on the way out, so PNGs come out with straight alpha.
import { type CanvasRenderer, type Character, type EditorCore, type Project, sharedGpu } from "@gelenk/core";

/** The world point at the frame's centre and the zoom (pixels per world unit). */
export interface View {
  centerX: number;
  centerY: number;
  pixelsPerUnit: number;
}

/** A premultiplied RGBA clear colour, 0–1. */
export type Clear = [number, number, number, number];

/** Which frames an export plays and how each is framed. */
export interface FramePlan {
  animation: string;
  fps: number;
  /**
   * A loop leaves out its last frame (it is the first again) and plays one cycle before
   * the first frame, so simulated cloth is in its steady swing and the frames loop cleanly.
   */
  loop: boolean;
  count: number;
  width: number;
  height: number;
  view: View;
}

export interface PlanOptions {
  animation: string;
  fps: number;
  loop: boolean;
  /** Output pixels per world unit. */
  scale: number;
  /** Pixels kept free around the character. */
  padding: number;
}

/** The largest frame side: past it a frame stops being something a sheet or a video holds. */
export const MAX_FRAME_SIDE = 8192;
export const MAX_FRAMES = 10_000;

export function frameCount(duration: number, fps: number, loop: boolean): number {
  const n = Math.max(1, Math.round(duration * fps));
  return loop ? n : n + 1;
}

/**
 * Poses `character` at each frame of `plan` in turn, yielding the frame's index: played
 * forward (so cloth simulates as in the player), each frame then set to its exact time.
 */
export function* play(character: Character, plan: Omit<FramePlan, "width" | "height" | "view">, duration: number) {
  const dt = 1 / plan.fps;
  const time = (i: number) => Math.min(i * dt, duration);
  const step = (i: number) => {
    character.advance(dt);
    if (character.eventCount() > 0) character.takeEvents();
    character.setTime(time(i));
    character.update();
  };
  character.setAnimation(plan.animation, plan.loop);
  character.setTime(0);
  character.update();
  character.resetCloth();
  if (plan.loop && plan.count > 1) for (let k = 1; k <= plan.count; k++) step(k % plan.count);
  yield 0;
  for (let i = 1; i < plan.count; i++) {
    step(i);
    yield i;
  }
}

export class FrameRenderer {
  private readonly context: OffscreenCanvasRenderingContext2D;
  /** The 2D canvas holding the last frame, straight alpha out. */
  readonly frame: OffscreenCanvas;

  private constructor(
    readonly project: Project,
    readonly character: Character,
    private readonly renderer: CanvasRenderer,
    private readonly target: OffscreenCanvas | HTMLCanvasElement,
  ) {
    this.frame = new OffscreenCanvas(1, 1);
    const context = this.frame.getContext("2d");
    if (!context) throw new Error("this browser has no 2D canvas to read frames from");
    this.context = context;
  }

  /**
   * A renderer of `project` (taken over: `dispose` frees it) on the page's GPU. WebGPU draws
   * into an OffscreenCanvas; the WebGL2 build copies its frames into page canvases only,
   * so there it is a canvas that is never attached to the page.
   */
  static async create(core: EditorCore, project: Project): Promise<FrameRenderer> {
    const gpu = await sharedGpu(core);
    const target = core.flavor === "webgpu" ? new OffscreenCanvas(1, 1) : document.createElement("canvas");
    const renderer =
      target instanceof OffscreenCanvas ? gpu.createOffscreenRenderer(target) : gpu.createRenderer(target);
    const character = new core.wasm.Character(project);
    renderer.setProject(project);
    return new FrameRenderer(project, character, renderer, target);
  }

  /** Frames `plan.count` poses so that every frame's pose fits (its bounds over all frames, plus padding). */
  plan(options: PlanOptions): FramePlan {
    const duration = this.project.animationDuration(options.animation);
    if (duration === undefined) throw new Error(`no animation named “${options.animation}”`);
    const count = frameCount(duration, options.fps, options.loop);
    if (count > MAX_FRAMES) throw new Error(`${count} frames: at most ${MAX_FRAMES} (lower the frame rate)`);
    const base = { animation: options.animation, fps: options.fps, loop: options.loop, count };
    let box: number[] | undefined;
    for (const _ of play(this.character, base, duration)) {
      const b = this.character.bounds();
      if (!b) continue;
      box = box
        ? [Math.min(box[0], b[0]), Math.min(box[1], b[1]), Math.max(box[2], b[2]), Math.max(box[3], b[3])]
        : [...b];
    }
    if (!box) throw new Error(`“${options.animation}” shows nothing to export`);
    const side = (extent: number) => Math.max(1, Math.ceil(extent * options.scale + 2 * options.padding));
    const width = side(box[2] - box[0]);
    const height = side(box[3] - box[1]);
    if (Math.max(width, height) > MAX_FRAME_SIDE) {
      throw new Error(`frames of ${width} × ${height} px: at most ${MAX_FRAME_SIDE} px a side (lower the scale)`);
    }
    const view = { centerX: (box[0] + box[2]) / 2, centerY: (box[1] + box[3]) / 2, pixelsPerUnit: options.scale };
    return { ...base, width, height, view };
  }

  duration(animation: string): number {
    return this.project.animationDuration(animation) ?? 0;
  }

  resize(width: number, height: number): void {
    this.target.width = width;
    this.target.height = height;
    this.renderer.resize(width, height);
    this.frame.width = width;
    this.frame.height = height;
  }

  /** Draws the character as it is posed now and copies the picture into `frame`. */
  render(view: View, clear: Clear): OffscreenCanvas {
    this.renderer.render(this.character, view.centerX, view.centerY, view.pixelsPerUnit, ...clear);
    this.context.clearRect(0, 0, this.frame.width, this.frame.height);
    this.context.drawImage(this.target, 0, 0);
    return this.frame;
  }

  dispose(): void {
    this.renderer.free();
    this.character.free();
    this.project.free();
  }
}

/** A canvas's picture as PNG bytes. */
export async function pngBytes(canvas: OffscreenCanvas): Promise<Uint8Array> {
  const blob = await canvas.convertToBlob({ type: "image/png" });
  return new Uint8Array(await blob.arrayBuffer());
}

// The frame-by-frame exports: a ZIP of PNGs, a sprite sheet, a WebM video. Each plays
// the plan's frames through a FrameRenderer, reports progress after every frame and gives
// the page a task between frames, where a Cancel (the AbortSignal) stops it: nothing is
// returned then, so nothing is downloaded.
import { type Clear, type FramePlan, type FrameRenderer, play, pngBytes } from "./frames.js";
import { type ZipEntry, zip } from "./zip.js";

export type Progress = (done: number, total: number) => void;

/** Lets the page paint the progress bar and handle a Cancel click (quicker than setTimeout's clamp). */
function nextTask(): Promise<void> {
  return new Promise((resolve) => {
    const channel = new MessageChannel();
    channel.port1.onmessage = () => resolve();
    channel.port2.postMessage(null);
  });
}

/** Plays every frame of `plan`, handing each picture to `visit` (which must use it before it resolves). */
async function eachFrame(
  frames: FrameRenderer,
  plan: FramePlan,
  clear: Clear,
  signal: AbortSignal,
  progress: Progress,
  visit: (frame: OffscreenCanvas, index: number) => Promise<void> | void,
): Promise<void> {
  frames.resize(plan.width, plan.height);
  for (const index of play(frames.character, plan, frames.duration(plan.animation))) {
    signal.throwIfAborted();
    await visit(frames.render(plan.view, clear), index);
    progress(index + 1, plan.count);
    await nextTask();
  }
  signal.throwIfAborted();
}

/** `walk_0000.png`: the frame number padded to four digits (more when there are more frames). */
export function frameName(base: string, index: number, count: number): string {
  return `${base}_${String(index).padStart(Math.max(4, String(count - 1).length), "0")}.png`;
}

export async function pngSequence(
  frames: FrameRenderer,
  plan: FramePlan,
  clear: Clear,
  signal: AbortSignal,
  progress: Progress,
): Promise<Blob> {
  const entries: ZipEntry[] = [];
  await eachFrame(frames, plan, clear, signal, progress, async (frame, i) => {
    entries.push({ name: frameName(plan.animation, i, plan.count), data: await pngBytes(frame) });
  });
  return zip(entries);
}

export interface SheetLayout {
  columns: number;
  rows: number;
  width: number;
  height: number;
}

/** The largest sheet side browsers draw (Chrome's canvas limit). */
export const MAX_SHEET_SIDE = 16384;

/** `columns` (0: as square as the frames allow) by as many rows as the frames need. */
export function sheetLayout(plan: Pick<FramePlan, "count" | "width" | "height">, columns: number): SheetLayout {
  const wanted = columns > 0 ? columns : Math.ceil(Math.sqrt((plan.count * plan.height) / plan.width));
  const cols = Math.max(1, Math.min(plan.count, Math.round(wanted)));
  const rows = Math.ceil(plan.count / cols);
  return { columns: cols, rows, width: cols * plan.width, height: rows * plan.height };
}

/** Where each frame sits on a sheet, for engines that read frame rects. */
export interface SheetFrames {
  animation: string;
  fps: number;
  loop: boolean;
  size: { width: number; height: number };
  frames: { x: number; y: number; width: number; height: number; time: number }[];
}

export function sheetFrames(plan: FramePlan, layout: SheetLayout): SheetFrames {
  const frames = Array.from({ length: plan.count }, (_, i) => ({
    x: (i % layout.columns) * plan.width,
    y: Math.floor(i / layout.columns) * plan.height,
    width: plan.width,
    height: plan.height,
    time: Math.round((i / plan.fps) * 1e6) / 1e6,
  }));
  return {
    animation: plan.animation,
    fps: plan.fps,
    loop: plan.loop,
    size: { width: layout.width, height: layout.height },
    frames,
  };
}

export async function spriteSheet(
  frames: FrameRenderer,
  plan: FramePlan,
  layout: SheetLayout,
  clear: Clear,
  signal: AbortSignal,
  progress: Progress,
): Promise<Blob> {
  if (Math.max(layout.width, layout.height) > MAX_SHEET_SIDE) {
    throw new Error(`a ${layout.width} × ${layout.height} px sheet: at most ${MAX_SHEET_SIDE} px a side`);
  }
  const sheet = new OffscreenCanvas(layout.width, layout.height);
  const context = sheet.getContext("2d");
  if (!context) throw new Error("this browser has no 2D canvas for the sheet");
  // An opaque background fills the cells no frame takes too.
  if (clear[3] === 1) {
    context.fillStyle = cssColor(clear);
    context.fillRect(0, 0, layout.width, layout.height);
  }
  await eachFrame(frames, plan, clear, signal, progress, (frame, i) => {
    context.drawImage(frame, (i % layout.columns) * plan.width, Math.floor(i / layout.columns) * plan.height);
  });
  return sheet.convertToBlob({ type: "image/png" });
}

function cssColor([r, g, b]: Clear): string {
  return `rgb(${Math.round(r * 255)} ${Math.round(g * 255)} ${Math.round(b * 255)})`;
}

const VIDEO_TYPES = ["video/webm;codecs=vp9", "video/webm;codecs=vp8", "video/webm"];

/** The WebM type this browser records a canvas in, or undefined when it cannot. */
export function videoType(): string | undefined {
  if (typeof MediaRecorder === "undefined" || typeof HTMLCanvasElement.prototype.captureStream !== "function") {
    return undefined;
  }
  return VIDEO_TYPES.find((t) => MediaRecorder.isTypeSupported(t));
}

/**
 * A WebM of the frames: a canvas stream that takes a frame only when asked
 * (`captureStream(0)` and `requestFrame`), recorded by MediaRecorder. The recorder stamps
 * frames with the wall clock, so frames are fed at the plan's rate and the export takes
 * the animation's own duration. Video has no alpha here: frames sit on an opaque colour.
 */
export async function webmVideo(
  frames: FrameRenderer,
  plan: FramePlan,
  clear: Clear,
  signal: AbortSignal,
  progress: Progress,
): Promise<Blob> {
  const type = videoType();
  if (!type) throw new Error("WebM video is not available in this browser");
  const canvas = document.createElement("canvas");
  // Encoders want even sides.
  canvas.width = plan.width + (plan.width % 2);
  canvas.height = plan.height + (plan.height % 2);
  const context = canvas.getContext("2d", { alpha: false });
  if (!context) throw new Error("this browser has no 2D canvas to record");
  const stream = canvas.captureStream(0);
  const track = stream.getVideoTracks()[0] as CanvasCaptureMediaStreamTrack | undefined;
  if (!track) throw new Error("WebM video is not available in this browser (no canvas stream)");
  const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8_000_000 });
  const chunks: Blob[] = [];
  recorder.ondataavailable = (event) => {
    if (event.data.size > 0) chunks.push(event.data);
  };
  const stopped = new Promise<void>((resolve) => {
    recorder.onstop = () => resolve();
  });
  const background = cssColor(clear);
  const frameMs = 1000 / plan.fps;
  let due = 0;
  recorder.start();
  try {
    await eachFrame(frames, plan, clear, signal, progress, async (frame) => {
      context.fillStyle = background;
      context.fillRect(0, 0, canvas.width, canvas.height);
      context.drawImage(frame, 0, 0);
      track.requestFrame();
      due = due === 0 ? performance.now() + frameMs : due + frameMs;
      await new Promise((resolve) => setTimeout(resolve, Math.max(0, due - performance.now())));
    });
  } finally {
    recorder.stop();
    await stopped;
    for (const t of stream.getTracks()) t.stop();
  }
  return new Blob(chunks, { type: "video/webm" });
}

// Helpers the specs share: opening the editor, waiting for frames, taking and reading
// shots, making and dropping files, pointing at the viewport.
import { mkdirSync, writeFileSync } from "node:fs";
import { expect, type Page, type TestInfo } from "@playwright/test";
import { PNG } from "pngjs";

/** Opens the editor with the demo and waits for it to draw; returns the page errors seen. */
export async function openEditor(page: Page): Promise<string[]> {
  const errors: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  return errors;
}

/** Waits until a few more frames were drawn (a change shows on the next frame). */
export async function nextFrames(page: Page): Promise<void> {
  const seen = await page.evaluate(() => window.gelenk?.player.frames ?? 0);
  await page.waitForFunction((n) => (window.gelenk?.player.frames ?? 0) > n + 2, seen);
}

/**
 * The share of the middle of a shot over a white background (x 30–70 %, y 20–80 %) that
 * is not near-white: how much of it the character covers.
 */
export function middleCoverage(shot: PNG): number {
  let drawn = 0;
  const x0 = Math.floor(shot.width * 0.3);
  const x1 = Math.floor(shot.width * 0.7);
  const y0 = Math.floor(shot.height * 0.2);
  const y1 = Math.floor(shot.height * 0.8);
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const i = (y * shot.width + x) * 4;
      if (shot.data[i] + shot.data[i + 1] + shot.data[i + 2] < 3 * 235) drawn++;
    }
  }
  return drawn / ((x1 - x0) * (y1 - y0));
}

/** Pixels whose colour differs between two shots of one size (alpha ignored). */
export function differingPixels(a: PNG, b: PNG): number {
  expect([a.width, a.height]).toEqual([b.width, b.height]);
  let count = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    if (a.data[i] !== b.data[i] || a.data[i + 1] !== b.data[i + 1] || a.data[i + 2] !== b.data[i + 2]) count++;
  }
  return count;
}

/** How `channelDiff` found two images to differ. */
export interface ChannelDiff {
  /** Pixels where some channel differs by more than the tolerance. */
  off: number;
  /** The largest difference in any channel of any pixel (0–255). */
  worst: number;
  /** Red where a pixel is off; elsewhere the expected image, grey and dimmed. */
  image: PNG;
}

/**
 * Compares RGBA8 pixels (`actual`, rows top to bottom) with a PNG of the same size,
 * channel by channel, alpha included: a pixel is off when a channel differs by more than
 * `channel` (of 255).
 */
export function channelDiff(actual: Uint8Array, expected: PNG, channel: number): ChannelDiff {
  expect(actual.length).toBe(expected.data.length);
  const image = new PNG({ width: expected.width, height: expected.height });
  let off = 0;
  let worst = 0;
  for (let i = 0; i < actual.length; i += 4) {
    let diff = 0;
    for (let c = 0; c < 4; c++) diff = Math.max(diff, Math.abs(actual[i + c] - expected.data[i + c]));
    worst = Math.max(worst, diff);
    if (diff > channel) {
      off++;
      image.data.set([255, 0, 0, 255], i);
    } else {
      const grey = Math.round((expected.data[i] + expected.data[i + 1] + expected.data[i + 2]) / 6);
      image.data.set([grey, grey, grey, 255], i);
    }
  }
  return { off, worst, image };
}

/** Clicks Undo and waits until the change shows. */
export async function undoStep(page: Page): Promise<void> {
  await page.locator("#undo").click();
  await nextFrames(page);
}

/** How `viewportShot` takes and keeps its picture. */
export interface ShotOptions {
  /** The folder the PNG is written to (created if missing). */
  dir: string;
  /** Moves the mouse to (2, 2) first, away from the bones, so no hover highlight differs. */
  moveAway?: boolean;
  /** Attaches the PNG to the test's report too. */
  attach?: boolean;
}

/** A shot of the viewport on the next frames, written to `dir/name.png`. */
export async function viewportShot(page: Page, info: TestInfo, name: string, options: ShotOptions): Promise<PNG> {
  if (options.moveAway) await page.mouse.move(2, 2);
  await nextFrames(page);
  const bytes = await page.locator("#viewport").screenshot();
  if (options.attach) await info.attach(name, { body: bytes, contentType: "image/png" });
  mkdirSync(options.dir, { recursive: true });
  writeFileSync(`${options.dir}/${name}.png`, bytes);
  return PNG.sync.read(bytes);
}

export type Rgb = [number, number, number];

/**
 * The number and centroid of pixels within `tolerance` (sum of |dr|, |dg|, |db|) of `color`
 * (the test images are flat colours); `offset` is added to each pixel's x and y (0.5 for
 * pixel centres).
 */
export function blob(
  png: PNG,
  color: Rgb,
  { tolerance = 40, offset = 0 }: { tolerance?: number; offset?: number } = {},
): { count: number; x: number; y: number } {
  let count = 0;
  let sx = 0;
  let sy = 0;
  for (let y = 0; y < png.height; y++) {
    for (let x = 0; x < png.width; x++) {
      const i = (y * png.width + x) * 4;
      const d =
        Math.abs(png.data[i] - color[0]) + Math.abs(png.data[i + 1] - color[1]) + Math.abs(png.data[i + 2] - color[2]);
      if (d < tolerance) {
        count++;
        sx += x + offset;
        sy += y + offset;
      }
    }
  }
  return { count, x: sx / Math.max(1, count), y: sy / Math.max(1, count) };
}

/** The bytes of an opaque PNG of one colour. */
export function pngOf(width: number, height: number, color: Rgb): number[] {
  const png = new PNG({ width, height });
  for (let i = 0; i < width * height; i++) png.data.set([...color, 255], i * 4);
  return [...PNG.sync.write(png)];
}

/** A file for `dropFiles`. */
export interface DroppedFile {
  name: string;
  type: string;
  bytes: number[];
}

/** Drops files on `selector` as the browser does for files dragged from the desktop. */
export async function dropFiles(page: Page, selector: string, files: DroppedFile[]): Promise<void> {
  const transfer = await page.evaluateHandle((list) => {
    const dt = new DataTransfer();
    for (const f of list) dt.items.add(new File([new Uint8Array(f.bytes)], f.name, { type: f.type }));
    return dt;
  }, files);
  await page.dispatchEvent(selector, "dragover", { dataTransfer: transfer });
  await page.dispatchEvent(selector, "drop", { dataTransfer: transfer });
}

/** A bone's origin on the canvas (CSS px). */
export function boneOnScreen(page: Page, name: string): Promise<[number, number]> {
  return page.evaluate((name) => {
    const player = window.gelenk?.player;
    const p = player?.character.boneWorldPosition(name);
    if (!player || !p) throw new Error(`no bone ${name}`);
    return player.toScreen(p[0], p[1]);
  }, name);
}

/** A point on the viewport canvas (CSS px) in page coordinates. */
export async function canvasPoint(page: Page, at: [number, number]): Promise<[number, number]> {
  const box = await page.locator("#viewport").boundingBox();
  if (!box) throw new Error("no viewport");
  return [box.x + at[0], box.y + at[1]];
}

/** A left-button drag on the viewport canvas between two canvas points, in `steps` moves. */
export async function canvasDrag(page: Page, from: [number, number], to: [number, number], steps = 8): Promise<void> {
  await page.mouse.move(...(await canvasPoint(page, from)));
  await page.mouse.down();
  await page.mouse.move(...(await canvasPoint(page, to)), { steps });
  await page.mouse.up();
}

// Helpers the specs share: opening the editor, waiting for frames, reading pixels.
import { expect, type Page } from "@playwright/test";
import type { PNG } from "pngjs";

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

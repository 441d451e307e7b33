// The editor opens the demo project and draws the character, on WebGPU and (with the
// WebGPU flags off) on the WebGL2 fallback build.
import { expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";

interface Shown {
  backend: string;
  frames: number;
  rect: { x: number; y: number; width: number; height: number };
}

async function openEditor(page: Page): Promise<Shown> {
  const errors: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 5, undefined, { timeout: 30_000 });
  expect(errors).toEqual([]);
  return page.evaluate(() => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    return { backend: player.backend, frames: player.frames, rect: player.characterRect() };
  });
}

/** Counts pixels of the screenshot that differ from the viewport's background colour. */
function countForeground(png: PNG, x0: number, y0: number, x1: number, y1: number): number {
  const [br, bg, bb] = [0x2b, 0x2f, 0x37];
  let count = 0;
  for (let y = Math.max(0, Math.floor(y0)); y < Math.min(png.height, Math.ceil(y1)); y++) {
    for (let x = Math.max(0, Math.floor(x0)); x < Math.min(png.width, Math.ceil(x1)); x++) {
      const i = (y * png.width + x) * 4;
      const diff = Math.abs(png.data[i] - br) + Math.abs(png.data[i + 1] - bg) + Math.abs(png.data[i + 2] - bb);
      if (diff > 24) count++;
    }
  }
  return count;
}

/** Pauses at time 0, where the walk's pose is the setup pose, and waits for it to be drawn. */
async function showSetupPose(page: Page): Promise<void> {
  const frames = await page.evaluate(() => {
    const player = window.gelenk?.player;
    player?.pause();
    player?.seek(0);
    // The cape is cloth: put it back at rest, or a swing in progress reaches past the bounds.
    player?.character.resetCloth();
    return player?.frames ?? 0;
  });
  await page.waitForFunction((seen) => (window.gelenk?.player.frames ?? 0) > seen + 2, frames);
}

test("the editor shows the demo character", async ({ page }, info) => {
  const shown = await openEditor(page);
  await showSetupPose(page);
  expect(shown.backend).toBe(info.project.name === "webgpu" ? "WebGPU" : "WebGL2/GL");
  await expect(page.locator("#status")).toContainText(shown.backend);

  const canvas = page.locator("#viewport");
  const box = await canvas.boundingBox();
  if (!box) throw new Error("the viewport has no box");
  const shot = PNG.sync.read(await canvas.screenshot());
  await info.attach("viewport", { body: PNG.sync.write(shot), contentType: "image/png" });
  const { x, y, width, height } = shown.rect;
  expect(width).toBeGreaterThan(100);
  expect(height).toBeGreaterThan(200);
  // The character covers a good part of its own bounds...
  const inside = countForeground(shot, x, y, x + width, y + height);
  expect(inside / (width * height)).toBeGreaterThan(0.3);
  // ...and nothing is drawn far outside them (the left and right margins stay empty).
  expect(countForeground(shot, 0, 0, x - 20, shot.height)).toBe(0);
  expect(countForeground(shot, x + width + 20, 0, shot.width, shot.height)).toBe(0);
});

test("the character animates", async ({ page }) => {
  await openEditor(page);
  const canvas = page.locator("#viewport");
  const first = await canvas.screenshot();
  await page.waitForTimeout(300);
  const second = await canvas.screenshot();
  expect(Buffer.compare(first, second)).not.toBe(0);
});

// A player in a worker: web/player/examples/offscreen.html hands its canvas to a worker
// (transferControlToOffscreen), which plays the demo in it with `@gelenk/player/worker`.
// WebGPU only: without it the worker's `Player.create` rejects with a clear message.
import { expect, test } from "@playwright/test";
import { PNG } from "pngjs";

interface Status {
  frames?: number;
  backend?: string;
  error?: string;
}

test("a worker plays the demo in an OffscreenCanvas", async ({ page }, testInfo) => {
  test.skip(testInfo.project.name !== "webgpu", "an OffscreenCanvas needs WebGPU");
  const problems: string[] = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await page.goto("./examples/player/offscreen.html");
  await page.waitForFunction(() => {
    const s = (window as unknown as { offscreenStatus?: Status }).offscreenStatus;
    return (s?.frames ?? 0) > 3 || s?.error !== undefined;
  });
  const result = await page.evaluate(() => (window as unknown as { offscreenStatus?: Status }).offscreenStatus);
  expect(result?.error).toBeUndefined();
  expect(result?.backend).toBe("WebGPU");
  expect(problems).toEqual([]);
  const shot = PNG.sync.read(await page.locator("#stage").screenshot());
  let drawn = 0;
  const x0 = Math.floor(shot.width * 0.3);
  const x1 = Math.floor(shot.width * 0.7);
  for (let y = Math.floor(shot.height * 0.2); y < shot.height * 0.8; y++) {
    for (let x = x0; x < x1; x++) {
      const i = (y * shot.width + x) * 4;
      if (shot.data[i] + shot.data[i + 1] + shot.data[i + 2] < 3 * 235) drawn++;
    }
  }
  expect(drawn / ((x1 - x0) * shot.height * 0.6)).toBeGreaterThan(0.3);
});

test("without WebGPU the worker's player says it needs it", async ({ page }, testInfo) => {
  test.skip(testInfo.project.name !== "webgl2", "needs a browser without WebGPU");
  await page.goto("./examples/player/offscreen.html");
  await page.waitForFunction(() => (window as unknown as { offscreenStatus?: Status }).offscreenStatus?.error);
  const result = await page.evaluate(() => (window as unknown as { offscreenStatus?: Status }).offscreenStatus);
  expect(result?.error).toMatch(/OffscreenCanvas needs WebGPU/);
});

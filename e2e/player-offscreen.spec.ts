// A player in a worker: web/player/examples/offscreen.html hands its canvas to a worker
// (transferControlToOffscreen), which plays the demo in it with `@gelenk/player/worker`.
// WebGPU only: without it the worker's `Player.create` rejects with a clear message.
import { expect, test } from "@playwright/test";
import { PNG } from "pngjs";
import { middleCoverage } from "./support";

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
  expect(middleCoverage(shot)).toBeGreaterThan(0.3);
});

test("without WebGPU the worker's player says it needs it", async ({ page }, testInfo) => {
  test.skip(testInfo.project.name !== "webgl2", "needs a browser without WebGPU");
  await page.goto("./examples/player/offscreen.html");
  await page.waitForFunction(() => (window as unknown as { offscreenStatus?: Status }).offscreenStatus?.error);
  const result = await page.evaluate(() => (window as unknown as { offscreenStatus?: Status }).offscreenStatus);
  expect(result?.error).toMatch(/OffscreenCanvas needs WebGPU/);
});

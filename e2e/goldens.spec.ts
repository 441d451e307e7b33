// The native golden cases (core-rs/render/tests/golden/<case>/) rendered in headless
// Chromium, on WebGPU (SwiftShader) and on the WebGL2 fallback (ANGLE on SwiftShader), with
// exactly the native camera and size, match the native expected.png (llvmpipe, Vulkan).
//
// Tolerance: a pixel is off when a channel differs by more than CHANNEL (of 255); at most
// SHARE of a case's pixels may be off. GPU rasterisation (coverage at triangle edges, MSAA
// resolve) and filtering round differently between SwiftShader and llvmpipe.
import { readdirSync, readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { expect, test } from "@playwright/test";
import { PNG } from "pngjs";

const CHANNEL = 24;
const SHARE = 0.005;

interface BrowserCase {
  document: string;
  animation: string | null;
  time: number;
  width: number;
  height: number;
  center: [number, number];
  pixelsPerUnit: number;
  clear: [number, number, number, number];
}

declare global {
  interface Window {
    gelenkGoldens?: { render(document: string, spec: BrowserCase): Promise<{ backend: string; pixels: string }> };
  }
}

const root = fileURLToPath(new URL("..", import.meta.url));
const goldens = `${root}core-rs/render/tests/golden/`;
// Every case with a browser.json (written by core-rs/render/tests/golden.rs).
const cases = readdirSync(goldens).filter((c) => {
  try {
    readFileSync(`${goldens}${c}/browser.json`);
    return true;
  } catch {
    return false;
  }
});

test("browser goldens match the native images", async ({ page }, info) => {
  test.setTimeout(120_000);
  expect(cases.length).toBeGreaterThan(0);
  const errors: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("./goldens.html");
  await page.waitForFunction(() => document.body.dataset.ready === "true");
  const backend = info.project.name === "webgpu" ? "WebGPU" : "WebGL2/GL";
  const report: string[] = [];
  const failures: string[] = [];
  for (const name of cases) {
    const spec: BrowserCase = JSON.parse(readFileSync(`${goldens}${name}/browser.json`, "utf8"));
    const document = readFileSync(`${root}${spec.document}`).toString("base64");
    const result = await page.evaluate(
      ([d, s]) => {
        if (!window.gelenkGoldens) throw new Error("the goldens page is not ready");
        return window.gelenkGoldens.render(d, s);
      },
      [document, spec] as const,
    );
    expect(result.backend).toBe(backend);
    const actual = Buffer.from(result.pixels, "base64");
    const expected = PNG.sync.read(readFileSync(`${goldens}${name}/expected.png`));
    expect([expected.width, expected.height]).toEqual([spec.width, spec.height]);
    expect(actual.length).toBe(expected.data.length);
    let off = 0;
    let worst = 0;
    for (let i = 0; i < actual.length; i += 4) {
      let diff = 0;
      for (let c = 0; c < 4; c++) diff = Math.max(diff, Math.abs(actual[i + c] - expected.data[i + c]));
      worst = Math.max(worst, diff);
      if (diff > CHANNEL) off++;
    }
    const share = off / (spec.width * spec.height);
    report.push(`${name}: ${(share * 100).toFixed(3)}% off by more than ${CHANNEL}, worst ${worst}`);
    if (share > SHARE) {
      failures.push(`${name}: ${(share * 100).toFixed(2)}% of pixels off by more than ${CHANNEL}`);
      const png = new PNG({ width: spec.width, height: spec.height });
      actual.copy(png.data);
      await info.attach(`${name}-actual.png`, { body: PNG.sync.write(png), contentType: "image/png" });
    }
  }
  console.log(`${backend}:\n  ${report.join("\n  ")}`);
  expect(failures).toEqual([]);
  expect(errors).toEqual([]);
});

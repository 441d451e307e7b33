// The native golden cases (core-rs/render/tests/golden/<case>/) rendered in headless
// Chromium, on WebGPU (SwiftShader) and on the WebGL2 fallback (ANGLE on SwiftShader), with
// exactly the native camera and size, match the native expected.png (llvmpipe, Vulkan).
//
// The overlay cases (overlays-on, overlays-off) give the overlays in browser.json: the
// layers of `setOverlays` and the bones (by name) of `setSelection`, `setHover` and
// `setWeightBone`, which web/editor/goldens.html sets before it draws. The ghosts case
// gives its onion-skin ghosts (`ghosts`: a time of the same animation and a tint each),
// which the page draws under the character through `CanvasRenderer.addGhost`.
//
// Tolerance: a pixel is off when a channel differs by more than CHANNEL (of 255); at most
// SHARE of a case's pixels may be off. GPU rasterisation (coverage at triangle edges, MSAA
// resolve) and filtering round differently between SwiftShader and llvmpipe. A failing
// case attaches its actual image and a diff (red: off).
import { readdirSync, readFileSync, writeFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { expect, test } from "@playwright/test";
import { PNG } from "pngjs";
import { channelDiff } from "./support";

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
  /** The overlay cases only: the layers on, and bones by name. */
  overlays?: ("bones" | "meshes" | "ik" | "cloth")[];
  selection?: string[];
  hover?: string | null;
  weightBone?: string | null;
  /** `setAnimation`'s looping, for the character and its ghosts; absent: true. */
  looping?: boolean;
  /** The ghosts case only: onion-skin ghosts (the same animation at `time`), under the character. */
  ghosts?: { time: number; tint: [number, number, number, number] }[];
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
    const { off, worst, image } = channelDiff(actual, expected, CHANNEL);
    const share = off / (spec.width * spec.height);
    report.push(`${name}: ${(share * 100).toFixed(3)}% off by more than ${CHANNEL}, worst ${worst}`);
    if (share > SHARE) {
      failures.push(`${name}: ${(share * 100).toFixed(2)}% of pixels off by more than ${CHANNEL}`);
      const png = new PNG({ width: spec.width, height: spec.height });
      actual.copy(png.data);
      // Kept in the test's output folder (test-results/) and listed with the failure.
      for (const [suffix, picture] of [
        ["actual", png],
        ["diff", image],
      ] as const) {
        const path = info.outputPath(`${name}-${suffix}.png`);
        writeFileSync(path, PNG.sync.write(picture));
        await info.attach(`${name}-${suffix}.png`, { path, contentType: "image/png" });
      }
    }
  }
  console.log(`${backend}:\n  ${report.join("\n  ")}`);
  expect(failures).toEqual([]);
  expect(errors).toEqual([]);
});

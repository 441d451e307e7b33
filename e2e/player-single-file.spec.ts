// The single-file build (web/player/dist/gelenk-player.iife.js, `npm run build`): a page
// with nothing but `<script src=".../gelenk-player.iife.js">` and the element, under the
// strict CSP `script-src 'self' 'wasm-unsafe-eval'`, plays the demo with WebGPU and breaks
// no rule; `window.Gelenk.Player` works too; without WebGPU it reports why.
import { existsSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";
import { middleCoverage } from "./support";

const script = fileURLToPath(new URL("../web/player/dist/gelenk-player.iife.js", import.meta.url));

const CSP = "script-src 'self' 'wasm-unsafe-eval'";
const PAGE = `<!doctype html>
<meta charset="utf-8" />
<meta http-equiv="Content-Security-Policy" content="${CSP}" />
<script src="./gelenk-player.iife.js"></script>
<gelenk-player id="hero" src="demo/hero.runtime.gelenk" animation="walk" background="#ffffff"
  style="width: 300px; height: 300px"></gelenk-player>
`;

type Element = HTMLElement & { player?: { frames: number; backend: string } };

/** The page above, served at the dev server's origin (the demo file is its public/). */
async function open(page: Page): Promise<{ problems: string[] }> {
  const problems: string[] = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await page.route("**/single-file.html", (route) => route.fulfill({ contentType: "text/html", body: PAGE }));
  await page.route("**/gelenk-player.iife.js", (route) =>
    route.fulfill({ contentType: "text/javascript", path: script }),
  );
  // The element's `error` events (they do not bubble: caught on the way down).
  await page.addInitScript(() => {
    const list: string[] = [];
    const violations: string[] = [];
    Object.assign(window, { singleFileErrors: list, cspViolations: violations });
    window.addEventListener("error", (e) => e instanceof CustomEvent && list.push(String(e.detail)), true);
    document.addEventListener("securitypolicyviolation", (e) =>
      violations.push(`${e.violatedDirective} ${e.blockedURI}`),
    );
  });
  await page.goto("./single-file.html");
  return { problems };
}

test.beforeAll(() => {
  if (!existsSync(script)) throw new Error(`${script} is missing: run \`node scripts/build.mjs\``);
});

test("a plain <script> tag plays the demo (WebGPU)", async ({ page }, testInfo) => {
  test.skip(testInfo.project.name !== "webgpu", "the single-file build inlines the WebGPU build only");
  const { problems } = await open(page);
  await page.waitForFunction(() => ((document.getElementById("hero") as Element | null)?.player?.frames ?? 0) > 3);
  expect(problems).toEqual([]);
  expect(await page.evaluate(() => (window as Window & { cspViolations?: string[] }).cspViolations)).toEqual([]);
  expect(await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute("content")).toBe(CSP);
  expect(await page.evaluate(() => (document.getElementById("hero") as Element).player?.backend)).toBe("WebGPU");
  const shot = PNG.sync.read(await page.locator("#hero").screenshot());
  expect(middleCoverage(shot)).toBeGreaterThan(0.3);

  // The global API: window.Gelenk.Player on a canvas of the page's own.
  const frames = await page.evaluate(async () => {
    const { Player } = (window as unknown as { Gelenk: typeof import("../web/player/src/index.js") }).Gelenk;
    const canvas = document.createElement("canvas");
    canvas.style.cssText = "width: 200px; height: 200px; display: block";
    document.body.append(canvas);
    // A straight-alpha canvas is asked for: no browser has one, so it says so and plays on.
    const player = await Player.create(canvas, { src: "demo/hero.runtime.gelenk", premultipliedAlpha: false });
    const errors: string[] = [];
    player.on("error", (e) => errors.push(e.message));
    while (player.frames < 2) await new Promise((r) => requestAnimationFrame(r));
    const result = { frames: player.frames, premultiplied: player.premultipliedAlpha, errors };
    player.dispose();
    return result;
  });
  expect(frames.frames).toBeGreaterThanOrEqual(2);
  expect(frames.premultiplied).toBe(true);
  expect(frames.errors).toEqual([expect.stringMatching(/^premultipliedAlpha: false is not available \(WebGPU/)]);
});

test("without WebGPU the single-file build says to use the ESM build", async ({ page }, testInfo) => {
  test.skip(testInfo.project.name !== "webgl2", "needs a browser without WebGPU");
  const { problems } = await open(page);
  await page.waitForFunction(
    () => ((window as Window & { singleFileErrors?: string[] }).singleFileErrors ?? []).length > 0,
  );
  const errors = await page.evaluate(() => (window as Window & { singleFileErrors?: string[] }).singleFileErrors);
  expect(errors?.[0]).toMatch(/WebGPU only: use the ESM build/);
  expect(problems).toEqual([]);
});

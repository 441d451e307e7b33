// The <gelenk-player> element on a plain page loads the demo and draws it, downloading
// only the wasm build it draws with.
import { expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";
import { middleCoverage } from "./support";

/** Opens the player page, records every request until the player drew a few frames. */
async function openPlayer(page: Page): Promise<{ errors: string[]; requests: string[] }> {
  const errors: string[] = [];
  const requests: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("request", (r) => requests.push(new URL(r.url()).pathname));
  await page.goto("./player.html");
  await page.waitForFunction(() => {
    const element = document.getElementById("hero") as (HTMLElement & { player?: { frames: number } }) | null;
    return (element?.player?.frames ?? 0) > 3;
  });
  return { errors, requests };
}

test("<gelenk-player> draws the demo character on a plain page", async ({ page }) => {
  const { errors } = await openPlayer(page);
  expect(errors).toEqual([]);
  const shot = PNG.sync.read(await page.locator("#hero").screenshot());
  // The element's background is white; the character covers a good share of the middle.
  expect(middleCoverage(shot)).toBeGreaterThan(0.3);
});

test("<gelenk-player> downloads only the player build of the backend it draws with", async ({ page }) => {
  const { errors, requests } = await openPlayer(page);
  expect(errors).toEqual([]);
  // The webgpu project has a WebGPU adapter (SwiftShader); the webgl2 project has none,
  // so the element falls back to the WebGL2 build (web/core/src/index.ts, `pick`).
  const flavor = test.info().project.name === "webgpu" ? "webgpu" : "webgl";
  const builds = requests.filter((path) => /\/wasm\/[^/]+\//.test(path));
  // The chosen build: its JS glue and its wasm.
  expect(builds).toContainEqual(expect.stringMatching(new RegExp(`/wasm/player-${flavor}/gelenk\\.js$`)));
  expect(builds).toContainEqual(expect.stringMatching(new RegExp(`/wasm/player-${flavor}/gelenk_bg\\.wasm$`)));
  // Nothing else: neither glue nor wasm of the other backend's player build, nor of the
  // editor's builds (`/wasm/webgpu/`, `/wasm/webgl/`).
  expect(builds.filter((path) => !path.includes(`/wasm/player-${flavor}/`))).toEqual([]);
});

// Twenty players on one page share one GPU device (WebGPU: a surface per canvas; the
// WebGL2 fallback: one WebGL context drawing for every canvas), each canvas shows the
// character, and disposing frees what they held: 100 create/dispose cycles leave no
// renderer, surface or texture behind and do not grow wasm memory or the JS heap.
import { expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";

interface Live {
  renderers: number;
  surfaces: number;
  imageSets: number;
  textures: number;
  textureBytes: number;
  backend: string;
  wasmBytes: number;
  jsHeap: number | null;
}

interface PlayersPage {
  create(count: number): Promise<number>;
  disposeAll(): void;
  cycles(count: number): Promise<void>;
  live(): Promise<Live>;
  errors: string[];
  frames(): number[];
  backends(): string[];
}

declare global {
  interface Window {
    gelenkPlayers?: PlayersPage;
  }
}

const COUNT = 20;
const CYCLES = 100;

async function open(page: Page, query = ""): Promise<string[]> {
  const problems: string[] = [];
  page.on("pageerror", (e) => problems.push(e.message));
  // Chromium warns (and loses the oldest context) past its cap of WebGL contexts.
  page.on("console", (m) => {
    if (/too many active webgl contexts|context lost/i.test(m.text())) problems.push(m.text());
  });
  await page.goto(`./players.html${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === "true");
  return problems;
}

/** JS heap in use after a full garbage collection (Chromium's DevTools protocol). */
async function heapAfterGc(page: Page): Promise<number> {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("HeapProfiler.collectGarbage");
  const { usedSize } = await cdp.send("Runtime.getHeapUsage");
  await cdp.detach();
  return usedSize;
}

/** Share of each canvas's pixels that are not the white background. */
async function drawnShares(page: Page): Promise<number[]> {
  const shot = PNG.sync.read(await page.screenshot({ fullPage: true, scale: "css" }));
  const boxes = await page.locator("#grid canvas").evaluateAll((canvases) =>
    canvases.map((c) => {
      const r = c.getBoundingClientRect();
      return { x: r.x + window.scrollX, y: r.y + window.scrollY, width: r.width, height: r.height };
    }),
  );
  return boxes.map((box) => {
    let drawn = 0;
    let total = 0;
    for (let y = Math.ceil(box.y); y < Math.floor(box.y + box.height); y++) {
      for (let x = Math.ceil(box.x); x < Math.floor(box.x + box.width); x++) {
        const i = (y * shot.width + x) * 4;
        total++;
        if (shot.data[i] + shot.data[i + 1] + shot.data[i + 2] < 3 * 235) drawn++;
      }
    }
    return drawn / Math.max(1, total);
  });
}

async function twentyThenCycles(page: Page, query: string, backend: string): Promise<void> {
  const problems = await open(page, query);
  const before = await page.evaluate(() => (window.gelenkPlayers as PlayersPage).live());
  expect(before).toMatchObject({ renderers: 0, surfaces: 0, imageSets: 0, textures: 0 });

  await page.evaluate((n) => (window.gelenkPlayers as PlayersPage).create(n), COUNT);
  await page.waitForFunction(() => (window.gelenkPlayers as PlayersPage).frames().every((f) => f > 3), undefined, {
    timeout: 30_000,
  });
  // HiDPI: every drawing buffer is its CSS size in device pixels.
  const sizes = await page
    .locator("#grid canvas")
    .evaluateAll((canvases: HTMLCanvasElement[]) =>
      canvases.map((c) => [c.width, c.height, Math.round(c.clientWidth * devicePixelRatio)]),
    );
  for (const [width, height, wanted] of sizes) expect([width, height]).toEqual([wanted, wanted]);
  const backends = await page.evaluate(() => (window.gelenkPlayers as PlayersPage).backends());
  expect(backends).toEqual(Array(COUNT).fill(backend));
  const shares = await drawnShares(page);
  expect(shares).toHaveLength(COUNT);
  // The walking character covers about a fifth of each canvas; every canvas shows it.
  for (const share of shares) expect(share).toBeGreaterThan(0.05);
  const busy = await page.evaluate(() => (window.gelenkPlayers as PlayersPage).live());
  // One project, so one set of textures for all twenty.
  expect(busy).toMatchObject({ backend, renderers: COUNT, imageSets: 1 });
  expect(busy.surfaces).toBe(backend === "WebGPU" ? COUNT : 0);
  expect(busy.textures).toBeGreaterThan(0);

  await page.evaluate(() => (window.gelenkPlayers as PlayersPage).disposeAll());
  expect(await page.evaluate(() => (window.gelenkPlayers as PlayersPage).live())).toMatchObject({
    renderers: 0,
    surfaces: 0,
    imageSets: 0,
    textures: 0,
  });

  // 100 cycles in four runs of 25, with wasm memory after each.
  const warmHeap = await heapAfterGc(page);
  const memory = [(await page.evaluate(() => (window.gelenkPlayers as PlayersPage).live())).wasmBytes];
  for (let run = 0; run < 4; run++) {
    await page.evaluate((n) => (window.gelenkPlayers as PlayersPage).cycles(n), CYCLES / 4);
    memory.push((await page.evaluate(() => (window.gelenkPlayers as PlayersPage).live())).wasmBytes);
  }
  const after = await page.evaluate(() => (window.gelenkPlayers as PlayersPage).live());
  const afterHeap = await heapAfterGc(page);
  console.log(
    `${backend}: wasm memory every 25 cycles ${memory.map((m) => `${(m / 1024).toFixed(0)} KiB`).join(", ")}; ` +
      `JS heap after GC ${warmHeap} → ${afterHeap} bytes; the project's images: ${busy.textureBytes} bytes`,
  );
  expect(after).toMatchObject({ renderers: 0, surfaces: 0, imageSets: 0, textures: 0, textureBytes: 0 });
  // wasm memory never shrinks, so a leak shows as steady growth: a leaked project would
  // take its decoded images (`textureBytes`) every cycle. WebGPU measures flat. On WebGL2
  // the high-water mark climbs for the first dozens of cycles (upload staging copies live
  // in wasm memory until a GL fence signals; more are in flight on slower frames), then
  // stays flat for hundreds: so the last 50 cycles must add less than two projects' worth.
  expect(memory[4] - memory[2]).toBeLessThan(2 * busy.textureBytes);
  // A leaked player (canvas, closures, wasm wrappers) would cost far more than this per cycle.
  expect(afterHeap - warmHeap).toBeLessThan(2_000_000);
  expect(await page.evaluate(() => (window.gelenkPlayers as PlayersPage).errors)).toEqual([]);
  expect(problems).toEqual([]);
}

test("20 players share one GPU device and dispose without leaks", async ({ page }, info) => {
  test.setTimeout(180_000);
  const backend = info.project.name === "webgpu" ? "WebGPU" : "WebGL2/GL";
  await twentyThenCycles(page, "", backend);
});

test.describe("at devicePixelRatio 2", () => {
  test.use({ deviceScaleFactor: 2 });
  test("forced WebGL2: 20 players on one WebGL context, disposed without leaks", async ({ page }, info) => {
    // The webgl2 project already runs WebGL2 above; here the fallback runs beside WebGPU.
    test.skip(info.project.name !== "webgpu", "the webgl2 project covers WebGL2 in the test above");
    test.setTimeout(180_000);
    await twentyThenCycles(page, "?flavor=webgl", "WebGL2/GL");
  });
});

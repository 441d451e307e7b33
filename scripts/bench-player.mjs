// The embeddable player's figures for `npm run bench` (issue 9): the download size of
// each build, and in headless Chromium the time from `Player.create` to the first frame
// and the CPU time per frame of 1, 10 and 100 players on one page. The built files
// (web/player/dist, web/core/dist) are served as they are, with an import map for the
// package names, so nothing is bundled or transformed on the way.
import { existsSync, readdirSync, readFileSync } from "node:fs";
import { createServer } from "node:http";
import { extname, join, normalize, sep } from "node:path";
import { gzipSync } from "node:zlib";

const kb = (bytes) => `${(bytes / 1024).toFixed(1)} KB`;
const gz = (bytes) => gzipSync(bytes, { level: 9 }).length;
const median = (values) => [...values].sort((a, b) => a - b)[Math.floor(values.length / 2)];

/** The demo file the browser figures play (the runtime export: one atlas page). */
const DEMO = "/public/demo/hero.runtime.gelenk";
/** Fresh pages (empty cache) timed from `create` to the first frame. */
const FIRST_FRAME_RUNS = 5;
/** Players on one page for the CPU-per-frame rows. */
const COUNTS = [1, 10, 100];
/** `frameTime` sums (each player's median of its last 60 frames) read every WINDOW frames. */
const SAMPLES = 5;
const WINDOW = 20;

/** Gzipped JS + wasm a page downloads for each build (unminified ESM, as in dist/). */
function sizeRows(root) {
  // What `import "@gelenk/player"` loads: not the worker and single-file entries.
  const other = new Set(["worker.js", "single.js", "gelenk-player.iife.js"]);
  const js = (dir) =>
    readdirSync(dir)
      .filter((f) => f.endsWith(".js") && !other.has(f))
      .map((f) => readFileSync(join(dir, f)));
  // The core's browser entry and what it imports: all but the Node entry.
  const coreJs = join(root, "web", "core", "dist");
  const playerJs = [
    ...js(join(root, "web", "player", "dist")),
    ...readdirSync(coreJs)
      .filter((f) => f.endsWith(".js") && f !== "node.js")
      .map((f) => readFileSync(join(coreJs, f))),
  ];
  const rows = [];
  for (const [flavor, label] of [
    ["player-webgpu", "default (WebGPU) build"],
    ["player-webgl", "WebGL2 fallback"],
  ]) {
    const dir = join(root, "web", "core", "dist", "wasm", flavor);
    const jsGz = gz(Buffer.concat([...playerJs, readFileSync(join(dir, "gelenk.js"))]));
    const wasmGz = gz(readFileSync(join(dir, "gelenk_bg.wasm")));
    rows.push([
      `player download, ${label}: JS + wasm`,
      `${kb(jsGz + wasmGz)} gz`,
      `JS ${kb(jsGz)} + wasm ${kb(wasmGz)}; player + core dist JS, unminified${flavor === "player-webgpu" ? "; target < 120 KB" : ""}`,
    ]);
  }
  const single = join(root, "web", "player", "dist", "gelenk-player.iife.js");
  if (existsSync(single)) {
    rows.push([
      "player single-file build (gelenk-player.iife.js, wasm inlined)",
      `${kb(gz(readFileSync(single)))} gz`,
      "minified; WebGPU only; the wasm inlined deflated + base64",
    ]);
  }
  return rows;
}

const TYPES = {
  ".html": "text/html",
  ".js": "text/javascript",
  ".mjs": "text/javascript",
  ".wasm": "application/wasm",
  ".gelenk": "application/octet-stream",
};

const PAGE = `<!doctype html>
<meta charset="utf-8" />
<script type="importmap">
  { "imports": { "@gelenk/core": "/web/core/dist/index.js", "@gelenk/player": "/web/player/dist/index.js" } }
</script>
<style>body { margin: 0; display: flex; flex-wrap: wrap; } canvas { width: 80px; height: 80px; display: block; }</style>
<script type="module">
  import { Player } from "@gelenk/player";
  const frame = () => new Promise((resolve) => requestAnimationFrame(resolve));
  const firstFrame = (player) => new Promise((resolve) => (player.frames > 0 ? resolve() : player.on("loaded", resolve)));
  const canvas = (size) => {
    const c = document.createElement("canvas");
    if (size) c.style.width = c.style.height = size;
    document.body.append(c);
    return c;
  };
  const kept = [];
  /** ms from Player.create to the end of its first frame. */
  window.benchFirstFrame = async (src) => {
    const start = performance.now();
    const player = await Player.create(canvas("300px"), { src });
    await firstFrame(player);
    kept.push(player);
    return { ms: performance.now() - start, backend: player.backend };
  };
  /** Sums of every player's frameTime, one per window of 60 frames; and frames per second. */
  window.benchPlayers = async (count, src, samples, every) => {
    const data = new Uint8Array(await (await fetch(src)).arrayBuffer());
    const players = await Promise.all(Array.from({ length: count }, () => Player.create(canvas(), { data })));
    const errors = [];
    for (const p of players) p.on("error", (e) => errors.push(e.message));
    await Promise.all(players.map(firstFrame));
    for (let i = 0; i < 30; i++) await frame();
    const sums = [];
    const start = performance.now();
    const frames0 = players[0].frames;
    for (let s = 0; s < samples; s++) {
      for (let i = 0; i < every; i++) await frame();
      sums.push(players.reduce((sum, p) => sum + p.frameTime, 0));
    }
    const fps = ((players[0].frames - frames0) * 1000) / (performance.now() - start);
    const running = players.filter((p) => p.running).length;
    const backend = players[0].backend;
    for (const p of players) p.dispose();
    return { sums, fps, running, errors, backend };
  };
  document.body.dataset.ready = "true";
</script>`;

/** Serves `root` (and the bench page), cross-origin isolated for 5 µs `performance.now()`. */
function serve(root) {
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? "/", "http://x").pathname);
    const headers = { "Cross-Origin-Opener-Policy": "same-origin", "Cross-Origin-Embedder-Policy": "require-corp" };
    if (path === "/bench.html") {
      res.writeHead(200, { ...headers, "Content-Type": "text/html" }).end(PAGE);
      return;
    }
    const file = normalize(join(root, path));
    if (!file.startsWith(root + sep) || !existsSync(file)) {
      res.writeHead(404, headers).end();
      return;
    }
    const type = TYPES[extname(file)] ?? "application/octet-stream";
    res.writeHead(200, { ...headers, "Content-Type": type }).end(readFileSync(file));
  });
  return new Promise((resolve) => server.listen(0, "127.0.0.1", () => resolve(server)));
}

/** The flags of playwright.config.ts's "webgpu" project (WebGPU on SwiftShader's Vulkan). */
const CHROMIUM_ARGS = [
  "--no-sandbox",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-quic",
  "--enable-unsafe-swiftshader",
  "--enable-unsafe-webgpu",
  "--enable-features=Vulkan",
  "--use-vulkan=swiftshader",
  "--use-angle=swiftshader",
];

async function browserRows(root) {
  const { chromium } = await import("@playwright/test");
  const server = await serve(root);
  const base = `http://127.0.0.1:${server.address().port}`;
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium",
    args: CHROMIUM_ARGS,
  });
  /** A fresh context (empty cache) on the bench page. */
  const open = async () => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    const problems = [];
    page.on("pageerror", (e) => problems.push(e.message));
    await page.goto(`${base}/bench.html`);
    await page.waitForFunction(() => document.body.dataset.ready === "true");
    return { page, context, problems };
  };
  const rows = [];
  try {
    const cold = [];
    const warm = [];
    let backend = "";
    for (let r = 0; r < FIRST_FRAME_RUNS; r++) {
      const { page, context, problems } = await open();
      const first = await page.evaluate((src) => window.benchFirstFrame(src), DEMO);
      const second = await page.evaluate((src) => window.benchFirstFrame(src), DEMO);
      if (problems.length > 0) throw new Error(`bench page: ${problems.join("; ")}`);
      cold.push(first.ms);
      warm.push(second.ms);
      backend = first.backend;
      await context.close();
    }
    const file = DEMO.split("/").pop();
    rows.push([
      `player: create → first frame, ${file}, first player of a page`,
      `${median(cold).toFixed(0)} ms`,
      `headless Chromium, ${backend} (SwiftShader); wasm load + GPU device + file; median of ${FIRST_FRAME_RUNS}`,
    ]);
    rows.push([
      `player: create → first frame, ${file}, second player`,
      `${median(warm).toFixed(1)} ms`,
      `core, device and project shared with the first; median of ${FIRST_FRAME_RUNS}`,
    ]);
    for (const count of COUNTS) {
      const { page, context, problems } = await open();
      const result = await page.evaluate(
        ([n, src, s, w]) => window.benchPlayers(n, src, s, w),
        [count, DEMO, SAMPLES, WINDOW],
      );
      if (problems.length > 0 || result.errors.length > 0) {
        throw new Error(`bench page: ${[...problems, ...result.errors].join("; ")}`);
      }
      if (result.running !== count) throw new Error(`only ${result.running} of ${count} players were running`);
      const ms = median(result.sums);
      rows.push([
        `player: CPU time per frame, ${count} demo player${count === 1 ? "" : "s"} on one page`,
        `${ms.toFixed(2)} ms`,
        `${((ms * 1000) / count).toFixed(0)} µs per player; ${result.fps.toFixed(0)} fps; 80×80 px canvases; in the frame callbacks; median of ${SAMPLES} samples`,
      ]);
      await context.close();
    }
  } finally {
    await browser.close();
    server.close();
  }
  return rows;
}

/** Every row of the player's figures; the browser ones need the built dist/ files. */
export async function playerRows(root) {
  return [...sizeRows(root), ...(await browserRows(root))];
}

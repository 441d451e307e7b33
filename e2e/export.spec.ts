// File ▸ Export: the runtime .gelenk plays in the player page as the editor draws the
// editable document; sprite sheets, PNG sequences (ZIP) and WebM come out whole and right;
// Cancel stops a frame export and downloads nothing.
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { type Download, expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";
import { openEditor } from "./support";

/** Where a run keeps its pictures, to look at by hand (GELENK_SHOTS: a folder other runs do not clear). */
const shots = () => `${process.env.GELENK_SHOTS ?? "test-results"}/export-${test.info().project.name}`;

/** What the export's test hook takes (`FrameRequest` in web/editor/src/export/index.ts). */
interface FrameRequest {
  animation: string;
  time: number;
  width: number;
  height: number;
  view: { centerX: number; centerY: number; pixelsPerUnit: number };
  clear: [number, number, number, number];
}
type Hooked = Window & { gelenkExport?: { renderFrame(request: FrameRequest): Promise<string> } };

async function openExport(page: Page): Promise<void> {
  await page.locator("#file-menu").click();
  await page.locator("#file-menu-list").screenshot({ path: `${shots()}/file-menu.png` });
  await page.locator("#export").click();
  await expect(page.locator("#export-dialog")).toBeVisible();
}

async function bytesOf(download: Download): Promise<Buffer> {
  const path = await download.path();
  return readFileSync(path);
}

/** Runs the dialog's export and returns its download(s). */
async function exportFiles(page: Page, count = 1): Promise<Download[]> {
  const downloads: Download[] = [];
  const all = new Promise<void>((resolve) => {
    const seen = (d: Download) => {
      downloads.push(d);
      if (downloads.length === count) {
        page.off("download", seen);
        resolve();
      }
    };
    page.on("download", seen);
  });
  await page.locator("#export-run").click();
  await all;
  return downloads;
}

/** A frame of the editable document through the export's renderer, as a PNG. */
async function editorFrame(page: Page, request: FrameRequest): Promise<PNG> {
  const base64 = await page.evaluate((r) => {
    const hook = (window as Hooked).gelenkExport;
    if (!hook) throw new Error("no export hook");
    return hook.renderFrame(r);
  }, request);
  return PNG.sync.read(Buffer.from(base64, "base64"));
}

/** Straight-alpha `png` over white, as the player's canvas shows over its white element. */
function overWhite(png: PNG): PNG {
  const out = new PNG({ width: png.width, height: png.height });
  for (let i = 0; i < png.data.length; i += 4) {
    const a = png.data[i + 3] / 255;
    for (let c = 0; c < 3; c++) out.data[i + c] = Math.round(png.data[i + c] * a + 255 * (1 - a));
    out.data[i + 3] = 255;
  }
  return out;
}

/** The share of pixels whose largest channel difference is over `threshold`. */
function differingShare(a: PNG, b: PNG, threshold: number): number {
  expect([a.width, a.height]).toEqual([b.width, b.height]);
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(
      Math.abs(a.data[i] - b.data[i]),
      Math.abs(a.data[i + 1] - b.data[i + 1]),
      Math.abs(a.data[i + 2] - b.data[i + 2]),
    );
    if (d > threshold) n++;
  }
  return n / (a.width * a.height);
}

function nonWhiteShare(png: PNG): number {
  let n = 0;
  for (let i = 0; i < png.data.length; i += 4) if (png.data[i] + png.data[i + 1] + png.data[i + 2] < 3 * 240) n++;
  return n / (png.width * png.height);
}

function save(png: PNG, name: string): void {
  mkdirSync(shots(), { recursive: true });
  writeFileSync(`${shots()}/${name}.png`, PNG.sync.write(png));
}

/** The entries of a store-only ZIP (what the export writes), read from its central directory. */
function unzip(bytes: Buffer): { name: string; data: Buffer }[] {
  const end = bytes.lastIndexOf(Buffer.from([0x50, 0x4b, 0x05, 0x06]));
  expect(end).toBeGreaterThan(0);
  const count = bytes.readUInt16LE(end + 10);
  let at = bytes.readUInt32LE(end + 16);
  const entries: { name: string; data: Buffer }[] = [];
  for (let i = 0; i < count; i++) {
    expect(bytes.readUInt32LE(at)).toBe(0x02014b50);
    expect(bytes.readUInt16LE(at + 10)).toBe(0); // stored
    const size = bytes.readUInt32LE(at + 20);
    const nameLength = bytes.readUInt16LE(at + 28);
    const extra = bytes.readUInt16LE(at + 30);
    const comment = bytes.readUInt16LE(at + 32);
    const local = bytes.readUInt32LE(at + 42);
    const name = bytes.subarray(at + 46, at + 46 + nameLength).toString("utf8");
    expect(bytes.readUInt32LE(local)).toBe(0x04034b50);
    const start = local + 30 + bytes.readUInt16LE(local + 26) + bytes.readUInt16LE(local + 28);
    entries.push({ name, data: bytes.subarray(start, start + size) });
    at += 46 + nameLength + extra + comment;
  }
  return entries;
}

/** `[count, width, height]` from the summary ("24 frames at 30 fps · 180 × 260 px …"). */
async function summary(page: Page): Promise<[number, number, number]> {
  const text = (await page.locator("#export-summary").textContent()) ?? "";
  const m = /^(\d+) frames at \d+ fps · (\d+) × (\d+) px/.exec(text);
  if (!m) throw new Error(`unexpected summary: ${text}`);
  return [Number(m[1]), Number(m[2]), Number(m[3])];
}

test("the runtime .gelenk plays in the player page as the editor draws the editable document", async ({
  page,
  context,
}) => {
  const errors = await openEditor(page);
  await openExport(page);
  await page.locator("#export-dialog").screenshot({ path: `${shots()}/dialog-runtime.png` });
  const [download] = await exportFiles(page);
  expect(download.suggestedFilename()).toBe("hero.runtime.gelenk");
  const runtime = await bytesOf(download);
  // One atlas page, every image used; the file's document (its first chunk, after the
  // 16-byte header) draws from that page and has no editor-only mesh hulls left.
  await expect(page.locator("#export-result")).toContainText("1 atlas page:");
  await expect(page.locator("#export-result")).not.toContainText("left out");
  expect(Number(await page.locator("#export-result").getAttribute("data-bytes"))).toBe(runtime.length);
  expect(runtime.subarray(16, 20).toString("latin1")).toBe("JSON");
  const json = runtime.subarray(24, 24 + runtime.readUInt32LE(20)).toString("utf8");
  const doc = JSON.parse(json) as { images: { name: string }[] };
  expect(doc.images.map((i) => i.name)).toEqual(["page-0"]);
  expect(json).not.toContain('"hull"');

  // The player page plays the exported bytes in place of its usual file.
  const player = await context.newPage();
  const playerErrors: string[] = [];
  player.on("pageerror", (e) => playerErrors.push(e.message));
  await player.route("**/demo/hero.runtime.gelenk", (route) =>
    route.fulfill({ body: runtime, contentType: "application/octet-stream" }),
  );
  await player.goto("./player.html");
  type Element = HTMLElement & {
    player?: import("@gelenk/player").Player;
  };
  await player.waitForFunction(() => ((document.getElementById("hero") as Element | null)?.player?.frames ?? 0) > 3);
  const time = 0.4;
  // Paused at the time, with the cloth at rest on that pose: what the editor's frame does.
  const framesNow = () => (document.getElementById("hero") as Element).player?.frames ?? 0;
  const waitFrames = async () => {
    const seen = await player.evaluate(framesNow);
    await player.waitForFunction(
      (n) => ((document.getElementById("hero") as Element).player?.frames ?? 0) > n + 2,
      seen,
    );
  };
  await player.evaluate((t) => {
    const p = (document.getElementById("hero") as Element).player;
    p?.pause();
    p?.seek(t);
  }, time);
  await waitFrames();
  await player.evaluate(() => (document.getElementById("hero") as Element).player?.character.resetCloth());
  await waitFrames();
  // The player's framing, measured through its public mapping.
  const framing = await player.evaluate(() => {
    const p = (document.getElementById("hero") as Element).player;
    if (!p) throw new Error("no player");
    const canvas = p.canvas;
    const dpr = canvas.width / canvas.clientWidth;
    const [cx, cy] = p.toWorld(canvas.clientWidth / 2, canvas.clientHeight / 2);
    const [x1] = p.toWorld(canvas.clientWidth / 2 + 1, canvas.clientHeight / 2);
    return { width: canvas.width, height: canvas.height, centerX: cx, centerY: cy, pixelsPerUnit: dpr / (x1 - cx) };
  });
  const shown = PNG.sync.read(await player.locator("#hero canvas").screenshot());
  save(shown, "player");
  expect([shown.width, shown.height]).toEqual([framing.width, framing.height]);

  const request = (t: number): FrameRequest => ({
    animation: "walk",
    time: t,
    width: framing.width,
    height: framing.height,
    view: { centerX: framing.centerX, centerY: framing.centerY, pixelsPerUnit: framing.pixelsPerUnit },
    clear: [0, 0, 0, 0],
  });
  const drawn = overWhite(await editorFrame(page, request(time)));
  save(drawn, "editor");
  expect(nonWhiteShare(shown)).toBeGreaterThan(0.1);
  // Tolerance: the atlas samples the same texels, but a region's quad now covers only its
  // trimmed part and the page's extruded border replaces the original image's clamp, so
  // edge pixels may differ by a filter step; and the two pages' canvases composite through
  // different paths (8-bit rounding). So: at most 0.5 % of pixels off by more than 24 levels.
  const same = differingShare(shown, drawn, 24);
  // The comparison tells frames apart: a quarter second later differs by far more.
  const other = differingShare(shown, overWhite(await editorFrame(page, request(time + 0.25))), 24);
  test.info().annotations.push({ type: "differing", description: `same time ${same}, 0.25 s later ${other}` });
  expect(same).toBeLessThan(0.005);
  expect(other).toBeGreaterThan(0.02);
  expect(errors).toEqual([]);
  expect(playerErrors).toEqual([]);
});

test("frames come out with straight alpha: transparent over white matches a white background", async ({ page }) => {
  const errors = await openEditor(page);
  // The whole character in a 320 × 400 frame.
  const bounds = await page.evaluate(() => [...(window.gelenk?.player.project.contentBounds() ?? [])]);
  const scale = Math.min(300 / (bounds[2] - bounds[0]), 380 / (bounds[3] - bounds[1]));
  const request: FrameRequest = {
    animation: "walk",
    time: 0.2,
    width: 320,
    height: 400,
    view: { centerX: (bounds[0] + bounds[2]) / 2, centerY: (bounds[1] + bounds[3]) / 2, pixelsPerUnit: scale },
    clear: [0, 0, 0, 0],
  };
  const transparent = await editorFrame(page, request);
  const white = await editorFrame(page, { ...request, clear: [1, 1, 1, 1] });
  let partial = 0;
  for (let i = 3; i < transparent.data.length; i += 4)
    if (transparent.data[i] > 0 && transparent.data[i] < 200) partial++;
  // Antialiased edges exist, and composited they match the frame drawn on white: a
  // premultiplied PNG read as straight would darken them (a dark fringe).
  expect(partial).toBeGreaterThan(50);
  expect(differingShare(overWhite(transparent), white, 6)).toBeLessThan(0.001);
  expect(errors).toEqual([]);
});

test("a sprite sheet of the walk: columns × rows of the frame size, every cell drawn and moving", async ({ page }) => {
  const errors = await openEditor(page);
  await openExport(page);
  await page.locator("#export-format").selectOption("sheet");
  await page.locator("#export-animation").selectOption("walk");
  await page.locator("#export-fps").fill("12");
  await page.locator("#export-scale").fill("50");
  await page.locator("#export-columns").fill("4");
  await page.locator("#export-sheet-json").check();
  const [count, width, height] = await summary(page);
  await page.locator("#export-dialog").screenshot({ path: `${shots()}/dialog-sheet.png` });
  const downloads = await exportFiles(page, 2);
  const sheetFile = downloads.find((d) => d.suggestedFilename().endsWith(".png"));
  const jsonFile = downloads.find((d) => d.suggestedFilename().endsWith(".json"));
  expect(sheetFile?.suggestedFilename()).toBe("hero-walk-sheet.png");
  if (!sheetFile || !jsonFile) throw new Error("missing downloads");
  const sheetBytes = await bytesOf(sheetFile);
  mkdirSync(shots(), { recursive: true });
  writeFileSync(`${shots()}/walk-sheet.png`, sheetBytes);
  const sheet = PNG.sync.read(sheetBytes);
  const rows = Math.ceil(count / 4);
  expect([sheet.width, sheet.height]).toEqual([4 * width, rows * height]);
  const rects = JSON.parse((await bytesOf(jsonFile)).toString("utf8")) as {
    frames: { x: number; y: number; width: number; height: number }[];
  };
  expect(rects.frames.length).toBe(count);
  expect(rects.frames[5]).toEqual({ x: width, y: height, width, height, time: expect.any(Number) });
  // Each cell: its alpha, how much of it is drawn, and whether it touches the cell's edge
  // (the whole character must fit inside its cell).
  const cell = (i: number) => {
    const alpha: number[] = [];
    let touches = false;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const a = sheet.data[((Math.floor(i / 4) * height + y) * sheet.width + (i % 4) * width + x) * 4 + 3];
        alpha.push(a);
        if (a > 0 && (x === 0 || y === 0 || x === width - 1 || y === height - 1)) touches = true;
      }
    }
    return { alpha, drawn: alpha.filter((a) => a > 0).length / alpha.length, touches };
  };
  const cells = Array.from({ length: count }, (_, i) => cell(i));
  for (const c of cells) {
    expect(c.drawn).toBeGreaterThan(0.1);
    expect(c.touches).toBe(false);
  }
  for (let i = 1; i < count; i++) {
    const changed = cells[i].alpha.filter((a, k) => Math.abs(a - cells[i - 1].alpha[k]) > 64).length;
    expect(changed).toBeGreaterThan(50);
  }
  expect(errors).toEqual([]);
});

test("a PNG sequence is one ZIP with a PNG per frame", async ({ page }) => {
  const errors = await openEditor(page);
  await openExport(page);
  await page.locator("#export-format").selectOption("png");
  await page.locator("#export-fps").fill("10");
  await page.locator("#export-scale").fill("40");
  await page.locator("#export-background").selectOption("color");
  await page.locator("#export-background-color").fill("#336699");
  const [count, width, height] = await summary(page);
  const [download] = await exportFiles(page);
  expect(download.suggestedFilename()).toBe("hero-walk.zip");
  const entries = unzip(await bytesOf(download));
  expect(entries.map((e) => e.name)).toEqual(
    Array.from({ length: count }, (_, i) => `walk_${String(i).padStart(4, "0")}.png`),
  );
  const first = PNG.sync.read(entries[0].data);
  expect([first.width, first.height]).toEqual([width, height]);
  // The chosen colour fills the corner.
  expect([...first.data.subarray(0, 4)]).toEqual([0x33, 0x66, 0x99, 255]);
  await expect(page.locator("#export-result")).toContainText("hero-walk.zip");
  expect(errors).toEqual([]);
});

test("Cancel stops a frame export between frames and downloads nothing", async ({ page }) => {
  const errors = await openEditor(page);
  await openExport(page);
  await page.locator("#export-format").selectOption("png");
  await page.locator("#export-fps").fill("120");
  await page.locator("#export-scale").fill("150");
  const [count] = await summary(page);
  let downloaded = false;
  page.on("download", () => {
    downloaded = true;
  });
  await page.locator("#export-run").click();
  await expect(page.locator("#export-progress-text")).toHaveText(/^[1-9]\d* \//);
  await page.locator("#export-dialog").screenshot({ path: `${shots()}/dialog-progress.png` });
  await page.locator("#export-cancel").click();
  await expect(page.locator("#export-result")).toHaveText("Cancelled: nothing was exported.");
  const done = Number(/^(\d+)/.exec((await page.locator("#export-progress-text").textContent()) ?? "")?.[1]);
  expect(done).toBeLessThan(count);
  await page.waitForTimeout(500);
  expect(downloaded).toBe(false);
  // The dialog works again afterwards.
  await expect(page.locator("#export-run")).toBeEnabled();
  expect(errors).toEqual([]);
});

test("WebM video records where the browser can, and says so where it cannot", async ({ page }) => {
  const errors = await openEditor(page);
  await openExport(page);
  await page.locator("#export-format").selectOption("webm");
  await page.locator("#export-fps").fill("10");
  await page.locator("#export-scale").fill("40");
  const available = await page.evaluate(
    () => typeof MediaRecorder !== "undefined" && MediaRecorder.isTypeSupported("video/webm"),
  );
  await page.locator("#export-dialog").screenshot({ path: `${shots()}/dialog-webm.png` });
  if (!available) {
    await expect(page.locator("#export-video-note")).toHaveText("WebM video is not available in this browser.");
    await expect(page.locator("#export-run")).toBeDisabled();
    return;
  }
  const [download] = await exportFiles(page);
  expect(download.suggestedFilename()).toBe("hero-walk.webm");
  const bytes = await bytesOf(download);
  // An EBML (Matroska/WebM) header, and more than a header's worth of video.
  expect([...bytes.subarray(0, 4)]).toEqual([0x1a, 0x45, 0xdf, 0xa3]);
  expect(bytes.length).toBeGreaterThan(2000);
  expect(errors).toEqual([]);
});

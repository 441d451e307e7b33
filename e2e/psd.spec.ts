// PSD import (issue 7): a Photoshop document written here with ag-psd (coloured rectangles
// that overlap, one in a group, one hidden, one half transparent) is dropped on the
// viewport; its visible layers come in as images and slots on the root, drawn bottom layer
// first, each where it was in the document; one undo removes the whole import.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { initializeCanvas, type Layer, type Psd, writePsdBuffer } from "ag-psd";
import { PNG } from "pngjs";
import { blob as blobOf, dropFiles, openEditor, type Rgb, viewportShot } from "./support";

// ag-psd makes image data through a canvas unless told how; Node has none (and needs none).
initializeCanvas(
  () => {
    throw new Error("no canvas in Node");
  },
  (width, height) => ({ width, height, data: new Uint8ClampedArray(width * height * 4) }) as ImageData,
);

const RED: Rgb = [220, 40, 40];
const GREEN: Rgb = [40, 200, 60];
const BLUE: Rgb = [40, 80, 230];
const YELLOW: Rgb = [240, 220, 30];
const BLACK: Rgb = [0, 0, 0];

/** A rectangle layer: `color` over [left, right) × [top, bottom) of the document. */
interface Rect {
  name: string;
  color: Rgb;
  left: number;
  top: number;
  width: number;
  height: number;
  hidden?: boolean;
  opacity?: number;
}

const DOC = { width: 240, height: 160 };
// Bottom first (as in the PSD). Green overlaps red, blue overlaps green: the top one shows.
const BACK: Rect = { name: "back", color: RED, left: 20, top: 24, width: 90, height: 70 };
const MIDDLE: Rect = { name: "middle", color: GREEN, left: 80, top: 54, width: 70, height: 60 };
const HIDDEN: Rect = { name: "hidden", color: YELLOW, left: 60, top: 40, width: 120, height: 80, hidden: true };
const TOP: Rect = { name: "top", color: BLUE, left: 130, top: 90, width: 80, height: 50 };
const GHOST: Rect = { name: "ghost", color: BLACK, left: 170, top: 16, width: 40, height: 30, opacity: 0.5 };
/** What shows, bottom first (the hidden one does not). */
const VISIBLE = [BACK, MIDDLE, TOP, GHOST];

function layer(r: Rect): Layer {
  // A transparent pixel frame around the colour: the import trims it.
  const [w, h] = [r.width + 4, r.height + 4];
  const data = new Uint8ClampedArray(w * h * 4);
  for (let y = 2; y < h - 2; y++) {
    for (let x = 2; x < w - 2; x++) data.set([...r.color, 255], (y * w + x) * 4);
  }
  return {
    name: r.name,
    left: r.left - 2,
    top: r.top - 2,
    right: r.left + r.width + 2,
    bottom: r.top + r.height + 2,
    hidden: r.hidden,
    opacity: r.opacity ?? 1,
    imageData: { width: w, height: h, data },
  };
}

function fixture(): number[] {
  const psd: Psd = {
    ...DOC,
    children: [
      layer(BACK),
      // A group: flattened, its layer keeps its place in the order.
      { name: "group", opened: true, children: [layer(MIDDLE)] },
      layer(HIDDEN),
      layer(TOP),
      layer(GHOST),
    ],
  };
  return [...writePsdBuffer(psd, { noBackground: true })];
}

/** The colour blobs as the document composites them: count and centroid, document pixels. */
function expectedBlobs(): Map<Rect, { count: number; x: number; y: number }> {
  const top = new Array<Rect | undefined>(DOC.width * DOC.height);
  for (const r of VISIBLE) {
    for (let y = r.top; y < r.top + r.height; y++) {
      for (let x = r.left; x < r.left + r.width; x++) top[y * DOC.width + x] = r;
    }
  }
  const out = new Map<Rect, { count: number; x: number; y: number }>();
  for (const r of VISIBLE) {
    let [count, sx, sy] = [0, 0, 0];
    for (let i = 0; i < top.length; i++) {
      if (top[i] !== r) continue;
      count++;
      // Pixel centres.
      sx += (i % DOC.width) + 0.5;
      sy += Math.floor(i / DOC.width) + 0.5;
    }
    out.set(r, { count, x: sx / count, y: sy / count });
  }
  return out;
}

/** The number and centroid of pixels near `color` (the layers are flat colours), by pixel centres. */
const blob = (png: PNG, color: Rgb) => blobOf(png, color, { offset: 0.5 });

/**
 * Checks a shot of the viewport against the document: each colour shows where the document
 * shows it (an overlap belongs to the layer above), at the camera's scale; the hidden layer
 * not at all; the half-transparent one as a darker background.
 */
async function showsLayers(page: Page, shot: PNG): Promise<void> {
  // Document pixels to the canvas: the document's centre on the root's origin, y up.
  const toScreen = (x: number, y: number) =>
    page.evaluate(([wx, wy]) => window.gelenk?.player.toScreen(wx, wy) ?? [0, 0], [
      x - DOC.width / 2,
      DOC.height / 2 - y,
    ] as const);
  const [x0] = await toScreen(0, 0);
  const [x1] = await toScreen(100, 0);
  const scale = (x1 - x0) / 100;
  expect(scale).toBeGreaterThan(1.5);
  const want = expectedBlobs();
  const back = want.get(BACK);
  const gotBack = blob(shot, BACK.color);
  for (const r of [BACK, MIDDLE, TOP]) {
    const got = blob(shot, r.color);
    const w = want.get(r);
    if (!w || !back) throw new Error("no blob");
    // The layout: each blob's centroid from the bottom layer's, as in the document (scaled).
    expect(Math.abs(got.x - gotBack.x - (w.x - back.x) * scale), `${r.name} dx`).toBeLessThan(2);
    expect(Math.abs(got.y - gotBack.y - (w.y - back.y) * scale), `${r.name} dy`).toBeLessThan(2);
    // And on the canvas, where the root's origin is.
    const [ex, ey] = await toScreen(w.x, w.y);
    expect(Math.abs(got.x - ex), `${r.name} x`).toBeLessThan(2);
    expect(Math.abs(got.y - ey), `${r.name} y`).toBeLessThan(2);
    const area = got.count / (w.count * scale * scale);
    expect(area, `${r.name} area`).toBeGreaterThan(0.9);
    expect(area, `${r.name} area`).toBeLessThan(1.1);
  }
  expect(blob(shot, YELLOW).count).toBe(0);
  // The ghost: black at half opacity, so half the background's colour in its middle.
  const [gx, gy] = await toScreen(GHOST.left + GHOST.width / 2, GHOST.top + GHOST.height / 2);
  const gi = (Math.round(gy) * shot.width + Math.round(gx)) * 4;
  const background = [...shot.data.subarray(0, 3)];
  for (let c = 0; c < 3; c++) {
    expect(Math.abs((shot.data[gi + c] ?? 0) - (background[c] ?? 0) / 2)).toBeLessThan(12);
  }
}

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: `test-results/psd-${info.project.name}`, moveAway: true });

const dropFile = (page: Page, name: string, bytes: number[]) =>
  dropFiles(page, "#viewport", [{ name, type: "image/vnd.adobe.photoshop", bytes }]);

interface SlotState {
  name: string;
  bone?: number;
  attachment?: string;
  color: string;
}

const state = (page: Page) =>
  page.evaluate(() => {
    const e = window.gelenk?.session.editor;
    if (!e) throw new Error("no editor");
    return {
      bones: e.bones(),
      images: e.images(),
      slots: e.slots() as unknown as SlotState[],
      history: e.history(),
    };
  });

/** Every text the status bar showed from now on (the progress lines come and go). */
async function recordStatus(page: Page): Promise<() => Promise<string[]>> {
  await page.evaluate(() => {
    const seen: string[] = [];
    (window as unknown as { statusSeen: string[] }).statusSeen = seen;
    const status = document.getElementById("status");
    if (!status) throw new Error("no status bar");
    new MutationObserver(() => seen.push(status.textContent ?? "")).observe(status, {
      childList: true,
      characterData: true,
      subtree: true,
    });
  });
  return () => page.evaluate(() => (window as unknown as { statusSeen: string[] }).statusSeen);
}

async function newProject(page: Page): Promise<void> {
  await page.locator("#file-menu").click();
  await page.locator("#new").click();
  await expect(page.locator("#project-name")).toHaveText("untitled");
}

test("a PSD's visible layers import in order and in place; one undo removes them", async ({ page }, info) => {
  const errors = await openEditor(page);
  await newProject(page);
  const psd = fixture();

  // A file that starts like a PSD but is cut short: an error, nothing changes.
  await dropFile(page, "broken.psd", psd.slice(0, 200));
  await expect(page.locator("#status")).toHaveText(/^Could not import “broken\.psd”: /);
  await expect(page.locator("#status")).toHaveClass(/error/);
  let s = await state(page);
  expect(s.history.labels).toEqual([]);
  expect(s.images).toEqual([]);

  const statusSeen = await recordStatus(page);
  await dropFile(page, "figure.psd", psd);
  await expect(page.locator("#status")).toHaveText("Imported 4 layers of figure.psd onto root");
  const seen = await statusSeen();
  for (const [i, r] of VISIBLE.entries()) expect(seen).toContain(`Importing layers ${i + 1}/4: ${r.name}…`);

  s = await state(page);
  const root = s.bones.find((b) => b.name === "root");
  expect(s.bones.map((b) => b.name)).toEqual(["root"]);
  expect(s.history.labels).toEqual(["Import figure.psd"]);
  expect(s.images.map((i) => i.name)).toEqual(["back", "middle", "top", "ghost"]);
  // Draw order: the PSD's bottom layer first; layer opacity is the slot colour's alpha.
  expect(s.slots.map((x) => [x.name, x.bone, x.attachment, x.color])).toEqual([
    ["back", root?.id, "back", "ffffffff"],
    ["middle", root?.id, "middle", "ffffffff"],
    ["top", root?.id, "top", "ffffffff"],
    ["ghost", root?.id, "ghost", "ffffff80"],
  ]);
  await expect(page.locator("#assets-list .asset")).toHaveText(["back", "middle", "top", "ghost"]);

  await page.keyboard.press("f");
  await showsLayers(page, await shot(page, info, "1-imported"));
  await page.screenshot({ path: `test-results/psd-${info.project.name}/editor-psd.png` });

  // One undo removes the whole import; redo brings it back.
  await page.keyboard.press("ControlOrMeta+z");
  s = await state(page);
  expect([s.images, s.slots, s.history.position]).toEqual([[], [], 0]);
  const undone = await shot(page, info, "2-undone");
  // Nothing but the background is left.
  const bg = [...undone.data.subarray(0, 3)] as Rgb;
  expect(blob(undone, bg).count).toBe(undone.width * undone.height);
  await page.keyboard.press("ControlOrMeta+Shift+z");
  expect((await state(page)).slots.length).toBe(4);
  await showsLayers(page, await shot(page, info, "3-redone"));
  expect(errors).toEqual([]);
});

test("a PSD dropped on a document whose root is turned goes on a new root bone named after the file", async ({
  page,
}) => {
  const errors = await openEditor(page);
  await newProject(page);
  await page.locator(".tree-row[data-bone-id]", { hasText: "root" }).click();
  await page.locator("#inspector-rotation").fill("30");
  await page.locator("#inspector-rotation").press("Enter");
  await page.locator("#inspector-rotation").blur();
  await expect.poll(async () => (await state(page)).bones[0]?.rotation).toBe(30);

  await dropFile(page, "figure.psd", fixture());
  await expect(page.locator("#status")).toHaveText("Imported 4 layers of figure.psd onto figure");
  const s = await state(page);
  expect(
    s.bones.map((b) => [b.name, b.parent, b.rotation]),
    JSON.stringify(s.bones),
  ).toEqual([
    ["root", undefined, 30],
    ["figure", undefined, 0],
  ]);
  const figure = s.bones[1]?.id;
  expect(s.slots.map((x) => [x.name, x.bone])).toEqual(VISIBLE.map((r) => [r.name, figure]));
  expect(s.history.labels.at(-1)).toBe("Import figure.psd");

  // A document saved without layers, chosen with Import…, comes in as its composite image;
  // the new root is plain, so it takes this import too.
  const flat = layer({ name: "", color: RED, left: 0, top: 0, width: 36, height: 20 }).imageData;
  await page.locator("#import-input").setInputFiles({
    name: "flat.psd",
    mimeType: "image/vnd.adobe.photoshop",
    buffer: writePsdBuffer({ width: 40, height: 24, imageData: flat }),
  });
  await expect(page.locator("#status")).toHaveText("Imported 1 layer of flat.psd onto figure");
  const after = await state(page);
  expect(after.bones.map((b) => b.name)).toEqual(["root", "figure"]);
  expect(after.slots.map((x) => [x.name, x.bone]).at(-1)).toEqual(["flat", figure]);
  expect(errors).toEqual([]);
});

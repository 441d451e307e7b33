// Cloth and vertex editing in the editor (issue 7): a slot's mesh becomes cloth pinned
// along its top, the pin brush pins more, "Simulate" runs it on the setup pose and a
// sideways gravity swings the unpinned part while the pinned top stays; moving, adding and
// deleting vertices with the vertex tool change the wireframe and the vertex count, and
// every step undoes exactly.
import { mkdirSync, writeFileSync } from "node:fs";
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";
import { nextFrames, openEditor } from "./support";

const SLOT = "thigh_left";
const shots = (info: TestInfo) => `${process.env.GELENK_SHOTS ?? "test-results"}/cloth-${info.project.name}`;

async function shot(page: Page, info: TestInfo, name: string): Promise<PNG> {
  await nextFrames(page);
  const bytes = await page.locator("#viewport").screenshot();
  const dir = shots(info);
  mkdirSync(dir, { recursive: true });
  writeFileSync(`${dir}/${name}.png`, bytes);
  return PNG.sync.read(bytes);
}

/** The editor calls this spec reads (beyond what globals.d.ts declares). */
interface ClothEditor {
  toJson(): string;
  history(): { labels: string[]; position: number };
  slots(): { id: number; name: string }[];
  slotMesh(slot: number): { vertices: Float32Array; triangles: Uint32Array } | undefined;
  slotCloth(slot: number): { pins: Uint32Array; gravity: [number, number] } | undefined;
}

const json = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.toJson() ?? "");
const lastLabel = (page: Page) =>
  page.evaluate(() => (window.gelenk?.session.editor as unknown as ClothEditor).history().labels.at(-1));

/** The slot's mesh on screen (CSS px, relative to the canvas): vertices and triangles. */
function screenMesh(page: Page): Promise<{ points: [number, number][]; triangles: number[] }> {
  return page.evaluate((name) => {
    const g = window.gelenk;
    const editor = g?.session.editor as unknown as ClothEditor;
    const slot = editor.slots().find((s) => s.name === name);
    const mesh = slot && editor.slotMesh(slot.id);
    if (!g || !mesh) throw new Error("no mesh");
    const points: [number, number][] = [];
    for (let i = 0; i < mesh.vertices.length; i += 2) {
      points.push(g.player.toScreen(mesh.vertices[i] ?? 0, mesh.vertices[i + 1] ?? 0));
    }
    return { points, triangles: [...mesh.triangles] };
  }, SLOT);
}

const pinCount = (page: Page) =>
  page.evaluate((name) => {
    const editor = window.gelenk?.session.editor as unknown as ClothEditor;
    const slot = editor.slots().find((s) => s.name === name);
    return slot ? (editor.slotCloth(slot.id)?.pins.length ?? 0) : 0;
  }, SLOT);

/** The cloth as simulated now: the mean x of its free vertices and how far the pinned
 * ones are from their setup-pose places (world units). */
const clothState = (page: Page) =>
  page.evaluate((name) => {
    const g = window.gelenk;
    const editor = g?.session.editor as unknown as ClothEditor;
    const slot = editor.slots().find((s) => s.name === name);
    const rest = slot && editor.slotMesh(slot.id)?.vertices;
    const pins = new Set(slot ? (editor.slotCloth(slot.id)?.pins ?? []) : []);
    const now = g?.player.character.slotVertices(name);
    if (!rest || !now) throw new Error("no cloth");
    let [sum, free, pinDrift] = [0, 0, 0];
    for (let v = 0; v < rest.length / 2; v++) {
      const [x, y] = [now[2 * v] ?? 0, now[2 * v + 1] ?? 0];
      if (pins.has(v)) pinDrift = Math.max(pinDrift, Math.hypot(x - (rest[2 * v] ?? 0), y - (rest[2 * v + 1] ?? 0)));
      else {
        sum += x;
        free++;
      }
    }
    return { meanX: sum / free, pinDrift };
  }, SLOT);

const vertexCount = async (page: Page) =>
  Number((await page.locator("#mesh-triangles").textContent())?.match(/(\d+) vertices/)?.[1]);

/** Pixels that differ between two shots inside a box (CSS px × the shot's scale). */
function differingIn(a: PNG, b: PNG, box: [number, number, number, number], scale: number): number {
  const [x0, y0, x1, y1] = box.map((v) => Math.round(v * scale));
  let count = 0;
  for (let y = Math.max(y0 ?? 0, 0); y < Math.min(y1 ?? 0, a.height); y++) {
    for (let x = Math.max(x0 ?? 0, 0); x < Math.min(x1 ?? 0, a.width); x++) {
      const i = (y * a.width + x) * 4;
      if (a.data[i] !== b.data[i] || a.data[i + 1] !== b.data[i + 1] || a.data[i + 2] !== b.data[i + 2]) count++;
    }
  }
  return count;
}

test("cloth: add, paint pins, simulate and tune gravity; vertices: move, add, delete; undo each", async ({
  page,
}, info) => {
  test.setTimeout(150_000);
  const errors = await openEditor(page);
  await page.locator("#setup-toggle").click();
  await page.locator(".tree-row.slot-row").filter({ hasText: SLOT }).click();
  await page.locator("#mesh-convert").click();
  await expect(page.locator("#mesh-kind")).toHaveText(`Mesh · ${SLOT}`);
  const meshed = await json(page);
  const canvas = await page.locator("#viewport").boundingBox();
  if (!canvas) throw new Error("no canvas");

  // Add cloth: pinned along the top.
  await expect(page.locator("#cloth-add")).toBeVisible();
  await page.locator("#cloth-add").click();
  await expect(page.locator("#cloth-info")).toContainText(`${SLOT} · `);
  expect(await lastLabel(page)).toBe("Add cloth");
  const pinned = await pinCount(page);
  expect(pinned).toBeGreaterThan(0);
  const added = await json(page);

  // The mesh's box on screen: its top band is pinned, its lower part hangs.
  const { points } = await screenMesh(page);
  const xs = points.map((p) => p[0]);
  const ys = points.map((p) => p[1]);
  const [left, right, top, bottom] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const height = bottom - top;

  // Paint pins a little below the top: more vertices are pinned, one undo step.
  await page.locator("#pin-brush").click();
  await expect(page.locator('input[data-layer="cloth"]')).toBeChecked();
  const y = canvas.y + top + height * 0.2;
  await page.mouse.move(canvas.x + left, y);
  await page.mouse.down();
  await page.mouse.move(canvas.x + right, y, { steps: 8 });
  await page.mouse.up();
  expect(await lastLabel(page)).toBe(`Pin vertices of ${SLOT}`);
  const painted = await pinCount(page);
  expect(painted).toBeGreaterThan(pinned);
  await page.locator("#pin-brush").click();
  await page.mouse.move(5, 5);
  await page.locator('input[data-layer="cloth"]').uncheck();
  const rest = await shot(page, info, "1-pinned-at-rest");
  const atRest = await clothState(page);
  const scale = rest.width / canvas.width;
  const lower: [number, number, number, number] = [left - height, top + height * 0.55, right + height, bottom + 10];
  const pinnedBand: [number, number, number, number] = [left, top - 2, right, top + height * 0.12];

  // Simulate, gravity to the side: the lower part swings away, the pinned top stays.
  await page.locator("#cloth-simulate").click();
  await expect(page.locator("#cloth-simulate")).toHaveAttribute("aria-pressed", "true");
  // Simulate shows the cloth overlay; the shots compare the document's pixels (and wireframe).
  await page.locator('input[data-layer="cloth"]').uncheck();
  await page.locator("#cloth-gravityX").fill("6000");
  await page.locator("#cloth-gravityX").press("Enter");
  expect(await lastLabel(page)).toBe("Cloth gravity x of thigh_left");
  const swung = await shot(page, info, "2-gravity-right");
  await page.locator("#cloth-panel").scrollIntoViewIfNeeded();
  await page.screenshot({ path: `${shots(info)}/cloth-panel.png` });
  expect(differingIn(rest, swung, lower, scale)).toBeGreaterThan(100);
  const toRight = await clothState(page);
  expect(toRight.meanX).toBeGreaterThan(atRest.meanX + 2);
  expect(toRight.pinDrift).toBeLessThan(0.01);
  expect(differingIn(rest, swung, pinnedBand, scale)).toBeLessThan(differingIn(rest, swung, lower, scale) / 10);
  // The cloth moves over frames: from rest it falls to the side.
  await page.locator("#cloth-reset").click();
  const a = await shot(page, info, "3-frame-a");
  await page.waitForTimeout(250);
  const b = await shot(page, info, "4-frame-b");
  expect(differingIn(a, b, lower, scale)).toBeGreaterThan(50);
  // Gravity the other way: the motion changes.
  await page.locator("#cloth-gravityX").fill("-6000");
  await page.locator("#cloth-gravityX").press("Enter");
  const left2 = await shot(page, info, "5-gravity-left");
  expect(differingIn(swung, left2, lower, scale)).toBeGreaterThan(60);
  const leftward = await clothState(page);
  expect(leftward.meanX).toBeLessThan(toRight.meanX - 2);
  expect(leftward.pinDrift).toBeLessThan(0.01);
  await page.locator("#cloth-simulate").click();

  // Undo the gravity edits, the pins and the cloth: each document comes back exactly.
  await page.locator("#undo").click();
  await page.locator("#undo").click();
  expect(await pinCount(page)).toBe(painted);
  await page.locator("#undo").click();
  expect(await pinCount(page)).toBe(pinned);
  expect((await json(page)) === added).toBe(true);
  await page.locator("#undo").click();
  expect((await json(page)) === meshed).toBe(true);
  await expect(page.locator("#cloth-add")).toBeVisible();

  // The vertex tool: drag the lowest vertex, one undo step.
  await page.locator("#vertex-tool").click();
  await expect(page.locator("#vertex-tool")).toHaveAttribute("aria-pressed", "true");
  const before = await shot(page, info, "6-vertices");
  const count = await vertexCount(page);
  const mesh = await screenMesh(page);
  const lowest = mesh.points.reduce((best, p, i) => (p[1] > (mesh.points[best]?.[1] ?? 0) ? i : best), 0);
  const [vx, vy] = mesh.points[lowest] ?? [0, 0];
  await page.mouse.move(canvas.x + vx, canvas.y + vy);
  await page.mouse.down();
  await page.mouse.move(canvas.x + vx + 30, canvas.y + vy + 25, { steps: 6 });
  await page.mouse.up();
  expect(await lastLabel(page)).toBe("Move vertices");
  const moved = await screenMesh(page);
  expect(moved.points[lowest]?.[0]).toBeCloseTo(vx + 30, 0);
  expect(moved.points[lowest]?.[1]).toBeCloseTo(vy + 25, 0);
  const dragged = await shot(page, info, "7-vertex-moved");
  expect(differingIn(before, dragged, [vx - 40, vy - 40, vx + 60, vy + 60], scale)).toBeGreaterThan(100);
  await page.locator("#undo").click();
  expect((await json(page)) === meshed).toBe(true);

  // Alt+click inside a triangle adds a vertex there; Delete removes the selected one.
  const [t0, t1, t2] = mesh.triangles;
  const corners = [t0, t1, t2].map((v) => mesh.points[v ?? 0] ?? [0, 0]);
  const cx = (corners[0][0] + corners[1][0] + corners[2][0]) / 3;
  const cy = (corners[0][1] + corners[1][1] + corners[2][1]) / 3;
  await page.keyboard.down("Alt");
  await page.mouse.click(canvas.x + cx, canvas.y + cy);
  await page.keyboard.up("Alt");
  expect(await lastLabel(page)).toBe("Add vertex");
  await expect.poll(() => vertexCount(page)).toBe(count + 1);
  await shot(page, info, "8-vertex-added");
  const withVertex = await json(page);
  // The new vertex is selected: Delete removes it again.
  await page.keyboard.press("Delete");
  expect(await lastLabel(page)).toBe("Delete vertices");
  await expect.poll(() => vertexCount(page)).toBe(count);
  await shot(page, info, "9-vertex-deleted");
  await page.locator("#undo").click();
  expect((await json(page)) === withVertex).toBe(true);
  await page.locator("#undo").click();
  expect((await json(page)) === meshed).toBe(true);
  expect(differingIn(before, await shot(page, info, "10-undone"), [0, 0, canvas.width, canvas.height], scale)).toBe(0);
  await page.screenshot({ path: `${shots(info)}/editor.png` });
  expect(errors).toEqual([]);
});

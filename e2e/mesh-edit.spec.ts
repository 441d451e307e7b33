// Meshes and weights in the editor (issue 7): a slot's image becomes a mesh, the padding
// slider regenerates it live (the wireframe and the triangle count change, one undo step
// per drag), auto weights bind it to its bone and the one below, the weight brush paints
// and the heat map follows; undo walks every step back, picture by picture.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { differingPixels, nextFrames, openEditor, undoStep, viewportShot } from "./support";

const SLOT = "thigh_left";
/** Where the shots go (test-results/ unless GELENK_SHOTS names another folder). */
const shots = (info: TestInfo) => `${process.env.GELENK_SHOTS ?? "test-results"}/mesh-edit-${info.project.name}`;

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: shots(info), attach: true });

/** The editor calls this spec reads (beyond what globals.d.ts declares). */
interface MeshEditor {
  toJson(): string;
  history(): { labels: string[]; position: number };
  slots(): { id: number; name: string }[];
  bones(): { id: number; name: string }[];
  slotMesh(slot: number): { triangleCount: number; weighted: boolean; bones: number[] } | undefined;
  slotWeights(slot: number, bone: number): Float32Array;
}

const json = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.toJson() ?? "");
const history = (page: Page) => page.evaluate(() => (window.gelenk?.session.editor as unknown as MeshEditor).history());
const triangleCount = async (page: Page) =>
  Number((await page.locator("#mesh-triangles").textContent())?.match(/^(\d+) triangles/)?.[1]);

/** The thigh's weight on each vertex of its mesh. */
function thighWeights(page: Page): Promise<number[]> {
  return page.evaluate((name) => {
    const editor = window.gelenk?.session.editor as unknown as MeshEditor;
    const slot = editor.slots().find((s) => s.name === name);
    const bone = editor.bones().find((b) => b.name === name);
    return slot && bone ? [...editor.slotWeights(slot.id, bone.id)] : [];
  }, SLOT);
}

/** Drags a range input's thumb from its value to `to` (one gesture, several input events). */
async function dragSlider(page: Page, selector: string, to: number): Promise<void> {
  const input = page.locator(selector);
  const [min, max, value] = await input.evaluate((e: HTMLInputElement) => [
    Number(e.min),
    Number(e.max),
    Number(e.value),
  ]);
  const box = await input.boundingBox();
  if (!box) throw new Error(`no ${selector}`);
  // The thumb travels the width less its own (about 16 px).
  const at = (v: number) => box.x + 8 + ((v - min) / (max - min)) * (box.width - 16);
  const y = box.y + box.height / 2;
  await page.mouse.move(at(value), y);
  await page.mouse.down();
  await page.mouse.move(at(to), y, { steps: 6 });
  await page.mouse.up();
}

test("generate a mesh, change its padding, auto-weight it, paint weights; undo restores each picture", async ({
  page,
}, info) => {
  test.setTimeout(120_000);
  const errors = await openEditor(page);
  await page.locator("#setup-toggle").click();
  await nextFrames(page);
  const original = await json(page);
  const steps = (await history(page)).labels.length;

  // Select the slot in the tree: the inspector shows its Mesh section.
  await page.locator(".tree-row.slot-row").filter({ hasText: SLOT }).click();
  await expect(page.locator("#mesh-slot")).toHaveText(`Slot · ${SLOT}`);
  await expect(page.locator("#mesh-kind")).toHaveText(`Region · ${SLOT}`);
  const region = await shot(page, info, "1-region");

  await page.locator("#mesh-convert").click();
  await expect(page.locator("#mesh-kind")).toHaveText(`Mesh · ${SLOT}`);
  await expect(page.locator('input[data-layer="meshes"]')).toBeChecked();
  const first = await triangleCount(page);
  expect(first).toBeGreaterThan(4);
  const meshed = await shot(page, info, "2-mesh");
  // The wireframe is drawn over the thigh.
  expect(differingPixels(region, meshed)).toBeGreaterThan(100);
  const afterConvert = await json(page);

  // One drag of the padding slider: the mesh follows, one undo step.
  await dragSlider(page, "#mesh-padding", 14);
  await expect(page.locator("#mesh-padding-value")).not.toHaveText("2");
  const padded = await triangleCount(page);
  expect(padded).not.toBe(first);
  const h = await history(page);
  expect(h.labels.length).toBe(steps + 2);
  expect(h.labels.at(-1)).toBe(`Mesh padding of ${SLOT}`);
  const wider = await shot(page, info, "3-padding");
  expect(differingPixels(meshed, wider)).toBeGreaterThan(100);
  const afterPadding = await json(page);

  // Auto weights: the thigh and the shin (which starts at the knee, within the mesh).
  await page.locator("#mesh-auto-weights").click();
  await expect(page.locator("#mesh-kind")).toHaveText(`Mesh · ${SLOT} · weighted`);
  await expect(page.locator("#mesh-bones .mesh-bone")).toHaveText([SLOT, "shin_left"]);
  await page.locator("#mesh-bones .mesh-bone").filter({ hasText: SLOT }).click();
  await expect(page.locator('input[data-layer="weights"]')).toBeChecked();
  const heat = await shot(page, info, "4-heat-map");
  expect(differingPixels(wider, heat)).toBeGreaterThan(200);
  const weights = await thighWeights(page);
  expect(Math.min(...weights)).toBeLessThan(0.5);
  const afterWeights = await json(page);

  // Paint the thigh's weight onto the knee (where the shin had it): one stroke, one step.
  await page.locator("#weight-brush").click();
  await expect(page.locator("#weight-brush")).toHaveAttribute("aria-pressed", "true");
  await page.locator("#brush-mode").selectOption("add");
  await page.locator("#brush-strength").evaluate((e: HTMLInputElement) => {
    e.value = "1";
    e.dispatchEvent(new Event("input", { bubbles: true }));
  });
  const knee = await page.evaluate(() => {
    const player = window.gelenk?.player;
    const p = player?.character.boneWorldPosition("shin_left");
    if (!player || !p) throw new Error("no knee");
    return player.toScreen(p[0] ?? 0, p[1] ?? 0);
  });
  const canvas = await page.locator("#viewport").boundingBox();
  if (!canvas) throw new Error("no canvas");
  const [kx, ky] = [canvas.x + knee[0], canvas.y + knee[1]];
  await page.mouse.move(kx - 10, ky);
  await page.mouse.down();
  await page.mouse.move(kx + 10, ky + 6, { steps: 8 });
  await page.mouse.move(kx - 10, ky + 12, { steps: 8 });
  await page.mouse.up();
  expect((await history(page)).labels.at(-1)).toBe(`Paint weights of ${SLOT}`);
  expect((await history(page)).labels.length).toBe(steps + 4);
  const painted = await thighWeights(page);
  const raised = painted.filter((w, i) => w > (weights[i] ?? 0) + 0.05).length;
  expect(raised).toBeGreaterThan(2);
  // Turning the brush off hides its cursor, so the shot shows only the document.
  await page.locator("#weight-brush").click();
  await page.mouse.move(5, 5);
  const repainted = await shot(page, info, "5-painted");
  expect(differingPixels(heat, repainted)).toBeGreaterThan(50);

  // Undo, step by step: each picture and document comes back exactly.
  const undo = () => undoStep(page);
  await undo();
  expect((await json(page)) === afterWeights).toBe(true);
  expect(differingPixels(heat, await shot(page, info, "6-undo-paint"))).toBe(0);
  await undo();
  expect((await json(page)) === afterPadding).toBe(true);
  await undo();
  expect((await json(page)) === afterConvert).toBe(true);
  await expect(page.locator("#mesh-triangles")).toHaveText(new RegExp(`^${first} triangles`));
  await undo();
  expect((await json(page)) === original).toBe(true);
  await expect(page.locator("#mesh-kind")).toHaveText(`Region · ${SLOT}`);
  await page.locator('input[data-layer="meshes"]').uncheck();
  await page.locator('input[data-layer="weights"]').uncheck();
  expect(differingPixels(region, await shot(page, info, "7-undo-all"))).toBe(0);
  // And redo brings the painted weights back.
  for (let i = 0; i < 4; i++) await page.locator("#redo").click();
  expect(await thighWeights(page)).toEqual(painted);
  // Prune drops the small influences (one step): the thigh keeps none below the threshold.
  await page.locator("#prune-threshold").fill("0.2");
  await page.locator("#weights-prune").click();
  expect((await history(page)).labels.at(-1)).toBe("Prune weights");
  const pruned = await thighWeights(page);
  expect(pruned.every((w) => w === 0 || w >= 0.2)).toBe(true);
  await page.screenshot({ path: `${shots(info)}/editor.png` });
  expect(errors).toEqual([]);
});

// Rigging in the editor (issue 7): pick a bone in the hierarchy, scrub its rotation in the
// inspector, undo and redo it; names stay text; unsaved work survives a closed tab.
import { mkdirSync, writeFileSync } from "node:fs";
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";
import { differingPixels, nextFrames, openEditor as open } from "./support";

async function shot(page: Page, info: TestInfo, name: string): Promise<PNG> {
  const bytes = await page.locator("#viewport").screenshot();
  await info.attach(name, { body: bytes, contentType: "image/png" });
  const dir = `test-results/rigging-${info.project.name}`;
  mkdirSync(dir, { recursive: true });
  writeFileSync(`${dir}/${name}.png`, bytes);
  return PNG.sync.read(bytes);
}

function boneRow(page: Page, name: string) {
  return page.locator(".tree-row[data-bone-id]").filter({ has: page.getByText(name, { exact: true }) });
}

/** Drags the inspector label of `property` by `dx` CSS pixels. */
async function scrub(page: Page, property: string, dx: number): Promise<void> {
  const box = await page.locator(`label[for="inspector-${property}"]`).boundingBox();
  if (!box) throw new Error(`no ${property} label`);
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + dx, y, { steps: 8 });
  await page.mouse.up();
}

const json = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.toJson() ?? "");

test("a bone picked in the hierarchy rotates by scrubbing; undo and redo restore each picture exactly", async ({
  page,
}, info) => {
  const errors = await open(page);
  await page.locator("#setup-toggle").click();
  await nextFrames(page);
  const original = await json(page);
  const before = await shot(page, info, "1-setup-pose");

  await boneRow(page, "head").click();
  await expect(page.locator("#inspector-target")).toHaveText("Bone · head");
  await expect(boneRow(page, "head")).toHaveAttribute("aria-selected", "true");
  const rotation = Number(await page.locator("#inspector-rotation").inputValue());

  await scrub(page, "rotation", 60);
  await nextFrames(page);
  const turned = Number(await page.locator("#inspector-rotation").inputValue());
  expect(turned - rotation).toBeCloseTo(30, 0);
  // One drag, one step.
  const history = await page.evaluate(() => window.gelenk?.session.editor.history());
  expect(history).toEqual({ labels: ["Rotate head"], position: 1 });
  await expect(page.locator("#history-list .history-step.current")).toHaveText("Rotate head");
  const rotated = await shot(page, info, "2-head-rotated");
  expect(differingPixels(before, rotated)).toBeGreaterThan(200);

  await page.keyboard.press("ControlOrMeta+z");
  await nextFrames(page);
  expect((await json(page)) === original).toBe(true);
  await expect(page.locator("#inspector-rotation")).toHaveValue(String(rotation));
  expect(differingPixels(before, await shot(page, info, "3-undone"))).toBe(0);

  await page.keyboard.press("ControlOrMeta+Shift+z");
  await nextFrames(page);
  expect(differingPixels(rotated, await shot(page, info, "4-redone"))).toBe(0);
  await page.screenshot({ path: `test-results/rigging-${info.project.name}/editor.png` });
  expect(errors).toEqual([]);
});

test("a name that looks like HTML stays text in the tree and the inspector", async ({ page }, info) => {
  const errors = await open(page);
  const dialogs: string[] = [];
  page.on("dialog", (d) => {
    dialogs.push(d.message());
    void d.dismiss();
  });
  const evil = "<img src=x onerror=alert(1)>";
  await boneRow(page, "head").dblclick();
  const input = page.locator(".tree-rename");
  await input.fill(evil);
  await input.press("Enter");
  const row = boneRow(page, evil);
  await expect(row).toHaveCount(1);
  await row.click();
  await expect(page.locator("#inspector-target")).toHaveText(`Bone · ${evil}`);
  await expect(page.locator("#inspector-name")).toHaveValue(evil);
  await expect(page.locator("#history-list .history-step.current")).toHaveText(`Rename to ${evil}`);
  expect(await page.locator("main img").count()).toBe(0);
  await page.waitForTimeout(200);
  await page.screenshot({ path: `test-results/rigging-${info.project.name}/xss.png` });
  expect(dialogs).toEqual([]);
  expect(errors).toEqual([]);
  // A taken name is refused, and the status bar says which.
  await boneRow(page, "torso").dblclick();
  await page.locator(".tree-rename").fill("hip");
  await page.locator(".tree-rename").press("Enter");
  await expect(page.locator("#status")).toHaveText("the name 'hip' is already taken by another bone");
});

test("unsaved work survives closing the tab and is restored exactly", async ({ page, context }, info) => {
  await open(page);
  await boneRow(page, "torso").click();
  const name = page.locator("#inspector-name");
  await name.fill("chest");
  await name.press("Enter");
  await boneRow(page, "head").click();
  await scrub(page, "rotation", -40);
  await page.locator("#inspector-x").fill("12.5");
  await page.locator("#inspector-x").press("Enter");
  const edited = await json(page);
  expect(edited).toContain('"chest"');
  // Autosave writes shortly after the last change.
  await page.waitForFunction(() => window.gelenk?.autosave.savedVersion === window.gelenk?.session.editor.version);
  await page.close();

  const again = await context.newPage();
  await open(again);
  await expect(again.locator("#restore")).toBeVisible();
  await again.screenshot({ path: `test-results/rigging-${info.project.name}/restore-offer.png` });
  await again.locator("#restore-yes").click();
  await expect(again.locator("#restore")).toHaveCount(0);
  const restored = JSON.parse(await json(again));
  const expected = JSON.parse(edited);
  // Field by field: every bone, slot, skin and animation as it was when the tab closed.
  expect(restored).toEqual(expected);
  const head = restored.bones.find((b: { name: string }) => b.name === "head");
  expect(head.x).toBe(12.5);
  await expect(boneRow(again, "chest")).toHaveCount(1);
});

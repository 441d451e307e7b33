// Skins in the editor: a new skin is created by name (shown at once, one undo step); a
// demo slot's attachment is put into it with the slot's "In skin" checkbox (a copy of the
// default skin's) and taken out of the default skin. The runtime falls back to the
// default skin for what the shown skin lacks (docs/format.md), so the new skin looks like
// the default until the default loses the attachment: then the default skin draws the
// slot no more and the new one still does. Undo walks each step back, picture by picture.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { differingPixels, nextFrames, openEditor, undoStep, viewportShot } from "./support";

const SLOT = "arm_left";
const SKIN = "<b>alt</b>";
const shots = (info: TestInfo) => `${process.env.GELENK_SHOTS ?? "test-results"}/skins-${info.project.name}`;

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: shots(info), attach: true });

const json = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.toJson() ?? "");
const labels = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.history().labels ?? []);
interface SkinState {
  name: string;
  slots: { slot: number; attachments: string[] }[];
}
const skins = (page: Page) =>
  page.evaluate(
    () => (window.gelenk?.session.editor as unknown as { skins(): SkinState[] } | undefined)?.skins() ?? [],
  );
const slotRow = (page: Page, name: string) =>
  page.locator(".tree-row.slot-row").filter({ has: page.getByText(name, { exact: true }) });

test("a new skin gets a slot's attachment, the default loses it; pixels follow the skin, undo exactly", async ({
  page,
}, info) => {
  test.setTimeout(120_000);
  const errors = await openEditor(page);
  await page.locator("#setup-toggle").click();
  await nextFrames(page);
  const original = await json(page);
  await slotRow(page, SLOT).click();
  await expect(page.locator("#slot-target")).toHaveText(`Slot · ${SLOT}`);
  const shown = await page.evaluate(
    (name) => window.gelenk?.session.editor.slots().find((s) => s.name === name)?.attachment ?? "",
    SLOT,
  );
  expect(shown).not.toBe("");
  const box = page.locator(`#skin-attachments input[data-attachment="${shown}"]`);
  await expect(box).toBeChecked();
  await expect(page.locator("#skin-delete")).toBeDisabled();
  const base = await shot(page, info, "1-default");

  // A new skin, named as text (never HTML); it is shown and lacks the attachment.
  await page.locator("#skin-new-name").fill(SKIN);
  await page.locator("#skin-add").click();
  await expect(page.locator("#skin-select")).toHaveValue(SKIN);
  await expect(page.locator("#skin-select option").filter({ hasText: SKIN })).toHaveCount(1);
  expect(await page.locator("b").count()).toBe(0);
  expect(await labels(page)).toEqual([`Add skin ${SKIN}`]);
  const afterAdd = await json(page);
  await expect(box).not.toBeChecked();
  // Falls back to the default skin: the same picture.
  expect(differingPixels(base, await shot(page, info, "2-new-skin"))).toBe(0);

  // Into the new skin: a copy of the default's attachment.
  await box.check();
  await expect(box).toBeChecked();
  expect((await labels(page)).length).toBe(2);
  const entry = (await skins(page)).find((k) => k.name === SKIN);
  expect(entry?.slots.some((s) => s.attachments.includes(shown))).toBe(true);
  const afterAssign = await json(page);
  expect(differingPixels(base, await shot(page, info, "3-assigned"))).toBe(0);

  // Out of the default skin: the default draws the slot no more, the new skin does.
  await page.locator("#skin-select").selectOption("");
  await expect(box).toBeChecked();
  await box.uncheck();
  await expect(box).not.toBeChecked();
  expect((await labels(page)).length).toBe(3);
  const without = await shot(page, info, "4-default-without");
  expect(differingPixels(base, without)).toBeGreaterThan(100);
  await page.locator("#skin-select").selectOption(SKIN);
  expect(differingPixels(base, await shot(page, info, "5-new-skin-with"))).toBe(0);
  await page.locator("#skin-select").selectOption("");
  expect(differingPixels(without, await shot(page, info, "6-default-again"))).toBe(0);

  // Undo, step by step.
  const undo = () => undoStep(page);
  await undo();
  expect((await json(page)) === afterAssign).toBe(true);
  await expect(box).toBeChecked();
  expect(differingPixels(base, await shot(page, info, "7-undo-remove"))).toBe(0);
  await undo();
  expect((await json(page)) === afterAdd).toBe(true);
  await undo();
  expect((await json(page)) === original).toBe(true);
  await expect(page.locator("#skin-select option")).toHaveCount(1);
  expect(differingPixels(base, await shot(page, info, "8-undo-all"))).toBe(0);

  // Redo the skin, then delete it: one step, and undo brings it back.
  await page.locator("#redo").click();
  await page.locator("#skin-select").selectOption(SKIN);
  await page.locator("#skin-delete").click();
  await expect(page.locator("#skin-select")).toHaveValue("");
  expect(await labels(page)).toEqual([`Add skin ${SKIN}`, `Delete skin ${SKIN}`]);
  expect((await json(page)) === original).toBe(true);
  await undo();
  expect((await json(page)) === afterAdd).toBe(true);
  expect(errors).toEqual([]);
});

// Slots in the editor (issue 7): a demo slot picked in the tree is tinted (one colour
// picker drag, one undo step), set to additive, blurred by scrubbing and moved in the draw
// order (a tree drag and "Bring forward"), each changing the pixels; the eye toggles hide
// a slot and a bone's slots without a history entry; a locked bone is no longer picked by
// a viewport click; undo walks every change back, picture by picture.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";
import { differingPixels, nextFrames, openEditor, undoStep, viewportShot } from "./support";

const SLOT = "arm_left";
const shots = (info: TestInfo) => `${process.env.GELENK_SHOTS ?? "test-results"}/slots-${info.project.name}`;

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: shots(info), attach: true });

/** Over the pixels that differ between two shots: how many, and the mean change of r, g, b. */
function change(a: PNG, b: PNG): { count: number; r: number; g: number; b: number } {
  let count = 0;
  const sum = [0, 0, 0];
  for (let i = 0; i < a.data.length; i += 4) {
    if (a.data[i] === b.data[i] && a.data[i + 1] === b.data[i + 1] && a.data[i + 2] === b.data[i + 2]) continue;
    count++;
    for (let c = 0; c < 3; c++) sum[c] += (b.data[i + c] ?? 0) - (a.data[i + c] ?? 0);
  }
  const mean = (c: number) => (count === 0 ? 0 : (sum[c] ?? 0) / count);
  return { count, r: mean(0), g: mean(1), b: mean(2) };
}

interface SlotState {
  id: number;
  name: string;
  color: string;
  blend: string;
  blur: number;
}
const json = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.toJson() ?? "");
const labels = (page: Page) => page.evaluate(() => window.gelenk?.session.editor.history().labels ?? []);
const slots = (page: Page) =>
  page.evaluate(() => (window.gelenk?.session.editor.slots() ?? []) as unknown as SlotState[]);
const slotRow = (page: Page, name: string) =>
  page.locator(".tree-row.slot-row").filter({ has: page.getByText(name, { exact: true }) });
const boneRow = (page: Page, name: string) =>
  page.locator(".tree-row[data-bone-id]").filter({ has: page.getByText(name, { exact: true }) });

/** A point on the bone (in CSS px over the canvas) where the viewport picks it. */
function pointOnBone(page: Page, bone: string): Promise<[number, number]> {
  return page.evaluate((name) => {
    const player = window.gelenk?.player;
    const origin = player?.character.boneWorldPosition(name);
    if (!player || !origin) throw new Error(`no bone ${name}`);
    for (let d = 4; d <= 80; d += 4) {
      for (let a = 0; a < 360; a += 15) {
        const x = (origin[0] ?? 0) + d * Math.cos((a * Math.PI) / 180);
        const y = (origin[1] ?? 0) + d * Math.sin((a * Math.PI) / 180);
        if (player.character.pickBone(x, y, 0.5) === name) return player.toScreen(x, y);
      }
    }
    throw new Error(`no point picks ${name}`);
  }, bone);
}

test("tint, blend, blur and draw order change the pixels, one undo step each; eye and lock are view state", async ({
  page,
}, info) => {
  test.setTimeout(120_000);
  const errors = await openEditor(page);
  await page.locator("#setup-toggle").click();
  await nextFrames(page);
  const original = await json(page);

  await slotRow(page, SLOT).click();
  await expect(page.locator("#slot-target")).toHaveText(`Slot · ${SLOT}`);
  await expect(page.locator("#slot-name")).toHaveValue(SLOT);
  await expect(page.locator("#slot-attachment")).toHaveValue(SLOT);
  await expect(page.locator("#slot-blend")).toHaveValue("normal");
  // The draw order lists every slot, front first; the demo has one skin.
  await expect(page.locator("#draw-order .draw-order-slot")).toHaveCount((await slots(page)).length);
  await expect(page.locator("#draw-order .draw-order-slot").first()).toHaveText("head");
  await expect(page.locator("#skin-select")).toBeDisabled();
  const before = await shot(page, info, "1-setup");

  // Tint: several picker steps (one drag in the picker), then its change: one undo step.
  await page.locator("#slot-color").evaluate((input: HTMLInputElement) => {
    for (const value of ["#ffaaaa", "#ff5555", "#ff0000"]) {
      input.value = value;
      input.dispatchEvent(new Event("input", { bubbles: true }));
    }
    input.dispatchEvent(new Event("change", { bubbles: true }));
  });
  expect(await labels(page)).toEqual([`Tint ${SLOT}`]);
  expect((await slots(page)).find((s) => s.name === SLOT)?.color).toBe("ff0000ff");
  const tinted = await shot(page, info, "2-tinted");
  const tint = change(before, tinted);
  expect(tint.count).toBeGreaterThan(300);
  // Red multiplies the arm: its green and blue drop, its red stays.
  expect(tint.g).toBeLessThan(-30);
  expect(tint.b).toBeLessThan(-30);
  expect(Math.abs(tint.r)).toBeLessThan(Math.abs(tint.g));
  const afterTint = await json(page);

  await page.locator("#slot-blend").selectOption("additive");
  expect((await labels(page)).length).toBe(2);
  const added = await shot(page, info, "3-additive");
  const add = change(tinted, added);
  expect(add.count).toBeGreaterThan(300);
  // Adding light brightens where the arm lies over the torso.
  expect(add.r + add.g + add.b).toBeGreaterThan(0);
  const afterBlend = await json(page);

  // Scrub the blur: one drag, one step.
  await page.locator('label[for="slot-blur"]').scrollIntoViewIfNeeded();
  await page.screenshot({ path: `${shots(info)}/inspector.png` });
  const label = await page.locator('label[for="slot-blur"]').boundingBox();
  if (!label) throw new Error("no blur label");
  const [lx, ly] = [label.x + label.width / 2, label.y + label.height / 2];
  await page.mouse.move(lx, ly);
  await page.mouse.down();
  await page.mouse.move(lx + 40, ly, { steps: 8 });
  await page.mouse.up();
  expect(await labels(page)).toEqual([`Tint ${SLOT}`, `Blend ${SLOT} additive`, `Blur ${SLOT}`]);
  const blur = (await slots(page)).find((s) => s.name === SLOT)?.blur ?? 0;
  expect(blur).toBeGreaterThan(2);
  await expect(page.locator("#slot-blur")).toHaveValue(String(blur));
  const blurred = await shot(page, info, "4-blurred");
  expect(differingPixels(added, blurred)).toBeGreaterThan(300);
  const afterBlur = await json(page);

  // Draw order: drop the arm on the torso in the tree (it goes behind the torso).
  const order = async () => (await slots(page)).map((s) => s.name);
  const torsoAt = (await order()).indexOf("torso");
  expect((await order()).indexOf(SLOT)).toBe(torsoAt + 1);
  // (By hand: the tree scrolls to the target, and dragTo would start on another row.)
  await slotRow(page, SLOT).hover();
  const from = await slotRow(page, SLOT).boundingBox();
  if (!from) throw new Error("no slot row");
  await page.mouse.down();
  await page.mouse.move(from.x + from.width / 2 + 6, from.y + from.height / 2 + 4, { steps: 2 });
  await slotRow(page, "torso").hover();
  await page.mouse.up();
  await expect.poll(async () => (await labels(page)).length).toBe(4);
  expect((await labels(page)).at(-1)).toBe(`Move ${SLOT} in the draw order`);
  expect((await order()).indexOf(SLOT)).toBe(torsoAt);
  const behind = await shot(page, info, "5-behind-torso");
  expect(differingPixels(blurred, behind)).toBeGreaterThan(100);
  const afterDrag = await json(page);
  // "Bring forward" puts it back in front: the picture before the drag, exactly.
  await page.locator("#slot-forward").click();
  expect((await labels(page)).length).toBe(5);
  expect((await order()).indexOf(SLOT)).toBe(torsoAt + 1);
  expect(differingPixels(blurred, await shot(page, info, "6-forward"))).toBe(0);

  // The eye: the slot vanishes, with no history entry and no document change.
  const document = await json(page);
  const hide = slotRow(page, SLOT).locator(".tree-hide");
  await hide.click();
  await expect(hide).toHaveAttribute("aria-pressed", "true");
  const hidden = await shot(page, info, "7-slot-hidden");
  const vanished = differingPixels(blurred, hidden);
  expect(vanished).toBeGreaterThan(300);
  expect((await labels(page)).length).toBe(5);
  expect((await json(page)) === document).toBe(true);
  // By keyboard: Enter on the focused toggle shows it again, exactly as before.
  await hide.focus();
  await page.keyboard.press("Enter");
  await expect(hide).toHaveAttribute("aria-pressed", "false");
  expect(differingPixels(blurred, await shot(page, info, "8-slot-shown"))).toBe(0);
  // Hiding the upper arm hides its slot and the hand below it: more pixels go.
  const boneHide = boneRow(page, "upper_arm_left").locator(".tree-hide");
  await boneHide.click();
  await expect(slotRow(page, "hand_left")).toHaveClass(/view-hidden/);
  const armHidden = await shot(page, info, "9-bone-hidden");
  expect(differingPixels(blurred, armHidden)).toBeGreaterThan(vanished);
  await boneHide.click();
  expect(differingPixels(blurred, await shot(page, info, "10-bone-shown"))).toBe(0);
  expect((await labels(page)).length).toBe(5);

  // Undo, step by step: each document and picture comes back exactly.
  const undo = () => undoStep(page);
  await undo();
  expect((await json(page)) === afterDrag).toBe(true);
  expect(differingPixels(behind, await shot(page, info, "11-undo-forward"))).toBe(0);
  await undo();
  expect((await json(page)) === afterBlur).toBe(true);
  expect(differingPixels(blurred, await shot(page, info, "12-undo-drag"))).toBe(0);
  await undo();
  expect((await json(page)) === afterBlend).toBe(true);
  expect(differingPixels(added, await shot(page, info, "13-undo-blur"))).toBe(0);
  await undo();
  expect((await json(page)) === afterTint).toBe(true);
  expect(differingPixels(tinted, await shot(page, info, "14-undo-blend"))).toBe(0);
  await undo();
  expect((await json(page)) === original).toBe(true);
  expect(differingPixels(before, await shot(page, info, "15-undo-tint"))).toBe(0);
  await expect(page.locator("#slot-blend")).toHaveValue("normal");

  // Lock: a viewport click picks the head bone, then no longer once it is locked.
  await page.locator('input[data-layer="bones"]').check();
  const headIndex = await page.evaluate(() => window.gelenk?.view.boneNames.indexOf("head") ?? -1);
  const selection = () => page.evaluate(() => [...(window.gelenk?.view.selection ?? [])]);
  const [hx, hy] = await pointOnBone(page, "head");
  await page.locator("#viewport").click({ position: { x: hx, y: hy } });
  expect(await selection()).toEqual([headIndex]);
  await page.locator("#viewport").click({ position: { x: 5, y: 5 } });
  expect(await selection()).toEqual([]);
  const lock = boneRow(page, "head").locator(".tree-lock");
  await lock.click();
  await expect(lock).toHaveAttribute("aria-pressed", "true");
  await page.locator("#viewport").click({ position: { x: hx, y: hy } });
  expect(await selection()).toEqual([]);
  // The tree still selects it; unlocked, the viewport picks it again.
  await boneRow(page, "head").click();
  expect(await selection()).toEqual([headIndex]);
  await lock.click();
  await page.locator("#viewport").click({ position: { x: 5, y: 5 } });
  await page.locator("#viewport").click({ position: { x: hx, y: hy } });
  expect(await selection()).toEqual([headIndex]);
  expect((await json(page)) === original).toBe(true);
  await page.screenshot({ path: `${shots(info)}/editor.png` });
  expect(errors).toEqual([]);
});

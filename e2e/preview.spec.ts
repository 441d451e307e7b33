// The editor's "Preview" panel drives the character's mixer: a masked layer, a blend
// space and crossfades really change the pose the core computes.
import { expect, type Page, test } from "@playwright/test";

type Point = [number, number];
type Pose = Record<string, Point>;

const LEG_BONES = ["shin_left", "foot_left", "shin_right", "foot_right"];

async function openEditor(page: Page): Promise<void> {
  const errors: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 5, undefined, { timeout: 30_000 });
  await expect(page.getByRole("region", { name: "Preview" })).toBeVisible();
  expect(errors).toEqual([]);
}

function modeRadio(page: Page, name: string) {
  return page.getByRole("radio", { name, exact: true });
}

async function pause(page: Page): Promise<void> {
  await page.getByRole("button", { name: "Pause" }).click();
  await expect(page.getByRole("button", { name: "Play" })).toBeVisible();
}

/** Seeks layer 0 to `seconds`, waits until a few frames have drawn it, and reads bones. */
async function poseAt(page: Page, seconds: number, bones: string[]): Promise<Pose> {
  const seen = await page.evaluate((t) => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    player.seek(t);
    return player.frames;
  }, seconds);
  await page.waitForFunction((n) => (window.gelenk?.player.frames ?? 0) > n + 2, seen);
  return page.evaluate((names) => {
    const character = window.gelenk?.player.character;
    if (!character) throw new Error("no player");
    const pose: Record<string, [number, number]> = {};
    for (const name of names) {
      const p = character.boneWorldPosition(name);
      if (!p) throw new Error(`no bone ${name}`);
      pose[name] = [p[0], p[1]];
    }
    return pose;
  }, bones);
}

function distance(a: Point, b: Point): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1]);
}

test("the layered mode raises the right hand while the body walks", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  const bones = ["hand_right", "head", "torso", ...LEG_BONES];

  await modeRadio(page, "Walk + wave (layered)").check();
  await expect(page.getByRole("slider", { name: "Layer 1 weight" })).toHaveValue("1");
  await expect(page.getByRole("checkbox", { name: "Additive" })).not.toBeChecked();
  const layered = await poseAt(page, 0.25, bones);
  expect(layered.hand_right[1]).toBeGreaterThan(layered.head[1]);

  // Back to plain walk: layer 1 is cleared, the arm swings low again.
  await modeRadio(page, "Walk").check();
  await expect(page.getByRole("slider", { name: "Layer 1 weight" })).toBeHidden();
  const walk = await poseAt(page, 0.25, bones);
  expect(walk.hand_right[1]).toBeLessThan(walk.torso[1]);
  // The mask keeps layer 1 off the legs: they walk the same in both modes.
  for (const bone of LEG_BONES) expect(distance(walk[bone], layered[bone])).toBeLessThan(0.01);
});

test("the blend mode's speed slider moves the legs from walk to run", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  await modeRadio(page, "Walk ↔ run (blend)").check();
  const slider = page.getByRole("slider", { name: "speed" });
  await expect(slider).toHaveValue("0");
  const slow = await poseAt(page, 0.25, LEG_BONES);

  await slider.focus();
  await page.keyboard.press("End");
  await expect(slider).toHaveValue("1");
  await expect(page.locator("output[for=preview-speed]")).toHaveText("1.00");
  const fast = await poseAt(page, 0.25, LEG_BONES);
  const moved = Math.max(...LEG_BONES.map((bone) => distance(slow[bone], fast[bone])));
  expect(moved).toBeGreaterThan(5);

  // Halfway lies between the two.
  await slider.evaluate((input: HTMLInputElement) => {
    input.value = "0.5";
    input.dispatchEvent(new Event("input", { bubbles: true }));
  });
  await expect(page.locator("output[for=preview-speed]")).toHaveText("0.50");
  const half = await poseAt(page, 0.25, LEG_BONES);
  expect(distance(half.foot_left, slow.foot_left)).toBeGreaterThan(1);
  expect(distance(half.foot_left, fast.foot_left)).toBeGreaterThan(1);
});

test("the crossfade buttons switch layer 0", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  await modeRadio(page, "Crossfade").check();
  const mix = page.getByRole("spinbutton", { name: "Mix duration (s)" });
  await expect(mix).toHaveValue("0.3");
  // Paused, a crossfade would stay half done: fade over no time at all.
  await mix.fill("0");
  const wave = page.getByRole("button", { name: "wave", exact: true });
  await wave.click();
  await expect(wave).toHaveAttribute("aria-pressed", "true");
  await expect(page.getByRole("button", { name: "walk", exact: true })).toHaveAttribute("aria-pressed", "false");
  const pose = await poseAt(page, 0.25, ["hand_right", "head"]);
  expect(pose.hand_right[1]).toBeGreaterThan(pose.head[1]);
});

test("a screenshot of the editor with the preview panel", async ({ page }, info) => {
  await openEditor(page);
  await modeRadio(page, "Walk + wave (layered)").check();
  await page.waitForFunction((n) => (window.gelenk?.player.frames ?? 0) > n + 2, await framesNow(page));
  // The panel has its own column: it does not cover the viewport, which fits the character.
  const canvas = await page.locator("#viewport").boundingBox();
  const panel = await page.getByRole("region", { name: "Preview" }).boundingBox();
  if (!canvas || !panel) throw new Error("no layout boxes");
  expect(panel.x).toBeGreaterThanOrEqual(canvas.x + canvas.width - 0.5);
  const rect = await page.evaluate(() => window.gelenk?.player.characterRect());
  if (!rect) throw new Error("no player");
  expect(rect.x).toBeGreaterThan(0);
  expect(rect.x + rect.width).toBeLessThan(canvas.width);
  expect(rect.y).toBeGreaterThan(0);
  expect(rect.y + rect.height).toBeLessThan(canvas.height);
  await info.attach("editor", { body: await page.screenshot(), contentType: "image/png" });
});

function framesNow(page: Page): Promise<number> {
  return page.evaluate(() => window.gelenk?.player.frames ?? 0);
}

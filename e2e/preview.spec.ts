// The editor's "Preview" panel drives the character's mixer: a masked layer, a blend
// space and crossfades really change the pose the core computes.
import { readFileSync } from "node:fs";
import { expect, type Page, test } from "@playwright/test";
import { dropFiles } from "./support.js";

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

/** A preset of the mixer panel (the demo's set-ups). */
async function preset(page: Page, name: string): Promise<void> {
  const button = page.getByRole("group", { name: "Presets" }).getByRole("button", { name, exact: true });
  await button.click();
  await expect(button).toHaveAttribute("aria-pressed", "true");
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

/** Seeks to 0.25 and reads the bones' local rotations (after the mixer) in degrees. */
async function rotations(page: Page, bones: string[]): Promise<number[]> {
  await poseAt(page, 0.25, []);
  return page.evaluate(
    (names) =>
      names.map((name) => {
        const local = window.gelenk?.player.character.boneLocal(name);
        if (!local) throw new Error(`no bone ${name}`);
        return local[2];
      }),
    bones,
  );
}

function distance(a: Point, b: Point): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1]);
}

test("the layered mode raises the right hand while the body walks", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  const bones = ["hand_right", "head", "torso", ...LEG_BONES];

  await preset(page, "Walk + wave (layered)");
  await expect(page.getByRole("slider", { name: "Layer 1 weight" })).toHaveValue("1");
  await expect(page.getByRole("checkbox", { name: "Layer 1 additive" })).not.toBeChecked();
  await expect(page.getByRole("combobox", { name: "Layer 1 plays" })).toHaveValue("wave");
  await expect(page.locator("#mixer-mask-1")).toHaveText("Mask: upper_arm_right + children");
  const layered = await poseAt(page, 0.25, bones);
  expect(layered.hand_right[1]).toBeGreaterThan(layered.head[1]);

  // Back to plain walk: layer 1 is cleared, the arm swings low again.
  await preset(page, "Walk");
  await expect(page.getByRole("slider", { name: "Layer 1 weight" })).toBeHidden();
  const walk = await poseAt(page, 0.25, bones);
  expect(walk.hand_right[1]).toBeLessThan(walk.torso[1]);
  // The mask keeps layer 1 off the legs: they walk the same in both modes.
  for (const bone of LEG_BONES) expect(distance(walk[bone], layered[bone])).toBeLessThan(0.01);
});

/** The preset buttons shown pressed (their labels). */
const pressedPresets = (page: Page) =>
  page.getByRole("group", { name: "Presets" }).locator('button[aria-pressed="true"]');

/** Sets a range input as a drag would (input events). */
async function slide(page: Page, name: string, value: string): Promise<void> {
  await page.getByRole("slider", { name }).evaluate((input: HTMLInputElement, v) => {
    input.value = v;
    input.dispatchEvent(new Event("input", { bubbles: true }));
  }, value);
}

test("a preset shows pressed exactly while the layers are that preset's", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  const status = page.locator("#status");
  await expect(pressedPresets(page)).toHaveText(["Walk"]);
  await preset(page, "Walk + wave (layered)");
  await expect(pressedPresets(page)).toHaveText(["Walk + wave (layered)"]);
  // Layer 1 removed by hand: what plays is the walk alone, Walk's set-up.
  await page.getByRole("button", { name: "Remove layer 1" }).click();
  await expect(pressedPresets(page)).toHaveText(["Walk"]);
  await expect(status).toHaveText(/preview: Walk$/);
  // Layer 0 plays run: no preset is that; walk again: Walk.
  const layer0 = page.getByRole("combobox", { name: "Layer 0 plays" });
  await layer0.selectOption("run");
  await expect(pressedPresets(page)).toHaveCount(0);
  await expect(status).toHaveText(/preview: custom mix$/);
  await layer0.selectOption("walk");
  await expect(pressedPresets(page)).toHaveText(["Walk"]);
  // A weight of 0.5 is no preset; 1 again is.
  await slide(page, "Layer 0 weight", "0.5");
  await expect(pressedPresets(page)).toHaveCount(0);
  await slide(page, "Layer 0 weight", "1");
  await expect(pressedPresets(page)).toHaveText(["Walk"]);
  // The blend preset stays pressed while its parameter moves (that is not the layers);
  // a crossfade of layer 0 to the walk makes it Walk.
  await preset(page, "Walk ↔ run (blend)");
  await expect(pressedPresets(page)).toHaveText(["Walk ↔ run (blend)"]);
  await slide(page, "speed", "0.5");
  await expect(pressedPresets(page)).toHaveText(["Walk ↔ run (blend)"]);
  await page.getByRole("spinbutton", { name: "Mix duration (s)" }).fill("0");
  await page.getByRole("combobox", { name: "Next animation" }).selectOption("walk");
  await page.getByRole("button", { name: "Switch", exact: true }).click();
  await expect(pressedPresets(page)).toHaveText(["Walk"]);
  // Layered, then its mask bone renamed: the mask is dropped, the wave plays on the whole
  // body, and no preset is pressed (the layered one cannot even be chosen now).
  await preset(page, "Walk + wave (layered)");
  await page.locator(".tree-row[data-bone-id]", { hasText: "upper_arm_right" }).first().click();
  await page.locator("#inspector-name").fill("arm_right");
  await page.locator("#inspector-name").press("Enter");
  await expect(page.locator("#mixer-mask-1")).toHaveText("Mask: all bones");
  await expect(
    page.getByRole("group", { name: "Presets" }).getByRole("button", { name: "Walk + wave (layered)" }),
  ).toBeDisabled();
  await expect(pressedPresets(page)).toHaveCount(0);
});

test("the blend mode's speed slider moves the legs from walk to run", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  await preset(page, "Walk ↔ run (blend)");
  const slider = page.getByRole("slider", { name: "speed" });
  await expect(slider).toHaveValue("0");
  const slow = await poseAt(page, 0.25, LEG_BONES);

  await slider.focus();
  await page.keyboard.press("End");
  await expect(slider).toHaveValue("1");
  await expect(page.locator("output[for=mixer-param-0-speed]")).toHaveText("1.00");
  const fast = await poseAt(page, 0.25, LEG_BONES);
  const moved = Math.max(...LEG_BONES.map((bone) => distance(slow[bone], fast[bone])));
  expect(moved).toBeGreaterThan(5);

  // Halfway lies between the two.
  await slider.evaluate((input: HTMLInputElement) => {
    input.value = "0.5";
    input.dispatchEvent(new Event("input", { bubbles: true }));
  });
  await expect(page.locator("output[for=mixer-param-0-speed]")).toHaveText("0.50");
  const half = await poseAt(page, 0.25, LEG_BONES);
  expect(distance(half.foot_left, slow.foot_left)).toBeGreaterThan(1);
  expect(distance(half.foot_left, fast.foot_left)).toBeGreaterThan(1);

  // Sampled in steps of 0.25 the legs move every step, and no step jumps: continuous.
  const samples: Pose[] = [];
  for (const value of ["0", "0.25", "0.5", "0.75", "1"]) {
    await slider.evaluate((input: HTMLInputElement, v) => {
      input.value = v;
      input.dispatchEvent(new Event("input", { bubbles: true }));
    }, value);
    samples.push(await poseAt(page, 0.25, LEG_BONES));
  }
  const legMove = (a: Pose, b: Pose) => Math.max(...LEG_BONES.map((bone) => distance(a[bone], b[bone])));
  for (let i = 1; i < samples.length; i++) {
    const step = legMove(samples[i - 1], samples[i]);
    expect(step).toBeGreaterThan(0.2);
    expect(step).toBeLessThan(0.75 * moved);
  }
});

test("the crossfade test switches layer 0 to the next animation", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  const mix = page.getByRole("spinbutton", { name: "Mix duration (s)" });
  await expect(mix).toHaveValue("0.3");
  // Paused, a crossfade would stay half done: fade over no time at all.
  await mix.fill("0");
  await page.getByRole("combobox", { name: "Next animation" }).selectOption("wave");
  await page.getByRole("button", { name: "Switch", exact: true }).click();
  await expect(page.getByRole("combobox", { name: "Layer 0 plays" })).toHaveValue("wave");
  await expect(page.getByRole("combobox", { name: "Next animation" })).toHaveValue("wave");
  const pose = await poseAt(page, 0.25, ["hand_right", "head"]);
  expect(pose.hand_right[1]).toBeGreaterThan(pose.head[1]);
});

test("a layer added by hand, masked to the selected bones, then cleared", async ({ page }) => {
  await openEditor(page);
  await pause(page);
  const bones = ["hand_right", "forearm_right", "head", ...LEG_BONES];
  const walk = await poseAt(page, 0.25, bones);
  await page.getByRole("button", { name: "Add layer" }).click();
  const layer = page.getByRole("listitem", { name: "Layer 1" });
  await expect(layer).toBeVisible();
  await page.getByRole("combobox", { name: "Layer 1 plays" }).selectOption("run");
  // Unmasked at weight 1, the run replaces the walk everywhere: the legs run.
  const run = await poseAt(page, 0.25, bones);
  const legMove = (a: Pose, b: Pose) => Math.max(...LEG_BONES.map((bone) => distance(a[bone], b[bone])));
  expect(legMove(run, walk)).toBeGreaterThan(2);
  expect(distance(run.hand_right, walk.hand_right)).toBeGreaterThan(1);
  // The tree's selection becomes the mask: the right arm runs, the legs walk.
  await page.locator(".tree-row[data-bone-id]", { hasText: "upper_arm_right" }).first().click();
  await expect
    .poll(() => page.evaluate(() => window.gelenk?.view.selection.map((i) => window.gelenk?.view.boneNames[i])))
    .toEqual(["upper_arm_right"]);
  await page.getByRole("button", { name: "Mask layer 1 to the selected bones" }).click();
  await expect(page.locator("#mixer-mask-1")).toHaveText("Mask: upper_arm_right + children");
  const masked = await poseAt(page, 0.25, bones);
  expect(legMove(masked, walk)).toBeLessThan(0.01);
  // The arm's own (local) rotations are the run's.
  const arm = ["upper_arm_right", "forearm_right"];
  const runArm = await rotations(page, arm);
  await page.getByRole("button", { name: "Remove layer 1" }).click();
  const walkArm = await rotations(page, arm);
  expect(Math.abs(walkArm[0] - runArm[0]) + Math.abs(walkArm[1] - runArm[1])).toBeGreaterThan(5);
  await page.getByRole("button", { name: "Add layer" }).click();
  await page.getByRole("combobox", { name: "Layer 1 plays" }).selectOption("run");
  await page.getByRole("button", { name: "Mask layer 1 to the selected bones" }).click();
  expect(await rotations(page, arm)).toEqual(runArm);
  // Without its children the mask takes the upper arm alone: the forearm walks.
  await page.getByRole("checkbox", { name: "Layer 1 mask includes children" }).uncheck();
  await expect(page.locator("#mixer-mask-1")).toHaveText("Mask: upper_arm_right only");
  const upperOnly = await rotations(page, arm);
  expect(upperOnly[0]).toBeCloseTo(runArm[0], 3);
  expect(upperOnly[1]).toBeCloseTo(walkArm[1], 3);
  // Cleared, the whole body runs again; removed, the walk is back exactly.
  await page.getByRole("button", { name: "Clear layer 1's mask" }).click();
  await expect(page.locator("#mixer-mask-1")).toHaveText("Mask: all bones");
  const cleared = await poseAt(page, 0.25, bones);
  expect(legMove(cleared, run)).toBeLessThan(0.01);
  await page.getByRole("button", { name: "Remove layer 1" }).click();
  await expect(layer).toBeHidden();
  const back = await poseAt(page, 0.25, bones);
  for (const bone of bones) expect(distance(back[bone], walk[bone])).toBeLessThan(0.01);
});

/**
 * The demo with a 2D blend space "aim" over parameters aimX and aimY: walk at (0, 0), run
 * at (1, 0), wave at (0, 1). The demo's own space is 1D. Written into the container's JSON
 * chunk (the first; docs/format.md), the image chunks kept as they are.
 */
function demoWith2dSpace(): number[] {
  const bytes = readFileSync("public/demo/hero.gelenk");
  const length = bytes.readUInt32LE(20);
  const doc = JSON.parse(bytes.subarray(24, 24 + length).toString("utf8"));
  doc.blendSpaces.push({
    name: "aim",
    parameters: ["aimX", "aimY"],
    points: [
      { animation: "walk", at: [0, 0] },
      { animation: "run", at: [1, 0] },
      { animation: "wave", at: [0, 1] },
    ],
  });
  const json = Buffer.from(JSON.stringify(doc), "utf8");
  const size = Buffer.alloc(4);
  size.writeUInt32LE(json.length);
  return [...Buffer.concat([bytes.subarray(0, 20), size, json, bytes.subarray(24 + length)])];
}

test("a 2D blend space plays on a layer, its point dragged on the pad", async ({ page }, info) => {
  await openEditor(page);
  await pause(page);
  await dropFiles(page, ".stage", [{ name: "aim.gelenk", type: "application/octet-stream", bytes: demoWith2dSpace() }]);
  await expect.poll(() => page.evaluate(() => window.gelenk?.player.project.blendSpaceNames())).toContain("aim");
  await page.getByRole("combobox", { name: "Layer 0 plays" }).selectOption("aim");
  const pad = page.locator("#mixer-pad-0");
  await expect(pad).toBeVisible();
  await expect(pad.locator(".mixer-pad-dot")).toHaveCount(3);
  await expect(pad.locator(".mixer-pad-label")).toHaveText(["walk", "run", "wave"]);
  const output = page.locator("output[for=mixer-pad-0]");
  await expect(output).toHaveText("aimX 0.00 · aimY 0.00");
  await pad.scrollIntoViewIfNeeded();
  const box = await pad.boundingBox();
  if (!box) throw new Error("no pad");
  // The pad spans 8–92 % of its box on both axes, y up.
  const at = (x: number, y: number): [number, number] => [
    box.x + ((8 + 84 * x) / 100) * box.width,
    box.y + ((92 - 84 * y) / 100) * box.height,
  ];
  const bones = ["hand_right", "head", ...LEG_BONES];
  const walk = await poseAt(page, 0.25, bones);
  // Drag the point from walk to run: the legs follow all the way.
  await page.mouse.move(...at(0, 0));
  await page.mouse.down();
  await page.mouse.move(...at(0.5, 0), { steps: 4 });
  await expect(output).toHaveText("aimX 0.50 · aimY 0.00");
  const half = await poseAt(page, 0.25, bones);
  await page.mouse.move(...at(1, 0), { steps: 4 });
  await page.mouse.up();
  await expect(output).toHaveText("aimX 1.00 · aimY 0.00");
  const run = await poseAt(page, 0.25, bones);
  const legMove = (a: Pose, b: Pose) => Math.max(...LEG_BONES.map((bone) => distance(a[bone], b[bone])));
  expect(legMove(walk, run)).toBeGreaterThan(5);
  expect(legMove(walk, half)).toBeGreaterThan(1);
  expect(legMove(half, run)).toBeGreaterThan(1);
  // Up to the wave: the right hand rises over the head.
  await page.mouse.click(...at(0, 1));
  await expect(output).toHaveText("aimX 0.00 · aimY 1.00");
  const wave = await poseAt(page, 0.25, bones);
  expect(wave.hand_right[1]).toBeGreaterThan(wave.head[1]);
  // The keyboard moves the point too.
  await pad.focus();
  await page.keyboard.press("ArrowRight");
  await expect(output).toHaveText("aimX 0.05 · aimY 1.00");
  await info.attach("pad", {
    body: await page.getByRole("region", { name: "Preview" }).screenshot(),
    contentType: "image/png",
  });
  await page
    .getByRole("region", { name: "Preview" })
    .screenshot({ path: `test-results/mixer-${info.project.name}/pad.png` });
});

test("a screenshot of the editor with the preview panel", async ({ page }, info) => {
  await openEditor(page);
  await preset(page, "Walk + wave (layered)");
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
  const shot = await page.screenshot({ path: `test-results/mixer-${info.project.name}/editor.png` });
  await info.attach("editor", { body: shot, contentType: "image/png" });
  // And the panel itself, scrolled into view: layer 0 walks, layer 1 waves masked.
  await page.getByRole("listitem", { name: "Layer 1" }).scrollIntoViewIfNeeded();
  const panelShot = await page.screenshot({ path: `test-results/mixer-${info.project.name}/panel.png` });
  await info.attach("panel", { body: panelShot, contentType: "image/png" });
});

function framesNow(page: Page): Promise<number> {
  return page.evaluate(() => window.gelenk?.player.frames ?? 0);
}

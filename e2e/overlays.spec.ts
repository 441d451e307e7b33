// The viewport's overlays: the "View" toggles draw the skeleton (and the other layers) over
// the character, hovering a bone highlights it, clicking selects it, Shift-click adds.
import { writeFileSync } from "node:fs";
import { expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";

/** Opens the editor paused at a fixed time, so every screenshot sees the same pose. */
async function openPaused(page: Page): Promise<void> {
  const errors: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  await page.evaluate(() => {
    const player = window.gelenk?.player;
    player?.pause();
    player?.seek(0.25);
  });
  await nextFrames(page);
  expect(errors).toEqual([]);
}

/** Waits until a few more frames were drawn (a change shows on the next frame). */
async function nextFrames(page: Page): Promise<void> {
  const seen = await page.evaluate(() => window.gelenk?.player.frames ?? 0);
  await page.waitForFunction((n) => (window.gelenk?.player.frames ?? 0) > n + 2, seen);
}

/** Where the middle of a bone is on the canvas (CSS px): halfway from its origin to its child's. */
function boneMiddle(page: Page, bone: string, child: string): Promise<[number, number]> {
  return page.evaluate(
    ([bone, child]) => {
      const player = window.gelenk?.player;
      if (!player) throw new Error("no player");
      const a = player.character.boneWorldPosition(bone);
      const b = player.character.boneWorldPosition(child);
      if (!a || !b) throw new Error(`no bone ${bone} or ${child}`);
      return player.toScreen((a[0] + b[0]) / 2, (a[1] + b[1]) / 2);
    },
    [bone, child],
  );
}

async function shot(page: Page): Promise<PNG> {
  return PNG.sync.read(await page.locator("#viewport").screenshot());
}

/** Pixels within `r` of (x, y) for which `test` holds. */
function countNear(png: PNG, [x, y]: [number, number], r: number, test: (rgb: number[]) => boolean): number {
  let count = 0;
  for (let py = Math.max(0, Math.round(y - r)); py < Math.min(png.height, Math.round(y + r)); py++) {
    for (let px = Math.max(0, Math.round(x - r)); px < Math.min(png.width, Math.round(x + r)); px++) {
      const i = (py * png.width + px) * 4;
      if (test([png.data[i], png.data[i + 1], png.data[i + 2]])) count++;
    }
  }
  return count;
}

function differingPixels(a: PNG, b: PNG): number {
  let count = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]);
    if (d + Math.abs(a.data[i + 2] - b.data[i + 2]) > 24) count++;
  }
  return count;
}

const yellow = ([r, g, b]: number[]) => r > 200 && g > 160 && b < 110;
const cyan = ([r, g, b]: number[]) => r < 130 && g > 160 && b > 200;

test("the View toggles draw bones; hovering highlights one and clicking selects it", async ({ page }, testInfo) => {
  await openPaused(page);
  const viewport = page.locator("#viewport");
  const box = await viewport.boundingBox();
  if (!box) throw new Error("no viewport");
  const plain = await shot(page);

  await page.getByRole("checkbox", { name: "Bones" }).check();
  await nextFrames(page);
  const bones = await shot(page);
  // The skeleton covers thousands of pixels the character alone does not.
  expect(differingPixels(plain, bones)).toBeGreaterThan(1500);
  await expect(page.locator("#selection")).toHaveText("No bone selected");

  // Hover the left thigh: it turns yellow under the pointer.
  const thigh = await boneMiddle(page, "thigh_left", "shin_left");
  await page.mouse.move(box.x + thigh[0], box.y + thigh[1]);
  await nextFrames(page);
  const hover = await page.evaluate(() => {
    const view = window.gelenk?.view;
    return view?.hover === undefined ? undefined : view.boneNames[view.hover];
  });
  expect(hover).toBe("thigh_left");
  const hovered = await shot(page);
  expect(countNear(hovered, thigh, 6, yellow)).toBeGreaterThan(4);
  expect(countNear(bones, thigh, 6, yellow)).toBe(0);

  // Click selects it (cyan); Shift-click on the upper arm adds that.
  await page.mouse.down();
  await page.mouse.up();
  await expect(page.locator("#selection")).toHaveText("Selected: thigh_left");
  const arm = await boneMiddle(page, "upper_arm_left", "forearm_left");
  await page.keyboard.down("Shift");
  await page.mouse.move(box.x + arm[0], box.y + arm[1]);
  await page.mouse.down();
  await page.mouse.up();
  await page.keyboard.up("Shift");
  await expect(page.locator("#selection")).toHaveText("Selected: upper_arm_left +1");
  // Away from every bone: the thigh is drawn selected now.
  await page.mouse.move(box.x + 4, box.y + 4);
  await nextFrames(page);
  const selected = await shot(page);
  expect(countNear(selected, thigh, 6, cyan)).toBeGreaterThan(4);
  expect(countNear(selected, thigh, 6, yellow)).toBe(0);

  // Every layer on: the weight heat map of the upper arm (its primary selection) shows.
  for (const name of ["Meshes", "Weights", "IK", "Cloth"]) await page.getByRole("checkbox", { name }).check();
  await nextFrames(page);
  const all = await shot(page);
  expect(differingPixels(selected, all)).toBeGreaterThan(3000);
  writeFileSync(testInfo.outputPath("all-overlays.png"), PNG.sync.write(all));
  const editor = await page.screenshot();
  writeFileSync(testInfo.outputPath("editor.png"), editor);
  await testInfo.attach("all overlays", { body: editor, contentType: "image/png" });

  // A click on nothing clears the selection; Bones off draws the character alone again.
  await page.mouse.move(box.x + 4, box.y + 4);
  await page.mouse.down();
  await page.mouse.up();
  await expect(page.locator("#selection")).toHaveText("Select a bone to see its weights");
  for (const name of ["Bones", "Meshes", "Weights", "IK", "Cloth"])
    await page.getByRole("checkbox", { name }).uncheck();
  await nextFrames(page);
  expect(differingPixels(plain, await shot(page))).toBe(0);
});

test("with the bones shown, dragging the hand still reaches and selects nothing", async ({ page }) => {
  await openPaused(page);
  await page.getByRole("checkbox", { name: "Bones" }).check();
  const box = await page.locator("#viewport").boundingBox();
  if (!box) throw new Error("no viewport");
  const hand = await page.evaluate(() => {
    const player = window.gelenk?.player;
    const [x, y] = player?.character.boneWorldPosition("hand_right") ?? [0, 0];
    return player?.toScreen(x, y) ?? [0, 0];
  });
  await page.mouse.move(box.x + hand[0], box.y + hand[1]);
  await page.mouse.down();
  await page.mouse.move(box.x + hand[0] + 50, box.y + hand[1] - 40, { steps: 5 });
  await page.waitForTimeout(100);
  const reached = await page.evaluate(() => {
    const player = window.gelenk?.player;
    const [x, y] = player?.character.boneWorldPosition("hand_right") ?? [0, 0];
    return player?.toScreen(x, y) ?? [0, 0];
  });
  expect(Math.hypot(reached[0] - hand[0] - 50, reached[1] - hand[1] + 40)).toBeLessThan(1.5);
  await page.mouse.up();
  await expect(page.locator("#selection")).toHaveText("No bone selected");
});

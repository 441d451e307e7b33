// The onion skin: ghosts of the walk's frames before (red) and after (green) the current
// time, drawn by the core's renderer under the character; toggling it off restores the
// picture exactly.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import type { PNG } from "pngjs";
import { nextFrames, openEditor, viewportShot } from "./support.js";

const dir = (info: TestInfo) => `test-results/onion-${info.project.name}`;
/** The editor's viewport background, #2b2f37. */
const BACKGROUND = [0x2b, 0x2f, 0x37];

async function pausedAt(page: Page, seconds: number): Promise<void> {
  await page.getByRole("button", { name: "Pause" }).click();
  await expect(page.getByRole("button", { name: "Play" })).toBeVisible();
  await page.evaluate((t) => window.gelenk?.player.seek(t), seconds);
  await nextFrames(page);
}

function isBackground(png: PNG, i: number): boolean {
  const d = png.data;
  return Math.abs(d[i] - BACKGROUND[0]) + Math.abs(d[i + 1] - BACKGROUND[1]) + Math.abs(d[i + 2] - BACKGROUND[2]) <= 6;
}

/**
 * What the ghosts added: pixels that were background in `plain` and changed in `ghosted`,
 * split by hue (red before, green after); and the character's own pixels that changed.
 */
function ghostPixels(plain: PNG, ghosted: PNG): { red: number; green: number; character: number; total: number } {
  let red = 0;
  let green = 0;
  let character = 0;
  let total = 0;
  const d = ghosted.data;
  for (let i = 0; i < d.length; i += 4) {
    const changed =
      Math.abs(d[i] - plain.data[i]) + Math.abs(d[i + 1] - plain.data[i + 1]) + Math.abs(d[i + 2] - plain.data[i + 2]);
    if (!isBackground(plain, i)) {
      total++;
      if (changed > 24) character++;
      continue;
    }
    if (changed <= 6) continue;
    const [r, g, b] = [d[i] - BACKGROUND[0], d[i + 1] - BACKGROUND[1], d[i + 2] - BACKGROUND[2]];
    if (r > g + 8 && r > b + 8) red++;
    else if (g > r + 8 && g > b + 8) green++;
  }
  return { red, green, character, total };
}

test("the onion skin shows tinted ghosts before and after the walk's current frame, behind the character", async ({
  page,
}, info) => {
  const errors = await openEditor(page);
  await pausedAt(page, 0.5);
  const toggle = page.locator("#onion-toggle");
  await expect(toggle).toHaveAttribute("aria-pressed", "false");
  const plain = await viewportShot(page, info, "off", { dir: dir(info), moveAway: true });
  const calls = await page.evaluate(() => window.gelenk?.player.drawCalls ?? 0);

  await toggle.click();
  await expect(toggle).toHaveAttribute("aria-pressed", "true");
  const on = await viewportShot(page, info, "on", { dir: dir(info), moveAway: true, attach: true });
  const added = ghostPixels(plain, on);
  expect(added.red, "reddish ghosts of the frames before").toBeGreaterThan(400);
  expect(added.green, "greenish ghosts of the frames after").toBeGreaterThan(400);
  // The character is drawn over its ghosts: only its soft edges let them show through.
  expect(added.character / added.total).toBeLessThan(0.05);
  // Ghosts merge into the character's batches: four ghosts cost at most four times its calls.
  const ghostCalls = await page.evaluate(() => window.gelenk?.player.drawCalls ?? 0);
  expect(ghostCalls).toBeGreaterThan(calls);
  expect(ghostCalls).toBeLessThanOrEqual(5 * calls);

  // Frames after: 0 takes the green ghosts away and keeps the red ones.
  await page.locator("#onion-settings-toggle").click();
  await expect(page.getByRole("dialog", { name: "Onion skin settings" })).toBeVisible();
  await page.screenshot({ path: `${dir(info)}/settings.png` });
  await page.getByRole("spinbutton", { name: "After", exact: true }).fill("0");
  await page.keyboard.press("Escape");
  const before = await viewportShot(page, info, "before-only", { dir: dir(info), moveAway: true });
  const onlyBefore = ghostPixels(plain, before);
  expect(onlyBefore.green).toBeLessThan(added.green / 20);
  expect(onlyBefore.red).toBeGreaterThan(400);

  // The shortcut turns it off; the picture is exactly the one without ghosts.
  await page.keyboard.press("o");
  await expect(toggle).toHaveAttribute("aria-pressed", "false");
  const off = await viewportShot(page, info, "off-again", { dir: dir(info), moveAway: true });
  expect(Buffer.compare(off.data, plain.data)).toBe(0);
  expect(errors).toEqual([]);
});

/** Counts the renderer's `addGhost` calls from now on, in `window.ghostsAdded`. */
async function countGhosts(page: Page): Promise<() => Promise<number>> {
  await page.evaluate(() => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    // The player keeps its renderer private; the test wraps the wasm method to count.
    const renderer = player["renderer"];
    const add = renderer.addGhost.bind(renderer);
    const counter = window as unknown as { ghostsAdded: number };
    counter.ghostsAdded = 0;
    renderer.addGhost = (...args: Parameters<typeof add>) => {
      counter.ghostsAdded++;
      add(...args);
    };
  });
  return () => page.evaluate(() => (window as unknown as { ghostsAdded: number }).ghostsAdded);
}

test("the ghosts follow the time and are rebuilt only when it changes", async ({ page }, info) => {
  await openEditor(page);
  await pausedAt(page, 0.5);
  const added = await countGhosts(page);
  await page.locator("#onion-toggle").click();
  const first = await viewportShot(page, info, "at-0.5", { dir: dir(info), moveAway: true });
  // Four ghosts (two before, two after), built once: paused, the next frames reuse them.
  expect(await added()).toBe(4);
  const again = await viewportShot(page, info, "at-0.5-again", { dir: dir(info), moveAway: true });
  expect(Buffer.compare(first.data, again.data)).toBe(0);
  expect(await added()).toBe(4);
  // Another time: built again, other ghosts (and another pose).
  await page.evaluate(() => window.gelenk?.player.seek(0.2));
  const later = await viewportShot(page, info, "at-0.2", { dir: dir(info), moveAway: true });
  expect(await added()).toBe(8);
  expect(Buffer.compare(first.data, later.data)).not.toBe(0);
  // Playing, they follow every frame.
  await page.getByRole("button", { name: "Play" }).click();
  await nextFrames(page);
  await nextFrames(page);
  expect(await added()).toBeGreaterThan(12);
  await page.getByRole("button", { name: "Pause" }).click();
  // In setup mode the character stands still: no ghosts.
  await page.locator("#setup-toggle").click();
  const setup = await viewportShot(page, info, "setup", { dir: dir(info), moveAway: true });
  await page.locator("#onion-toggle").click();
  const setupOff = await viewportShot(page, info, "setup-off", { dir: dir(info), moveAway: true });
  expect(Buffer.compare(setup.data, setupOff.data)).toBe(0);
});

test("in keys mode the ghosts stand at the neighbouring keys", async ({ page }, info) => {
  await openEditor(page);
  // The walk has keys every 0.125 s: at 0.1 one key (0) lies before, many after.
  await pausedAt(page, 0.1);
  const plain = await viewportShot(page, info, "keys-off", { dir: dir(info), moveAway: true });
  const added = await countGhosts(page);
  await page.locator("#onion-toggle").click();
  await nextFrames(page);
  // Frames mode first: two ghosts on each side.
  expect(await added()).toBe(4);
  await page.locator("#onion-settings-toggle").click();
  await page.getByRole("combobox", { name: "Ghosts" }).selectOption("keys");
  await expect(page.getByRole("spinbutton", { name: "Step (frames)" })).toBeHidden();
  await page.keyboard.press("Escape");
  const keys = await viewportShot(page, info, "keys-0.1", { dir: dir(info), moveAway: true, attach: true });
  // Keys: the one key before (0) and the two after (0.125, 0.25).
  expect(await added()).toBe(4 + 3);
  const tinted = ghostPixels(plain, keys);
  expect(tinted.red).toBeGreaterThan(100);
  expect(tinted.green).toBeGreaterThan(100);
  await page.evaluate(() => window.gelenk?.player.seek(0.5));
  await nextFrames(page);
  expect(await added()).toBe(7 + 4);
  await viewportShot(page, info, "keys-0.5", { dir: dir(info), moveAway: true });
});

test("in animate mode the ghosts follow the timeline's animation and playhead", async ({ page }, info) => {
  // Room for the timeline under a viewport that still shows the character large.
  await page.setViewportSize({ width: 1280, height: 1100 });
  await openEditor(page);
  await page.locator("#animate-toggle").click();
  await expect(page.locator("#timeline-panel")).toBeVisible();
  const plain = await viewportShot(page, info, "animate-off", { dir: dir(info), moveAway: true });
  await page.locator("#onion-toggle").click();
  const on = await viewportShot(page, info, "animate-on", { dir: dir(info), moveAway: true, attach: true });
  const tinted = ghostPixels(plain, on);
  // Relative to the character's size on screen, which the timeline's height decides.
  expect(tinted.red / tinted.total).toBeGreaterThan(0.02);
  expect(tinted.green / tinted.total).toBeGreaterThan(0.02);
  // Moving the playhead moves the ghosts with it.
  for (let i = 0; i < 3; i++) await page.locator("#frame-next").click();
  const moved = await viewportShot(page, info, "animate-next", { dir: dir(info), moveAway: true });
  expect(Buffer.compare(moved.data, on.data)).not.toBe(0);
});

// Dragging the hand in the editor: the right arm's IK reaches for the pointer, and lets go
// on release.
import { expect, test } from "@playwright/test";

test("dragging the hand makes the arm reach for the pointer", async ({ page }, testInfo) => {
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  const viewport = page.locator("#viewport");
  const box = await viewport.boundingBox();
  if (!box) throw new Error("no viewport");
  const hand = await page.evaluate(() => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    player.pause();
    const [x, y] = player.character.boneWorldPosition("hand_right") ?? [0, 0];
    return player.toScreen(x, y);
  });
  // Grab the hand and pull it out to the side and up.
  const goal = [hand[0] + 60, hand[1] - 50];
  await page.mouse.move(box.x + hand[0], box.y + hand[1]);
  await page.mouse.down();
  await page.mouse.move(box.x + goal[0], box.y + goal[1], { steps: 5 });
  await page.waitForTimeout(100);
  const reached = await page.evaluate(() => {
    const player = window.gelenk?.player;
    const [x, y] = player?.character.boneWorldPosition("hand_right") ?? [0, 0];
    return player?.toScreen(x, y) ?? [0, 0];
  });
  await testInfo.attach("reaching", { body: await page.screenshot(), contentType: "image/png" });
  // The wrist (the hand's origin) is on the pointer, within a pixel.
  expect(Math.hypot(reached[0] - goal[0], reached[1] - goal[1])).toBeLessThan(1.5);
  await page.mouse.up();
  await page.waitForTimeout(100);
  const released = await page.evaluate(() => {
    const player = window.gelenk?.player;
    const [x, y] = player?.character.boneWorldPosition("hand_right") ?? [0, 0];
    return player?.toScreen(x, y) ?? [0, 0];
  });
  expect(Math.hypot(released[0] - hand[0], released[1] - hand[1])).toBeLessThan(1.5);
});

test("the cape swings as cloth while the character walks", async ({ page }, testInfo) => {
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  const sample = () =>
    page.evaluate(() => {
      const player = window.gelenk?.player;
      return { frames: player?.frames ?? 0, cape: Array.from(player?.character.slotVertices("cape") ?? []) };
    });
  const first = await sample();
  await page.waitForFunction((f) => (window.gelenk?.player.frames ?? 0) > f + 20, first.frames);
  await testInfo.attach("walking", { body: await page.screenshot(), contentType: "image/png" });
  const later = await sample();
  expect(later.cape.length).toBe(first.cape.length);
  expect(later.cape.every(Number.isFinite)).toBe(true);
  // The hem (the lowest vertices) moves from frame to frame.
  let lowest = 0;
  for (let i = 1; i < first.cape.length; i += 2) if (first.cape[i] < first.cape[lowest * 2 + 1]) lowest = (i - 1) / 2;
  const moved = Math.hypot(
    later.cape[2 * lowest] - first.cape[2 * lowest],
    later.cape[2 * lowest + 1] - first.cape[2 * lowest + 1],
  );
  expect(moved).toBeGreaterThan(0.5);
});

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

test("with the walk playing, the dragged hand stays on the pointer and the cape swings; release lets go", async ({
  page,
}, testInfo) => {
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  const viewport = page.locator("#viewport");
  const box = await viewport.boundingBox();
  if (!box) throw new Error("no viewport");
  // The frame, the walk's time, the hand on screen, the cape's vertices.
  const sample = () =>
    page.evaluate(() => {
      const player = window.gelenk?.player;
      if (!player) throw new Error("no player");
      const screen = (bone: string) => {
        const [x, y] = player.character.boneWorldPosition(bone) ?? [Number.NaN, Number.NaN];
        return player.toScreen(x, y);
      };
      return {
        frames: player.frames,
        paused: player.paused,
        time: player.time,
        hand: screen("hand_right"),
        cape: Array.from(player.character.slotVertices("cape") ?? []),
      };
    });
  const off = (a: number[], b: number[]) => Math.hypot(a[0] - b[0], a[1] - b[1]);
  // The walk moves the hand every frame; the press must land on it. Freeze the pose for the
  // press alone (the grab radius is checked against the last frame's hand), then walk on.
  const hand = await page.evaluate(() => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    if (player.paused) throw new Error("the walk should be playing");
    player.pause();
    const [x, y] = player.character.boneWorldPosition("hand_right") ?? [0, 0];
    return player.toScreen(x, y);
  });
  await page.mouse.move(box.x + hand[0], box.y + hand[1]);
  await page.mouse.down();
  await page.evaluate(() => window.gelenk?.player.play());
  await testInfo.attach("grab", { body: await page.screenshot(), contentType: "image/png" });
  // Pull it out to the side and up, and hold it there while the walk plays on.
  const goal = [hand[0] + 60, hand[1] - 50];
  await page.mouse.move(box.x + goal[0], box.y + goal[1], { steps: 5 });
  // The bone positions are the last frame's: let a frame draw the last move first.
  const seen = await page.evaluate(() => window.gelenk?.player.frames ?? 0);
  await page.waitForFunction((f) => (window.gelenk?.player.frames ?? 0) > f + 1, seen);
  const start = await sample();
  await page.waitForFunction((f) => (window.gelenk?.player.frames ?? 0) > f + 10, start.frames);
  const during = await sample();
  await testInfo.attach("dragging while walking", { body: await page.screenshot(), contentType: "image/png" });
  await page.waitForFunction((f) => (window.gelenk?.player.frames ?? 0) > f + 10, during.frames);
  const later = await sample();
  expect(later.frames - start.frames).toBeGreaterThanOrEqual(20);
  for (const s of [start, during, later]) {
    expect(s.paused).toBe(false);
    // The wrist (the hand's origin) is on the pointer although the body under it walks.
    expect(off(s.hand, goal)).toBeLessThan(1.5);
    expect(s.cape.length).toBe(start.cape.length);
    expect(s.cape.every(Number.isFinite)).toBe(true);
  }
  // The walk went on under the held hand.
  expect(later.time).not.toBe(start.time);
  // The cape swings: its hem (the lowest vertex) moved between the samples 20+ frames apart.
  let lowest = 0;
  for (let i = 1; i < start.cape.length; i += 2) if (start.cape[i] < start.cape[lowest * 2 + 1]) lowest = (i - 1) / 2;
  const swung = Math.hypot(
    later.cape[2 * lowest] - start.cape[2 * lowest],
    later.cape[2 * lowest + 1] - start.cape[2 * lowest + 1],
  );
  expect(swung).toBeGreaterThan(0.5);
  // Released, the arm lets go: the hand goes back to the walk, away from the goal.
  await page.mouse.up();
  const released = await sample();
  await page.waitForFunction((f) => (window.gelenk?.player.frames ?? 0) > f + 5, released.frames);
  const after = await sample();
  expect(after.paused).toBe(false);
  expect(off(after.hand, goal)).toBeGreaterThan(20);
});

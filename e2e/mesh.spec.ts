// The demo's arms are meshes weighted to the upper arm and the forearm: when the elbow
// turns, the sleeve bends smoothly instead of breaking in two.
import { expect, test } from "@playwright/test";

test("the sleeve bends smoothly when the elbow rotates", async ({ page }, testInfo) => {
  await page.goto("./");
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  const turns = await page.evaluate(() => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    player.pause();
    const c = player.character;
    const pose = () => {
      c.update();
      const v = c.slotVertices("arm_right") ?? [];
      const elbow = c.boneWorldPosition("forearm_right") ?? [0, 0];
      const shoulder = c.boneWorldPosition("upper_arm_right") ?? [0, 0];
      return { v, elbow, shoulder };
    };
    c.clearLayer(1);
    c.setAnimation(undefined, false);
    const setup = pose();
    // "wave" at its start: the arm raised, the forearm turned 47° at the elbow.
    c.setAnimation("wave", false);
    c.setTime(0);
    const bent = pose();
    const angle = (x: number, y: number) => (Math.atan2(y, x) * 180) / Math.PI;
    const upper =
      angle(bent.shoulder[0] - bent.elbow[0], bent.shoulder[1] - bent.elbow[1]) -
      angle(setup.shoulder[0] - setup.elbow[0], setup.shoulder[1] - setup.elbow[1]);
    // Per vertex: how far above (+) or below the elbow it is along the arm in the setup
    // pose, and how much it turned about the elbow, relative to the upper arm's turn.
    const out: { along: number; turn: number }[] = [];
    for (let i = 0; i < setup.v.length; i += 2) {
      const [sx, sy] = [setup.v[i] - setup.elbow[0], setup.v[i + 1] - setup.elbow[1]];
      const [bx, by] = [bent.v[i] - bent.elbow[0], bent.v[i + 1] - bent.elbow[1]];
      if (Math.hypot(sx, sy) < 6) continue;
      const turn = ((((angle(bx, by) - angle(sx, sy) - upper + 540) % 360) + 360) % 360) - 180;
      out.push({ along: sy, turn });
    }
    return out;
  });
  await testInfo.attach("bent arm", { body: await page.screenshot(), contentType: "image/png" });
  expect(turns.length).toBeGreaterThan(20);
  // Up the upper arm the sleeve stays with it; down the forearm it turns with the elbow;
  // around the elbow it blends, so some vertices turn part of the way.
  for (const { along, turn } of turns) {
    if (along > 40) expect(Math.abs(turn)).toBeLessThan(2);
    if (along < -40) expect(Math.abs(turn - 47)).toBeLessThan(2);
  }
  const blended = turns.filter(({ turn }) => turn > 5 && turn < 42);
  expect(blended.length).toBeGreaterThan(2);
});

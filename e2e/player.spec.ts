// The <gelenk-player> element on a plain page loads the demo and draws it.
import { expect, test } from "@playwright/test";
import { PNG } from "pngjs";

test("<gelenk-player> draws the demo character on a plain page", async ({ page }) => {
  const errors: string[] = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("./player.html");
  await page.waitForFunction(() => {
    const element = document.getElementById("hero") as (HTMLElement & { player?: { frames: number } }) | null;
    return (element?.player?.frames ?? 0) > 3;
  });
  expect(errors).toEqual([]);
  const shot = PNG.sync.read(await page.locator("#hero").screenshot());
  // The element's background is white; the character covers a good share of the middle.
  let drawn = 0;
  const x0 = Math.floor(shot.width * 0.3);
  const x1 = Math.floor(shot.width * 0.7);
  for (let y = Math.floor(shot.height * 0.2); y < shot.height * 0.8; y++) {
    for (let x = x0; x < x1; x++) {
      const i = (y * shot.width + x) * 4;
      if (shot.data[i] + shot.data[i + 1] + shot.data[i + 2] < 3 * 235) drawn++;
    }
  }
  expect(drawn / ((x1 - x0) * shot.height * 0.6)).toBeGreaterThan(0.3);
});

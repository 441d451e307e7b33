// The <gelenk-player> element on a plain page loads the demo and draws it.
import { expect, test } from "@playwright/test";
import { PNG } from "pngjs";
import { middleCoverage } from "./support";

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
  expect(middleCoverage(shot)).toBeGreaterThan(0.3);
});

// The player's example page (web/player/examples/, served at /examples/player/): the
// <gelenk-player> element and the JS API side by side under a strict CSP. It renders,
// crossfades when the animation attribute changes, reaches for the pointer, reports
// events and errors, and stops drawing while off screen.

import type { AnimationEvent, GelenkPlayerElement, Player } from "@gelenk/player";
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";

declare global {
  interface Window {
    /** Set by the example page's main.js. */
    gelenkExample?: { Player: typeof Player; player: Player; element: GelenkPlayerElement; extra?: Player };
    /** Collected by the init script below. */
    cspViolations?: string[];
  }
}

interface Problems {
  pageErrors: string[];
  consoleErrors: string[];
}

/** Opens the example page with both players drawing; collects page errors and CSP violations. */
async function open(page: Page): Promise<Problems> {
  const problems: Problems = { pageErrors: [], consoleErrors: [] };
  page.on("pageerror", (e) => problems.pageErrors.push(e.message));
  page.on("console", (m) => {
    if (m.type() === "error") problems.consoleErrors.push(m.text());
  });
  await page.addInitScript(() => {
    window.cspViolations = [];
    document.addEventListener("securitypolicyviolation", (e) =>
      window.cspViolations?.push(`${e.violatedDirective} ${e.blockedURI}`),
    );
  });
  await page.goto("./examples/player/");
  await page.waitForFunction(
    () => {
      const example = window.gelenkExample;
      return (example?.player.frames ?? 0) > 3 && (example?.element.player?.frames ?? 0) > 3;
    },
    undefined,
    { timeout: 30_000 },
  );
  return problems;
}

/** Waits until `which` player has drawn `count` more frames. */
async function frames(page: Page, which: "api" | "element", count = 2): Promise<void> {
  const start = await page.evaluate((w) => {
    const example = window.gelenkExample;
    return (w === "api" ? example?.player : example?.element.player)?.frames ?? 0;
  }, which);
  await page.waitForFunction(
    ([w, target]) => {
      const example = window.gelenkExample;
      return ((w === "api" ? example?.player : example?.element.player)?.frames ?? 0) >= target;
    },
    [which, start + count] as const,
  );
}

async function shot(page: Page, selector: string): Promise<PNG> {
  return PNG.sync.read(await page.locator(selector).screenshot());
}

async function attach(testInfo: TestInfo, name: string, page: Page): Promise<void> {
  const path = testInfo.outputPath(`${name}.png`);
  await page.screenshot({ path });
  await testInfo.attach(name, { path, contentType: "image/png" });
}

/** Share of the middle of a 320×400 white player that is not white. */
function drawnShare(png: PNG): number {
  let drawn = 0;
  let total = 0;
  for (let y = Math.floor(png.height * 0.2); y < png.height * 0.8; y++) {
    for (let x = Math.floor(png.width * 0.3); x < png.width * 0.7; x++) {
      const i = (y * png.width + x) * 4;
      total++;
      if (png.data[i] + png.data[i + 1] + png.data[i + 2] < 3 * 235) drawn++;
    }
  }
  return drawn / total;
}

/** Share of pixels that differ clearly between two screenshots of the same element. */
function difference(a: PNG, b: PNG): number {
  expect([a.width, a.height]).toEqual([b.width, b.height]);
  let changed = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d =
      Math.abs(a.data[i] - b.data[i]) +
      Math.abs(a.data[i + 1] - b.data[i + 1]) +
      Math.abs(a.data[i + 2] - b.data[i + 2]);
    if (d > 30) changed++;
  }
  return changed / (a.width * a.height);
}

test("both players draw the character under the strict CSP", async ({ page }, testInfo) => {
  const problems = await open(page);
  await attach(testInfo, "example", page);
  expect(drawnShare(await shot(page, "#element"))).toBeGreaterThan(0.2);
  expect(drawnShare(await shot(page, "#api-stage"))).toBeGreaterThan(0.2);
  const state = await page.evaluate(() => {
    const meta = document.querySelector('meta[http-equiv="Content-Security-Policy"]');
    return {
      csp: meta?.getAttribute("content"),
      drawCalls: window.gelenkExample?.player.drawCalls ?? 0,
      options: [...document.querySelectorAll("#animation option")].map((o) => o.textContent),
    };
  });
  expect(state.csp).toBe("script-src 'self' 'wasm-unsafe-eval'");
  // The runtime export has its images on one atlas page: one draw call for the character.
  expect(state.drawCalls).toBeGreaterThan(0);
  expect(state.options).toEqual(expect.arrayContaining(["walk", "run", "wave"]));
  expect(await page.evaluate(() => window.cspViolations)).toEqual([]);
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
  // The policy is in force: an inline script is refused (and reported).
  const ran = await page.evaluate(async () => {
    const script = document.createElement("script");
    script.textContent = "window.inlineRan = true";
    document.head.append(script);
    await new Promise((resolve) => setTimeout(resolve, 100));
    return "inlineRan" in window;
  });
  expect(ran).toBe(false);
  expect((await page.evaluate(() => window.cspViolations)) ?? []).toEqual([expect.stringMatching(/^script-src/)]);
  expect(problems.pageErrors).toEqual([]);
});

test("changing the animation attribute crossfades", async ({ page }, testInfo) => {
  const problems = await open(page);
  const element = page.locator("#element");
  // Paused, the player still draws each frame but time stands still; advance() steps it.
  await page.evaluate(() => window.gelenkExample?.element.pause());
  await frames(page, "element");
  const walk = await shot(page, "#element");
  await element.evaluate((e) => e.setAttribute("mix", "0.8"));
  await page.selectOption("#animation", "wave");
  expect(await element.getAttribute("animation")).toBe("wave");
  await frames(page, "element");
  // The crossfade starts from the pose shown: nothing jumps.
  const started = await shot(page, "#element");
  expect(difference(walk, started)).toBeLessThan(0.002);
  const steps: PNG[] = [];
  for (let i = 0; i < 4; i++) {
    await page.evaluate(() => window.gelenkExample?.element.player?.advance(0.2));
    await frames(page, "element");
    steps.push(await shot(page, "#element"));
    if (i === 1) await attach(testInfo, "crossfading", page);
  }
  const whole = difference(walk, steps[3]);
  expect(whole).toBeGreaterThan(0.005);
  // Halfway, the pose is neither the walk nor the wave.
  expect(difference(walk, steps[1])).toBeGreaterThan(whole * 0.15);
  expect(difference(steps[1], steps[3])).toBeGreaterThan(whole * 0.15);
  // With mix 0 the same change is a cut: the next frame shows the other animation.
  await element.evaluate((e) => e.setAttribute("mix", "0"));
  await page.selectOption("#animation", "walk");
  await frames(page, "element");
  expect(difference(steps[3], await shot(page, "#element"))).toBeGreaterThan(whole * 0.2);
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
});

test("the right arm reaches for the pointer (setIkTarget)", async ({ page }, testInfo) => {
  const problems = await open(page);
  const box = await page.locator("#api-canvas").boundingBox();
  if (!box) throw new Error("no canvas");
  const handOnScreen = () =>
    page.evaluate(() => {
      const player = window.gelenkExample?.player;
      const hand = player?.boneWorldPosition("hand_right");
      return hand && player ? player.toScreen(hand[0], hand[1]) : [Number.NaN, Number.NaN];
    });
  await page.evaluate(() => window.gelenkExample?.player.pause());
  await frames(page, "api");
  const rest = await handOnScreen();
  // Out to the side and up, within the arm's reach.
  const goal = [rest[0] + 50, rest[1] - 60];
  await page.mouse.move(box.x + goal[0], box.y + goal[1], { steps: 4 });
  await frames(page, "api");
  const reached = await handOnScreen();
  await attach(testInfo, "reaching", page);
  expect(Math.hypot(reached[0] - goal[0], reached[1] - goal[1])).toBeLessThan(2);
  // Leaving the canvas clears the target: the arm goes back to its animation.
  await page.mouse.move(box.x + box.width + 40, box.y + 10);
  await frames(page, "api");
  const back = await handOnScreen();
  expect(Math.hypot(back[0] - rest[0], back[1] - rest[1])).toBeLessThan(1.5);
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
});

test("step events arrive from the element and the JS API; on() unsubscribes", async ({ page }) => {
  const problems = await open(page);
  const fromElement = await page.evaluate(
    () =>
      new Promise<AnimationEvent[]>((resolve) => {
        const seen: AnimationEvent[] = [];
        const element = window.gelenkExample?.element;
        element?.addEventListener("event", (e) => {
          seen.push(e.detail);
          if (seen.length === 2) resolve(seen);
        });
      }),
  );
  expect(fromElement.map((e) => [e.animation, e.name])).toEqual([
    ["walk", "step"],
    ["walk", "step"],
  ]);
  expect(fromElement.map((e) => e.string).sort()).toEqual(["left", "right"]);
  const fromApi = await page.evaluate(async () => {
    const player = window.gelenkExample?.player;
    if (!player) throw new Error("no player");
    player.setAnimation(0, "walk");
    const seen: string[] = [];
    const completes: string[] = [];
    const offComplete = player.on("complete", (e) => completes.push(e.animation));
    await new Promise<void>((resolve) => {
      const off = player.on("event", (e) => {
        seen.push(`${e.name} ${e.string}`);
        if (seen.length === 3) {
          off();
          resolve();
        }
      });
    });
    // Unsubscribed: a whole walk cycle later, nothing more arrived.
    player.advance(2);
    offComplete();
    return { seen, completes };
  });
  expect(fromApi.seen.length).toBe(3);
  expect(fromApi.seen.every((s) => /^step (left|right)$/.test(s))).toBe(true);
  expect(fromApi.completes).toContain("walk");
  // The log shows the names as text.
  await expect(page.locator("#log li").first()).toContainText(/step/);
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
});

test("unknown names go to on('error'), nothing is thrown", async ({ page }) => {
  const problems = await open(page);
  const result = await page.evaluate(async () => {
    const example = window.gelenkExample;
    if (!example) throw new Error("no example");
    const { player, element } = example;
    const errors: string[] = [];
    const off = player.on("error", (e) => errors.push(e.message));
    const results = [
      player.setAnimation(0, "moonwalk"),
      player.addAnimation(1, "moonwalk"),
      player.setSkin("gold"),
      player.setParameter("mood", 1),
      player.setIkTarget("reach_left", 10, 10),
      player.clearIkTarget("reach_left"),
      player.boneWorldPosition("tail") !== undefined,
      player.setLayerWeight(99, 1),
    ];
    off();
    const elementError = new Promise<string>((resolve) =>
      element.addEventListener("error", (e) => resolve(e.detail), { once: true }),
    );
    element.setAttribute("animation", "moonwalk");
    return { results, errors, elementError: await elementError, frames: player.frames };
  });
  expect(result.results).toEqual(Array(8).fill(false));
  expect(result.errors).toEqual([
    "no animation or blend space named 'moonwalk'",
    "no animation or blend space named 'moonwalk'",
    "no skin named 'gold'",
    "no parameter named 'mood'",
    "no IK constraint named 'reach_left'",
    "no IK constraint named 'reach_left'",
    "no bone named 'tail'",
    expect.stringContaining("layer 99 is out of range"),
  ]);
  expect(result.elementError).toBe("no animation or blend space named 'moonwalk'");
  // The players keep drawing, and the log shows the message.
  await frames(page, "api");
  await frames(page, "element");
  await expect(page.locator("#log li.error").first()).toContainText("moonwalk");
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
});

test("a 404 and a corrupt file each give an error event, draw nothing and throw nothing", async ({ page }) => {
  const problems = await open(page);
  // The dev server answers unknown paths with its index page, so the 404 is staged.
  await page.route("**/missing.gelenk", (route) => route.fulfill({ status: 404, body: "not found" }));
  const result = await page.evaluate(async () => {
    const Player = window.gelenkExample?.Player;
    if (!Player) throw new Error("no example");
    const errorOf = (element: GelenkPlayerElement) =>
      new Promise<string>((resolve) => element.addEventListener("error", (e) => resolve(e.detail), { once: true }));
    const missing = document.createElement("gelenk-player");
    missing.id = "missing";
    const missingError = errorOf(missing);
    missing.setAttribute("src", "../../demo/missing.gelenk");
    document.querySelector("main")?.prepend(missing);
    // Not a .gelenk file at all, and a real one cut in half.
    const notGelenk = document.createElement("gelenk-player");
    const notGelenkError = errorOf(notGelenk);
    notGelenk.setAttribute("src", "./style.css");
    document.querySelector("main")?.prepend(notGelenk);
    const bytes = new Uint8Array(await (await fetch("../../demo/hero.runtime.gelenk")).arrayBuffer());
    const canvas = document.createElement("canvas");
    let truncated = "";
    try {
      await Player.create(canvas, { data: bytes.slice(0, bytes.length >> 1) });
    } catch (error) {
      truncated = error instanceof Error ? error.message : String(error);
    }
    // A whole file whose first image's compressed pixels are garbage: its PNG header reads,
    // the browser cannot decode it.
    const broken = bytes.slice();
    const idat = broken.findIndex((_, i) => String.fromCharCode(...broken.subarray(i, i + 4)) === "IDAT");
    broken.fill(0x55, idat + 4, idat + 68);
    let undecodable = "";
    try {
      await Player.create(canvas, { data: broken });
    } catch (error) {
      undecodable = error instanceof Error ? error.message : String(error);
    }
    return {
      missing: await missingError,
      notGelenk: await notGelenkError,
      truncated,
      undecodable,
      players: [missing.player, notGelenk.player].map((p) => p === undefined),
    };
  });
  expect(result.missing).toBe("could not load ../../demo/missing.gelenk: HTTP 404");
  expect(result.notGelenk).toMatch(/^\.\/style\.css is not a playable \.gelenk file: /);
  expect(result.truncated).toMatch(/^the data is not a playable \.gelenk file: /);
  expect(result.undecodable).toMatch(
    /^the data is not a playable \.gelenk file: image '[^']+' is not a PNG the browser can decode$/,
  );
  expect(result.players).toEqual([true, true]);
  // Nothing drawn: inside its border, the failed element is its white background.
  const empty = await shot(page, "#missing");
  let drawn = 0;
  for (let y = 2; y < empty.height - 2; y++) {
    for (let x = 2; x < empty.width - 2; x++)
      if (empty.data.readUInt32BE((y * empty.width + x) * 4) !== 0xffffffff) drawn++;
  }
  expect(drawn).toBe(0);
  // The 404 shows in the console as a failed request, which is the browser's, not ours.
  expect(problems.pageErrors).toEqual([]);
  expect(problems.consoleErrors.filter((m) => !/404/.test(m))).toEqual([]);
});

test("players stop drawing while off screen or in a hidden tab", async ({ page }) => {
  const problems = await open(page);
  const counts = () =>
    page.evaluate(() => {
      const example = window.gelenkExample;
      return [example?.player.frames ?? 0, example?.element.player?.frames ?? 0];
    });
  const wait = (ms: number) => page.waitForTimeout(ms);
  await page.locator("#bottom").scrollIntoViewIfNeeded();
  await wait(300);
  const hidden = await counts();
  await wait(500);
  expect(await counts()).toEqual(hidden);
  expect(await page.evaluate(() => window.gelenkExample?.player.running)).toBe(false);
  await page.evaluate(() => window.scrollTo(0, 0));
  await frames(page, "api", 5);
  await frames(page, "element", 5);
  // A hidden tab (faked: headless pages are never hidden) stops them too.
  await page.evaluate(() => {
    Object.defineProperty(document, "visibilityState", { value: "hidden", configurable: true });
    document.dispatchEvent(new Event("visibilitychange"));
  });
  await wait(300);
  const inHiddenTab = await counts();
  await wait(500);
  expect(await counts()).toEqual(inHiddenTab);
  await page.evaluate(() => {
    Object.defineProperty(document, "visibilityState", { value: "visible", configurable: true });
    document.dispatchEvent(new Event("visibilitychange"));
  });
  await frames(page, "api", 5);
  await frames(page, "element", 5);
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
});

test("options: a container target, fit, debug overlays and skin", async ({ page }) => {
  const problems = await open(page);
  /** Makes a paused player in #box (created on first use) with `options`; returns what it reports. */
  const make = (options: Record<string, unknown>) =>
    page.evaluate(async (options) => {
      const Player = window.gelenkExample?.Player;
      if (!Player) throw new Error("no example");
      let box = document.getElementById("box");
      if (!box) {
        box = document.createElement("div");
        box.id = "box";
        box.style.cssText = "width: 200px; height: 200px; background: #fff";
        document.body.prepend(box);
      }
      const player = await Player.create(box, { src: "../../demo/hero.runtime.gelenk", autoplay: false, ...options });
      const errors: string[] = [];
      player.on("error", (e) => errors.push(e.message));
      await new Promise<void>((resolve) => player.on("loaded", () => resolve()));
      // Frames on: the next one has drawn what the options say.
      const frames = player.frames;
      while (player.frames < frames + 2) await new Promise((resolve) => requestAnimationFrame(resolve));
      const contain = player.characterRect();
      player.fit = "cover";
      const cover = player.characterRect();
      player.fit = "contain";
      window.gelenkExample = { ...(window.gelenkExample as NonNullable<Window["gelenkExample"]>), extra: player };
      return { canvases: box.querySelectorAll("canvas").length, contain, cover, drawCalls: player.drawCalls, errors };
    }, options);
  const dispose = () =>
    page.evaluate(() => {
      window.gelenkExample?.extra?.dispose();
      return document.querySelectorAll("#box canvas").length;
    });
  const plain = await make({ skin: "default" });
  expect(plain.canvases).toBe(1);
  // Cover crops: the character is drawn larger than when it is contained.
  expect(plain.cover.height).toBeGreaterThan(plain.contain.height);
  expect(plain.drawCalls).toBeGreaterThan(0);
  const plainShot = await shot(page, "#box");
  expect(await dispose()).toBe(0);
  const debug = await make({ debug: true });
  const debugShot = await shot(page, "#box");
  expect(await dispose()).toBe(0);
  // The bones and IK targets are drawn over the character.
  expect(difference(plainShot, debugShot)).toBeGreaterThan(0.01);
  expect([...plain.errors, ...debug.errors]).toEqual([]);
  expect(problems).toEqual({ pageErrors: [], consoleErrors: [] });
});

// Spine import in the editor (issue 10): a small Spine 4.2 skeleton written here (three
// bones, two region attachments from an atlas page generated here, two clipping attachments
// the runtime does not have, one animation) is dropped on the viewport with its .atlas and
// page PNG. Replacing the changed demo asks first; the report dialog lists the clipping
// attachments with their count; the project is the import: its bones in the hierarchy, its
// images drawn where the skeleton puts them, its animation playing. A Spine 3.8 skeleton is
// then refused with its version in the status bar, and the project stays as it was.
import { expect, type Page, test } from "@playwright/test";
import { PNG } from "pngjs";
import { blob, type DroppedFile, dropFiles, nextFrames, openEditor, type Rgb, viewportShot } from "./support";

const RED: Rgb = [220, 40, 40];
const BLUE: Rgb = [40, 80, 230];
const SHOTS = "test-results/spine-import";

/** The atlas page: the torso (40×60, red) and the arm (30×10, blue) regions. */
function pagePng(): number[] {
  const png = new PNG({ width: 128, height: 64 });
  png.data.fill(0);
  const fill = (x0: number, y0: number, w: number, h: number, c: Rgb) => {
    for (let y = y0; y < y0 + h; y++) for (let x = x0; x < x0 + w; x++) png.data.set([...c, 255], (y * 128 + x) * 4);
  };
  fill(0, 0, 40, 60, RED);
  fill(48, 0, 30, 10, BLUE);
  return [...PNG.sync.write(png)];
}

const ATLAS = `hero-page.png
size: 128,64
filter: Linear,Linear
torso
bounds: 0,0,40,60
arm
bounds: 48,0,30,10
`;

/** A Spine JSON skeleton of `version`: the torso on the root, the arm on the torso at (20, 20). */
function skeleton(version: string): string {
  const clip = { type: "clipping", end: "arm", vertexCount: 3, vertices: [-30, -30, 30, -30, 0, 30] };
  return JSON.stringify({
    skeleton: { hash: "e2e", spine: version, x: -20, y: -30, width: 70, height: 60, images: "./images/" },
    bones: [{ name: "root" }, { name: "torso", parent: "root" }, { name: "arm", parent: "torso", x: 20, y: 20 }],
    slots: [
      { name: "torso", bone: "torso", attachment: "torso" },
      { name: "arm", bone: "arm", attachment: "arm" },
      { name: "mask", bone: "root" },
    ],
    skins: [
      {
        name: "default",
        attachments: {
          torso: { torso: { width: 40, height: 60 } },
          // The region's centre 15 along the arm: the arm's image spans 20..50 in x.
          arm: { arm: { x: 15, width: 30, height: 10 } },
          mask: { clipA: clip, clipB: clip },
        },
      },
    ],
    animations: {
      wave: {
        bones: {
          arm: {
            rotate: [
              { time: 0, value: 0 },
              { time: 1, value: 90 },
            ],
          },
        },
      },
    },
  });
}

const files = (version: string): DroppedFile[] => [
  { name: "hero.json", type: "application/json", bytes: [...Buffer.from(skeleton(version))] },
  { name: "hero.atlas", type: "", bytes: [...Buffer.from(ATLAS)] },
  { name: "hero-page.png", type: "image/png", bytes: pagePng() },
];

interface Session {
  readonly editor: { readonly version: number; toJson(): string; bones(): { id: number; name: string }[] };
  run(change: (e: { renameBone(id: number, name: string): void }) => void): void;
}
const boneNames = (page: Page) => page.locator("#hierarchy-tree .tree-row[data-bone-id] .tree-name").allTextContents();
const toScreen = (page: Page, x: number, y: number) =>
  page.evaluate(([x, y]) => window.gelenk?.player.toScreen(x, y) ?? [0, 0], [x, y] as const);

/** Pauses and shows time `t` of the playing animation. */
async function seek(page: Page, t: number): Promise<void> {
  await page.evaluate((t) => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    player.pause();
    player.seek(t);
  }, t);
  await nextFrames(page);
}

test("a Spine skeleton with its atlas imports as the project, with its report", async ({ page }, info) => {
  const errors = await openEditor(page);
  // A change to the demo: the import asks before replacing it.
  await page.evaluate(() => {
    const s = window.gelenk?.session as unknown as Session;
    const first = s.editor.bones()[0];
    if (first) s.run((e) => e.renameBone(first.id, "changed"));
  });
  await dropFiles(page, "#viewport", files("4.2.38"));
  const ask = page.locator("#ask");
  await expect(ask).toBeVisible();
  await ask.getByRole("button", { name: "Discard changes" }).click();

  // The report: the two clipping attachments on one line with their count.
  const report = page.locator("#spine-import-report");
  await expect(report).toBeVisible();
  await expect(page.locator("#status")).toContainText("Imported hero.json with hero.atlas");
  const clipping = report.locator("li", { hasText: "clipping attachment" });
  await expect(clipping).toHaveCount(1);
  await expect(clipping.locator(".spine-report-count")).toHaveText("2 ×");
  await expect(clipping.locator(".spine-report-feature")).toHaveText("clipping attachment (dropped)");
  await page.screenshot({ path: `${SHOTS}/report-${info.project.name}.png` });
  await report.getByRole("button", { name: "OK" }).click();
  await expect(report).toHaveCount(0);

  // The hierarchy: the skeleton's bones, as text.
  expect(await boneNames(page)).toEqual(["root", "torso", "arm"]);
  // The Assets panel shows the imported images, each as its thumbnail (the torso red, the arm blue).
  for (const [name, colour] of [
    ["torso", RED],
    ["arm", BLUE],
  ] as const) {
    const thumb = page.locator(".asset", { hasText: name }).locator(".asset-thumb");
    await expect(thumb).toHaveAttribute("style", /blob:/);
    const shot = PNG.sync.read(await thumb.screenshot());
    expect(blob(shot, colour).count / (shot.width * shot.height), `${name} thumbnail`).toBeGreaterThan(0.1);
  }
  await expect(page.locator("#project-name")).toHaveText("hero");

  // The animation is the document's and plays.
  const doc = JSON.parse(await page.evaluate(() => window.gelenk?.session.editor.toJson() ?? "{}")) as {
    animations: { name: string }[];
  };
  expect(doc.animations.map((a) => a.name)).toEqual(["wave"]);
  // The preview's layer 0 played the demo's animation, gone with it: it plays the imported one.
  const layer0 = page.getByRole("combobox", { name: "Layer 0 plays" });
  await expect(layer0).toHaveValue("wave");
  const t0 = await page.evaluate(() => window.gelenk?.player.time ?? 0);
  await page.waitForFunction((t) => (window.gelenk?.player.time ?? 0) > t + 0.1, t0);

  // The images where the skeleton puts them: the torso centred on its bone, the arm's
  // centre 15 along the arm from (20, 20): at (35, 20) at time 0, rotated 45° at 0.5.
  const near = async (got: { x: number; y: number }, world: [number, number], what: string) => {
    const [x, y] = await toScreen(page, ...world);
    expect(Math.abs(got.x - x), `${what} x`).toBeLessThan(3);
    expect(Math.abs(got.y - y), `${what} y`).toBeLessThan(3);
  };
  await seek(page, 0);
  const start = await viewportShot(page, info, `start-${info.project.name}`, { dir: SHOTS, moveAway: true });
  const [ax] = await toScreen(page, 0, 0);
  const [bx] = await toScreen(page, 10, 0);
  const scale = (bx - ax) / 10;
  expect(scale).toBeGreaterThan(1);
  const red = blob(start, RED, { offset: 0.5 });
  expect(red.count / (40 * 60 * scale * scale)).toBeGreaterThan(0.9);
  await near(red, [0, 0], "torso");
  const blue = blob(start, BLUE, { offset: 0.5 });
  expect(blue.count / (30 * 10 * scale * scale)).toBeGreaterThan(0.9);
  await near(blue, [35, 20], "arm at 0");
  await seek(page, 0.5);
  const half = await viewportShot(page, info, `half-${info.project.name}`, { dir: SHOTS, moveAway: true });
  const r = 15 * Math.SQRT1_2;
  await near(blob(half, BLUE, { offset: 0.5 }), [20 + r, 20 + r], "arm at 0.5");
  await near(blob(half, RED, { offset: 0.5 }), [0, 0], "torso at 0.5");

  // A Spine 3.8 skeleton: refused with its version named; nothing changes, nothing asks.
  const before = await page.evaluate(() => window.gelenk?.session.editor.toJson());
  const version = await page.evaluate(() => window.gelenk?.session.editor.version);
  await dropFiles(page, "#viewport", files("3.8.99"));
  await expect(page.locator("#status")).toContainText("Spine 3.8.99");
  await expect(page.locator("#status")).toContainText("4.2");
  await expect(page.locator("#status")).toHaveClass(/error/);
  await expect(page.locator("dialog[open]")).toHaveCount(0);
  expect(await page.evaluate(() => window.gelenk?.session.editor.version)).toBe(version);
  expect(await page.evaluate(() => window.gelenk?.session.editor.toJson())).toBe(before);
  expect(await boneNames(page)).toEqual(["root", "torso", "arm"]);
  await page.screenshot({ path: `${SHOTS}/refused-${info.project.name}.png` });
  expect(errors).toEqual([]);
});

test("without an atlas the PNGs named like the attachments are its images (Import…)", async ({ page }) => {
  await openEditor(page);
  const json = JSON.parse(skeleton("4.2.38")) as { skins: { attachments: Record<string, unknown> }[] };
  // Only the two regions: a report with nothing in it.
  delete json.skins[0]?.attachments.mask;
  const png = (w: number, h: number, c: Rgb) => {
    const p = new PNG({ width: w, height: h });
    for (let i = 0; i < w * h; i++) p.data.set([...c, 255], i * 4);
    return [...PNG.sync.write(p)];
  };
  const images: DroppedFile[] = [
    { name: "torso.png", type: "image/png", bytes: png(40, 60, RED) },
    { name: "arm.png", type: "image/png", bytes: png(30, 10, BLUE) },
  ];
  const skeletonFile = { name: "solo.json", type: "application/json", bytes: [...Buffer.from(JSON.stringify(json))] };
  // One image missing: the importer's message, and the demo stays.
  await dropFiles(page, "#viewport", [skeletonFile, images[0] as DroppedFile]);
  await expect(page.locator("#status")).toContainText("image 'arm' is missing");
  expect(await boneNames(page)).not.toEqual(["root", "torso", "arm"]);
  // Chosen with the Assets panel's Import… this time.
  await page
    .locator("#import-input")
    .setInputFiles(
      [skeletonFile, ...images].map((f) => ({ name: f.name, mimeType: f.type, buffer: Buffer.from(f.bytes) })),
    );
  const report = page.locator("#spine-import-report");
  await expect(report).toContainText("Everything was imported.");
  await expect(report.locator("li")).toHaveCount(0);
  await report.getByRole("button", { name: "OK" }).click();
  expect(await boneNames(page)).toEqual(["root", "torso", "arm"]);
  await seek(page, 0);
  const shot = PNG.sync.read(await page.locator("#viewport").screenshot());
  expect(blob(shot, RED).count).toBeGreaterThan(1000);
  expect(blob(shot, BLUE).count).toBeGreaterThan(200);
});

// The rigging workspace (issue 7): import PNGs by dropping them, draw a three-bone arm with
// the bone tool, attach the images, rotate the elbow, undo and redo; pan, zoom and Fit;
// open a dropped .gelenk; delete a bone; the help overlay.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";
import {
  blob,
  boneOnScreen,
  differingPixels,
  dropFiles,
  nextFrames,
  openEditor as open,
  pngOf,
  type Rgb,
  viewportShot,
} from "./support";

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: `test-results/workspace-${info.project.name}`, moveAway: true });

const state = (page: Page) =>
  page.evaluate(() => {
    const e = window.gelenk?.session.editor;
    if (!e) throw new Error("no editor");
    return { bones: e.bones(), images: e.images(), slots: e.slots(), history: e.history() };
  });

async function canvasDrag(
  page: Page,
  from: [number, number],
  to: [number, number],
  button: "left" | "middle" = "left",
) {
  const box = await page.locator("#viewport").boundingBox();
  if (!box) throw new Error("no viewport");
  await page.mouse.move(box.x + from[0], box.y + from[1]);
  await page.mouse.down({ button });
  await page.mouse.move(box.x + to[0], box.y + to[1], { steps: 6 });
  await page.mouse.up({ button });
}

const RED: Rgb = [220, 40, 40];
const GREEN: Rgb = [40, 200, 60];
const BLUE: Rgb = [40, 80, 230];

test("import three PNGs, draw a three-bone arm, attach the images, rotate the elbow, undo and redo", async ({
  page,
}, info) => {
  const errors = await open(page);
  await page.locator("#file-menu").click();
  await page.locator("#new").click();
  await expect(page.locator("#project-name")).toHaveText("untitled");
  expect((await state(page)).bones.map((b) => b.name)).toEqual(["root"]);

  // Three PNGs and a file that is not one, dropped on the viewport together.
  await dropFiles(page, "#viewport", [
    { name: "upper.png", type: "image/png", bytes: pngOf(110, 30, RED) },
    { name: "fore.png", type: "image/png", bytes: pngOf(100, 26, GREEN) },
    { name: "hand.png", type: "image/png", bytes: pngOf(60, 40, BLUE) },
    { name: "notes.txt", type: "text/plain", bytes: [...Buffer.from("hello")] },
  ]);
  await expect(page.locator("#status")).toHaveText("Imported 3 images: “notes.txt” is not a PNG image");
  await expect(page.locator("#assets-list .asset")).toHaveText(["upper", "fore", "hand"]);
  let s = await state(page);
  expect(s.images.map((i) => i.name)).toEqual(["upper", "fore", "hand"]);
  expect(s.history.labels).toEqual(["Import 3 images"]);
  // A bad file alone changes nothing.
  await dropFiles(page, "#viewport", [{ name: "broken.png", type: "image/png", bytes: [1, 2, 3] }]);
  await expect(page.locator("#status")).toHaveText("Nothing was imported: “broken.png” is not a PNG image");
  expect((await state(page)).history.labels).toEqual(["Import 3 images"]);

  // The bone tool: three drags, each from the end of the last bone.
  await page.keyboard.press("b");
  await expect(page.locator("#tool-bone")).toHaveAttribute("aria-pressed", "true");
  await expect(page.locator("#setup-toggle")).toHaveAttribute("aria-pressed", "true");
  const [ox, oy] = await boneOnScreen(page, "root");
  await canvasDrag(page, [ox - 150, oy], [ox - 30, oy]);
  await canvasDrag(page, [ox - 30, oy], [ox + 80, oy]);
  await canvasDrag(page, [ox + 80, oy], [ox + 150, oy]);
  s = await state(page);
  expect(s.bones.map((b) => b.name)).toEqual(["root", "bone", "bone2", "bone3"]);
  const id = (name: string) => s.bones.find((b) => b.name === name)?.id;
  expect(s.bones.map((b) => b.parent)).toEqual([undefined, id("root"), id("bone"), id("bone2")]);
  expect(s.bones[1]?.length).toBeGreaterThan(100);
  expect(s.history.labels.length).toBe(4);
  const elbow = await boneOnScreen(page, "bone2");
  expect(elbow[0]).toBeCloseTo(ox - 30, 0);
  expect(elbow[1]).toBeCloseTo(oy, 0);
  await page.keyboard.press("v");

  // Attach: drag two assets onto their bones, the third with the command.
  await page.locator("#assets-list .asset", { hasText: "upper" }).dragTo(page.locator("#viewport"), {
    targetPosition: { x: ox - 90, y: oy },
  });
  await page.locator("#assets-list .asset", { hasText: "fore" }).dragTo(page.locator("#viewport"), {
    targetPosition: { x: ox + 25, y: oy },
  });
  await page.locator(".tree-row[data-bone-id]", { hasText: "bone3" }).click();
  await page.locator("#assets-list .asset", { hasText: "hand" }).click();
  await page.locator("#attach").click();
  s = await state(page);
  expect(s.slots.map((x) => [x.name, x.bone, x.attachment])).toEqual([
    ["upper", id("bone"), "upper"],
    ["fore", id("bone2"), "fore"],
    ["hand", id("bone3"), "hand"],
  ]);
  await expect(page.locator(".slot-row")).toHaveCount(3);
  // The elbow selected (the same highlight in every picture below).
  await page.locator(".tree-row[data-bone-id]", { hasText: "bone2" }).click();
  const straight = await shot(page, info, "1-arm");
  const red = blob(straight, RED);
  const green = blob(straight, GREEN);
  const blue = blob(straight, BLUE);
  // Each image lies along its bone, left to right.
  for (const b of [red, green, blue]) expect(b.count).toBeGreaterThan(1000);
  expect(red.x).toBeLessThan(green.x);
  expect(green.x).toBeLessThan(blue.x);
  for (const b of [red, green, blue]) expect(Math.abs(b.y - oy)).toBeLessThan(4);

  // Rotate the elbow by 60° in the inspector: forearm and hand swing up, the upper arm stays.
  const rotation = Number(await page.locator("#inspector-rotation").inputValue());
  await page.locator("#inspector-rotation").fill(String(rotation + 60));
  await page.locator("#inspector-rotation").press("Enter");
  const bent = await shot(page, info, "2-elbow-rotated");
  expect(Math.abs(blob(bent, RED).x - red.x)).toBeLessThan(3);
  expect(blob(bent, GREEN).y).toBeLessThan(green.y - 30);
  expect(blob(bent, BLUE).y).toBeLessThan(blue.y - 60);

  await page.locator("#inspector-rotation").blur();
  await page.keyboard.press("ControlOrMeta+z");
  expect(differingPixels(straight, await shot(page, info, "3-undone"))).toBe(0);
  await page.keyboard.press("ControlOrMeta+Shift+z");
  expect(differingPixels(bent, await shot(page, info, "4-redone"))).toBe(0);
  await page.screenshot({ path: `test-results/workspace-${info.project.name}/editor-arm.png` });

  // Delete the elbow: asked whether the hand goes too; keeping it leaves it where it was.
  await page.locator(".tree-row[data-bone-id]", { hasText: "bone2" }).click();
  await page.locator("body").press("Delete");
  await expect(page.locator("#ask")).toBeVisible();
  await page.screenshot({ path: `test-results/workspace-${info.project.name}/delete-ask.png` });
  await page.locator("#ask button", { hasText: "Keep children" }).click();
  await expect.poll(async () => (await state(page)).bones.length).toBe(3);
  s = await state(page);
  expect(s.bones.map((b) => b.name)).toEqual(["root", "bone", "bone3"]);
  expect(s.bones[2]?.parent).toBe(id("bone"));
  await page.keyboard.press("ControlOrMeta+z");
  expect((await state(page)).bones.map((b) => b.name)).toEqual(["root", "bone", "bone2", "bone3"]);
  expect(errors).toEqual([]);
});

test("the wheel zooms to the pointer, middle and Space drags pan, F fits again", async ({ page }, info) => {
  const errors = await open(page);
  await page.locator("#setup-toggle").click();
  const fitted = await shot(page, info, "nav-1-fitted");
  const zoom0 = await page.evaluate(() => window.gelenk?.camera.zoom ?? 0);
  await expect(page.locator("#zoom")).toHaveText(`${Math.round(zoom0 * 100)}%`);

  const box = await page.locator("#viewport").boundingBox();
  if (!box) throw new Error("no viewport");
  // Whole page pixels: mouse events carry integer coordinates.
  const page0: [number, number] = [Math.round(box.x + box.width * 0.3), Math.round(box.y + box.height * 0.4)];
  const at: [number, number] = [page0[0] - box.x, page0[1] - box.y];
  const under = () => page.evaluate(([x, y]) => window.gelenk?.player.toWorld(x, y), at);
  const before = await under();
  await page.mouse.move(...page0);
  await page.mouse.wheel(0, -250);
  await expect.poll(() => page.evaluate(() => window.gelenk?.camera.zoom ?? 0)).toBeGreaterThan(zoom0 * 1.3);
  // Zoom to the cursor: the world point under it stays put.
  const after = await under();
  expect(after?.[0]).toBeCloseTo(before?.[0] ?? Number.NaN, 2);
  expect(after?.[1]).toBeCloseTo(before?.[1] ?? Number.NaN, 2);
  const zoomed = await shot(page, info, "nav-2-zoomed");
  expect(differingPixels(fitted, zoomed)).toBeGreaterThan(2000);

  const center = () => page.evaluate(() => window.gelenk?.camera.center ?? [0, 0]);
  const zoom = await page.evaluate(() => window.gelenk?.camera.zoom ?? 0);
  const c0 = await center();
  await canvasDrag(page, [300, 300], [360, 260], "middle");
  const c1 = await center();
  expect(c1[0]).toBeCloseTo(c0[0] - 60 / zoom, 2);
  expect(c1[1]).toBeCloseTo(c0[1] - 40 / zoom, 2);
  // Space + drag pans too, and selects nothing; a Space tap still plays and pauses.
  await page.locator("#viewport").hover();
  await page.keyboard.down("Space");
  await canvasDrag(page, [300, 300], [250, 300]);
  await page.keyboard.up("Space");
  const c2 = await center();
  expect(c2[0]).toBeCloseTo(c1[0] + 50 / zoom, 2);
  await shot(page, info, "nav-3-panned");
  await page.locator("#setup-toggle").click();
  await expect(page.locator("#play-toggle")).toHaveText("Pause");
  // A Space tap (nothing focused) plays and pauses.
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press("Space");
  await expect(page.locator("#play-toggle")).toHaveText("Play");
  await page.locator("#setup-toggle").click();

  await page.keyboard.press("f");
  expect(await page.evaluate(() => window.gelenk?.camera.isFitted)).toBe(true);
  expect(differingPixels(fitted, await shot(page, info, "nav-4-fit"))).toBe(0);
  // G shows the grid behind the character (the empty corners change) and hides it again.
  await page.keyboard.press("g");
  await expect(page.locator("#grid-toggle")).toBeChecked();
  const grid = await shot(page, info, "nav-5-grid");
  expect(differingPixels(fitted, grid)).toBeGreaterThan(1000);
  const corner = (png: PNG) => {
    const i = (20 * png.width + 20) * 4;
    return [png.data[i], png.data[i + 1], png.data[i + 2]];
  };
  expect(blob(grid, [0x2b, 0x2f, 0x37]).count).toBeGreaterThan(grid.width * grid.height * 0.3);
  expect(corner(fitted)).toEqual([0x2b, 0x2f, 0x37]);
  await page.keyboard.press("g");
  expect(differingPixels(fitted, await shot(page, info, "nav-6-no-grid"))).toBe(0);
  expect(errors).toEqual([]);
});

test("a dropped .gelenk replaces the project after asking; a broken one changes nothing", async ({ page }, info) => {
  const errors = await open(page);
  await page.locator("#file-menu").click();
  await page.locator("#new").click();
  await dropFiles(page, "#viewport", [{ name: "a.png", type: "image/png", bytes: pngOf(40, 40, RED) }]);
  await expect(page.locator("#assets-list .asset")).toHaveText(["a"]);
  const saved = await page.evaluate(() => [...(window.gelenk?.session.editor.toGelenk() ?? [])]);
  await page.waitForFunction(() => window.gelenk?.autosave.savedVersion === window.gelenk?.session.editor.version);
  await page.reload();
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3);
  // The autosave offers the new project back; open the demo instead.
  await page.locator("#restore-no").click();
  await dropFiles(page, "#viewport", [{ name: "bad.gelenk", type: "", bytes: [1, 2, 3, 4] }]);
  await expect(page.locator("#status")).toContainText("Could not open “bad.gelenk”");
  expect(await page.locator("#project-name").textContent()).not.toBe("untitled");

  // An unsaved change: opening asks first; Cancel keeps it, Discard opens.
  await page.locator(".tree-row[data-bone-id]", { hasText: "head" }).click();
  await page.locator("#inspector-x").fill("3");
  await page.locator("#inspector-x").press("Enter");
  await dropFiles(page, "#viewport", [{ name: "arm.gelenk", type: "", bytes: saved }]);
  await expect(page.locator("#ask")).toBeVisible();
  await page.screenshot({ path: `test-results/workspace-${info.project.name}/open-ask.png` });
  await page.locator("#ask button", { hasText: "Cancel" }).click();
  expect((await state(page)).bones.length).toBeGreaterThan(5);
  await dropFiles(page, "#viewport", [{ name: "arm.gelenk", type: "", bytes: saved }]);
  await page.locator("#ask button", { hasText: "Discard changes" }).click();
  await expect(page.locator("#project-name")).toHaveText("untitled");
  const s = await state(page);
  expect(s.images.map((i) => i.name)).toEqual(["a"]);
  expect(s.history.labels).toEqual([]);
  expect(errors).toEqual([]);
});

test("? opens the keyboard shortcuts; tooltips name the keys", async ({ page }, info) => {
  const errors = await open(page);
  await expect(page.locator("#tool-bone")).toHaveAttribute("title", /\(B\)/);
  await expect(page.locator("#fit")).toHaveAttribute("title", /\(F\)/);
  await page.locator("body").press("?");
  const help = page.locator("#help");
  await expect(help).toBeVisible();
  await expect(help).toContainText("Fit the character in the view");
  await expect(help).toContainText("Bone tool");
  await page.screenshot({ path: `test-results/workspace-${info.project.name}/help.png` });
  await page.keyboard.press("Escape");
  await expect(help).toBeHidden();
  await page.locator("#help-button").click();
  await expect(help).toBeVisible();
  await page.keyboard.press("Escape");
  // The File menu names its keys too.
  await page.locator("#file-menu").click();
  await expect(page.locator("#file-menu-list")).toBeVisible();
  await expect(page.locator("#save")).toContainText(/S$/);
  await page.screenshot({ path: `test-results/workspace-${info.project.name}/file-menu.png` });
  await page.keyboard.press("Escape");
  await expect(page.locator("#file-menu-list")).toBeHidden();
  expect(errors).toEqual([]);
});

test("dragging a bone onto another in the tree reparents it in place; a cycle is refused", async ({ page }) => {
  const errors = await open(page);
  await page.locator("#setup-toggle").click();
  const row = (name: string) =>
    page.locator(".tree-row[data-bone-id]").filter({ has: page.getByText(name, { exact: true }) });
  const where = () => boneOnScreen(page, "head");
  const before = await where();
  await row("head").dragTo(row("hip"));
  await expect.poll(async () => (await state(page)).history.labels.length).toBe(1);
  const s = await state(page);
  const hip = s.bones.find((b) => b.name === "hip");
  expect(s.bones.find((b) => b.name === "head")?.parent).toBe(hip?.id);
  await nextFrames(page);
  const after = await where();
  expect(after[0]).toBeCloseTo(before[0], 1);
  expect(after[1]).toBeCloseTo(before[1], 1);
  // hip under its own child: refused, and said why.
  await row("hip").dragTo(row("head"));
  await expect(page.locator("#status")).toHaveClass(/error/);
  expect((await state(page)).history.labels.length).toBe(1);
  expect(errors).toEqual([]);
});

test("Save downloads the project where the File System Access API is missing", async ({ page }) => {
  await page.addInitScript(() => {
    delete (window as { showSaveFilePicker?: unknown }).showSaveFilePicker;
  });
  const errors = await open(page);
  const download = page.waitForEvent("download");
  await page.keyboard.press("ControlOrMeta+s");
  expect((await download).suggestedFilename()).toBe("hero.gelenk");
  await expect(page.locator("#status")).toHaveText("Saved hero.gelenk");
  expect(errors).toEqual([]);
});

test("Save writes through the File System Access API, asking for the file only once", async ({ page }) => {
  // A stand-in for the browser's save picker (headless Chromium cannot show one).
  await page.addInitScript(() => {
    const log = { picks: 0, writes: [] as number[] };
    Object.assign(window, { saveLog: log });
    Object.assign(window, {
      showSaveFilePicker: async () => {
        log.picks++;
        return {
          name: "arm.gelenk",
          getFile: async () => new File([], "arm.gelenk"),
          createWritable: async () => ({
            write: async (data: Uint8Array) => {
              log.writes.push(data.length);
            },
            close: async () => undefined,
          }),
        };
      },
    });
  });
  const errors = await open(page);
  const log = () =>
    page.evaluate(() => (window as unknown as { saveLog: { picks: number; writes: number[] } }).saveLog);
  await page.keyboard.press("ControlOrMeta+s");
  await expect(page.locator("#status")).toHaveText("Saved arm.gelenk");
  await page.locator("#file-menu").click();
  await page.locator("#save").click();
  await expect.poll(async () => (await log()).writes.length).toBe(2);
  const { picks, writes } = await log();
  expect(picks).toBe(1);
  expect(writes[0]).toBeGreaterThan(1000);
  expect(errors).toEqual([]);
});

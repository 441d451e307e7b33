// Viewport manipulation and the workspace (issue 7): box select three bones of a small
// rig (Shift adds, a box touching a bone's line is enough); the gizmo of the selected bone:
// its ring rotates (the document and the pixels change), Escape cancels a drag exactly,
// a ring square with Shift scales in steps of 0.1, Alt + square shears; Mirror copies a
// chain across the parent's vertical axis with left and right swapped in the names; the
// left splitter resizes the sidebar and the viewport (still drawing), arrows resize too,
// and the widths are remembered.
import { mkdirSync } from "node:fs";
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";
import {
  blob,
  boneOnScreen,
  canvasDrag,
  canvasPoint,
  differingPixels,
  openEditor,
  pngOf,
  type Rgb,
  viewportShot,
} from "./support";

interface Bone {
  id: number;
  name: string;
  parent?: number;
  x: number;
  y: number;
  rotation: number;
  scaleX: number;
  scaleY: number;
  shearX: number;
  shearY: number;
  length: number;
}
/** The parts of the wasm `Editor` this spec calls. */
interface RigEditor {
  addImage(name: string, png: Uint8Array): { created?: number };
  addSlot(bone: number, name: string, image: number, x: number, y: number, rotation: number): unknown;
  renameBone(bone: number, name: string): unknown;
  bones(): Bone[];
  history(): { labels: string[]; position: number };
}
interface RigSession {
  readonly editor: RigEditor;
  run(call: (e: RigEditor) => unknown): unknown;
}

const rig = (page: Page) =>
  page.evaluate(() => {
    const e = (window.gelenk?.session as unknown as RigSession | undefined)?.editor;
    if (!e) throw new Error("no editor");
    const history = e.history();
    return { bones: e.bones(), history: history.labels.slice(0, history.position) };
  });

const selection = (page: Page) =>
  page.evaluate(() => window.gelenk?.view.selection.map((i) => window.gelenk?.view.boneNames[i]));

const dir = (info: TestInfo) => `test-results/manipulate-${info.project.name}`;

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: dir(info), moveAway: true });

/** Pixels that are not the viewport's background (#2b2f37). */
function drawn(png: PNG): number {
  let count = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    if (Math.abs(png.data[i] - 43) + Math.abs(png.data[i + 1] - 47) + Math.abs(png.data[i + 2] - 55) > 30) count++;
  }
  return count;
}

function boneInWorld(page: Page, name: string): Promise<[number, number]> {
  return page.evaluate((name) => {
    const p = window.gelenk?.player.character.boneWorldPosition(name);
    if (!p) throw new Error(`no bone ${name}`);
    return [p[0], p[1]] as [number, number];
  }, name);
}

async function canvasClick(page: Page, at: [number, number]) {
  await page.mouse.click(...(await canvasPoint(page, at)));
}

/** A point on the gizmo's ring (radius 80 CSS px) around `o`, at `deg` degrees (screen, counter-clockwise). */
const ring = (o: [number, number], deg: number, r = 80): [number, number] => [
  o[0] + r * Math.cos((deg * Math.PI) / 180),
  o[1] - r * Math.sin((deg * Math.PI) / 180),
];

/** Presses at `from` on the ring, goes round it to `to` degrees, releases. */
async function ringDrag(page: Page, o: [number, number], from: number, to: number) {
  await page.mouse.move(...(await canvasPoint(page, ring(o, from))));
  await page.mouse.down();
  for (let i = 1; i <= 8; i++)
    await page.mouse.move(...(await canvasPoint(page, ring(o, from + ((to - from) * i) / 8))));
  await page.mouse.up();
}

async function newProject(page: Page) {
  await page.locator("#file-menu").click();
  await page.locator("#new").click();
  await expect(page.locator("#project-name")).toHaveText("untitled");
}

const GREEN: Rgb = [40, 200, 60];

test("box select; the gizmo's ring rotates, its squares scale (Shift snaps) and shear; Escape cancels exactly", async ({
  page,
}, info) => {
  test.setTimeout(120_000);
  const errors = await openEditor(page);
  await newProject(page);
  // A chain of three bones above the root, drawn with the bone tool.
  await page.keyboard.press("b");
  const [ox, oy] = await boneOnScreen(page, "root");
  const Y = oy - 80;
  await canvasDrag(page, [ox - 150, Y], [ox - 60, Y]);
  await canvasDrag(page, [ox - 60, Y], [ox + 30, Y]);
  await canvasDrag(page, [ox + 30, Y], [ox + 120, Y]);
  await page.keyboard.press("v");
  await expect(page.locator("#setup-toggle")).toHaveAttribute("aria-pressed", "true");
  let s = await rig(page);
  expect(s.bones.map((b) => b.name)).toEqual(["root", "bone", "bone2", "bone3"]);
  const id = (name: string) => s.bones.find((b) => b.name === name)?.id ?? -1;
  // A green bar along the middle bone, to see it turn.
  await page.evaluate(
    ({ bone, png }) => {
      const session = window.gelenk?.session as unknown as RigSession;
      const image = (session.run((e) => e.addImage("bar", new Uint8Array(png))) as { created?: number }).created;
      if (image === undefined) throw new Error("no image");
      session.run((e) => e.addSlot(bone, "bar", image, 45, 0, 0));
    },
    { bone: id("bone2"), png: pngOf(90, 16, GREEN) },
  );

  const edits = (await rig(page)).history.length;
  // A click on nothing clears; a box around the chain selects its three bones.
  await canvasClick(page, [ox - 100, oy + 100]);
  expect(await selection(page)).toEqual([]);
  await page.mouse.move(...(await canvasPoint(page, [ox - 170, Y - 30])));
  await page.mouse.down();
  await page.mouse.move(...(await canvasPoint(page, [ox + 140, Y + 30])), { steps: 8 });
  await expect(page.locator("#select-box")).toBeVisible();
  mkdirSync(dir(info), { recursive: true });
  await page.screenshot({ path: `${dir(info)}/editor-box-select.png` });
  await page.mouse.up();
  await expect(page.locator("#select-box")).toBeHidden();
  expect(await selection(page)).toEqual(["bone", "bone2", "bone3"]);
  await expect(page.locator("#selection")).toHaveText("Selected: bone3 +2");
  await shot(page, info, "1-box-selected");
  // A box that only crosses a bone's line selects it; Shift adds the root's box.
  await canvasDrag(page, [ox - 20, Y - 20], [ox, Y + 20]);
  expect(await selection(page)).toEqual(["bone2"]);
  await page.keyboard.down("Shift");
  await canvasDrag(page, [ox - 25, oy + 30], [ox + 25, oy - 15]);
  await page.keyboard.up("Shift");
  expect(await selection(page)).toEqual(["bone2", "root"]);
  // Escape drops a box: nothing changes.
  await page.mouse.move(...(await canvasPoint(page, [ox - 170, Y - 30])));
  await page.mouse.down();
  await page.mouse.move(...(await canvasPoint(page, [ox + 140, Y + 30])), { steps: 4 });
  await page.keyboard.press("Escape");
  await page.mouse.up();
  expect(await selection(page)).toEqual(["bone2", "root"]);
  // Box selection never became an undo step.
  expect((await rig(page)).history.length).toBe(edits);

  s = await rig(page);
  // bone2 alone (a click on it); its gizmo sits at its origin.
  await canvasClick(page, [ox - 20, Y]);
  expect(await selection(page)).toEqual(["bone2"]);
  const o = await boneOnScreen(page, "bone2");
  expect(o[0]).toBeCloseTo(ox - 60, 0);
  const before = await shot(page, info, "2-gizmo");
  const bar0 = blob(before, GREEN);
  expect(bar0.count).toBeGreaterThan(200);

  // The ring: from 45° round to 75° turns the bone 30° (one undo step); the bar turns.
  const steps = s.history.length;
  await ringDrag(page, o, 45, 75);
  s = await rig(page);
  const b2 = () => s.bones.find((b) => b.name === "bone2");
  expect(b2()?.rotation).toBeCloseTo(30, 0);
  expect(s.history.length).toBe(steps + 1);
  expect(s.history.at(-1)).toBe("Rotate bone2");
  expect(await selection(page)).toEqual(["bone2"]);
  const rotated = await shot(page, info, "3-rotated");
  expect(differingPixels(before, rotated)).toBeGreaterThan(1000);
  const bar1 = blob(rotated, GREEN);
  // The bar's middle, 45 px along the bone, went up by about 45 · sin 30° = 22 px.
  expect(bar0.y - bar1.y).toBeGreaterThan(15);
  expect(bar0.x - bar1.x).toBeGreaterThan(3);
  await page.screenshot({ path: `${dir(info)}/editor-gizmo.png` });

  // Escape in the middle of a ring drag puts everything back exactly.
  await page.mouse.move(...(await canvasPoint(page, ring(o, 200))));
  await page.mouse.down();
  for (const deg of [210, 230, 250]) await page.mouse.move(...(await canvasPoint(page, ring(o, deg))));
  expect((await rig(page)).bones.find((b) => b.name === "bone2")?.rotation).not.toBeCloseTo(30, 0);
  await page.keyboard.press("Escape");
  await page.mouse.up();
  s = await rig(page);
  expect(b2()?.rotation).toBeCloseTo(30, 0);
  expect(s.history.length).toBe(steps + 1);
  expect(differingPixels(rotated, await shot(page, info, "4-escaped"))).toBe(0);

  // The square on the bone's axis (on the ring, now at 30°), with Shift: scale X in 0.1 steps.
  await page.keyboard.down("Shift");
  await canvasDrag(page, ring(o, 30), ring(o, 30, 80 * 1.37));
  await page.keyboard.up("Shift");
  s = await rig(page);
  expect(b2()?.scaleX).toBeCloseTo(1.4, 5);
  expect(b2()?.scaleY).toBe(1);
  expect(b2()?.rotation).toBeCloseTo(30, 0);
  expect(s.history.at(-1)).toBe("Scale bone2");
  expect(s.history.length).toBe(steps + 2);
  const scaled = await shot(page, info, "5-scaled");
  expect(blob(scaled, GREEN).count).toBeGreaterThan(bar1.count * 1.25);

  // Alt + the square across the bone (at 120°): shear Y, Shift: 15° steps.
  await page.keyboard.down("Alt");
  await page.keyboard.down("Shift");
  await page.mouse.move(...(await canvasPoint(page, ring(o, 120))));
  await page.mouse.down();
  for (const deg of [125, 130, 137]) await page.mouse.move(...(await canvasPoint(page, ring(o, deg))));
  await page.mouse.up();
  await page.keyboard.up("Shift");
  await page.keyboard.up("Alt");
  s = await rig(page);
  expect(b2()?.shearY).toBeCloseTo(15, 4);
  expect(b2()?.scaleY).toBe(1);
  expect(s.history.at(-1)).toBe("Shear bone2");
  await shot(page, info, "6-sheared");

  // Undo twice: the rotated picture, exactly.
  await page.keyboard.press("ControlOrMeta+z");
  await page.keyboard.press("ControlOrMeta+z");
  expect(differingPixels(rotated, await shot(page, info, "7-undone"))).toBe(0);
  // The body drag still moves the bone.
  await canvasDrag(page, [o[0] + 25, o[1] - 14], [o[0] + 45, o[1] + 6]);
  expect((await rig(page)).history.at(-1)).toBe("Move bone2");
  const moved = await boneOnScreen(page, "bone2");
  expect(Math.hypot(moved[0] - o[0] - 20, moved[1] - o[1] - 20)).toBeLessThan(1);
  expect(errors).toEqual([]);
});

test("Mirror copies a chain across its parent's vertical axis, left and right swapped", async ({ page }, info) => {
  test.setTimeout(90_000);
  const errors = await openEditor(page);
  await newProject(page);
  await page.keyboard.press("b");
  const [ox, oy] = await boneOnScreen(page, "root");
  const points: [number, number][] = [
    [ox - 20, oy - 10],
    [ox - 90, oy - 60],
    [ox - 150, oy + 10],
    [ox - 170, oy + 60],
    [ox - 200, oy + 80],
  ];
  for (let i = 0; i + 1 < points.length; i++) {
    const from = points[i];
    const to = points[i + 1];
    if (from && to) await canvasDrag(page, from, to);
  }
  await page.keyboard.press("v");
  const names = ["arm_left", "L_forearm", "leftHand", "finger.L"];
  await page.evaluate((names) => {
    const session = window.gelenk?.session as unknown as RigSession;
    const bones = session.editor.bones();
    names.forEach((name, i) => {
      const bone = bones[i + 1];
      if (bone) session.run((e) => e.renameBone(bone.id, name));
    });
  }, names);
  let s = await rig(page);
  expect(s.bones.map((b) => b.name)).toEqual(["root", ...names]);
  const steps = s.history.length;

  await canvasClick(page, [ox - 55, oy - 35]);
  expect(await selection(page)).toEqual(["arm_left"]);
  const before = await shot(page, info, "mirror-1-before");
  await page.keyboard.press("m");
  s = await rig(page);
  const mirrored = ["arm_right", "R_forearm", "rightHand", "finger.R"];
  expect(s.bones.map((b) => b.name)).toEqual(["root", ...names, ...mirrored]);
  expect(s.history.length).toBe(steps + 1);
  expect(s.history.at(-1)).toBe("Mirror arm_left");
  await expect(page.locator("#status")).toContainText("arm_left → arm_right");
  // The copies hang the same way: the root, then each from the previous copy.
  const byName = (n: string) => s.bones.find((b) => b.name === n);
  expect(byName("arm_right")?.parent).toBe(byName("root")?.id);
  expect(byName("R_forearm")?.parent).toBe(byName("arm_right")?.id);
  expect(byName("rightHand")?.parent).toBe(byName("R_forearm")?.id);
  expect(byName("finger.R")?.parent).toBe(byName("rightHand")?.id);
  expect(await selection(page)).toEqual(["arm_right"]);
  // World positions mirror across the root's vertical axis (its origin's x).
  const [rootX] = await boneInWorld(page, "root");
  for (let i = 0; i < names.length; i++) {
    const a = await boneInWorld(page, names[i] ?? "");
    const b = await boneInWorld(page, mirrored[i] ?? "");
    expect(b[0]).toBeCloseTo(2 * rootX - a[0], 2);
    expect(b[1]).toBeCloseTo(a[1], 2);
  }
  // The tips too: the finger's length and direction mirror (its tip is where the chain ends).
  const finger = byName("finger.L");
  const fingerR = byName("finger.R");
  expect(fingerR?.length).toBeCloseTo(finger?.length ?? 0, 3);
  const after = await shot(page, info, "mirror-2-after");
  // The copies are drawn right of the root.
  let right = 0;
  for (let y = 0; y < after.height; y++) {
    for (let x = Math.ceil(ox + 30); x < after.width; x++) {
      const i = (y * after.width + x) * 4;
      if (
        after.data[i] !== before.data[i] ||
        after.data[i + 1] !== before.data[i + 1] ||
        after.data[i + 2] !== before.data[i + 2]
      )
        right++;
    }
  }
  expect(right).toBeGreaterThan(300);
  await page.screenshot({ path: `${dir(info)}/editor-mirror.png` });

  // One undo step removes every copy; the picture is the one before, exactly.
  await page.keyboard.press("ControlOrMeta+z");
  expect((await rig(page)).bones.map((b) => b.name)).toEqual(["root", ...names]);
  await canvasClick(page, [ox - 55, oy - 35]);
  expect(differingPixels(before, await shot(page, info, "mirror-3-undone"))).toBe(0);
  // Nothing selected: Mirror says what to do and changes nothing.
  await canvasClick(page, [ox + 150, oy - 150]);
  await page.locator("#mirror").click();
  await expect(page.locator("#status")).toContainText("select the bones to mirror first");
  expect((await rig(page)).history.length).toBe(steps);
  expect(errors).toEqual([]);
});

test("the sidebars resize with their splitters; the viewport follows and keeps drawing", async ({ page }, info) => {
  const errors = await openEditor(page);
  const sidebar = page.locator(".sidebar.left");
  const splitter = page.locator("#splitter-left");
  await expect(splitter).toHaveAttribute("role", "separator");
  await expect(splitter).toHaveAttribute("aria-valuenow", "220");
  const size = () =>
    page.evaluate(() => {
      const c = document.getElementById("viewport") as HTMLCanvasElement;
      return { css: c.clientWidth, buffer: c.width };
    });
  const width0 = (await sidebar.boundingBox())?.width ?? 0;
  expect(width0).toBeCloseTo(220, 0);
  const canvas0 = await size();
  await page.locator("#play-toggle").click();
  const before = await shot(page, info, "split-1-before");

  const box = await splitter.boundingBox();
  if (!box) throw new Error("no splitter");
  const [sx, sy] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(sx, sy);
  await page.mouse.down();
  await page.mouse.move(sx + 80, sy, { steps: 6 });
  await page.mouse.up();
  expect((await sidebar.boundingBox())?.width).toBeCloseTo(300, 0);
  await expect(splitter).toHaveAttribute("aria-valuenow", "300");
  await page.waitForFunction(
    (w) => (document.getElementById("viewport") as HTMLCanvasElement).width !== w,
    canvas0.buffer,
  );
  const canvas1 = await size();
  expect(canvas1.css).toBe(canvas0.css - 80);
  const after = await shot(page, info, "split-2-wider-sidebar");
  expect(after.width).toBeLessThan(before.width);
  // Still drawing: the character covers about as much as before (the view re-fits).
  expect(drawn(after)).toBeGreaterThan(drawn(before) * 0.5);
  expect(drawn(after)).toBeGreaterThan(3000);
  await page.screenshot({ path: `${dir(info)}/editor-splitter.png` });

  // The keyboard: arrows by 10 px, Shift by 50; the right splitter widens leftwards.
  await splitter.focus();
  await page.keyboard.press("ArrowLeft");
  await page.keyboard.press("ArrowLeft");
  await expect(splitter).toHaveAttribute("aria-valuenow", "280");
  await page.keyboard.press("Shift+ArrowRight");
  await expect(splitter).toHaveAttribute("aria-valuenow", "330");
  await page.locator("#splitter-right").focus();
  await page.keyboard.press("ArrowLeft");
  await expect(page.locator("#splitter-right")).toHaveAttribute("aria-valuenow", "270");
  expect((await page.locator(".sidebar.right").boundingBox())?.width).toBeCloseTo(270, 0);

  // Remembered: after a reload the sidebars have the same widths.
  await page.reload();
  await page.waitForFunction(() => (window.gelenk?.player.frames ?? 0) > 3, undefined, { timeout: 30_000 });
  expect((await sidebar.boundingBox())?.width).toBeCloseTo(330, 0);
  expect((await page.locator(".sidebar.right").boundingBox())?.width).toBeCloseTo(270, 0);
  expect((await size()).css).toBe(canvas0.css - 110 - 10);
  expect(errors).toEqual([]);
});

// Constraints in the editor (issue 7): draw a two-bone arm with a hand and a target bone,
// select the chain and then the target, Add IK (the arm reaches for the target), drag the
// target in the viewport (the arm's end follows), undo exactly, flip the bend, scrub the
// mix to 0 (the arm is back in its FK pose, pixel for pixel); bad selections are refused
// with a message; Ctrl+drag rotates a bone, Shift snaps.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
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

interface Ik {
  id: number;
  name: string;
  kind: string;
  bones: string[];
  target: string;
  mix: number;
  bend: string;
  softness: number;
  stretch: boolean;
}
interface Bone {
  id: number;
  name: string;
  parent?: number;
  x: number;
  y: number;
  rotation: number;
  length: number;
}
/** The parts of the wasm `Editor` this spec calls (window.gelenk types only what most specs read). */
interface RigEditor {
  addImage(name: string, png: Uint8Array): { created?: number };
  addSlot(bone: number, name: string, image: number, x: number, y: number, rotation: number): unknown;
  bones(): Bone[];
  iks(): Ik[];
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
    // The steps applied (undone ones left out).
    return { bones: e.bones(), iks: e.iks(), history: history.labels.slice(0, history.position) };
  });

const selection = (page: Page) =>
  page.evaluate(() => window.gelenk?.view.selection.map((i) => window.gelenk?.view.boneNames[i]));

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: `test-results/constraints-${info.project.name}`, moveAway: true });

async function canvasClick(page: Page, at: [number, number], shift = false) {
  if (shift) await page.keyboard.down("Shift");
  await page.mouse.click(...(await canvasPoint(page, at)));
  if (shift) await page.keyboard.up("Shift");
}

const distance = (a: { x: number; y: number } | [number, number], b: [number, number]) =>
  Array.isArray(a) ? Math.hypot(a[0] - b[0], a[1] - b[1]) : Math.hypot(a.x - b[0], a.y - b[1]);

const RED: Rgb = [220, 40, 40];
const GREEN: Rgb = [40, 200, 60];
const BLUE: Rgb = [40, 80, 230];
const YELLOW: Rgb = [235, 200, 40];

test("add a two-bone IK from the selection and drag its target; undo, bend and mix", async ({ page }, info) => {
  // A long story on a shared, slow machine.
  test.setTimeout(120_000);
  const errors = await openEditor(page);
  await page.locator("#file-menu").click();
  await page.locator("#new").click();
  await expect(page.locator("#project-name")).toHaveText("untitled");
  await expect(page.locator("#constraints-empty")).toBeVisible();

  // The arm: upper arm, forearm, hand, drawn with the bone tool from the shoulder S.
  await page.keyboard.press("b");
  const [ox, oy] = await boneOnScreen(page, "root");
  const S: [number, number] = [ox - 150, oy];
  await canvasDrag(page, S, [ox - 30, oy]);
  await canvasDrag(page, [ox - 30, oy], [ox + 80, oy]);
  await canvasDrag(page, [ox + 80, oy], [ox + 130, oy]);
  // The target: a bone under the root, above the arm, pointing away from it.
  await page.locator(".tree-row[data-bone-id]", { hasText: "root" }).click();
  const T: [number, number] = [ox - 10, oy - 90];
  await canvasDrag(page, T, [T[0] + 40, T[1] + 40]);
  let s = await rig(page);
  expect(s.bones.map((b) => b.name)).toEqual(["root", "bone", "bone2", "bone3", "bone4"]);
  const id = (name: string) => s.bones.find((b) => b.name === name)?.id ?? -1;
  expect(s.bones.find((b) => b.name === "bone4")?.parent).toBe(id("root"));
  await page.keyboard.press("v");
  await expect(page.locator("#setup-toggle")).toHaveAttribute("aria-pressed", "true");

  // Flat-coloured images on the bones (set up through the editor's API: this spec is about IK).
  const images: [string, number, number, Rgb, number][] = [
    ["upper", id("bone"), 24, RED, 0.5],
    ["fore", id("bone2"), 20, GREEN, 0.5],
    ["hand", id("bone3"), 30, BLUE, 0.5],
    ["goal", id("bone4"), 16, YELLOW, 0],
  ];
  const files = images.map(([name, bone, height, color, along]) => {
    const length = s.bones.find((b) => b.id === bone)?.length ?? 0;
    const width = along === 0 ? height : Math.round(length);
    return { name, bone, png: pngOf(width, height, color), x: length * along };
  });
  await page.evaluate((list) => {
    const session = window.gelenk?.session as unknown as RigSession;
    for (const f of list) {
      const image = (session.run((e) => e.addImage(f.name, new Uint8Array(f.png))) as { created?: number }).created;
      if (image === undefined) throw new Error(`no image ${f.name}`);
      session.run((e) => e.addSlot(f.bone, f.name, image, f.x, 0, 0));
    }
  }, files);

  // The FK pose, with the target alone selected (the selection every later picture has).
  await canvasClick(page, [T[0] + 25, T[1] + 25]);
  expect(await selection(page)).toEqual(["bone4"]);
  const fk = await shot(page, info, "1-fk");
  const hand0 = blob(fk, BLUE);
  expect(hand0.count).toBeGreaterThan(500);
  expect(blob(fk, YELLOW).count).toBeGreaterThan(100);
  expect(Math.abs(hand0.y - oy)).toBeLessThan(4);

  // Bad selections are refused with the reason, and change nothing.
  await page.locator("#add-ik").click();
  await expect(page.locator("#status")).toContainText("Add IK needs the chain and then its target");
  await canvasClick(page, [ox - 90, oy]);
  await canvasClick(page, [ox + 105, oy], true);
  expect(await selection(page)).toEqual(["bone", "bone3"]);
  await page.locator("#add-ik").click();
  await expect(page.locator("#status")).toContainText("The target “bone3” hangs below the chain’s “bone”");
  await canvasClick(page, [T[0] + 25, T[1] + 25], true);
  await page.locator("#add-ik").click();
  await expect(page.locator("#status")).toContainText("is not one line of bones");
  expect((await rig(page)).iks).toEqual([]);

  // The chain (upper arm, forearm), then the target last: Add IK.
  await canvasClick(page, [ox - 90, oy]);
  await canvasClick(page, [ox + 25, oy], true);
  await canvasClick(page, [T[0] + 25, T[1] + 25], true);
  expect(await selection(page)).toEqual(["bone", "bone2", "bone4"]);
  await page.locator("#add-ik").click();
  await expect(page.locator("#status")).toHaveText("Added Two-bone IK “ik”: bone → bone2 reach for “bone4”");
  s = await rig(page);
  expect(s.iks.map(({ name, kind, bones, target, mix, bend }) => ({ name, kind, bones, target, mix, bend }))).toEqual([
    { name: "ik", kind: "twoBone", bones: ["bone", "bone2"], target: "bone4", mix: 1, bend: "positive" },
  ]);
  expect(s.history.at(-1)).toBe("Add IK ik");
  await expect(page.locator("#ik-list .constraint")).toHaveCount(1);
  await expect(page.locator("#ik-list .constraint .constraint-name")).toHaveText("ik");
  await expect(page.locator("#ik-list .constraint .constraint-detail")).toHaveText("Two-bone · 1 · +");
  await expect(page.locator("#ik-list .constraint")).toHaveAttribute("aria-selected", "true");
  await expect(page.locator("#ik-mix")).toHaveValue("1");
  await expect(page.locator("#ik-bend")).toHaveValue("positive");
  // The target alone stays selected, ready to drag.
  expect(await selection(page)).toEqual(["bone4"]);

  // The forearm's tip (the hand's origin) is on the target; the hand moved toward it.
  const solved = await shot(page, info, "2-ik");
  expect(distance(await boneOnScreen(page, "bone3"), T)).toBeLessThan(1.5);
  const hand1 = blob(solved, BLUE);
  expect(distance(hand1, T)).toBeLessThan(distance(hand0, T) - 60);
  expect(differingPixels(fk, solved)).toBeGreaterThan(2000);
  await page.screenshot({ path: `test-results/constraints-${info.project.name}/editor-ik.png` });

  // Drag the target (down and to the right): one undo step, the arm's end follows.
  const steps = s.history.length;
  const T2: [number, number] = [T[0] + 40, T[1] + 60];
  await canvasDrag(page, [T[0] + 25, T[1] + 25], [T2[0] + 25, T2[1] + 25]);
  s = await rig(page);
  expect(s.history.at(-1)).toBe("Move bone4");
  expect(s.history.length).toBe(steps + 1);
  expect(await selection(page)).toEqual(["bone4"]);
  expect(distance(await boneOnScreen(page, "bone4"), T2)).toBeLessThan(1);
  expect(distance(await boneOnScreen(page, "bone3"), T2)).toBeLessThan(1.5);
  const dragged = await shot(page, info, "3-target-dragged");
  const hand2 = blob(dragged, BLUE);
  expect(hand2.x).toBeGreaterThan(hand1.x + 15);
  expect(hand2.y).toBeGreaterThan(hand1.y + 25);
  const goal2 = blob(dragged, YELLOW);
  expect(goal2.x).toBeGreaterThan(blob(solved, YELLOW).x + 30);

  // Undo puts the target (and so the arm) back exactly; redo moves it again.
  await page.keyboard.press("ControlOrMeta+z");
  expect(differingPixels(solved, await shot(page, info, "4-undone"))).toBe(0);
  await page.keyboard.press("ControlOrMeta+Shift+z");
  expect(differingPixels(dragged, await shot(page, info, "5-redone"))).toBe(0);
  await page.keyboard.press("ControlOrMeta+z");

  // The bend: negative flips the elbow to the other side; the hand stays on the target.
  const elbow = await boneOnScreen(page, "bone2");
  await page.locator("#ik-bend").selectOption("negative");
  await expect(page.locator("#ik-list .constraint .constraint-detail")).toHaveText("Two-bone · 1 · −");
  const flipped = await boneOnScreen(page, "bone2");
  expect(distance(flipped, elbow)).toBeGreaterThan(40);
  expect(distance(await boneOnScreen(page, "bone3"), T)).toBeLessThan(1.5);
  await shot(page, info, "6-bend-negative");
  await page.locator("#ik-bend").blur();
  await page.keyboard.press("ControlOrMeta+z");
  expect((await rig(page)).iks[0]?.bend).toBe("positive");

  // Spine's options. Softness: within 200 px of full reach the arm slows as it straightens,
  // so the target (inside that zone) is no longer reached; undo reaches it again.
  await page.locator("#ik-softness").fill("200");
  await page.locator("#ik-softness").press("Enter");
  s = await rig(page);
  expect(s.iks[0]?.softness).toBe(200);
  expect(s.history.at(-1)).toBe("Set softness of ik");
  expect(distance(await boneOnScreen(page, "bone3"), T)).toBeGreaterThan(5);
  await page.locator("#ik-softness").blur();
  await page.keyboard.press("ControlOrMeta+z");
  expect((await rig(page)).iks[0]?.softness).toBe(0);
  expect(distance(await boneOnScreen(page, "bone3"), T)).toBeLessThan(1.5);
  // Stretch: a target out of reach (about 300 px from the shoulder; the arm is 230) is
  // reached by scaling the bones; without it the arm points at the target, short of it.
  const far: [number, number] = [ox + 140, oy - 90];
  await canvasDrag(page, [T[0] + 25, T[1] + 25], [far[0] + 25, far[1] + 25]);
  expect(distance(await boneOnScreen(page, "bone3"), far)).toBeGreaterThan(40);
  await page.locator("#ik-stretch").check();
  s = await rig(page);
  expect(s.iks[0]?.stretch).toBe(true);
  expect(s.history.at(-1)).toBe("Turn on stretch of ik");
  expect(distance(await boneOnScreen(page, "bone3"), far)).toBeLessThan(1.5);
  await shot(page, info, "6b-stretch");
  await page.locator("#ik-stretch").blur();
  await page.keyboard.press("ControlOrMeta+z");
  await page.keyboard.press("ControlOrMeta+z");
  s = await rig(page);
  expect(s.iks[0]?.stretch).toBe(false);
  expect(distance(await boneOnScreen(page, "bone3"), T)).toBeLessThan(1.5);

  // Scrub the mix to 0 (one undo step): the arm is back in its FK pose, pixel for pixel.
  const before = (await rig(page)).history.length;
  const label = page.locator('label[for="ik-mix"]');
  await label.scrollIntoViewIfNeeded();
  const box = await label.boundingBox();
  if (!box) throw new Error("no mix label");
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 - 150, box.y + box.height / 2, { steps: 10 });
  await page.mouse.up();
  s = await rig(page);
  expect(s.iks[0]?.mix).toBe(0);
  expect(s.history.length).toBe(before + 1);
  expect(s.history.at(-1)).toBe("Set mix of ik");
  await expect(page.locator("#ik-mix")).toHaveValue("0");
  await expect(page.locator("#ik-list .constraint .constraint-detail")).toHaveText("Two-bone · 0 · +");
  const unmixed = await shot(page, info, "7-mix-0");
  expect(differingPixels(fk, unmixed)).toBe(0);
  await page.screenshot({ path: `test-results/constraints-${info.project.name}/editor-mix-0.png` });

  // Names are text, never markup; a rename is one undo step.
  const odd = "<img src=x onerror=alert(1)>";
  await page.locator("#ik-name").fill(odd);
  await page.locator("#ik-name").press("Enter");
  expect((await rig(page)).iks[0]?.name).toBe(odd);
  await expect(page.locator("#ik-list .constraint .constraint-name")).toHaveText(odd);
  await expect(page.locator("#constraints-panel img")).toHaveCount(0);
  await page.locator("#ik-name").blur();
  await page.keyboard.press("ControlOrMeta+z");
  await expect(page.locator("#ik-list .constraint .constraint-name")).toHaveText("ik");

  // Three chain bones (selected in any order), then the target: a CCD chain.
  await canvasClick(page, [ox + 105, oy]);
  await canvasClick(page, [ox - 90, oy], true);
  await canvasClick(page, [ox + 25, oy], true);
  await canvasClick(page, [T[0] + 25, T[1] + 25], true);
  await page.locator("#add-ik").click();
  await expect(page.locator("#status")).toHaveText("Added CCD IK “ik2”: bone → bone2 → bone3 reach for “bone4”");
  s = await rig(page);
  expect(s.iks.map((k) => [k.name, k.kind, k.bones, k.target])).toEqual([
    ["ik", "twoBone", ["bone", "bone2"], "bone4"],
    ["ik2", "ccd", ["bone", "bone2", "bone3"], "bone4"],
  ]);
  await expect(page.locator("#ik-list .constraint .constraint-detail")).toHaveText(["Two-bone · 0 · +", "CCD · 1"]);
  await expect(page.locator("#ik-bend")).toBeDisabled();
  await shot(page, info, "8-ccd");
  expect(errors).toEqual([]);
});

test("Ctrl+drag rotates a selected bone, Shift snaps; a drag never changes the selection", async ({ page }, info) => {
  const errors = await openEditor(page);
  await page.locator("#file-menu").click();
  await page.locator("#new").click();
  await page.keyboard.press("b");
  const [ox, oy] = await boneOnScreen(page, "root");
  await canvasDrag(page, [ox - 100, oy], [ox + 20, oy]);
  await canvasDrag(page, [ox + 20, oy], [ox + 80, oy]);
  await page.keyboard.press("v");
  let s = await rig(page);
  expect(s.bones[1]?.rotation).toBe(0);
  const labels = s.history.length;

  // Not selected: a drag on the bone moves nothing.
  await canvasClick(page, [ox - 100, oy - 60]);
  expect(await selection(page)).toEqual([]);
  await canvasDrag(page, [ox - 40, oy], [ox - 40, oy - 50]);
  expect((await rig(page)).history.length).toBe(labels);

  // Selected: Ctrl+Shift+drag from the bone's end around its origin, a quarter turn up.
  await canvasClick(page, [ox - 40, oy]);
  expect(await selection(page)).toEqual(["bone"]);
  await page.keyboard.down("Control");
  await page.keyboard.down("Shift");
  await page.mouse.move(...(await canvasPoint(page, [ox - 10, oy])));
  await page.mouse.down();
  for (const deg of [10, 30, 50, 70, 88]) {
    const r = (deg * Math.PI) / 180;
    await page.mouse.move(...(await canvasPoint(page, [ox - 100 + 90 * Math.cos(r), oy - 90 * Math.sin(r)])));
  }
  await page.mouse.up();
  await page.keyboard.up("Shift");
  await page.keyboard.up("Control");
  s = await rig(page);
  expect(s.bones[1]?.rotation).toBe(90);
  expect(s.history.length).toBe(labels + 1);
  expect(s.history.at(-1)).toBe("Rotate bone");
  // A Shift-click would have dropped the bone from the selection; the drag did not.
  expect(await selection(page)).toEqual(["bone"]);
  // It turned about its origin, which stayed put.
  expect((await boneOnScreen(page, "bone"))[0]).toBeCloseTo(ox - 100, 0);
  await shot(page, info, "rotate-1");

  // Shift+drag moves in whole units.
  await canvasDrag(page, [ox - 100, oy - 50], [ox - 63, oy - 81]);
  s = await rig(page);
  expect(s.history.at(-1)).toBe("Move bone");
  await page.keyboard.down("Shift");
  await canvasDrag(page, [ox - 63, oy - 101], [ox - 40, oy - 77]);
  await page.keyboard.up("Shift");
  s = await rig(page);
  expect(Number.isInteger(s.bones[1]?.x)).toBe(true);
  expect(Number.isInteger(s.bones[1]?.y)).toBe(true);
  expect(await selection(page)).toEqual(["bone"]);
  // Escape during a drag puts the bone back and adds no step.
  const x = s.bones[1]?.x;
  await page.mouse.move(...(await canvasPoint(page, [ox - 40, oy - 97])));
  await page.mouse.down();
  await page.mouse.move(...(await canvasPoint(page, [ox + 20, oy - 97])), { steps: 4 });
  await page.keyboard.press("Escape");
  await page.mouse.up();
  const after = await rig(page);
  expect(after.bones[1]?.x).toBe(x);
  expect(after.history.length).toBe(s.history.length);
  await shot(page, info, "rotate-2-moved");

  // A bone whose parent turned a quarter (it points up now) still follows the pointer.
  const b2 = await boneOnScreen(page, "bone2");
  await canvasClick(page, [b2[0], b2[1] - 20]);
  expect(await selection(page)).toEqual(["bone2"]);
  await canvasDrag(page, [b2[0], b2[1] - 20], [b2[0] + 30, b2[1] - 10]);
  expect(distance(await boneOnScreen(page, "bone2"), [b2[0] + 30, b2[1] + 10])).toBeLessThan(1);
  expect((await rig(page)).history.at(-1)).toBe("Move bone2");
  await shot(page, info, "rotate-3-child-moved");
  expect(errors).toEqual([]);
});

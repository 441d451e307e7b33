// Transform constraints in the editor: on the demo's setup pose, select the head and then
// the reach target, Add transform (the head snaps onto the target: its world position and
// rotation read from the character's world transforms), a rotate mix of 0.5 turns it
// halfway, local and relative each move it where Spine's formulas put it, a rename; each
// is one undo step and undoing them all leaves no constraint and the first picture; redo,
// a typed mix (clamped to 0–1), an offset, then Delete. The wasm API refuses unknown fields
// and bad mixes with a message.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { differingPixels, openEditor, viewportShot } from "./support";

interface Transform {
  id: number;
  name: string;
  bones: string[];
  target: string;
  rotation: number;
  x: number;
  y: number;
  scaleX: number;
  scaleY: number;
  shearY: number;
  mixRotate: number;
  mixX: number;
  mixY: number;
  mixScaleX: number;
  mixScaleY: number;
  mixShearY: number;
  local: boolean;
  relative: boolean;
}
/** The parts of the wasm `Editor` this spec calls (window.gelenk types only what most specs read). */
interface TransformEditor {
  transforms(): Transform[];
  setTransform(id: number, props: Record<string, unknown>): unknown;
  history(): { labels: string[]; position: number };
}
interface TransformSession {
  readonly editor: TransformEditor;
  run(call: (e: TransformEditor) => unknown): unknown;
}

/** The transform constraints and the applied steps' labels. */
const doc = (page: Page) =>
  page.evaluate(() => {
    const e = (window.gelenk?.session as unknown as TransformSession | undefined)?.editor;
    if (!e) throw new Error("no editor");
    const history = e.history();
    return { transforms: e.transforms(), history: history.labels.slice(0, history.position) };
  });

/** A bone's world origin and the direction of its x axis (degrees) in the pose the viewport shows. */
const world = (page: Page, bone: string) =>
  page.evaluate((bone) => {
    const player = window.gelenk?.player;
    if (!player) throw new Error("no player");
    const index = player.project.boneNames().indexOf(bone);
    if (index < 0) throw new Error(`no bone ${bone}`);
    const c = player.character;
    const all = new Float32Array(player.core.memory.buffer, c.worldTransformsPtr(), c.worldTransformsLen());
    const [a, , cc, , x, y] = all.slice(index * 6, index * 6 + 6);
    return { x, y, rotation: (Math.atan2(cc, a) * 180) / Math.PI };
  }, bone);

async function expectWorld(page: Page, bone: string, expected: { x: number; y: number; rotation: number }) {
  const w = await world(page, bone);
  expect(w.x, `${bone} x`).toBeCloseTo(expected.x, 2);
  expect(w.y, `${bone} y`).toBeCloseTo(expected.y, 2);
  expect(w.rotation, `${bone} rotation`).toBeCloseTo(expected.rotation, 2);
}

const selection = (page: Page) =>
  page.evaluate(() => window.gelenk?.view.selection.map((i) => window.gelenk?.view.boneNames[i]));

const treeRow = (page: Page, name: string) =>
  page.locator(".tree-row[data-bone-id]").filter({ has: page.getByText(name, { exact: true }) });

const shot = (page: Page, info: TestInfo, name: string) =>
  viewportShot(page, info, name, { dir: `test-results/transform-${info.project.name}`, moveAway: true });

// The setup pose: the hip at (0, 200) turns the torso up (90°); the head sits 130 along it.
const HEAD = { x: 0, y: 330, rotation: 90 };
// The reach target hangs from the root at (58, 183), unturned.
const TARGET = { x: 58, y: 183, rotation: 0 };

test("add a transform constraint from the selection; mixes, local, relative, rename, undo, delete", async ({
  page,
}, info) => {
  test.setTimeout(120_000);
  const errors = await openEditor(page);
  await page.locator("#setup-toggle").click();
  await expect(page.locator("#setup-toggle")).toHaveAttribute("aria-pressed", "true");
  await expect(page.locator("#transform-empty")).toBeVisible();
  await expect(page.locator("#transform-list .constraint")).toHaveCount(0);
  await expectWorld(page, "head", HEAD);
  await expectWorld(page, "reach_target_right", TARGET);
  const braid0 = await world(page, "braid_1");
  const before = await shot(page, info, "1-setup");
  const steps0 = (await doc(page)).history.length;

  // One bone is not enough: the status bar says what to do.
  await treeRow(page, "head").click();
  await page.locator("#add-transform").click();
  await expect(page.locator("#status")).toContainText("Add transform needs the bones to constrain and then the target");
  expect((await doc(page)).transforms).toEqual([]);

  // The head, then the target last (Shift-click): Add transform.
  await treeRow(page, "reach_target_right").click({ modifiers: ["Shift"] });
  expect(await selection(page)).toEqual(["head", "reach_target_right"]);
  await page.locator("#add-transform").click();
  await expect(page.locator("#status")).toHaveText("Added transform “transform”: “head” follow “reach_target_right”");
  let s = await doc(page);
  expect(s.transforms).toHaveLength(1);
  const { id, ...props } = s.transforms[0] as Transform;
  expect(props).toEqual({
    name: "transform",
    bones: ["head"],
    target: "reach_target_right",
    rotation: 0,
    x: 0,
    y: 0,
    scaleX: 0,
    scaleY: 0,
    shearY: 0,
    mixRotate: 1,
    mixX: 1,
    mixY: 1,
    mixScaleX: 1,
    mixScaleY: 1,
    mixShearY: 1,
    local: false,
    relative: false,
  });
  expect(s.history.at(-1)).toBe("Add transform transform");
  expect(s.history.length).toBe(steps0 + 1);
  await expect(page.locator("#transform-list .constraint")).toHaveCount(1);
  await expect(page.locator("#transform-list .constraint .constraint-name")).toHaveText("transform");
  await expect(page.locator("#transform-list .constraint .constraint-detail")).toHaveText("World · 1");
  await expect(page.locator("#transform-list .constraint")).toHaveAttribute("aria-selected", "true");
  await expect(page.locator("#transform-bones")).toHaveText("head follow reach_target_right");
  await expect(page.locator("#transform-mixRotate-value")).toHaveValue("1");
  await expect(page.locator("#transform-local")).not.toBeChecked();
  // The target alone stays selected, ready to drag.
  expect(await selection(page)).toEqual(["reach_target_right"]);

  // World, absolute, every mix 1: the head is on the target, turned as it is; the braid
  // below the head came along; the target did not move.
  await expectWorld(page, "head", TARGET);
  await expectWorld(page, "reach_target_right", TARGET);
  const braid1 = await world(page, "braid_1");
  expect(Math.hypot(braid1.x - braid0.x, braid1.y - braid0.y)).toBeGreaterThan(100);
  const snapped = await shot(page, info, "2-added");
  expect(differingPixels(before, snapped)).toBeGreaterThan(2000);

  // The rotate mix at 0.5 (the slider, one undo step): halfway from 90° to 0°.
  await page.locator("#transform-mixRotate").fill("0.5");
  s = await doc(page);
  expect(s.transforms[0]?.mixRotate).toBe(0.5);
  expect(s.history.at(-1)).toBe("Set rotate mix of transform");
  expect(s.history.length).toBe(steps0 + 2);
  await expect(page.locator("#transform-mixRotate-value")).toHaveValue("0.5");
  await expect(page.locator("#transform-list .constraint .constraint-detail")).toHaveText("World · 0.5");
  await expectWorld(page, "head", { ...TARGET, rotation: 45 });
  const halfway = await shot(page, info, "3-mix-rotate-half");

  // Local: the head takes the target's local (58, 183) in its own parent's (the torso's)
  // space, and its local 0° (the target's) is the torso's 90°.
  await page.locator("#transform-local").check();
  await expect(page.locator("#transform-list .constraint .constraint-detail")).toHaveText("Local · 0.5");
  expect((await doc(page)).history.at(-1)).toBe("Set local of transform");
  await expectWorld(page, "head", { x: -183, y: 258, rotation: 90 });
  await page.locator("#transform-local").uncheck();
  await expectWorld(page, "head", { ...TARGET, rotation: 45 });
  // Relative: the target's world transform is added (its origin; it has no turn).
  await page.locator("#transform-relative").check();
  await expect(page.locator("#transform-list .constraint .constraint-detail")).toHaveText("World · relative · 0.5");
  await expectWorld(page, "head", { x: 58, y: 330 + 183, rotation: 90 });
  await shot(page, info, "4-relative");

  // A rename (text, never markup) is one undo step too.
  await page.locator("#transform-name").fill("follow");
  await page.locator("#transform-name").press("Enter");
  await expect(page.locator("#transform-list .constraint .constraint-name")).toHaveText("follow");
  s = await doc(page);
  expect(s.transforms[0]?.name).toBe("follow");
  expect(s.history.slice(steps0)).toEqual([
    "Add transform transform",
    "Set rotate mix of transform",
    "Set local of transform",
    "Set local of transform",
    "Set relative of transform",
    "Rename to follow",
  ]);
  const final = JSON.stringify(s.transforms);
  await page.locator("#transform-name").blur();

  // Undo each step: the name, relative, local (on, then off again), the mix, the constraint.
  const undo = () => page.keyboard.press("ControlOrMeta+z");
  await undo();
  await expect(page.locator("#transform-list .constraint .constraint-name")).toHaveText("transform");
  await expectWorld(page, "head", { x: 58, y: 513, rotation: 90 });
  await undo();
  await expect(page.locator("#transform-relative")).not.toBeChecked();
  await expectWorld(page, "head", { ...TARGET, rotation: 45 });
  await undo();
  await expect(page.locator("#transform-local")).toBeChecked();
  await expectWorld(page, "head", { x: -183, y: 258, rotation: 90 });
  await undo();
  await expect(page.locator("#transform-local")).not.toBeChecked();
  expect(differingPixels(halfway, await shot(page, info, "5-undone-to-half"))).toBe(0);
  await undo();
  await expect(page.locator("#transform-mixRotate-value")).toHaveValue("1");
  await expectWorld(page, "head", TARGET);
  await undo();
  expect((await doc(page)).transforms).toEqual([]);
  expect((await doc(page)).history.length).toBe(steps0);
  await expect(page.locator("#transform-empty")).toBeVisible();
  await expect(page.locator("#transform-fields")).toBeHidden();
  await expectWorld(page, "head", HEAD);
  expect(differingPixels(before, await shot(page, info, "6-undone-all"))).toBe(0);

  // Redo all six: the same constraint again (picked in the list to edit it).
  for (let i = 0; i < 6; i++) await page.keyboard.press("ControlOrMeta+Shift+z");
  s = await doc(page);
  expect(JSON.stringify(s.transforms)).toBe(final);
  await expectWorld(page, "head", { x: 58, y: 513, rotation: 90 });
  await expect(page.locator("#transform-fields")).toBeHidden();
  await page.locator("#transform-list .constraint", { hasText: "follow" }).click();
  await expect(page.locator("#transform-fields")).toBeVisible();
  await expect(page.locator("#transform-relative")).toBeChecked();

  // The wasm API names what it refuses and changes nothing.
  const refused = async (fields: Record<string, unknown>, message: string) => {
    await page.evaluate(
      ([tid, f]) => {
        const session = window.gelenk?.session as unknown as TransformSession;
        session.run((e) => e.setTransform(tid as number, f as Record<string, unknown>));
      },
      [id, fields] as const,
    );
    await expect(page.locator("#status")).toContainText(message);
    expect(JSON.stringify((await doc(page)).transforms)).toBe(final);
  };
  await refused({ mixRotat: 0.5 }, "transform constraints have no property 'mixRotat'");
  await refused({ mixRotate: 2 }, "mixRotate must be between 0 and 1, got 2");
  await refused({ local: "yes" }, "transform constraint local must be true or false");
  // A typed mix is one step; beyond 1 it is clamped to 1.
  const typed = page.locator("#transform-mixX-value");
  await typed.fill("0.25");
  await typed.press("Enter");
  s = await doc(page);
  expect(s.transforms[0]?.mixX).toBe(0.25);
  expect(s.history.at(-1)).toBe("Set x mix of follow");
  await typed.fill("1.7");
  await typed.press("Enter");
  expect((await doc(page)).transforms[0]?.mixX).toBe(1);
  await typed.blur();
  // An offset: 90° more than the target's turn, half of it mixed in (relative: added).
  await page.locator("#transform-rotation").fill("90");
  await page.locator("#transform-rotation").press("Enter");
  s = await doc(page);
  expect(s.transforms[0]?.rotation).toBe(90);
  expect(s.history.at(-1)).toBe("Set rotate offset of follow");
  await expectWorld(page, "head", { x: 58, y: 513, rotation: 135 });
  await page.locator("#transform-rotation").blur();

  // Delete: one step, the head back where it was.
  await page.locator("#transform-delete").click();
  await expect(page.locator("#status")).toHaveText("Deleted transform “follow”");
  s = await doc(page);
  expect(s.transforms).toEqual([]);
  expect(s.history.at(-1)).toBe("Delete transform");
  await expect(page.locator("#transform-list .constraint")).toHaveCount(0);
  await expectWorld(page, "head", HEAD);
  await undo();
  expect((await doc(page)).transforms.map((t) => [t.id, t.name])).toEqual([[id, "follow"]]);
  await page.screenshot({ path: `test-results/transform-${info.project.name}/editor.png` });
  // The whole panel with the constraint selected, on a page tall enough to show it.
  await page.setViewportSize({ width: 960, height: 1400 });
  await page.locator("#transform-list .constraint", { hasText: "follow" }).click();
  await expect(page.locator("#transform-fields")).toBeVisible();
  await page
    .locator("#constraints-panel")
    .screenshot({ path: `test-results/transform-${info.project.name}/panel.png` });
  expect(errors).toEqual([]);
});

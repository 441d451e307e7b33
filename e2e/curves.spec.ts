// The curve editor (issue 8): a key's span shows its curve with two Bézier handles;
// dragging a handle reshapes the curve (the document's key gets the Bézier, the pose at the
// span's middle follows it exactly), Escape puts a drag back, a typed handle coordinate is
// one step, dragging a key down changes its value; each step undoes exactly. A key whose y
// has a curve of its own (curveY, as Spine imports key them) shows and keeps it.
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import { PNG } from "pngjs";
import { nextFrames, openEditor, undoStep } from "./support";

type Point = [number, number];
interface CurvesEditor {
  animation(name: string): string | undefined;
  setAnimation(json: string): unknown;
  toJson(): string;
  bones(): { name: string; rotation: number }[];
}
interface CurvesSession {
  readonly editor: CurvesEditor;
  run(call: (e: CurvesEditor) => unknown): unknown;
}

const BONE = "upper_arm_left";
/** A second of the arm turning 60° further, linearly, at 30 fps. */
const ANIMATION = {
  name: "curvy",
  duration: 1,
  bones: {
    [BONE]: {
      rotate: [
        { time: 0, value: 0 },
        { time: 1, value: 60 },
      ],
    },
  },
};

const documentJson = (page: Page) =>
  page.evaluate(() => (window.gelenk?.session as unknown as CurvesSession).editor.toJson());

const firstKey = (page: Page) =>
  page.evaluate((bone) => {
    const json = (window.gelenk?.session as unknown as CurvesSession).editor.animation("curvy");
    type Keyed = { bones: Record<string, { rotate?: unknown[] }> };
    const keys = json && (JSON.parse(json) as Keyed).bones[bone]?.rotate;
    return keys as ({ time: number; value: number; curve?: unknown } | undefined)[] | undefined;
  }, BONE);

const points = (page: Page) =>
  page.evaluate(() => window.gelenk?.curves?.points() ?? { keys: [] as Point[], handles: [] as Point[] });

/** The rotation the inspector shows (the posed local value in animate mode). */
const rotation = async (page: Page) => Number(await page.locator("#inspector-rotation").inputValue());

async function seekFrame(page: Page, frame: number): Promise<void> {
  await page.locator("#timeline-frame").fill(String(frame));
  await page.locator("#timeline-frame").press("Enter");
  await page.locator("#timeline-frame").blur();
  await nextFrames(page);
}

async function drag(page: Page, from: Point, to: Point, finish: "up" | "escape" = "up"): Promise<void> {
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  for (let i = 1; i <= 6; i++) {
    await page.mouse.move(from[0] + ((to[0] - from[0]) * i) / 6, from[1] + ((to[1] - from[1]) * i) / 6);
  }
  if (finish === "escape") await page.keyboard.press("Escape");
  await page.mouse.up();
  await nextFrames(page);
}

/** y of a CSS Bézier at x (bisection on the monotone x(s)). */
function bezierAt([x1, y1, x2, y2]: number[], x: number): number {
  const at = (a: number, b: number, s: number) => 3 * (1 - s) ** 2 * s * a + 3 * (1 - s) * s * s * b + s ** 3;
  let lo = 0;
  let hi = 1;
  for (let i = 0; i < 60; i++) {
    const mid = (lo + hi) / 2;
    if (at(x1 ?? 0, x2 ?? 0, mid) < x) lo = mid;
    else hi = mid;
  }
  return at(y1 ?? 0, y2 ?? 0, (lo + hi) / 2);
}

async function graphShot(page: Page, info: TestInfo, name: string): Promise<PNG> {
  await page.mouse.move(2, 2);
  const bytes = await page.locator("#curves-canvas").screenshot({
    path: `test-results/curves-${info.project.name}/${name}.png`,
  });
  return PNG.sync.read(bytes);
}

/** Pixels of the rotate curve's blue (#6cb6ff) in a graph shot. */
function bluePixels(shot: PNG): number {
  let n = 0;
  for (let i = 0; i < shot.data.length; i += 4) {
    const [r, g, b] = [shot.data[i] ?? 0, shot.data[i + 1] ?? 0, shot.data[i + 2] ?? 0];
    if (b > 200 && r < 150 && g > 140 && g < 210) n++;
  }
  return n;
}

test("handles reshape a span's curve and the pose follows; key drags, typed handles, Escape and undo", async ({
  page,
}, info) => {
  const errors = await openEditor(page);
  await page.evaluate((json) => {
    (window.gelenk?.session as unknown as CurvesSession).run((e) => e.setAnimation(json));
  }, JSON.stringify(ANIMATION));
  await page.locator("#animate-toggle").click();
  await page.locator("#animation-list [role=option]", { hasText: "curvy" }).click();
  const setup = await page.evaluate(
    (bone) =>
      (window.gelenk?.session as unknown as CurvesSession).editor.bones().find((b) => b.name === bone)?.rotation,
    BONE,
  );
  if (setup === undefined) throw new Error(`no bone ${BONE}`);

  // The bone and its first key selected in the dopesheet: the graph shows its span with two handles.
  await page.locator(`.dopesheet-row[data-bone="${BONE}"][data-property="all"] .row-label`).click();
  await page.locator(`.key[data-bone="${BONE}"][data-property="all"][data-frame="0"]`).click();
  await page.locator("#curves-toggle").click();
  await expect(page.locator("#curves-toggle")).toHaveAttribute("aria-expanded", "true");
  await expect.poll(async () => (await points(page)).handles.length).toBe(2);
  const linear = await graphShot(page, info, "1-linear");
  expect(bluePixels(linear)).toBeGreaterThan(50);
  await seekFrame(page, 15);
  expect(await rotation(page)).toBeCloseTo(setup + 30, 2);
  const before = await documentJson(page);

  // Dragging the first handle along the bottom to the span's middle makes a slow start.
  const { keys, handles } = await points(page);
  const [k0, k1] = keys as [Point, Point];
  const target: Point = [(k0[0] + k1[0]) / 2, k0[1]];
  await drag(page, handles[0] as Point, target, "escape");
  expect(await documentJson(page)).toBe(before);
  await drag(page, handles[0] as Point, target);
  const curve = (await firstKey(page))?.[0]?.curve as number[];
  expect(curve).toHaveLength(4);
  expect(curve[0]).toBeCloseTo(0.5, 1);
  expect(curve[1]).toBeCloseTo(0, 1);
  expect(curve.slice(2)).toEqual([0.6667, 0.6667]);
  const eased = setup + 60 * bezierAt(curve, 0.5);
  expect(await rotation(page)).toBeCloseTo(eased, 1);
  expect(await rotation(page)).toBeLessThan(setup + 29);
  const bent = await graphShot(page, info, "2-bent");
  expect(bent.data.equals(linear.data)).toBe(false);

  // A typed handle coordinate is one more step.
  await page.locator("#curve-y2").fill("1.2");
  await page.locator("#curve-y2").press("Enter");
  await nextFrames(page);
  expect(((await firstKey(page))?.[0]?.curve as number[])[3]).toBeCloseTo(1.2, 5);
  expect(await rotation(page)).toBeCloseTo(setup + 60 * bezierAt([curve[0] ?? 0, curve[1] ?? 0, 0.6667, 1.2], 0.5), 1);

  // Dragging the last key down to the middle of the graph lowers its value.
  const last = (await points(page)).keys[1] as Point;
  const first = (await points(page)).keys[0] as Point;
  await drag(page, last, [last[0], (last[1] + first[1]) / 2]);
  const lowered = (await firstKey(page))?.[1]?.value ?? Number.NaN;
  expect(lowered).toBeGreaterThan(15);
  expect(lowered).toBeLessThan(45);
  await page.locator("#curves-fit").click();
  await graphShot(page, info, "3-key-lowered-fit");
  await page.screenshot({ path: `test-results/curves-${info.project.name}/editor.png` });

  // Undo walks back the key drag, the typed handle and the handle drag: exactly.
  for (let i = 0; i < 3; i++) await undoStep(page);
  expect(await documentJson(page)).toBe(before);
  expect(await rotation(page)).toBeCloseTo(setup + 30, 2);
  expect(errors).toEqual([]);
});

test("a key whose y has its own curve shows it, and a handle drag on x keeps it", async ({ page }) => {
  const errors = await openEditor(page);
  // x eases linearly to 10, y holds (stepped) and jumps at the next key: as a Spine import keys them.
  const apart = {
    name: "curvy",
    duration: 1,
    bones: {
      [BONE]: {
        translate: [
          { time: 0, x: 0, y: 0, curveY: "stepped" },
          { time: 1, x: 10, y: 10 },
        ],
      },
    },
  };
  await page.evaluate((json) => {
    (window.gelenk?.session as unknown as CurvesSession).run((e) => e.setAnimation(json));
  }, JSON.stringify(apart));
  await page.locator("#animate-toggle").click();
  await page.locator("#animation-list [role=option]", { hasText: "curvy" }).click();
  await page.locator(`.dopesheet-row[data-bone="${BONE}"][data-property="all"] .row-label`).click();
  await page.locator(`.key[data-bone="${BONE}"][data-property="all"][data-frame="0"]`).click();
  await page.locator("#curves-toggle").click();
  // Two curves (x, y); only x's linear span has handles, y's stepped one has none.
  await expect.poll(async () => (await points(page)).keys.length).toBe(4);
  expect((await points(page)).handles).toHaveLength(2);
  const before = await documentJson(page);
  const translateKey = () =>
    page.evaluate((bone) => {
      const json = (window.gelenk?.session as unknown as CurvesSession).editor.animation("curvy");
      type Keyed = { bones: Record<string, { translate?: { curve?: unknown; curveY?: unknown }[] }> };
      return json ? (JSON.parse(json) as Keyed).bones[bone]?.translate?.[0] : undefined;
    }, BONE);
  const { keys, handles } = await points(page);
  const [k0, k1] = keys as [Point, Point];
  await drag(page, handles[0] as Point, [(k0[0] + k1[0]) / 2, k0[1]]);
  const key = await translateKey();
  expect(key?.curve).toHaveLength(4);
  expect(key?.curveY).toBe("stepped");
  await undoStep(page);
  expect(await documentJson(page)).toBe(before);
  expect(errors).toEqual([]);
});

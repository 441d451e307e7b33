// Animate mode and the timeline (issue 8, keys): setup-mode edits stay setup edits; in
// animate mode a new animation (its name shown as text), the inspector keys the upper
// arm's rotation at frames 0 and 30, frame 15 reads the linear midpoint from the runtime's
// pose, a stepped curve holds the first key (inspector and pixels change), a key's diamond
// dragged moves it by whole frames (Escape cancels a drag), copy and Paste mirrored put the
// keys on the right arm with the values negated, Delete, K and auto-key off (the pending
// pose, keyed by K); every step undone, the document JSON and the pixels back exactly.
// Then the gizmo keying the posed bone, box select, scaling keys in time, the play range
// and speed, and events (defined with their first key in one undo step).
import { expect, type Page, type TestInfo, test } from "@playwright/test";
import type { PNG } from "pngjs";
import { boneOnScreen, canvasPoint, differingPixels, nextFrames, openEditor, viewportShot } from "./support";

interface RotateKey {
  time: number;
  value: number;
  curve?: unknown;
}
interface Animation {
  name: string;
  duration?: number;
  fps?: number;
  events?: { time: number; name: string }[];
  bones?: Record<string, Record<string, ({ time: number; curve?: unknown } & Record<string, unknown>)[]>>;
}
interface TimelineEditor {
  animation(name: string): string | undefined;
  toJson(): string;
  bones(): { id: number; name: string; rotation: number }[];
}
interface TimelineSession {
  readonly editor: TimelineEditor;
  selectBone(id: number | undefined, additive?: boolean): void;
}

const animation = (page: Page, name: string) =>
  page.evaluate((name) => {
    const s = window.gelenk?.session as unknown as TimelineSession;
    const json = s.editor.animation(name);
    return json === undefined ? undefined : (JSON.parse(json) as Animation);
  }, name);

const documentJson = (page: Page) =>
  page.evaluate(() => (window.gelenk?.session as unknown as TimelineSession).editor.toJson());

const setupRotation = (page: Page, bone: string) =>
  page.evaluate(
    (bone) =>
      (window.gelenk?.session as unknown as TimelineSession).editor.bones().find((b) => b.name === bone)?.rotation ??
      NaN,
    bone,
  );

const select = (page: Page, bone: string, additive = false) =>
  page.evaluate(
    ([bone, additive]) => {
      const s = window.gelenk?.session as unknown as TimelineSession;
      s.selectBone(s.editor.bones().find((b) => b.name === bone)?.id, additive === "add");
    },
    [bone, additive ? "add" : ""] as const,
  );

const inspectorValue = async (page: Page, field: string) =>
  Number(await page.locator(`#inspector-${field}`).inputValue());

/** Types a value into a field and commits it with Enter, then leaves the field (so keys go to the editor). */
async function typeInto(page: Page, selector: string, value: string) {
  await page.locator(selector).fill(value);
  await page.locator(selector).press("Enter");
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
}

const diamond = (page: Page, bone: string, frame: number, property = "all") =>
  page.locator(`.key[data-bone="${bone}"][data-property="${property}"][data-frame="${frame}"]`);

/** The page x of a frame on the ruler (from two diamonds' frames, or the ruler's ticks). */
async function frameX(page: Page, frame: number): Promise<number> {
  return page.evaluate((frame) => {
    const tick = [...document.querySelectorAll<HTMLElement>("#timeline-ruler .tick")].find(
      (t) => t.textContent === "0",
    );
    const ruler = document.getElementById("timeline-ruler");
    const rows = document.querySelector<HTMLElement>(".row-track");
    if (!tick || !ruler || !rows) throw new Error("no ruler");
    // Ticks are placed at PAD + frame × perFrame; frame 0 and the last major tick give both.
    const majors = [...document.querySelectorAll<HTMLElement>("#timeline-ruler .tick.major")];
    const last = majors.at(-1);
    if (!last) throw new Error("no ticks");
    const x0 = parseFloat(tick.style.left);
    const per = (parseFloat(last.style.left) - x0) / Number(last.textContent);
    return ruler.getBoundingClientRect().left + x0 + frame * per;
  }, frame);
}

async function scrubTo(page: Page, frame: number) {
  const box = await page.locator("#timeline-ruler").boundingBox();
  if (!box) throw new Error("no ruler");
  await page.mouse.click(await frameX(page, frame), box.y + box.height / 2);
  await expect(page.locator("#timeline-frame")).toHaveValue(String(frame));
}

async function undo(page: Page) {
  await page.locator("#undo").click();
  await nextFrames(page);
}

const dir = (info: TestInfo) => `test-results/timeline-${info.project.name}`;
const shot = (page: Page, info: TestInfo, name: string): Promise<PNG> =>
  viewportShot(page, info, name, { dir: dir(info), moveAway: true });
const panelShot = async (page: Page, info: TestInfo, name: string) => {
  await page.screenshot({ path: `${dir(info)}/${name}.png` });
};

test("setup edits stay setup edits; animate mode keys, curves, key drags, mirrored paste, undo", async ({
  page,
}, info) => {
  const errors = await openEditor(page);
  // The curve editor under the timeline (curves.spec.ts) grows with the key selection; hidden
  // here, the viewport keeps one size, so shots compare pixel for pixel.
  await page.addStyleTag({ content: "#curves-panel { display: none !important; }" });
  const arm = "upper_arm_left";
  const r0 = await setupRotation(page, arm);

  // Setup mode: a rotation typed in the inspector changes the setup pose, no animation.
  await page.locator("#setup-toggle").click();
  await select(page, arm);
  const animationsBefore = JSON.stringify((JSON.parse(await documentJson(page)) as { animations: unknown }).animations);
  await typeInto(page, "#inspector-rotation", String(r0 + 5));
  expect(await setupRotation(page, arm)).toBeCloseTo(r0 + 5, 4);
  expect(JSON.stringify((JSON.parse(await documentJson(page)) as { animations: unknown }).animations)).toBe(
    animationsBefore,
  );
  await undo(page);
  expect(await setupRotation(page, arm)).toBeCloseTo(r0, 4);

  // Animate mode: exclusive with the setup pose; the timeline shows.
  await page.locator("#animate-toggle").click();
  await expect(page.locator("#animate-toggle")).toHaveAttribute("aria-pressed", "true");
  await expect(page.locator("#setup-toggle")).toHaveAttribute("aria-pressed", "false");
  await expect(page.locator("#timeline-panel")).toBeVisible();
  const start = await documentJson(page);

  // A new animation, renamed: the name is text, never HTML.
  await page.locator("#animation-new").click();
  const name = "arm <b>swing</b>";
  await typeInto(page, "#animation-name", name);
  await expect(page.locator('#animation-list [aria-selected="true"]')).toHaveText(name);
  await expect(page.locator("#animation-list b")).toHaveCount(0);
  expect(await animation(page, name)).toMatchObject({ name, duration: 1, fps: 30 });

  // Frame 0: +40°; frame 30: −20° (the inspector shows posed values, the keys are offsets).
  await select(page, arm);
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(r0, 1);
  await typeInto(page, "#inspector-rotation", String(r0 + 40));
  await typeInto(page, "#timeline-frame", "30");
  await typeInto(page, "#inspector-rotation", String(r0 - 20));
  const keys = (a: Animation | undefined) => a?.bones?.[arm]?.rotate as RotateKey[] | undefined;
  const keyed = keys(await animation(page, name));
  expect(keyed?.map((k) => [k.time, Number(k.value.toFixed(3))])).toEqual([
    [0, 40],
    [1, -20],
  ]);
  expect(await setupRotation(page, arm)).toBeCloseTo(r0, 4);

  // Frame 15 on the ruler: the linear curve's midpoint, read from the runtime's pose.
  await scrubTo(page, 15);
  const [k0, k1] = keyed ?? [];
  const linear = r0 + (k0?.value ?? 0) + ((k1?.value ?? 0) - (k0?.value ?? 0)) * 0.5;
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(linear, 1);
  const linearShot = await shot(page, info, "frame15-linear");
  await panelShot(page, info, "timeline-linear");

  // Stepped: frame 15 holds frame 0's key; the picture changes. Undo puts both back exactly.
  await diamond(page, arm, 0).click();
  await expect(page.locator("#key-inspector")).toBeVisible();
  const beforeCurve = await documentJson(page);
  await page.locator("#key-curve").selectOption("stepped");
  expect(keys(await animation(page, name))?.[0]?.curve).toBe("stepped");
  await expect.poll(() => inspectorValue(page, "rotation")).toBeCloseTo(r0 + 40, 1);
  const steppedShot = await shot(page, info, "frame15-stepped");
  expect(differingPixels(linearShot, steppedShot)).toBeGreaterThan(50);
  await undo(page);
  expect(await documentJson(page)).toBe(beforeCurve);
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(linear, 1);
  expect(differingPixels(linearShot, await shot(page, info, "frame15-undone"))).toBe(0);

  // Drag frame 30's diamond to frame 20: the key's time changes by whole frames.
  const drag = async (from: number, to: number, cancel: boolean) => {
    const box = await diamond(page, arm, from).boundingBox();
    if (!box) throw new Error("no diamond");
    const y = box.y + box.height / 2;
    await page.mouse.move(box.x + box.width / 2, y);
    await page.mouse.down();
    await page.mouse.move(await frameX(page, (from + to) / 2), y, { steps: 4 });
    await page.mouse.move(await frameX(page, to), y, { steps: 4 });
    if (cancel) await page.keyboard.press("Escape");
    await page.mouse.up();
  };
  const beforeDrag = await documentJson(page);
  await drag(30, 20, true);
  expect(await documentJson(page)).toBe(beforeDrag);
  await drag(30, 20, false);
  const times = (a: Animation | undefined) => keys(a)?.map((k) => Math.round(k.time * 30));
  expect(times(await animation(page, name))).toEqual([0, 20]);
  await expect(diamond(page, arm, 20)).toHaveClass(/selected/);
  await panelShot(page, info, "timeline-dragged");
  await undo(page);
  expect(await documentJson(page)).toBe(beforeDrag);

  // Copy both keys, Paste mirrored at frame 0: the right arm gets them, values negated.
  await scrubTo(page, 0);
  const beforePaste = await documentJson(page);
  const beforePasteShot = await shot(page, info, "frame0-before-paste");
  await diamond(page, arm, 0).click();
  await diamond(page, arm, 30).click({ modifiers: ["Shift"] });
  await page.keyboard.press("ControlOrMeta+c");
  await page.keyboard.press("ControlOrMeta+Shift+v");
  const mirrored = (await animation(page, name))?.bones?.upper_arm_right?.rotate as RotateKey[] | undefined;
  expect(mirrored?.map((k) => [Math.round(k.time * 30), Number(k.value.toFixed(3))])).toEqual([
    [0, -40],
    [30, 20],
  ]);
  expect(differingPixels(beforePasteShot, await shot(page, info, "frame0-pasted-mirrored"))).toBeGreaterThan(50);
  await panelShot(page, info, "timeline-pasted");
  await undo(page);
  expect(await documentJson(page)).toBe(beforePaste);
  expect(differingPixels(beforePasteShot, await shot(page, info, "frame0-paste-undone"))).toBe(0);

  // Delete removes the selected keys (one undo step).
  await diamond(page, arm, 30).click();
  await page.keyboard.press("Delete");
  expect(times(await animation(page, name))).toEqual([0]);
  expect(await setupRotation(page, arm)).toBeCloseTo(r0, 4);
  await undo(page);
  expect(await documentJson(page)).toBe(beforePaste);

  // K keys the selected bone's four timelines at the playhead with what it shows.
  await select(page, "forearm_left");
  await page.keyboard.press("k");
  const forearm = (await animation(page, name))?.bones?.forearm_left;
  expect(Object.keys(forearm ?? {}).sort()).toEqual(["rotate", "scale", "shear", "translate"]);
  expect(forearm?.scale?.[0]).toMatchObject({ time: 0, x: 1, y: 1 });
  await undo(page);
  expect(await documentJson(page)).toBe(beforePaste);

  // Auto-key off: an edit waits as the pending pose (shown, not in the document) until K.
  await page.locator("#auto-key").click();
  await expect(page.locator("#auto-key")).toHaveAttribute("aria-pressed", "false");
  await select(page, arm);
  await typeInto(page, "#inspector-rotation", String(r0 + 70));
  await expect(page.locator("#status")).toContainText("Auto-key is off: press K to key");
  expect(await documentJson(page)).toBe(beforePaste);
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(r0 + 70, 1);
  expect(differingPixels(beforePasteShot, await shot(page, info, "frame0-pending"))).toBeGreaterThan(50);
  await page.keyboard.press("k");
  expect(keys(await animation(page, name))?.[0]?.value).toBeCloseTo(70, 3);
  await undo(page);
  expect(await documentJson(page)).toBe(beforePaste);
  await page.locator("#auto-key").click();

  // Back to the start: every step undone, the document is as animate mode found it.
  for (let i = 0; i < 4; i++) await undo(page);
  expect(await documentJson(page)).toBe(start);

  // Leaving animate mode plays the preview again.
  await page.locator("#animate-toggle").click();
  await expect(page.locator("#timeline-panel")).toBeHidden();
  await expect(page.locator("#play-toggle")).toHaveText("Pause");
  expect(errors).toEqual([]);
});

/** A point on the gizmo's ring (radius 80 CSS px) around `o`, at `deg` degrees (screen, counter-clockwise). */
const ring = (o: [number, number], deg: number): [number, number] => [
  o[0] + 80 * Math.cos((deg * Math.PI) / 180),
  o[1] - 80 * Math.sin((deg * Math.PI) / 180),
];

test("animate mode: the gizmo keys, box select, scale keys, play range and speed, events", async ({ page }, info) => {
  const errors = await openEditor(page);
  await page.addStyleTag({ content: "#curves-panel { display: none !important; }" });
  const arm = "upper_arm_left";
  const r0 = await setupRotation(page, arm);
  await page.locator("#animate-toggle").click();
  await page.locator("#animation-new").click();
  const name = "animation";
  await expect(page.locator('#animation-list [aria-selected="true"]')).toHaveText(name);

  // Duplicate and Delete (one undo step each); the length and frame rate fields.
  await page.locator("#animation-duplicate").click();
  await expect(page.locator('#animation-list [aria-selected="true"]')).toHaveText(`${name} copy`);
  await typeInto(page, "#animation-length", "2");
  await typeInto(page, "#animation-fps", "24");
  expect(await animation(page, `${name} copy`)).toMatchObject({ duration: 2, fps: 24 });
  await expect(page.locator("#timeline-total")).toHaveText("/ 48");
  await page.locator("#animation-delete").click();
  expect(await animation(page, `${name} copy`)).toBeUndefined();
  await expect(page.locator("#animation-list .animation-row")).toHaveCount(4);
  await page.locator('#animation-list .animation-row[data-name="animation"]').click();

  // The gizmo's ring turns the posed bone: a rotate key at the playhead, the setup pose kept.
  await page.locator('input[data-layer="bones"]').check();
  await select(page, arm);
  const o = await boneOnScreen(page, arm);
  await page.mouse.move(...(await canvasPoint(page, ring(o, 45))));
  await page.mouse.down();
  for (let i = 1; i <= 8; i++) await page.mouse.move(...(await canvasPoint(page, ring(o, 45 + (30 * i) / 8))));
  await page.mouse.up();
  const turned = (await animation(page, name))?.bones?.[arm]?.rotate as RotateKey[] | undefined;
  expect(turned).toHaveLength(1);
  expect(Math.abs(turned?.[0]?.value ?? 0)).toBeCloseTo(30, 0);
  expect(await setupRotation(page, arm)).toBeCloseTo(r0, 4);
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(r0 + (turned?.[0]?.value ?? 0), 1);
  await undo(page);
  expect((await animation(page, name))?.bones).toBeUndefined();

  // The gizmo's move handle (at the origin) keys translate, x and y, as offsets from setup.
  const origin = await boneOnScreen(page, arm);
  await page.mouse.move(...(await canvasPoint(page, origin)));
  await page.mouse.down();
  await page.mouse.move(...(await canvasPoint(page, [origin[0] + 20, origin[1] + 10])), { steps: 5 });
  await page.mouse.up();
  const moved = (await animation(page, name))?.bones?.[arm]?.translate?.[0];
  expect(Math.abs(Number(moved?.x ?? 0)) + Math.abs(Number(moved?.y ?? 0))).toBeGreaterThan(5);
  await undo(page);
  expect((await animation(page, name))?.bones).toBeUndefined();

  // Three keys (frames 0, 10, 20), then a box over the arm's row selects them all.
  for (const [frame, value] of [
    [0, 10],
    [10, 20],
    [20, 30],
  ] as const) {
    await typeInto(page, "#timeline-frame", String(frame));
    await typeInto(page, "#inspector-rotation", String(r0 + value));
  }
  const times = async () =>
    ((await animation(page, name))?.bones?.[arm]?.rotate as RotateKey[] | undefined)?.map((k) =>
      Math.round(k.time * 30),
    );
  expect(await times()).toEqual([0, 10, 20]);
  /** A box over the bone's row from before frame 0 to frame 25. */
  const boxSelect = async () => {
    const row = await page.locator(`.dopesheet-row[data-bone="${arm}"][data-property="all"] .row-track`).boundingBox();
    if (!row) throw new Error("no row");
    await page.mouse.move((await frameX(page, 0)) - 9, row.y + 2);
    await page.mouse.down();
    await page.mouse.move(await frameX(page, 25), row.y + row.height - 2, { steps: 5 });
    await page.mouse.up();
  };
  await boxSelect();
  await expect(page.locator("#key-count")).toHaveText("3 keys");
  await page.screenshot({ path: `${dir(info)}/box-selected.png` });

  // The bone's row opens into property rows; one key's value and its curve presets.
  await page.locator(`.dopesheet-row[data-bone="${arm}"] .row-toggle`).click();
  await expect(page.locator(`.dopesheet-row[data-bone="${arm}"][data-property="rotate"]`)).toBeVisible();
  await diamond(page, arm, 10, "rotate").click();
  await expect(page.locator("#key-count")).toHaveText("Key · rotate");
  await typeInto(page, "#key-value", "25");
  const rotate = async () => (await animation(page, name))?.bones?.[arm]?.rotate as RotateKey[] | undefined;
  expect((await rotate())?.[1]?.value).toBe(25);
  await page.locator("#key-curve").selectOption("ease-out");
  expect((await rotate())?.[1]?.curve).toEqual([0, 0, 0.58, 1]);
  await page.locator("#key-curve").selectOption("smoothstep");
  expect((await rotate())?.[1]?.curve).toBe("smoothstep");
  for (let i = 0; i < 3; i++) await undo(page);
  expect((await rotate())?.[1]).toEqual({ time: expect.any(Number), value: 20 });
  await boxSelect();
  await expect(page.locator("#key-count")).toHaveText("3 keys");

  // Scale ×0.5 around the first key: 0, 5, 10; one undo step.
  await typeInto(page, "#key-scale", "0.5");
  expect(await times()).toEqual([0, 5, 10]);
  await undo(page);
  expect(await times()).toEqual([0, 10, 20]);

  // The play range 5–10 at double speed: playback stays within it; Space pauses.
  await typeInto(page, "#range-in", "5");
  await typeInto(page, "#range-out", "10");
  await typeInto(page, "#timeline-speed", "2");
  await page.screenshot({ path: `${dir(info)}/play-range.png` });
  await page.locator("#timeline-play").click();
  await expect(page.locator("#timeline-play")).toHaveText("Pause");
  const seen: number[] = [];
  for (let i = 0; i < 8; i++) {
    await page.waitForTimeout(120);
    seen.push(Number(await page.locator("#timeline-frame").inputValue()));
  }
  await page.keyboard.press("Space");
  await expect(page.locator("#timeline-play")).toHaveText("Play");
  expect(Math.min(...seen)).toBeGreaterThanOrEqual(5);
  expect(Math.max(...seen)).toBeLessThanOrEqual(10);
  expect(new Set(seen).size).toBeGreaterThan(2);

  // Ctrl+V pastes the copied keys at the playhead onto the selected bone.
  await typeInto(page, "#timeline-frame", "0");
  await diamond(page, arm, 0).click();
  await page.keyboard.press("ControlOrMeta+c");
  await select(page, "forearm_left");
  await typeInto(page, "#timeline-frame", "3");
  await page.keyboard.press("ControlOrMeta+v");
  const pasted = (await animation(page, name))?.bones?.forearm_left?.rotate as RotateKey[] | undefined;
  expect(pasted?.map((k) => [Math.round(k.time * 30), k.value])).toEqual([[3, 10]]);
  await undo(page);
  expect((await animation(page, name))?.bones?.forearm_left).toBeUndefined();

  // Auto-key off: the pending pose is dropped when the playhead moves.
  await page.locator("#auto-key").click();
  await select(page, arm);
  await typeInto(page, "#inspector-rotation", String(r0 + 90));
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(r0 + 90, 1);
  await typeInto(page, "#timeline-frame", "10");
  expect(await inspectorValue(page, "rotation")).toBeCloseTo(r0 + 20, 1);
  expect(((await animation(page, name))?.bones?.[arm]?.rotate as unknown as RotateKey[]).map((k) => k.value)).toEqual([
    10, 20, 30,
  ]);
  await page.locator("#auto-key").click();

  // An event at the playhead: a new name is defined with its key in one undo step.
  const events = () =>
    page.evaluate(() =>
      (window.gelenk?.session as unknown as { editor: { eventNames(): string[] } }).editor.eventNames(),
    );
  await typeInto(page, "#timeline-frame", "10");
  await typeInto(page, "#event-name", "clap");
  expect(await events()).toContain("clap");
  // Times are stored as 32-bit floats: frame 10 of 30 comes back as 0.33333334.
  const keyed = (await animation(page, name))?.events;
  expect(keyed?.map((e) => [e.name, Math.round(e.time * 30)])).toEqual([["clap", 10]]);
  await expect(page.locator('.event-marker[data-name="clap"][data-frame="10"]')).toBeVisible();
  await undo(page);
  expect(await events()).not.toContain("clap");
  expect((await animation(page, name))?.events).toBeUndefined();
  await page.locator("#redo").click();
  await page.locator('.event-marker[data-name="clap"]').click();
  await page.keyboard.press("Delete");
  expect((await animation(page, name))?.events).toBeUndefined();
  expect(await events()).toContain("clap");
  expect(errors).toEqual([]);
});

/**
 * The bar's controls (and, while keys are selected, the key row's) as laid out: each
 * visible control's box, the row's box, and whether the row scrolls sideways.
 */
const rowLayout = (page: Page, selector: string) =>
  page.evaluate((selector) => {
    const row = document.querySelector<HTMLElement>(selector);
    if (!row) throw new Error(`no ${selector}`);
    const box = (e: Element) => {
      const r = e.getBoundingClientRect();
      return { left: r.left, right: r.right, top: r.top, bottom: r.bottom };
    };
    const elements = [
      ...row.querySelectorAll<HTMLElement>("button, input, select, label, .frame-total, .key-count"),
    ].filter((e) => e.getClientRects().length > 0);
    const controls = elements.map((e) => ({ id: e.id || e.textContent || e.tagName, ...box(e) }));
    // Each control scrolled into view lies wholly inside the row: nothing is out of reach.
    const unreachable = elements.flatMap((e, i) => {
      e.scrollIntoView({ block: "nearest", inline: "nearest" });
      const [r, b] = [box(e), box(row)];
      return r.left >= b.left - 0.5 && r.right <= b.right + 0.5 ? [] : [controls[i]?.id];
    });
    row.scrollLeft = 0;
    return { row: box(row), controls, unreachable, scrolls: row.scrollWidth > row.clientWidth };
  }, selector);

/**
 * One row: every control's middle within 3 px of the first's (a label is shorter than a
 * button, both centred), none overlapping the next, all inside the row.
 */
function expectOneRow(layout: Awaited<ReturnType<typeof rowLayout>>) {
  const { row, controls } = layout;
  expect(controls.length).toBeGreaterThan(3);
  const middle = (c: { top: number; bottom: number }) => (c.top + c.bottom) / 2;
  const first = controls[0] ? middle(controls[0]) : 0;
  for (const c of controls) {
    expect(Math.abs(middle(c) - first), `${c.id} on the first line`).toBeLessThanOrEqual(3);
    expect(c.top, `${c.id} inside the row`).toBeGreaterThanOrEqual(row.top - 0.5);
    expect(c.bottom, `${c.id} inside the row`).toBeLessThanOrEqual(row.bottom + 0.5);
  }
  const tallest = Math.max(...controls.map((c) => c.bottom - c.top));
  expect(row.bottom - row.top).toBeLessThan(2 * tallest);
  for (let i = 1; i < controls.length; i++) {
    const [a, b] = [controls[i - 1], controls[i]];
    if (a && b) expect(b.left, `${b.id} after ${a.id}`).toBeGreaterThanOrEqual(a.right - 0.5);
  }
  expect(layout.unreachable).toEqual([]);
}

test("the timeline bar stays one row at 960 px wide (keys selected too); at 1280 px it needs no scrolling", async ({
  page,
}, info) => {
  await page.setViewportSize({ width: 960, height: 700 });
  const errors = await openEditor(page);
  await page.locator("#animate-toggle").click();
  await expect(page.locator("#timeline-panel")).toBeVisible();
  expectOneRow(await rowLayout(page, ".timeline-bar"));
  // The transport and the frame come first and are seen without scrolling.
  const bar = await rowLayout(page, ".timeline-bar");
  for (const id of ["frame-prev", "timeline-play", "frame-next", "timeline-frame"]) {
    const c = bar.controls.find((x) => x.id === id);
    expect(c?.right ?? Infinity, id).toBeLessThanOrEqual(bar.row.right);
  }
  await page.screenshot({ path: `${dir(info)}/bar-960.png` });
  // Two keys selected: the key inspector is a row of its own, one line too.
  const hipKeys = page.locator('.key[data-bone="hip"][data-property="all"]');
  await hipKeys.nth(0).click();
  await hipKeys.nth(1).click({ modifiers: ["Shift"] });
  await expect(page.locator("#key-count")).toHaveText(/keys$/);
  expectOneRow(await rowLayout(page, ".timeline-bar"));
  expectOneRow(await rowLayout(page, "#key-inspector"));
  await page.screenshot({ path: `${dir(info)}/bar-960-keys.png` });

  await page.setViewportSize({ width: 1280, height: 700 });
  const wide = await rowLayout(page, ".timeline-bar");
  expectOneRow(wide);
  expect(wide.scrolls).toBe(false);
  expectOneRow(await rowLayout(page, "#key-inspector"));
  await page.screenshot({ path: `${dir(info)}/bar-1280-keys.png` });
  expect(errors).toEqual([]);
});

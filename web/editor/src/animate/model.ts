// Key edits as pure functions over one animation's JSON (docs/format.md): each returns a
// new animation and leaves its input alone, so a gesture can start again from the JSON it
// began with (a drag of keys, a paste) and the document gets one `setAnimation` per step.
// Bone keys are offsets from the setup pose: rotate and shear add degrees, translate adds
// units, scale multiplies.

export type Curve = "linear" | "stepped" | "smoothstep" | [number, number, number, number];
export type BoneProperty = "rotate" | "translate" | "scale" | "shear";
export const BONE_PROPERTIES: readonly BoneProperty[] = ["rotate", "translate", "scale", "shear"];

export interface RotateKey {
  time: number;
  value: number;
  curve?: Curve;
}
export interface XYKey {
  time: number;
  x: number;
  y: number;
  curve?: Curve;
  /** y's own curve (imported from Spine); the editor keeps it until a curve is set for the key. */
  curveY?: Curve;
}
export type BoneKey = RotateKey | XYKey;
export type BoneTimelines = { [P in BoneProperty]?: (P extends "rotate" ? RotateKey : XYKey)[] };

export interface EventKey {
  time: number;
  name: string;
  [field: string]: unknown;
}

export interface AnimationJson {
  name: string;
  duration?: number;
  fps?: number;
  bones?: Record<string, BoneTimelines>;
  events?: EventKey[];
  /** Slots, deform, draw order, IK keys: kept as they are. */
  [field: string]: unknown;
}

/** One key of a bone timeline, by where it is (times are unique per timeline, a frame apart at least). */
export interface KeyRef {
  bone: string;
  property: BoneProperty;
  time: number;
}

/** What a key holds, as offsets from the setup pose: rotate uses `x` only. */
export interface KeyValue {
  x: number;
  y: number;
}

export const DEFAULT_FPS = 30;
/** Two times within this many seconds are the same key (float noise from frame maths). */
const SAME_TIME = 1e-4;

export function fpsOf(animation: AnimationJson): number {
  return animation.fps !== undefined && animation.fps > 0 ? animation.fps : DEFAULT_FPS;
}

/** The animation's length: its `duration`, else its last key's time. */
export function durationOf(animation: AnimationJson): number {
  if (animation.duration !== undefined) return animation.duration;
  let last = 0;
  for (const timelines of Object.values(animation.bones ?? {})) {
    for (const property of BONE_PROPERTIES)
      for (const key of timelines[property] ?? []) last = Math.max(last, key.time);
  }
  for (const key of animation.events ?? []) last = Math.max(last, key.time);
  return last;
}

/** Snaps a time to the frame grid (and never before 0). */
export function snapTime(time: number, fps: number): number {
  return Math.max(0, Math.round(time * fps)) / fps;
}

export function sameTime(a: number, b: number): boolean {
  return Math.abs(a - b) < SAME_TIME;
}

export function sameKey(a: KeyRef, b: KeyRef): boolean {
  return a.bone === b.bone && a.property === b.property && sameTime(a.time, b.time);
}

function clone(animation: AnimationJson): AnimationJson {
  return structuredClone(animation);
}

function keysOf(animation: AnimationJson, bone: string, property: BoneProperty): BoneKey[] | undefined {
  return animation.bones?.[bone]?.[property];
}

/** The key at `ref`, if there is one. */
export function keyAt(animation: AnimationJson, ref: KeyRef): BoneKey | undefined {
  return keysOf(animation, ref.bone, ref.property)?.find((k) => sameTime(k.time, ref.time));
}

export function valueOf(key: BoneKey): KeyValue {
  return "value" in key ? { x: key.value, y: 0 } : { x: key.x, y: key.y };
}

function makeKey(property: BoneProperty, time: number, value: KeyValue, curve: Curve | undefined): BoneKey {
  const key: BoneKey = property === "rotate" ? { time, value: value.x } : { time, x: value.x, y: value.y };
  if (curve !== undefined && curve !== "linear") key.curve = curve;
  return key;
}

/** Drops empty timelines and bones, so deleting every key leaves no trace. */
function tidy(animation: AnimationJson): AnimationJson {
  if (!animation.bones) return animation;
  for (const [bone, timelines] of Object.entries(animation.bones)) {
    for (const property of BONE_PROPERTIES) if (timelines[property]?.length === 0) delete timelines[property];
    if (Object.keys(timelines).length === 0) delete animation.bones[bone];
  }
  return animation;
}

function sortKeys(keys: BoneKey[]): void {
  keys.sort((a, b) => a.time - b.time);
}

/** Sets (or adds) the key at `time`; an existing key keeps its curve. */
export function setKey(
  animation: AnimationJson,
  bone: string,
  property: BoneProperty,
  time: number,
  value: KeyValue,
): AnimationJson {
  const out = clone(animation);
  out.bones ??= {};
  const timelines = (out.bones[bone] ??= {});
  const keys = (timelines[property] ??= []) as BoneKey[];
  const at = keys.findIndex((k) => sameTime(k.time, time));
  if (at >= 0) {
    const old = keys[at] as BoneKey;
    const key = makeKey(property, old.time, value, old.curve);
    if ("curveY" in old && "x" in key) key.curveY = old.curveY;
    keys[at] = key;
  } else {
    keys.push(makeKey(property, time, value, undefined));
    sortKeys(keys);
  }
  return out;
}

export function deleteKeys(animation: AnimationJson, refs: readonly KeyRef[]): AnimationJson {
  const out = clone(animation);
  for (const ref of refs) {
    const timelines = out.bones?.[ref.bone];
    const keys = timelines?.[ref.property] as BoneKey[] | undefined;
    if (!timelines || !keys) continue;
    (timelines as Record<BoneProperty, BoneKey[]>)[ref.property] = keys.filter((k) => !sameTime(k.time, ref.time));
  }
  return tidy(out);
}

/**
 * Moves the keys by `delta` seconds (each then snapped to the frame grid, never before 0).
 * A moved key lands on an unmoved one's frame: the moved one wins, as in Spine. Returns
 * the animation and where the keys are now.
 */
export function moveKeys(
  animation: AnimationJson,
  refs: readonly KeyRef[],
  delta: number,
  fps: number,
): { animation: AnimationJson; moved: KeyRef[] } {
  return retime(animation, refs, (t) => snapTime(t + delta, fps));
}

/** Scales the keys' times about `pivot` by `factor` (snapped to frames). */
export function scaleKeys(
  animation: AnimationJson,
  refs: readonly KeyRef[],
  pivot: number,
  factor: number,
  fps: number,
): { animation: AnimationJson; moved: KeyRef[] } {
  return retime(animation, refs, (t) => snapTime(pivot + (t - pivot) * factor, fps));
}

function retime(
  animation: AnimationJson,
  refs: readonly KeyRef[],
  time: (t: number) => number,
): { animation: AnimationJson; moved: KeyRef[] } {
  const out = clone(animation);
  const moved: KeyRef[] = [];
  const groups = new Map<string, KeyRef[]>();
  for (const ref of refs) {
    const id = `${ref.bone}\u0000${ref.property}`;
    groups.set(id, [...(groups.get(id) ?? []), ref]);
  }
  for (const group of groups.values()) {
    const { bone, property } = group[0] as KeyRef;
    const timelines = out.bones?.[bone];
    const keys = timelines?.[property] as BoneKey[] | undefined;
    if (!timelines || !keys) continue;
    const taken = keys.filter((k) => group.some((r) => sameTime(r.time, k.time)));
    const staying = keys.filter((k) => !taken.includes(k));
    const placed = new Map<number, BoneKey>();
    for (const key of taken) {
      const t = time(key.time);
      placed.set(Math.round(t * 1e6), { ...key, time: t });
      moved.push({ bone, property, time: t });
    }
    const kept = staying.filter((k) => ![...placed.values()].some((p) => sameTime(p.time, k.time)));
    const all = [...kept, ...placed.values()];
    sortKeys(all);
    (timelines as Record<BoneProperty, BoneKey[]>)[property] = all;
  }
  return { animation: tidy(out), moved };
}

export function setCurve(animation: AnimationJson, refs: readonly KeyRef[], curve: Curve): AnimationJson {
  const out = clone(animation);
  for (const ref of refs) {
    const key = keyAt(out, ref);
    if (!key) continue;
    if (curve === "linear") delete key.curve;
    else key.curve = curve;
    // One curve for both values from now on.
    if ("curveY" in key) delete key.curveY;
  }
  return out;
}

/** The curve one value of a key moves by: y's own where the key gives y one (`curveY`). */
export function curveOf(key: BoneKey, component: "x" | "y"): Curve | undefined {
  return component === "y" && "curveY" in key && key.curveY !== undefined ? key.curveY : key.curve;
}

/**
 * Sets the curve of one value of a key: on a key whose y has its own curve, only that
 * value's (both again once they are the same); on any other key, the key's one curve.
 */
export function setComponentCurve(
  animation: AnimationJson,
  ref: KeyRef,
  component: "x" | "y",
  curve: Curve,
): AnimationJson {
  const old = keyAt(animation, ref);
  if (!old || !("curveY" in old) || old.curveY === undefined) return setCurve(animation, [ref], curve);
  const out = clone(animation);
  const key = keyAt(out, ref) as XYKey;
  if (component === "y") key.curveY = curve;
  else if (curve === "linear") delete key.curve;
  else key.curve = curve;
  if (JSON.stringify(key.curveY) === JSON.stringify(key.curve ?? "linear")) delete key.curveY;
  return out;
}

/** Sets one component (`x`, or `y` of a two-value key) of the keys' values. */
export function setKeyComponent(
  animation: AnimationJson,
  refs: readonly KeyRef[],
  component: "x" | "y",
  value: number,
): AnimationJson {
  const out = clone(animation);
  for (const ref of refs) {
    const key = keyAt(out, ref);
    if (!key) continue;
    if ("value" in key) {
      if (component === "x") key.value = value;
    } else key[component] = value;
  }
  return out;
}

/** Copied keys: bone, property, value, curve and time after the first copied key. */
export interface ClipboardKey {
  bone: string;
  property: BoneProperty;
  value: KeyValue;
  curve?: Curve;
  curveY?: Curve;
  /** Seconds after the earliest copied key (pasted that long after the playhead). */
  offset: number;
}

/** The keys as clipboard entries (times relative to the earliest). */
export function copyKeys(animation: AnimationJson, refs: readonly KeyRef[]): ClipboardKey[] {
  const first = Math.min(...refs.map((r) => r.time));
  return refs.flatMap((ref) => {
    const key = keyAt(animation, ref);
    if (!key) return [];
    const entry: ClipboardKey = {
      bone: ref.bone,
      property: ref.property,
      value: valueOf(key),
      offset: ref.time - first,
    };
    if (key.curve !== undefined) entry.curve = structuredClone(key.curve);
    if ("curveY" in key && key.curveY !== undefined) entry.curveY = structuredClone(key.curveY);
    return [entry];
  });
}

/**
 * How a key's value mirrors across the vertical axis: a turn goes the other way (rotate
 * and shear negate, both axes of shear), a move goes the other way in x, scale stays.
 * This is the rule for a left/right pair whose setup poses are each other's mirror
 * images hanging from the same parent (what Mirror makes).
 */
export function mirrorValue(property: BoneProperty, value: KeyValue): KeyValue {
  switch (property) {
    case "rotate":
      return { x: -value.x, y: 0 };
    case "shear":
      return { x: -value.x, y: -value.y };
    case "translate":
      return { x: -value.x, y: value.y };
    case "scale":
      return { ...value };
  }
}

/**
 * Pastes keys at `time` (plus each one's offset). `target` maps a copied bone's name to
 * the bones that get its keys. Returns the animation and the keys written.
 */
export function pasteKeys(
  animation: AnimationJson,
  clipboard: readonly ClipboardKey[],
  time: number,
  fps: number,
  target: (bone: string) => readonly string[],
  mirrored: boolean,
): { animation: AnimationJson; written: KeyRef[] } {
  let out = animation;
  const written: KeyRef[] = [];
  for (const key of clipboard)
    for (const bone of target(key.bone)) {
      const at = snapTime(time + key.offset, fps);
      const value = mirrored ? mirrorValue(key.property, key.value) : key.value;
      out = setKey(out, bone, key.property, at, value);
      const ref = { bone, property: key.property, time: at };
      out = setCurve(out, [ref], key.curve ?? "linear");
      const pasted = keyAt(out, ref);
      if (key.curveY !== undefined && pasted && "x" in pasted) pasted.curveY = key.curveY;
      written.push(ref);
    }
  return { animation: out, written };
}

/** Every key of the animation's bone timelines. */
export function allKeys(animation: AnimationJson): KeyRef[] {
  const out: KeyRef[] = [];
  for (const [bone, timelines] of Object.entries(animation.bones ?? {})) {
    for (const property of BONE_PROPERTIES) {
      for (const key of timelines[property] ?? []) out.push({ bone, property, time: key.time });
    }
  }
  return out;
}

export function renameBoneKeys(animation: AnimationJson, from: string, to: string): AnimationJson {
  const out = clone(animation);
  const timelines = out.bones?.[from];
  if (out.bones && timelines) {
    delete out.bones[from];
    out.bones[to] = timelines;
  }
  return out;
}

/** Adds an event key at `time` (an event already at that time with that name is kept once). */
export function addEventKey(animation: AnimationJson, name: string, time: number): AnimationJson {
  const out = clone(animation);
  const events = (out.events ??= []);
  if (!events.some((e) => e.name === name && sameTime(e.time, time))) events.push({ time, name });
  events.sort((a, b) => a.time - b.time);
  return out;
}

export function deleteEventKey(animation: AnimationJson, name: string, time: number): AnimationJson {
  const out = clone(animation);
  out.events = (out.events ?? []).filter((e) => !(e.name === name && sameTime(e.time, time)));
  if (out.events.length === 0) delete out.events;
  return out;
}

/** The curve presets of the key inspector (CSS Bézier handles for the eases). */
export const CURVE_PRESETS: readonly { id: string; label: string; curve: Curve }[] = [
  { id: "linear", label: "Linear", curve: "linear" },
  { id: "stepped", label: "Stepped", curve: "stepped" },
  { id: "smoothstep", label: "Ease in-out", curve: "smoothstep" },
  { id: "ease-in", label: "Ease in", curve: [0.42, 0, 1, 1] },
  { id: "ease-out", label: "Ease out", curve: [0, 0, 0.58, 1] },
  // The "back" eases overshoot (y outside 0–1); an elastic ease needs more than one cubic.
  { id: "back-in", label: "Back in", curve: [0.36, 0, 0.66, -0.56] },
  { id: "back-out", label: "Back out", curve: [0.34, 1.56, 0.64, 1] },
];

/** The preset a curve is, or "custom" for another Bézier. */
export function presetOf(curve: Curve | undefined): string {
  const c = curve ?? "linear";
  const found = CURVE_PRESETS.find((p) =>
    typeof p.curve === "string" || typeof c === "string"
      ? p.curve === c
      : p.curve.every((v, i) => Math.abs(v - (c[i] ?? Number.NaN)) < 1e-6),
  );
  return found?.id ?? "custom";
}

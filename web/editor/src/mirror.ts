// Mirror (M, or "Mirror" in the tool strip): for each selected bone, a mirrored copy of it
// and of the bones below it, across the vertical line (world up) through its parent's
// origin (the world's x = 0 for a root bone), with left and right swapped in the names
// (`arm_left` → `arm_right`, `leftHand` → `rightHand`, `L_arm` → `R_arm`, `arm.L` →
// `arm.R`; a name with no side gets `_mirror`; a name taken gets a number). The copy hangs
// from the same parent; one undo step for all. Positions come from the setup pose as
// forward kinematics computes it (every bone treated as inheriting normally). Only bones
// are copied: the editor API has no command to copy a slot or its attachment yet.
import type { EditorBone } from "@gelenk/core";
import { freeName } from "./bone-tool.js";
import type { EditSession } from "./session.js";

type Matrix = [number, number, number, number, number, number];

const RAD = Math.PI / 180;

/** A bone's local transform as (a, b, c, d, x, y), as Spine composes it. */
function localMatrix(b: EditorBone): Matrix {
  const rx = (b.rotation + b.shearX) * RAD;
  const ry = (b.rotation + 90 + b.shearY) * RAD;
  return [Math.cos(rx) * b.scaleX, Math.cos(ry) * b.scaleY, Math.sin(rx) * b.scaleX, Math.sin(ry) * b.scaleY, b.x, b.y];
}

function multiply(p: Matrix, l: Matrix): Matrix {
  return [
    p[0] * l[0] + p[1] * l[2],
    p[0] * l[1] + p[1] * l[3],
    p[2] * l[0] + p[3] * l[2],
    p[2] * l[1] + p[3] * l[3],
    p[0] * l[4] + p[1] * l[5] + p[4],
    p[2] * l[4] + p[3] * l[5] + p[5],
  ];
}

/** The setup pose's world transforms by bone id (forward kinematics, normal inheritance). */
export function setupWorld(bones: readonly EditorBone[]): Map<number, Matrix> {
  const byId = new Map(bones.map((b) => [b.id, b]));
  const out = new Map<number, Matrix>();
  const world = (b: EditorBone): Matrix => {
    const known = out.get(b.id);
    if (known) return known;
    const parent = b.parent === undefined ? undefined : byId.get(b.parent);
    const m = parent ? multiply(world(parent), localMatrix(b)) : localMatrix(b);
    out.set(b.id, m);
    return m;
  };
  for (const b of bones) world(b);
  return out;
}

const SIDE_WORD = /(left|right|Left|Right|LEFT|RIGHT)(?![a-z])/g;
const SIDE_LETTER = /(^|[_.\- ])([LRlr])(?=$|[_.\- ])/g;

/** The name with left and right swapped; undefined when it names no side. */
export function swapSide(name: string): string | undefined {
  let found = false;
  const words = name.replace(SIDE_WORD, (word: string, _w: string, at: number) => {
    const before = at > 0 ? (name[at - 1] ?? "") : "";
    // A word of its own: at the start, after a non-letter, or a camelCase part ("handLeft").
    const own = before === "" || !/[a-zA-Z]/.test(before) || /[A-Z]/.test(word[0] ?? "");
    if (!own) return word;
    found = true;
    const other = word.toLowerCase() === "left" ? "right" : "left";
    if (word === word.toUpperCase()) return other.toUpperCase();
    if (word[0] === word[0]?.toUpperCase()) return other[0]?.toUpperCase() + other.slice(1);
    return other;
  });
  if (found) return words;
  const letters = name.replace(SIDE_LETTER, (_m: string, sep: string, side: string) => {
    found = true;
    const swapped = { L: "R", R: "L", l: "r", r: "l" }[side] ?? side;
    return sep + swapped;
  });
  return found ? letters : undefined;
}

/** The mirrored copy's name: sides swapped (or `_mirror` added), not taken by `taken`. */
export function mirrorName(name: string, taken: readonly string[]): string {
  return freeName(swapSide(name) ?? `${name}_mirror`, taken);
}

export interface MirrorResult {
  /** The ids of the copies of the selected bones (the subtrees' tops). */
  created: number[];
  /** Original name → copy name, for every bone copied. */
  names: [string, string][];
}

/**
 * Mirrors the bones with the given ids (and the bones below them; a bone below another
 * selected one is copied once, with it), in one undo step. Undefined when refused.
 */
export function mirrorBones(session: EditSession, ids: readonly number[]): MirrorResult | undefined {
  const bones = session.bones();
  const byId = new Map(bones.map((b) => [b.id, b]));
  const chosen = new Set(ids.filter((id) => byId.has(id)));
  const below = (b: EditorBone): boolean => {
    for (let p = b.parent; p !== undefined; p = byId.get(p)?.parent) if (chosen.has(p)) return true;
    return false;
  };
  const tops = bones.filter((b) => chosen.has(b.id) && !below(b));
  if (tops.length === 0) return undefined;
  const world = setupWorld(bones);
  const children = (id: number) => bones.filter((b) => b.parent === id);
  const taken = bones.map((b) => b.name);
  const result: MirrorResult = { created: [], names: [] };
  session.begin(tops.length === 1 ? `Mirror ${tops[0]?.name}` : `Mirror ${tops.length} bones`);
  const add = (parent: number | undefined, b: EditorBone, x: number, y: number, rotation: number, top: boolean) => {
    const name = mirrorName(b.name, taken);
    taken.push(name);
    const change = session.run((e) => e.addBone(parent, name, x, y, false, rotation, b.length));
    const id = change?.created;
    if (id === undefined) throw new Error(`could not add ${name}`);
    result.names.push([b.name, name]);
    if (top) result.created.push(id);
    // Reflected on both sides: the scales stay, the shears turn the other way.
    const set = (property: "scaleX" | "scaleY" | "shearX" | "shearY", value: number, unset: number) => {
      if (value !== unset && !session.run((e) => e.setBone(id, property, value)))
        throw new Error(`${name}: ${property}`);
    };
    set("scaleX", b.scaleX, 1);
    set("scaleY", b.scaleY, 1);
    set("shearX", b.shearX === 0 ? 0 : -b.shearX, 0);
    set("shearY", b.shearY === 0 ? 0 : -b.shearY, 0);
    if (b.inherit !== "normal" && !session.run((e) => e.setBoneInherit(id, b.inherit))) throw new Error(name);
    // Below the top, each bone is its original seen through the reflection: y and the
    // angles change sign.
    for (const child of children(b.id)) add(id, child, child.x, -child.y, normalize(-child.rotation), false);
  };
  try {
    for (const top of tops) {
      const parent = top.parent === undefined ? undefined : byId.get(top.parent);
      const p = parent ? world.get(parent.id) : undefined;
      const own = world.get(top.id);
      if (!own) continue;
      // Reflect across x = cx in the world: the origin and the bone's direction.
      const cx = p ? p[4] : 0;
      const origin: [number, number] = [2 * cx - own[4], own[5]];
      const direction: [number, number] = [-own[0], own[2]];
      const [x, y] = p ? toLocal(p, origin[0] - p[4], origin[1] - p[5]) : origin;
      const [dx, dy] = p ? toLocal(p, ...direction) : direction;
      // The direction is the x axis's, turned by the shear (and flipped by a negative scale).
      const shearX = top.shearX === 0 ? 0 : -top.shearX;
      const angle = Math.atan2(dy, dx) / RAD - shearX - (top.scaleX < 0 ? 180 : 0);
      add(top.parent, top, round(x), round(y), normalize(angle), true);
    }
  } catch {
    session.cancel();
    return undefined;
  }
  session.commit();
  return result;
}

/** The parent-space vector of world vector (x, y) under the parent's matrix `p`. */
function toLocal(p: Matrix, x: number, y: number): [number, number] {
  const det = p[0] * p[3] - p[1] * p[2];
  if (Math.abs(det) < 1e-12) return [x, y];
  return [(p[3] * x - p[1] * y) / det, (-p[2] * x + p[0] * y) / det];
}

/** Degrees in (−180, 180], rounded off float dust. */
function normalize(degrees: number): number {
  let d = degrees % 360;
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return round(d);
}

function round(value: number): number {
  const r = Number(value.toFixed(4));
  return r === 0 ? 0 : r;
}

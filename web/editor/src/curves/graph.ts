// The curve editor's geometry, without any DOM: which curves a key selection shows, the
// plane cubic each span draws, the handles of a span and the curve a dragged handle makes.
// A key's curve is a CSS-style Bézier [x1, y1, x2, y2] normalized to its span (t0, v0) →
// (t1, v1), so in the graph it is exactly the cubic with control points
// (t0 + x1·Δt, v0 + y1·Δv) and (t0 + x2·Δt, v0 + y2·Δv).
import {
  type AnimationJson,
  type BoneKey,
  type BoneProperty,
  type Curve,
  curveOf,
  type KeyRef,
  sameKey,
  valueOf,
} from "../animate/model.js";

export type Component = "x" | "y";
export type Point = [number, number];

/** One drawn curve: a component of one bone property's timeline. */
export interface Channel {
  bone: string;
  property: BoneProperty;
  component: Component;
  keys: BoneKey[];
}

/** The handles the linear and smoothstep curves have when drawn as Béziers. */
const LINEAR: Bezier = [1 / 3, 1 / 3, 2 / 3, 2 / 3];
const SMOOTHSTEP: Bezier = [1 / 3, 0, 2 / 3, 1];
export type Bezier = [number, number, number, number];

/** The curves of the selected keys' timelines (rotate has one, the others x and y). */
export function channelsOf(animation: AnimationJson, selection: readonly KeyRef[]): Channel[] {
  const seen = new Set<string>();
  const channels: Channel[] = [];
  for (const ref of selection) {
    const id = `${ref.bone}\u0000${ref.property}`;
    const keys = animation.bones?.[ref.bone]?.[ref.property] as BoneKey[] | undefined;
    if (seen.has(id) || !keys?.length) continue;
    seen.add(id);
    const components: Component[] = ref.property === "rotate" ? ["x"] : ["x", "y"];
    for (const component of components) channels.push({ bone: ref.bone, property: ref.property, component, keys });
  }
  return channels;
}

export function componentOf(key: BoneKey, component: Component): number {
  return valueOf(key)[component];
}

/** The span's curve as Bézier handles, or undefined for stepped (no handles). */
export function bezierOf(curve: Curve | undefined): Bezier | undefined {
  if (curve === undefined || curve === "linear") return LINEAR;
  if (curve === "smoothstep") return SMOOTHSTEP;
  if (curve === "stepped") return undefined;
  return curve;
}

/** A span of a channel from key `i` to key `i + 1`, in (time, value). */
export interface Span {
  from: Point;
  to: Point;
  /** The control points; undefined for a stepped span. */
  controls?: [Point, Point];
}

export function spanOf(channel: Channel, i: number): Span | undefined {
  const a = channel.keys[i];
  const b = channel.keys[i + 1];
  if (!a || !b) return undefined;
  const from: Point = [a.time, componentOf(a, channel.component)];
  const to: Point = [b.time, componentOf(b, channel.component)];
  const h = bezierOf(curveOf(a, channel.component));
  if (!h) return { from, to };
  const dt = to[0] - from[0];
  const dv = to[1] - from[1];
  return {
    from,
    to,
    controls: [
      [from[0] + h[0] * dt, from[1] + h[1] * dv],
      [from[0] + h[2] * dt, from[1] + h[3] * dv],
    ],
  };
}

/**
 * The curve of key `i` after its handle `handle` (0: leaving key i, 1: entering key i + 1)
 * is dragged to the graph point `to`: time clamped into the span (a CSS Bézier's x stays
 * in 0–1, so the curve stays a function of time); a flat span keeps the handle's height.
 */
export function draggedCurve(channel: Channel, i: number, handle: 0 | 1, to: Point): Bezier | undefined {
  const span = spanOf(channel, i);
  const key = channel.keys[i];
  const old = key && bezierOf(curveOf(key, channel.component));
  if (!span || !old) return undefined;
  const dt = span.to[0] - span.from[0];
  const dv = span.to[1] - span.from[1];
  const x = dt > 0 ? Math.min(1, Math.max(0, (to[0] - span.from[0]) / dt)) : old[handle * 2];
  const y = Math.abs(dv) > 1e-9 ? (to[1] - span.from[1]) / dv : old[handle * 2 + 1];
  const out: Bezier = [...old];
  out[handle * 2] = x ?? 0;
  out[handle * 2 + 1] = y ?? 0;
  return out.map(round) as Bezier;
}

/** Four decimals: a handle's place is a pointer position, not a measurement. */
function round(v: number): number {
  return Math.round(v * 1e4) / 1e4;
}

/** The value range of the channels (keys and handles), never empty. */
export function valueRange(channels: readonly Channel[]): [number, number] {
  let lo = Number.POSITIVE_INFINITY;
  let hi = Number.NEGATIVE_INFINITY;
  const take = (v: number) => {
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  };
  for (const channel of channels) {
    channel.keys.forEach((key, i) => {
      take(componentOf(key, channel.component));
      for (const c of spanOf(channel, i)?.controls ?? []) take(c[1]);
    });
  }
  if (!Number.isFinite(lo)) return [-1, 1];
  if (hi - lo < 1e-6) return [lo - 1, hi + 1];
  return [lo, hi];
}

export function refOf(channel: Channel, i: number): KeyRef | undefined {
  const key = channel.keys[i];
  return key && { bone: channel.bone, property: channel.property, time: key.time };
}

export function selected(channel: Channel, i: number, selection: readonly KeyRef[]): boolean {
  const ref = refOf(channel, i);
  return ref !== undefined && selection.some((r) => sameKey(r, ref));
}

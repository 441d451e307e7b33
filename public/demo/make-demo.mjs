#!/usr/bin/env node
// Draws the Gelenk demo character ("hero") and writes its project source:
//
//   hero/images/<part>.png   one RGBA8 PNG per body part, drawn upright (setup pose)
//   hero/hero.json           the document: bones, slots, skin, images, the animations
//                            walk, run and wave, and a walk–run blend space
//
// The torso, the arms and the cape are meshes: generated from their images' alpha and
// bound to their bones with auto weights by the core itself (its Node build), so build
// first (`npm run build`).
//
// Everything is drawn procedurally here with a tiny anti-aliased signed-distance
// rasterizer; no external art. The output is deterministic (same bytes every run).
// Paths are relative to this script's folder, so it runs from any working directory.
//
//   node public/demo/make-demo.mjs
//   npm run gelenk -- pack public/demo/hero/hero.json -o public/demo/hero.gelenk

import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import zlib from "node:zlib";

const HERE = path.dirname(fileURLToPath(import.meta.url));
const OUT_DIR = path.join(HERE, "hero");
const IMAGE_DIR = path.join(OUT_DIR, "images");

/** Transparent border around every part image, in pixels. */
const MARGIN = 2;
/** Width of every part's outline, in pixels. */
const OUTLINE = 3;

// ---------------------------------------------------------------------------
// PNG encoding (RGBA8, straight alpha, filter 0 on every row)
// ---------------------------------------------------------------------------

function pngChunk(type, data) {
  const head = Buffer.alloc(8);
  head.writeUInt32BE(data.length, 0);
  head.write(type, 4, "ascii");
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(zlib.crc32(Buffer.concat([head.subarray(4), data])) >>> 0, 0);
  return Buffer.concat([head, data, crc]);
}

function encodePng(width, height, rgba) {
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; // bit depth
  ihdr[9] = 6; // colour type: RGBA
  ihdr[10] = 0; // deflate
  ihdr[11] = 0; // adaptive filtering (we use filter 0 everywhere)
  ihdr[12] = 0; // no interlace
  const stride = width * 4;
  const raw = Buffer.alloc((stride + 1) * height);
  for (let y = 0; y < height; y++) {
    raw[y * (stride + 1)] = 0;
    rgba.copy(raw, y * (stride + 1) + 1, y * stride, (y + 1) * stride);
  }
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    pngChunk("IHDR", ihdr),
    pngChunk("IDAT", zlib.deflateSync(raw, { level: 9 })),
    pngChunk("IEND", Buffer.alloc(0)),
  ]);
}

// ---------------------------------------------------------------------------
// Signed distance functions. Coordinates: origin at the image centre, x right,
// y DOWN (image rows). Negative inside, positive outside, in pixels.
// ---------------------------------------------------------------------------

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const len = (x, y) => Math.sqrt(x * x + y * y);

const circle = (cx, cy, r) => (x, y) => len(x - cx, y - cy) - r;

/** Ellipse: Inigo Quilez's cheap approximation, good enough near the edge. */
const ellipse = (cx, cy, rx, ry) => (x, y) => {
  const px = (x - cx) / rx;
  const py = (y - cy) / ry;
  const k0 = len(px, py);
  const k1 = len(px / rx, py / ry);
  return k1 === 0 ? -Math.min(rx, ry) : (k0 * (k0 - 1)) / k1;
};

/**
 * Rounded rectangle centred at (cx, cy) with half sizes (hw, hh). `r` is one radius
 * or [topLeft, topRight, bottomRight, bottomLeft] (y-down: "top" is the top row).
 */
const roundRect = (cx, cy, hw, hh, r) => {
  const [tl, tr, br, bl] = Array.isArray(r) ? r : [r, r, r, r];
  return (x, y) => {
    const px = x - cx;
    const py = y - cy;
    const rr = px >= 0 ? (py >= 0 ? br : tr) : py >= 0 ? bl : tl;
    const qx = Math.abs(px) - hw + rr;
    const qy = Math.abs(py) - hh + rr;
    return Math.min(Math.max(qx, qy), 0) + len(Math.max(qx, 0), Math.max(qy, 0)) - rr;
  };
};

/** Capsule: all points within r of the segment a–b. */
const capsule = (ax, ay, bx, by, r) => (x, y) => {
  const pax = x - ax;
  const pay = y - ay;
  const bax = bx - ax;
  const bay = by - ay;
  const h = clamp((pax * bax + pay * bay) / (bax * bax + bay * bay), 0, 1);
  return len(pax - bax * h, pay - bay * h) - r;
};

/** Exact distance to a simple polygon (list of [x, y]). */
const polygon = (pts) => (x, y) => {
  let d = Infinity;
  let s = 1;
  for (let i = 0, j = pts.length - 1; i < pts.length; j = i, i++) {
    const [vix, viy] = pts[i];
    const [vjx, vjy] = pts[j];
    const ex = vjx - vix;
    const ey = vjy - viy;
    const wx = x - vix;
    const wy = y - viy;
    const h = clamp((wx * ex + wy * ey) / (ex * ex + ey * ey), 0, 1);
    const bx = wx - ex * h;
    const by = wy - ey * h;
    d = Math.min(d, bx * bx + by * by);
    const c1 = y >= viy;
    const c2 = y < vjy;
    const c3 = ex * wy > ey * wx;
    if ((c1 && c2 && c3) || (!c1 && !c2 && !c3)) s = -s;
  }
  return s * Math.sqrt(d);
};

/** Moves every edge of a convex polygon inwards by r (vertices in either winding). */
function insetConvex(pts, r) {
  const n = pts.length;
  let area = 0;
  for (let i = 0; i < n; i++) {
    const [ax, ay] = pts[i];
    const [bx, by] = pts[(i + 1) % n];
    area += ax * by - bx * ay;
  }
  const sign = area > 0 ? 1 : -1;
  const lines = pts.map(([ax, ay], i) => {
    const [bx, by] = pts[(i + 1) % n];
    const l = len(bx - ax, by - ay);
    // Inward normal for this winding.
    const nx = (-(by - ay) / l) * sign;
    const ny = ((bx - ax) / l) * sign;
    return { px: ax + nx * r, py: ay + ny * r, dx: bx - ax, dy: by - ay };
  });
  return lines.map((cur, i) => {
    const prev = lines[(i + n - 1) % n];
    // Intersect prev (p + t·d) with cur (q + u·e).
    const den = prev.dx * cur.dy - prev.dy * cur.dx;
    const t = ((cur.px - prev.px) * cur.dy - (cur.py - prev.py) * cur.dx) / den;
    return [prev.px + prev.dx * t, prev.py + prev.dy * t];
  });
}

/** A convex polygon with rounded corners that stays inside the given outline. */
const roundPolygon = (pts, r) => {
  const inner = polygon(insetConvex(pts, r));
  return (x, y) => inner(x, y) - r;
};

/** Ring arc: a stroke of half thickness t along a circle of radius R. */
const ring = (cx, cy, R, t) => (x, y) => Math.abs(len(x - cx, y - cy) - R) - t;

/** Half plane y > y0 (inside below the line, image y-down). */
const below = (y0) => (_x, y) => y0 - y;
const above = (y0) => (_x, y) => y - y0;
const leftOf = (x0) => (x) => x - x0;
const rightOf = (x0) => (x) => x0 - x;

const union =
  (...fs) =>
  (x, y) => {
    let d = Infinity;
    for (const f of fs) d = Math.min(d, f(x, y));
    return d;
  };
const intersect =
  (...fs) =>
  (x, y) => {
    let d = -Infinity;
    for (const f of fs) d = Math.max(d, f(x, y));
    return d;
  };
const subtract = (a, b) => (x, y) => Math.max(a(x, y), -b(x, y));
/** Grows (k > 0) or shrinks (k < 0) a shape by k pixels. */
const grow = (f, k) => (x, y) => f(x, y) - k;
const shift = (f, dx, dy) => (x, y) => f(x - dx, y - dy);

// ---------------------------------------------------------------------------
// Canvas: straight-alpha floating point RGBA, "over" compositing.
// ---------------------------------------------------------------------------

function hex(h) {
  const v = parseInt(h.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

class Canvas {
  constructor(width, height) {
    this.width = width;
    this.height = height;
    this.px = new Float64Array(width * height * 4); // r, g, b in 0..255; a in 0..1
  }

  /** Composites `color` over the canvas wherever `sd` is inside, anti-aliased. */
  fill(sd, color, opacity = 1) {
    const [r, g, b] = typeof color === "string" ? hex(color) : color;
    const { width, height, px } = this;
    const ox = width / 2;
    const oy = height / 2;
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        const cov = clamp(0.5 - sd(i + 0.5 - ox, j + 0.5 - oy), 0, 1);
        if (cov <= 0) continue;
        const a = cov * opacity;
        const k = (j * width + i) * 4;
        const da = px[k + 3];
        const oa = a + da * (1 - a);
        const wd = (da * (1 - a)) / oa;
        const ws = a / oa;
        px[k] = r * ws + px[k] * wd;
        px[k + 1] = g * ws + px[k + 1] * wd;
        px[k + 2] = b * ws + px[k + 2] * wd;
        px[k + 3] = oa;
      }
    }
  }

  toRgba8() {
    const out = Buffer.alloc(this.width * this.height * 4);
    for (let k = 0; k < out.length; k += 4) {
      const a = Math.round(clamp(this.px[k + 3], 0, 1) * 255);
      if (a === 0) continue; // fully transparent pixels stay 0,0,0,0
      out[k] = Math.round(clamp(this.px[k], 0, 255));
      out[k + 1] = Math.round(clamp(this.px[k + 1], 0, 255));
      out[k + 2] = Math.round(clamp(this.px[k + 2], 0, 255));
      out[k + 3] = a;
    }
    return out;
  }
}

/**
 * Draws one flat-shaded cartoon shape: a dark outline, the fill, a soft shadow
 * crescent on the lower right and a thin highlight crescent on the upper left
 * (light comes from the upper left for every part).
 */
function shape(canvas, sd, pal, opts = {}) {
  const { shadow = [5, 4], light = [3, 3], outline = OUTLINE } = opts;
  const inner = grow(sd, -outline);
  canvas.fill(sd, pal.line);
  canvas.fill(inner, pal.fill);
  if (pal.dark && shadow) {
    canvas.fill(subtract(inner, shift(inner, -shadow[0], -shadow[1])), pal.dark);
  }
  if (pal.light && light) {
    const lit = grow(inner, -2);
    canvas.fill(subtract(lit, shift(lit, light[0], light[1])), pal.light, 0.85);
  }
  return inner;
}

/** Clips a detail to the inside of a part so it never covers the outline. */
function detail(canvas, inner, sd, color, opacity = 1) {
  canvas.fill(intersect(inner, sd), color, opacity);
}

// ---------------------------------------------------------------------------
// Palette
// ---------------------------------------------------------------------------

const SKIN = { fill: "#f2c29b", line: "#8c5637", dark: "#dfa77f", light: "#fcdcc2" };
const HAIR = { fill: "#4b2e21", line: "#24150e", dark: "#3b2319", light: "#74492f" };
const TUNIC = { fill: "#2f8c9c", line: "#174650", dark: "#257483", light: "#57b5c2" };
const CAPE = { fill: "#b8323a", line: "#5e161c", dark: "#9a2830", light: "#d25760" };
const HEM = "#86212a";
const TROUSERS = { fill: "#3e4a67", line: "#1c2336", dark: "#333d57", light: "#5a6784" };
const SHOE = { fill: "#5c3a27", line: "#2a180e", dark: "#4a2d1d", light: "#82583d" };
const SOLE = "#3a2417";
const BELT = { fill: "#5b3a22", line: "#2a180c" };
const GOLD = { fill: "#e3b341", line: "#7a5512", light: "#f7dc86" };
const EYE_WHITE = "#ffffff";
const PUPIL = "#2a2030";
const MOUTH = "#7a3328";
const CHEEK = "#f08f86";

// ---------------------------------------------------------------------------
// The parts. Each draw function gets a canvas whose origin is the image centre;
// (w, h) is the part's on-screen box (the image adds MARGIN on every side).
// ---------------------------------------------------------------------------

function drawCape(c) {
  // Trapezoid: 110 wide at the top, 170 at the bottom, 210 tall.
  const outline = [
    [-55, -105],
    [55, -105],
    [85, 105],
    [-85, 105],
  ];
  const sd = roundPolygon(outline, 9);
  const inner = shape(c, sd, CAPE, { shadow: [7, 0], light: [3, 3] });
  // Folds: two long soft wedges, darker, fanning out towards the hem.
  for (const s of [-1, 1]) {
    detail(
      c,
      inner,
      polygon([
        [s * 20, -80],
        [s * 46, 95],
        [s * 30, 95],
      ]),
      CAPE.dark,
      0.9,
    );
    detail(
      c,
      inner,
      polygon([
        [s * 44, -60],
        [s * 72, 95],
        [s * 62, 95],
      ]),
      CAPE.dark,
      0.7,
    );
  }
  detail(
    c,
    inner,
    polygon([
      [0, -70],
      [5, 95],
      [-5, 95],
    ]),
    CAPE.dark,
    0.9,
  );
  // Hem band.
  detail(c, inner, below(80), HEM);
  detail(c, inner, intersect(below(78), above(81)), CAPE.line, 0.6);
}

function drawTorso(c) {
  const sd = roundRect(0, 0, 50, 75, [20, 20, 14, 14]);
  const inner = shape(c, sd, TUNIC, { shadow: [7, 5] });
  // V-neck opening showing the neck.
  const neck = polygon([
    [-15, -76],
    [15, -76],
    [0, -52],
  ]);
  detail(c, inner, grow(neck, 3), TUNIC.line);
  detail(c, inner, neck, SKIN.fill);
  detail(c, inner, intersect(neck, subtract(neck, shift(neck, -4, -3))), SKIN.dark);
  // Gold clasps holding the cape.
  for (const s of [-1, 1]) {
    c.fill(circle(s * 27, -60, 7), GOLD.line);
    c.fill(circle(s * 27, -60, 4.5), GOLD.fill);
    c.fill(circle(s * 27 - 1.5, -61.5, 1.6), GOLD.light);
  }
  // Tunic hem below the belt: slightly darker skirt, with a line at the bottom.
  detail(c, inner, below(52), TUNIC.dark);
  detail(c, inner, intersect(below(64), above(67)), TUNIC.line, 0.55);
  // Belt with a buckle.
  const belt = intersect(below(36), above(52));
  detail(c, inner, belt, BELT.line);
  detail(c, inner, intersect(below(38.5), above(49.5)), BELT.fill);
  detail(c, inner, intersect(below(39.5), above(41)), "#7a5235", 0.8);
  const buckle = roundRect(0, 44, 10, 10, 3);
  c.fill(buckle, GOLD.line);
  c.fill(grow(buckle, -2.5), GOLD.fill);
  c.fill(roundRect(0, 44, 4, 4, 1.5), BELT.fill);
  c.fill(intersect(grow(buckle, -2.5), subtract(grow(buckle, -2.5), shift(grow(buckle, -2.5), 2, 2))), GOLD.light);
  // A seam down the middle, above the belt.
  detail(c, inner, intersect(capsule(0, -50, 0, 34, 1), below(-51)), TUNIC.line, 0.35);
}

function drawHead(c) {
  // Face with ears, one outlined shape.
  const face = union(circle(0, 9, 38), circle(-37, 13, 7), circle(37, 13, 7));
  const faceInner = shape(c, face, SKIN, { shadow: [6, 5] });
  // Inner ears.
  for (const s of [-1, 1]) detail(c, faceInner, circle(s * 38, 13, 3), SKIN.dark);
  // Cheeks.
  for (const s of [-1, 1]) c.fill(ellipse(s * 23, 27, 7, 4.5), CHEEK, 0.45);
  // Eyes: whites, pupils looking slightly to the viewer's left, glints.
  for (const s of [-1, 1]) {
    const eye = ellipse(s * 14, 12, 8, 10);
    c.fill(grow(eye, 2), SKIN.line);
    c.fill(eye, EYE_WHITE);
    c.fill(intersect(eye, circle(s * 14 - 1, 14, 5)), PUPIL);
    c.fill(circle(s * 14 - 3, 11, 1.8), EYE_WHITE);
  }
  // Eyebrows.
  for (const s of [-1, 1]) c.fill(capsule(s * 9, -1, s * 20, -2.5, 2.2), HAIR.fill);
  // Nose: a small shaded arc.
  c.fill(intersect(ring(0, 20, 3.5, 1.2), below(20)), SKIN.line, 0.6);
  // Mouth: a smile.
  c.fill(intersect(ring(0, 24, 9, 1.6), below(27)), MOUTH);
  // Hair: a cap over the top of the head, with side locks and a fringe.
  // The side locks end in rounded tips just above the ears.
  const cap = intersect(ellipse(0, -4, 44, 46), roundRect(0, -30, 44, 34, [0, 0, 12, 12]));
  const fringe = union(circle(-16, 8, 14), circle(10, 6, 15), circle(32, 10, 9), circle(-36, 12, 8));
  const hair = subtract(cap, intersect(fringe, below(-12)));
  const hairInner = shape(c, hair, HAIR, { shadow: [5, 4], light: [3, 3] });
  // A shine streak across the hair.
  detail(c, hairInner, intersect(ring(-4, 10, 40, 2.2), rightOf(-30), leftOf(0)), HAIR.light, 0.8);
}

/** A plait hanging from under the hair: lobes alternating side to side, a gold tie, a tuft. */
function drawBraid(c) {
  const lobes = [0, 1, 2, 3, 4, 5].map((k) => ellipse((k % 2 ? 1 : -1) * 2.5, -44 + k * 13, 8.5, 8.5));
  const tuft = intersect(ellipse(0, 43, 7, 8.5), below(36));
  const inner = shape(c, union(...lobes, tuft), HAIR, { shadow: [3, 2], light: [2, 2] });
  // The crossing strands.
  for (let k = 0; k < 6; k++) {
    const y = -44 + k * 13;
    const s = k % 2 ? 1 : -1;
    detail(c, inner, capsule(-s * 6.5, y - 5, s * 5, y + 5, 0.9), HAIR.line, 0.55);
  }
  shape(c, roundRect(0, 34, 7, 3, 1.5), GOLD, { shadow: [1, 1], light: [1, 1], outline: 1 });
}

/** A vertical capsule of width w filling a box of height h, in the given palette. */
function drawLimb(c, w, h, pal, extra) {
  const r = w / 2;
  const half = h / 2 - r;
  const sd = capsule(0, -half, 0, half, r);
  const inner = shape(c, sd, pal, { shadow: [4, 0], light: [2, 2] });
  if (extra) extra(inner, r, half);
}

/**
 * Shoulder to wrist in one image (the elbow at y = 3.5, image y down): the forearm's skin
 * under a tunic sleeve that reaches past the elbow, so the bend shows cloth.
 */
function drawArm(c) {
  shape(c, capsule(0, 3.5, 0, 68.5, 12), SKIN, { shadow: [4, 0], light: [2, 2] });
  const cuff = 16;
  const inner = shape(c, capsule(0, -66.5, 0, cuff, 14), TUNIC, { shadow: [4, 0], light: [2, 2] });
  detail(c, inner, below(cuff + 2), TUNIC.dark);
  detail(c, inner, intersect(below(cuff), above(cuff + 3)), TUNIC.line, 0.6);
}

function drawHand(c, side) {
  // side = -1 for the viewer's left hand (thumb towards the body, at +x).
  const palm = roundRect(side * 2, 1, 12, 16, [10, 10, 11, 11]);
  const thumb = capsule(-side * 9, -7, -side * 10, 4, 4.5);
  const sd = union(palm, thumb);
  const inner = shape(c, sd, SKIN, { shadow: [4, 3], light: [2, 2] });
  // Finger creases.
  for (const dx of [-5, 0, 5]) {
    detail(c, inner, capsule(side * 2 + dx, 10, side * 2 + dx, 17, 0.8), SKIN.line, 0.45);
  }
}

function drawThigh(c) {
  drawLimb(c, 34, 124, TROUSERS, (inner, _r, half) => {
    // A faint crease running down the front.
    detail(c, inner, capsule(-2, -half + 20, -1, half - 12, 0.9), TROUSERS.line, 0.3);
  });
}

function drawShin(c) {
  drawLimb(c, 30, 114, TROUSERS, (inner, _r, half) => {
    // Turned-up cuff at the ankle (the shoe covers the very bottom).
    detail(c, inner, intersect(below(half - 26), above(half - 12)), TROUSERS.dark);
    detail(c, inner, intersect(below(half - 27), above(half - 24.5)), TROUSERS.line, 0.6);
  });
}

function drawFoot(c, side) {
  // side = -1: the viewer's left foot, toes pointing out (towards -x).
  const out = side; // outward direction in x
  // Seen from the front: a flat sole and a domed upper, fuller on the toe side.
  const sole = roundRect(0, 6, 25, 6, 4);
  const upper = ellipse(out * 2, 5, 22, 16);
  const toe = ellipse(out * 11, 3, 13, 9);
  const sd = intersect(union(sole, upper, toe), below(-12), above(12));
  const inner = shape(c, sd, SHOE, { shadow: [4, 3], light: [2, 2] });
  // Sole.
  detail(c, inner, below(6), SOLE);
  detail(c, inner, intersect(below(4.5), above(6.5)), SHOE.line, 0.7);
  // Laces.
  for (const dy of [-6, -2]) detail(c, inner, capsule(-out * 4 - 4, dy, -out * 4 + 4, dy, 1), "#d8c8a8", 0.9);
}

// ---------------------------------------------------------------------------
// The rig: world joints (y up, feet at y = 0) and the parts' on-screen boxes.
// ---------------------------------------------------------------------------

/** name, parent, world joint [x, y], world rotation (degrees, CCW), length. */
const BONES = [
  ["root", null, [0, 0], 0, 0],
  ["hip", "root", [0, 200], 0, 0],
  ["torso", "hip", [0, 200], 90, 130],
  ["head", "torso", [0, 330], 90, 100],
  ["cape", "torso", [0, 328], -90, 100],
  ["cape_tip", "cape", [0, 228], -90, 100],
  ...braidBones(),
];

/**
 * A braid from under the hair on the viewer's left: four links in a gentle S (a chain
 * held straight could not bend towards a target on its own line), and the point it hangs
 * towards, a little within its reach (a CCD chain follows it).
 */
function braidBones() {
  const bones = [];
  let [x, y] = [-36, 356];
  [-96, -87, -84, -93].forEach((rotation, i) => {
    const name = `braid_${i + 1}`;
    bones.push([name, i ? `braid_${i}` : "head", [x, y], rotation, 25]);
    x += 25 * Math.cos((rotation * Math.PI) / 180);
    y += 25 * Math.sin((rotation * Math.PI) / 180);
  });
  bones.push(["braid_target", "torso", [-36, 257.5], 0, 0]);
  return bones;
}
for (const [side, s] of [
  ["left", -1],
  ["right", 1],
]) {
  BONES.push(
    [`upper_arm_${side}`, "torso", [s * 58, 318], -90, 70],
    [`forearm_${side}`, `upper_arm_${side}`, [s * 58, 248], -90, 65],
    [`hand_${side}`, `forearm_${side}`, [s * 58, 183], -90, 30],
    [`thigh_${side}`, "hip", [s * 26, 200], -90, 90],
    [`shin_${side}`, `thigh_${side}`, [s * 26, 110], -90, 84],
    [`foot_${side}`, `shin_${side}`, [s * 26, 26], -90, 20],
    // Where the ankle should be: the legs' IK targets, on the ground.
    [`ankle_target_${side}`, "root", [s * 26, 26], 0, 0],
  );
}

// What the right hand reaches for when a page aims its IK (at the wrist in the setup pose).
BONES.push(["reach_target_right", "root", [58, 183], 0, 0]);

/** Part name → world centre, on-screen box size, and how to draw it. */
const PARTS = {
  cape: { c: [0, 225], w: 170, h: 210, draw: drawCape },
  torso: { c: [0, 265], w: 100, h: 150, draw: drawTorso },
  head: { c: [0, 382], w: 88, h: 100, draw: drawHead },
  braid: { c: [-36, 306], w: 24, h: 104, draw: drawBraid, bone: "braid_1" },
};
for (const [side, s] of [
  ["left", -1],
  ["right", 1],
]) {
  // Capsules run from joint to joint, so a box is the joint span plus the width. The arm
  // is one image from shoulder to wrist (a mesh that bends at the elbow).
  PARTS[`arm_${side}`] = { c: [s * 58, 251.5], w: 28, h: 161, draw: drawArm, bone: `upper_arm_${side}` };
  PARTS[`hand_${side}`] = { c: [s * 58, 166], w: 30, h: 34, draw: (cv) => drawHand(cv, s) };
  PARTS[`thigh_${side}`] = { c: [s * 26, 155], w: 34, h: 124, draw: drawThigh };
  PARTS[`shin_${side}`] = { c: [s * 26, 68], w: 30, h: 114, draw: drawShin };
  PARTS[`foot_${side}`] = { c: [s * 30, 13], w: 50, h: 24, draw: (cv) => drawFoot(cv, s) };
}

/** Draw order, back to front. */
const DRAW_ORDER = [
  "cape",
  "thigh_left",
  "shin_left",
  "foot_left",
  "thigh_right",
  "shin_right",
  "foot_right",
  "torso",
  "arm_left",
  "hand_left",
  "arm_right",
  "hand_right",
  "braid",
  "head",
];

// ---------------------------------------------------------------------------
// Transforms
// ---------------------------------------------------------------------------

const round3 = (v) => {
  const r = Math.round(v * 1000) / 1000;
  return r === 0 ? 0 : r; // no "-0"
};

/** Wraps degrees into (-180, 180]. */
function wrapDeg(d) {
  let r = d % 360;
  if (r > 180) r -= 360;
  if (r <= -180) r += 360;
  return r;
}

/** Rotates (x, y) by `deg` degrees counter-clockwise. Exact for multiples of 90. */
function rotate(x, y, deg) {
  const q = wrapDeg(deg);
  let c;
  let s;
  if (q === 0) [c, s] = [1, 0];
  else if (q === 90) [c, s] = [0, 1];
  else if (q === 180) [c, s] = [-1, 0];
  else if (q === -90) [c, s] = [0, -1];
  else [c, s] = [Math.cos((q * Math.PI) / 180), Math.sin((q * Math.PI) / 180)];
  return [c * x - s * y, s * x + c * y];
}

const boneByName = new Map(BONES.map((b) => [b[0], b]));

function fileBone([name, parent, [wx, wy], wrot, length]) {
  const bone = { name };
  if (parent) bone.parent = parent;
  let x = wx;
  let y = wy;
  let rotation = wrot;
  if (parent) {
    const [, , [px, py], prot] = boneByName.get(parent);
    [x, y] = rotate(wx - px, wy - py, -prot);
    rotation = wrapDeg(wrot - prot);
  }
  // Zero/default fields are left out, as the Rust serializer would.
  if (length) bone.length = round3(length);
  if (round3(x)) bone.x = round3(x);
  if (round3(y)) bone.y = round3(y);
  if (round3(rotation)) bone.rotation = round3(rotation);
  return bone;
}

/** The bone a part hangs from (its own name unless it says otherwise). */
const partBone = (part) => PARTS[part].bone ?? part;

function fileRegion(part) {
  const [, , [jx, jy], wrot] = boneByName.get(partBone(part));
  const [cx, cy] = PARTS[part].c;
  const [x, y] = rotate(cx - jx, cy - jy, -wrot);
  const region = { type: "region", image: part };
  if (round3(x)) region.x = round3(x);
  if (round3(y)) region.y = round3(y);
  const rotation = wrapDeg(-wrot);
  if (round3(rotation)) region.rotation = round3(rotation);
  return region;
}

// ---------------------------------------------------------------------------
// The animations: keys are offsets from the setup pose. A sampled timeline evaluates
// a smooth periodic curve of the cycle's phase u in [0, 1) at `steps` evenly spaced
// keys (linear interpolation in between), so the swings ease in and out, and the last
// key (u = 1) equals the first.
// ---------------------------------------------------------------------------

const DURATION = 1;
const STEPS = 8;
const TAU = 2 * Math.PI;

function valueKeys(f, duration = DURATION, steps = STEPS) {
  const keys = [];
  for (let i = 0; i <= steps; i++) {
    const u = i / steps;
    keys.push({ time: round3(u * duration), value: round3(f(i === steps ? 0 : u)) });
  }
  return keys;
}

function vectorKeys(f, duration = DURATION, steps = STEPS) {
  const keys = [];
  for (let i = 0; i <= steps; i++) {
    const u = i / steps;
    const [x, y] = f(i === steps ? 0 : u);
    keys.push({ time: round3(u * duration), x: round3(x), y: round3(y) });
  }
  return keys;
}

const sin = (t) => Math.sin(TAU * t);
/** Half a sine bump: 0 → 1 → 0 over [start, start + 0.5], zero elsewhere. */
const bump = (t, start) => {
  const u = (((t - start) % 1) + 1) % 1;
  return u < 0.5 ? Math.sin(TAU * u) : 0;
};

/**
 * Where a leg's keys put the ankle with the hip at rest, as an offset from the setup
 * ankle: the IK target of a foot that stays on the ground while the hip bobs and sways,
 * and lifts as the leg's keys lift it.
 */
function ankleOffset(side, leg, t) {
  const [, , [hx, hy]] = boneByName.get(`thigh_${side}`);
  const thigh = -90 + leg.thigh(t);
  const [kx, ky] = rotate(90 * leg.thighScale(t), 0, thigh);
  const [ax, ay] = rotate(84 * leg.shinScale(t), 0, thigh + leg.shin(t));
  const [, , [sx, sy]] = boneByName.get(`ankle_target_${side}`);
  return [hx + kx + ax - sx, hy + ky + ay - sy];
}

function walk() {
  const bones = {};
  // Seen from the front, a step is a leg that lifts and foreshortens: the thigh and shin
  // shorten (scale x along the bone) and the knee turns out, one leg per half-cycle.
  for (const [side, s, start] of [
    ["left", 1, 0],
    ["right", -1, 0.5],
  ]) {
    const lift = (t) => bump(t, start);
    const otherLift = (t) => bump(t, 0.5 - start);
    const leg = {
      thigh: (t) => -s * 6 * lift(t),
      thighScale: (t) => 1 - 0.22 * lift(t),
      shin: (t) => s * 4 * lift(t),
      shinScale: (t) => 1 - 0.12 * lift(t),
    };
    bones[`thigh_${side}`] = { rotate: valueKeys(leg.thigh), scale: vectorKeys((t) => [leg.thighScale(t), 1]) };
    bones[`shin_${side}`] = { rotate: valueKeys(leg.shin), scale: vectorKeys((t) => [leg.shinScale(t), 1]) };
    bones[`ankle_target_${side}`] = { translate: vectorKeys((t) => ankleOffset(side, leg, t)) };
    // Each arm swings out while the opposite leg lifts; the forearm follows a little late.
    bones[`upper_arm_${side}`] = { rotate: valueKeys((t) => -s * 14 * otherLift(t)) };
    bones[`forearm_${side}`] = { rotate: valueKeys((t) => -s * 10 * otherLift(t - 0.125)) };
  }
  // The weight shifts onto the standing leg and bobs up twice per cycle.
  bones.hip = { translate: vectorKeys((t) => [-5 * sin(t), 4 * Math.abs(sin(t))]) };
  bones.torso = { rotate: valueKeys((t) => 2 * sin(t)) };
  bones.head = { rotate: valueKeys((t) => -3 * sin(t)) };
  // The cape lags behind the body's sway.
  bones.cape = { rotate: valueKeys((t) => 4 * sin(t - 0.125)) };
  bones.cape_tip = { rotate: valueKeys((t) => 7 * sin(t - 0.25)) };
  // The braid's tip swings sideways after the sway, and the chain follows it (the target
  // hangs from the torso, whose y axis points to the viewer's left).
  bones.braid_target = { translate: vectorKeys((t) => [0, -6 * sin(t - 0.3)]) };
  return { name: "walk", duration: DURATION, bones: sortedBones(bones), events: footsteps(DURATION) };
}

/** Bone timelines in BTreeMap order, so a Rust round trip writes the same file. */
/** A "step" event each time a foot lands: the right at the start, the left halfway. */
function footsteps(duration) {
  return [
    { time: 0, name: "step", string: "right" },
    { time: round3(duration / 2), name: "step", string: "left" },
  ];
}

function sortedBones(bones) {
  const sorted = {};
  for (const k of Object.keys(bones).sort()) sorted[k] = bones[k];
  return sorted;
}

// The run cycle has walk's phase layout (the left leg lifts in the first half, the right
// leg in the second), so the two can be blended frame by frame in normalised time; every
// swing is bigger. Sampled a little denser than walk, since the curves are steeper.
const RUN_DURATION = 0.6;
const RUN_STEPS = 12;

function run() {
  const bones = {};
  const values = (f) => valueKeys(f, RUN_DURATION, RUN_STEPS);
  const vectors = (f) => vectorKeys(f, RUN_DURATION, RUN_STEPS);
  for (const [side, s, start] of [
    ["left", 1, 0],
    ["right", -1, 0.5],
  ]) {
    const lift = (u) => bump(u, start);
    const otherLift = (u) => bump(u, 0.5 - start);
    // The lifted leg foreshortens hard (thigh to 0.62) with the knee well out; the
    // standing leg gives a little (the thigh to 0.95) as it takes the weight.
    const leg = {
      thigh: (u) => -s * 13 * lift(u),
      thighScale: (u) => 1 - 0.38 * lift(u) - 0.05 * otherLift(u),
      shin: (u) => s * 10 * lift(u),
      shinScale: (u) => 1 - 0.2 * lift(u),
    };
    bones[`thigh_${side}`] = { rotate: values(leg.thigh), scale: vectors((u) => [leg.thighScale(u), 1]) };
    bones[`shin_${side}`] = { rotate: values(leg.shin), scale: vectors((u) => [leg.shinScale(u), 1]) };
    bones[`ankle_target_${side}`] = { translate: vectors((u) => ankleOffset(side, leg, u)) };
    // Arms held a little out, elbows bent in towards the body; each arm swings out while
    // the opposite leg lifts, and the elbow bends further as it does, a little late.
    bones[`upper_arm_${side}`] = { rotate: values((u) => -s * (8 + 24 * otherLift(u))) };
    bones[`forearm_${side}`] = { rotate: values((u) => s * (30 + 22 * otherLift(u - 0.08))) };
  }
  // Highest in the flight between steps (both legs long), lowest when the standing leg
  // takes the weight mid-step: a 10 unit bob, twice per cycle.
  bones.hip = { translate: vectors((u) => [-6 * sin(u), 6 - 10 * Math.abs(sin(u))]) };
  bones.torso = { rotate: values((u) => 5 * sin(u)) };
  bones.head = { rotate: values((u) => -6 * sin(u)) };
  bones.cape = { rotate: values((u) => 8 * sin(u - 0.125)) };
  bones.cape_tip = { rotate: values((u) => 14 * sin(u - 0.25)) };
  bones.braid_target = { translate: vectors((u) => [0, -11 * sin(u - 0.3)]) };
  return { name: "run", duration: RUN_DURATION, bones: sortedBones(bones), events: footsteps(RUN_DURATION) };
}

const smoothstep = (x) => x * x * (3 - 2 * x);

/**
 * The part [a, b] of the smoothstep curve, stretched to run from (0, 0) to (1, 1), as a
 * cubic Bézier: a piece of a cubic is a cubic, and with x1 = 1/3, x2 = 2/3 the Bézier's
 * x is the time itself, so y1 and y2 follow from the slopes at the ends.
 */
function smoothstepPiece(a, b) {
  const slope = (x) => 6 * x * (1 - x) * ((b - a) / (smoothstep(b) - smoothstep(a)));
  return [round3(1 / 3), round3(slope(a) / 3), round3(2 / 3), round3(1 - slope(b) / 3)];
}

/**
 * Keys for a swing between centre + amp and centre − amp, `swings` times back and forth
 * per cycle, with "smoothstep" keys at the extremes. The first extreme (centre + amp)
 * comes `lag` seconds into the cycle (0 ≤ lag < a half swing); with a lag, the keys at
 * 0 and at the end sit part-way through a swing, and Bézier pieces of the smoothstep
 * curve keep that swing's motion unbroken. The last key equals the first.
 */
function swingKeys(duration, swings, centre, amp, lag = 0) {
  const half = duration / (2 * swings);
  const extreme = (k) => ({ time: round3(lag + k * half), value: round3(centre + (k % 2 ? -amp : amp)) });
  const keys = [];
  if (lag === 0) {
    for (let k = 0; k <= 2 * swings; k++) keys.push({ ...extreme(k), curve: "smoothstep" });
    delete keys[keys.length - 1].curve;
    return keys;
  }
  // At time 0 the swing from extreme −1 (centre − amp) to extreme 0 is a way through.
  const a = (half - lag) / half;
  const start = round3(centre - amp + 2 * amp * smoothstep(a));
  keys.push({ time: 0, value: start, curve: smoothstepPiece(a, 1) });
  for (let k = 0; k < 2 * swings; k++) keys.push({ ...extreme(k), curve: "smoothstep" });
  keys[keys.length - 1].curve = smoothstepPiece(0, a);
  keys.push({ time: round3(duration), value: start });
  return keys;
}

// A wave with the right arm, meant to be layered over walk (or run) with a bone mask on
// the right arm, so it keys only those three bones. The arm is raised out to the side
// and up; the forearm waves twice per cycle, the hand following a little late.
const WAVE_DURATION = 1.2;

function wave() {
  const bones = {
    upper_arm_right: { rotate: swingKeys(WAVE_DURATION, 2, 150, 4) },
    forearm_right: { rotate: swingKeys(WAVE_DURATION, 2, 22, 25) },
    hand_right: { rotate: swingKeys(WAVE_DURATION, 2, 0, 12, 0.075) },
  };
  return { name: "wave", duration: WAVE_DURATION, bones: sortedBones(bones) };
}

// ---------------------------------------------------------------------------
// Main
// ---------------------------------------------------------------------------

// ---------------------------------------------------------------------------
// Meshes: generated from the image's alpha and auto-weighted by the core
// ---------------------------------------------------------------------------

/** Meshed parts, the bones that move them, and their interior point spacing in pixels
 * (arms denser, so the elbow bends smoothly). */
const MESHES = {
  torso: { bones: ["hip", "torso"], density: 14 },
  cape: { bones: ["cape", "cape_tip"], density: 14 },
  braid: { bones: ["braid_1", "braid_2", "braid_3", "braid_4"], density: 5 },
  arm_left: { bones: ["upper_arm_left", "forearm_left"], density: 6 },
  arm_right: { bones: ["upper_arm_right", "forearm_right"], density: 6 },
};
/** Mesh generation: alpha threshold, padding and contour tolerance in pixels. */
const MESH_PARAMS = { alphaThreshold: 0, padding: 2, detail: 1.5 };

const round = (v, digits) => {
  const r = Number(v.toFixed(digits));
  return r === 0 ? 0 : r;
};

/** A mesh attachment for a part drawn into a PNG of `width` × `height` pixels. */
function fileMesh(core, name, png, width, height) {
  const { alphaThreshold, padding, detail } = MESH_PARAMS;
  const mesh = JSON.parse(core.generateMesh(png, alphaThreshold, padding, detail, MESHES[name].density));
  const [cx, cy] = PARTS[name].c;
  // Image pixels (y down, origin top left) → world (y up); the image centre is the part's.
  const world = mesh.vertices.map(([px, py]) => [cx - width / 2 + px, cy + height / 2 - py]);
  const bones = MESHES[name].bones.map((b) => boneByName.get(b));
  const segments = bones.flatMap(([, , [jx, jy], rot, length]) => {
    const [dx, dy] = rotate(length, 0, rot);
    return [jx, jy, jx + dx, jy + dy];
  });
  const weights = JSON.parse(
    core.autoWeights(
      Float32Array.from(world.flat()),
      Uint32Array.from(mesh.triangles.flat()),
      Float32Array.from(segments),
    ),
  );
  const attachment = {
    type: "mesh",
    image: name,
    uvs: mesh.uvs.map(([u, v]) => [round(u, 5), round(v, 5)]),
    triangles: mesh.triangles,
    weights: world.map(([x, y], v) => {
      // Bind positions in each bone's space; the last weight makes the sum exactly 1.
      let rest = 1;
      return weights[v].map(([b, w], k, all) => {
        const [bone, , [jx, jy], rot] = bones[b];
        const [bx, by] = rotate(x - jx, y - jy, -rot);
        const weight = k === all.length - 1 ? round(rest, 4) : round(w, 4);
        rest -= weight;
        return { bone, x: round(bx, 3), y: round(by, 3), weight };
      });
    }),
    hull: mesh.hull,
  };
  return { attachment, world };
}

/** The cape hangs as cloth from the vertices along its top (its shoulders). */
const CLOTH = { name: "cape", slot: "cape", pinnedBelowTop: 14 };

async function main() {
  fs.mkdirSync(IMAGE_DIR, { recursive: true });
  const { loadCoreNode } = await import("../../web/core/dist/node.js");
  const core = loadCoreNode().wasm;

  const attachments = {};
  const cloth = [];
  for (const name of DRAW_ORDER) {
    const part = PARTS[name];
    const canvas = new Canvas(part.w + 2 * MARGIN, part.h + 2 * MARGIN);
    part.draw(canvas);
    const png = encodePng(canvas.width, canvas.height, canvas.toRgba8());
    fs.writeFileSync(path.join(IMAGE_DIR, `${name}.png`), png);
    if (!MESHES[name]) {
      attachments[name] = { [name]: fileRegion(name) };
      continue;
    }
    const { attachment, world } = fileMesh(core, name, png, canvas.width, canvas.height);
    attachments[name] = { [name]: attachment };
    if (name === CLOTH.slot) {
      const top = Math.max(...world.map(([, y]) => y));
      const pins = world.flatMap(([, y], v) => (y >= top - CLOTH.pinnedBelowTop ? [v] : []));
      cloth.push({ name: CLOTH.name, slot: name, attachment: name, pins });
    }
  }
  const sortedAttachments = {};
  for (const name of Object.keys(attachments).sort()) sortedAttachments[name] = attachments[name];

  const doc = {
    format: "gelenk",
    version: 1,
    name: "hero",
    bones: BONES.map(fileBone),
    slots: DRAW_ORDER.map((name) => ({ name, bone: partBone(name), attachment: name })),
    skins: [{ name: "default", attachments: sortedAttachments }],
    images: DRAW_ORDER.map((name) => ({ name })),
    events: [{ name: "step" }],
    animations: [walk(), run(), wave()],
    // The legs reach their ankle targets (stretching or compressing a little as the hip
    // bobs, so the feet stay planted); the right arm can reach for a point (mix 0 until a
    // page aims it, as the editor does while its hand target is dragged).
    cloth,
    ik: [
      ...["left", "right"].map((side) => ({
        name: `leg_${side}`,
        type: "twoBone",
        bones: [`thigh_${side}`, `shin_${side}`],
        target: `ankle_target_${side}`,
        stretch: true,
        compress: true,
      })),
      {
        name: "braid",
        type: "ccd",
        bones: ["braid_1", "braid_2", "braid_3", "braid_4"],
        target: "braid_target",
        iterations: 50,
        // CCD pulls a nearly straight chain in slowly, so it may sweep often (4 links are
        // cheap); the first link turns freely under the hair, the others at most 35°.
        limits: [
          [-180, 180],
          [-35, 35],
          [-35, 35],
          [-35, 35],
        ],
      },
      {
        name: "reach_right",
        type: "twoBone",
        bones: ["upper_arm_right", "forearm_right"],
        target: "reach_target_right",
        mix: 0,
        bend: "positive",
      },
    ],
    // Speed 0 walks, speed 1 runs; in between, the two blend in normalised time.
    blendSpaces: [
      {
        name: "locomotion",
        parameters: ["speed"],
        points: [
          { animation: "walk", at: [0] },
          { animation: "run", at: [1] },
        ],
      },
    ],
  };
  fs.writeFileSync(path.join(OUT_DIR, "hero.json"), `${JSON.stringify(doc, null, 2)}\n`);

  console.log(`wrote ${DRAW_ORDER.length} images and hero.json to ${path.relative(process.cwd(), OUT_DIR) || "."}`);
}

await main();

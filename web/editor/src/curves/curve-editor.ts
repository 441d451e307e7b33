// The curve editor (animate mode, under the timeline): the selected keys' timelines as
// value over time, one curve per component (rotate; translate, scale and shear x and y),
// the playhead, and on each selected key's span its two Bézier handles. Dragging a handle
// reshapes the span's curve, dragging a key up or down changes its value (one undo step per
// drag, Escape puts it back); "Fit" frames the curves; the handle fields type a curve in.
// Curves are per key, shared by a key's x and y, as in the file format.
import { readAnimation, writeAnimation } from "../animate/doc.js";
import {
  type AnimationJson,
  curveOf,
  durationOf,
  type KeyRef,
  sameKey,
  setComponentCurve,
  setKeyComponent,
} from "../animate/model.js";
import { animateState } from "../animate/state.js";
import { el } from "../dom.js";
import { numberField } from "../number-field.js";
import type { EditSession } from "../session.js";
import {
  type Bezier,
  bezierOf,
  type Channel,
  type Component,
  channelsOf,
  componentOf,
  draggedCurve,
  type Point,
  refOf,
  selected,
  spanOf,
  valueRange,
} from "./graph.js";
import "./curves.css";

const MARGIN = { left: 44, right: 10, top: 10, bottom: 18 };
/** Pointer reach of keys and handles, CSS px. */
const REACH = 7;
const COLORS: Record<string, string> = { rotate: "#6cb6ff", x: "#ff7a6b", y: "#7bd88f" };

/** What a press grabbed. */
type Grab =
  | { kind: "handle"; channel: number; key: number; handle: 0 | 1 }
  | { kind: "key"; channel: number; key: number };

export interface CurveEditor {
  /** Re-reads the animation and redraws (after a document or timeline change). */
  refresh(): void;
  /** Where keys and the shown handles are, in page (client) pixels: for tests. */
  points(): { keys: Point[]; handles: Point[] };
}

export function createCurveEditor(root: HTMLElement, session: EditSession): CurveEditor {
  const expand = el(
    "button",
    { type: "button", class: "curves-toggle", id: "curves-toggle", "aria-expanded": "false" },
    "Curves",
  );
  const fit = el("button", { type: "button", id: "curves-fit", title: "Frame the curves" }, "Fit");
  const hint = el("span", { class: "hint curves-hint" });
  const canvas = el("canvas", { class: "curves-canvas", id: "curves-canvas", "aria-label": "Curve graph" });
  const body = el("div", { class: "curves-body", hidden: true }, canvas);

  let animation: AnimationJson | undefined;
  let channels: Channel[] = [];
  /** The value range shown; kept while dragging, reset by Fit and by a new selection. */
  let range: [number, number] = [-1, 1];
  let channelIds = "";

  const handleField = (index: number, label: string) =>
    numberField({
      id: `curve-${label}`,
      label,
      step: 0.01,
      digits: 3,
      title: `The curve's ${label} handle coordinate (x within 0–1 of the span, y of its change)`,
      begin: () => session.begin("Edit curve"),
      apply: (v) => setHandleCoordinate(index, v),
      end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
      commit: (v) => setHandleCoordinate(index, v),
    });
  const fields = ["x1", "y1", "x2", "y2"].map((label, i) => handleField(i, label));
  const fieldBox = el(
    "div",
    { class: "curves-fields", role: "group", "aria-label": "Curve handles" },
    ...fields.map((f) => f.element),
  );
  const bar = el("div", { class: "curves-bar" }, expand, fit, fieldBox, hint);
  root.append(bar, body);

  /**
   * The first selected key that starts a span with handles, with the value whose curve
   * that is (a key's y may have its own): the fields edit that curve.
   */
  const editedKey = (): { ref: KeyRef; component: Component; curve: Bezier } | undefined => {
    for (const channel of channels) {
      for (let i = 0; i + 1 < channel.keys.length; i++) {
        const key = channel.keys[i];
        const curve = key && bezierOf(curveOf(key, channel.component));
        const ref = refOf(channel, i);
        if (curve && ref && selected(channel, i, animateState.selection)) {
          return { ref, component: channel.component, curve };
        }
      }
    }
    return undefined;
  };

  function setHandleCoordinate(index: number, value: number): void {
    const edited = editedKey();
    if (!animation || !edited) return;
    const next: Bezier = [...edited.curve];
    next[index] = index % 2 === 0 ? Math.min(1, Math.max(0, value)) : value;
    writeAnimation(session, setComponentCurve(animation, edited.ref, edited.component, next));
  }

  // --- drawing ---

  const size = () => ({ width: canvas.clientWidth, height: canvas.clientHeight });
  const timeRange = (): [number, number] => {
    const end = animation ? Math.max(durationOf(animation), ...channels.flatMap((c) => c.keys.map((k) => k.time))) : 1;
    return [0, end > 0 ? end : 1];
  };
  const toScreen = ([t, v]: Point): Point => {
    const { width, height } = size();
    const [t0, t1] = timeRange();
    const [lo, hi] = range;
    return [
      MARGIN.left + ((t - t0) / (t1 - t0)) * (width - MARGIN.left - MARGIN.right),
      MARGIN.top + ((hi - v) / (hi - lo)) * (height - MARGIN.top - MARGIN.bottom),
    ];
  };
  const toGraph = ([x, y]: Point): Point => {
    const { width, height } = size();
    const [t0, t1] = timeRange();
    const [lo, hi] = range;
    return [
      t0 + ((x - MARGIN.left) / (width - MARGIN.left - MARGIN.right)) * (t1 - t0),
      hi - ((y - MARGIN.top) / (height - MARGIN.top - MARGIN.bottom)) * (hi - lo),
    ];
  };

  const fitView = () => {
    const [lo, hi] = valueRange(channels);
    const pad = (hi - lo) * 0.12;
    range = [lo - pad, hi + pad];
  };

  const draw = () => {
    if (body.hidden) return;
    const { width, height } = size();
    const dpr = window.devicePixelRatio || 1;
    if (canvas.width !== Math.round(width * dpr) || canvas.height !== Math.round(height * dpr)) {
      canvas.width = Math.round(width * dpr);
      canvas.height = Math.round(height * dpr);
    }
    const g = canvas.getContext("2d");
    if (!g) return;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, width, height);
    drawGrid(g, width, height);
    channels.forEach((channel) => drawChannel(g, channel));
  };

  const drawGrid = (g: CanvasRenderingContext2D, width: number, height: number) => {
    g.font = "10px system-ui, sans-serif";
    g.fillStyle = "#8a93a3";
    g.strokeStyle = "#2c3340";
    g.lineWidth = 1;
    const [lo, hi] = range;
    const step = niceStep((hi - lo) / 4);
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      const y = Math.round(toScreen([0, v])[1]) + 0.5;
      g.beginPath();
      g.moveTo(MARGIN.left, y);
      g.lineTo(width - MARGIN.right, y);
      g.stroke();
      g.fillText(formatValue(v), 4, y + 3);
    }
    const fps = animateState.fps;
    const [, t1] = timeRange();
    const frameStep = Math.max(1, niceStep((t1 * fps) / 8));
    for (let f = 0; f <= t1 * fps + 1e-6; f += frameStep) {
      const x = Math.round(toScreen([f / fps, 0])[0]) + 0.5;
      g.fillText(String(f), x - 3, height - 4);
    }
    const playhead = toScreen([animateState.time, 0])[0];
    g.strokeStyle = "#f2c94c";
    g.beginPath();
    g.moveTo(playhead, MARGIN.top);
    g.lineTo(playhead, height - MARGIN.bottom);
    g.stroke();
  };

  const drawChannel = (g: CanvasRenderingContext2D, channel: Channel) => {
    const color = COLORS[channel.property === "rotate" ? "rotate" : channel.component] ?? "#ccc";
    const keys = channel.keys;
    const first = keys[0];
    const last = keys[keys.length - 1];
    if (!first || !last) return;
    const { width } = size();
    g.strokeStyle = color;
    g.lineWidth = 1.5;
    g.beginPath();
    const start = toScreen([first.time, componentOf(first, channel.component)]);
    g.moveTo(MARGIN.left, start[1]);
    g.lineTo(start[0], start[1]);
    for (let i = 0; i + 1 < keys.length; i++) {
      const span = spanOf(channel, i);
      if (!span) continue;
      const to = toScreen(span.to);
      if (span.controls) {
        const [c1, c2] = span.controls.map(toScreen) as [Point, Point];
        g.bezierCurveTo(c1[0], c1[1], c2[0], c2[1], to[0], to[1]);
      } else {
        g.lineTo(to[0], toScreen(span.from)[1]);
        g.lineTo(to[0], to[1]);
      }
    }
    g.lineTo(width - MARGIN.right, toScreen([last.time, componentOf(last, channel.component)])[1]);
    g.stroke();

    keys.forEach((key, i) => {
      const [x, y] = toScreen([key.time, componentOf(key, channel.component)]);
      const on = selected(channel, i, animateState.selection);
      if (on) drawHandles(g, channel, i, color);
      g.fillStyle = on ? "#ffffff" : color;
      g.fillRect(x - 3.5, y - 3.5, 7, 7);
    });
  };

  const drawHandles = (g: CanvasRenderingContext2D, channel: Channel, i: number, color: string) => {
    const span = spanOf(channel, i);
    if (!span?.controls) return;
    const ends = [span.from, span.to].map(toScreen) as [Point, Point];
    span.controls.forEach((c, h) => {
      const [x, y] = toScreen(c);
      const end = ends[h] as Point;
      g.strokeStyle = color;
      g.globalAlpha = 0.7;
      g.lineWidth = 1;
      g.beginPath();
      g.moveTo(end[0], end[1]);
      g.lineTo(x, y);
      g.stroke();
      g.globalAlpha = 1;
      g.beginPath();
      g.arc(x, y, 4, 0, Math.PI * 2);
      g.fillStyle = "#1b1f27";
      g.fill();
      g.stroke();
    });
  };

  // --- reading the document and the timeline ---

  const refresh = () => {
    const name = animateState.animation;
    animation = animateState.active && name ? readAnimation(session.editor, name) : undefined;
    channels = animation ? channelsOf(animation, animateState.selection) : [];
    const ids = channels.map((c) => `${c.bone}/${c.property}/${c.component}`).join("|");
    if (ids !== channelIds && !dragging) fitView();
    channelIds = ids;
    root.hidden = !animateState.active;
    hint.textContent = channels.length === 0 ? "Select keys in the timeline to see their curves" : "";
    const edited = editedKey();
    fields.forEach((f, i) => f.show(edited?.curve[i]));
    fieldBox.toggleAttribute("data-disabled", !edited);
    draw();
  };

  // --- pointer ---

  let dragging = false;
  const grabAt = (p: Point): Grab | undefined => {
    const near = (q: Point) => Math.hypot(q[0] - p[0], q[1] - p[1]) <= REACH;
    for (const [c, channel] of channels.entries()) {
      for (let i = 0; i < channel.keys.length; i++) {
        if (!selected(channel, i, animateState.selection)) continue;
        const controls = spanOf(channel, i)?.controls;
        const h = controls?.findIndex((q) => near(toScreen(q)));
        if (h !== undefined && h >= 0) return { kind: "handle", channel: c, key: i, handle: h as 0 | 1 };
      }
    }
    for (const [c, channel] of channels.entries()) {
      const i = channel.keys.findIndex((k) => near(toScreen([k.time, componentOf(k, channel.component)])));
      if (i >= 0) return { kind: "key", channel: c, key: i };
    }
    return undefined;
  };
  const local = (event: PointerEvent): Point => {
    const box = canvas.getBoundingClientRect();
    return [event.clientX - box.left, event.clientY - box.top];
  };

  canvas.addEventListener("pointerdown", (event) => {
    if (event.button !== 0 || !animation) return;
    const grab = grabAt(local(event));
    const channel = grab && channels[grab.channel];
    const ref = channel && refOf(channel, grab.key);
    if (!grab || !channel || !ref) return;
    event.preventDefault();
    if (grab.kind === "key") {
      const already = animateState.selection.some((r) => sameKey(r, ref));
      if (event.shiftKey) animateState.selection = already ? animateState.selection : [...animateState.selection, ref];
      else if (!already) animateState.selection = [ref];
      animateState.changed();
    }
    const base = animation;
    const fixed = channel;
    dragging = true;
    canvas.setPointerCapture(event.pointerId);
    session.begin(grab.kind === "handle" ? "Edit curve" : "Edit key value");
    const move = (e: PointerEvent) => {
      const to = toGraph(local(e));
      if (grab.kind === "handle") {
        const curve = draggedCurve(fixed, grab.key, grab.handle, to);
        if (curve) writeAnimation(session, setComponentCurve(base, ref, fixed.component, curve));
      } else {
        const v = Math.round(to[1] * 100) / 100;
        writeAnimation(session, setKeyComponent(base, [ref], fixed.component, v));
      }
    };
    const finish = (cancelled: boolean) => {
      canvas.removeEventListener("pointermove", move);
      canvas.removeEventListener("pointerup", up);
      window.removeEventListener("keydown", escape, true);
      dragging = false;
      if (cancelled) session.cancel();
      else session.commit();
      refresh();
    };
    const up = () => finish(false);
    const escape = (e: KeyboardEvent) => {
      if (e.key !== "Escape") return;
      e.preventDefault();
      e.stopPropagation();
      finish(true);
    };
    canvas.addEventListener("pointermove", move);
    canvas.addEventListener("pointerup", up);
    window.addEventListener("keydown", escape, true);
  });

  expand.addEventListener("click", () => {
    body.hidden = !body.hidden;
    expand.setAttribute("aria-expanded", String(!body.hidden));
    refresh();
  });
  fit.addEventListener("click", () => {
    fitView();
    draw();
  });
  new ResizeObserver(() => draw()).observe(canvas);
  session.onChange(() => refresh());
  animateState.onChange(() => refresh());
  const points = () => {
    const box = canvas.getBoundingClientRect();
    const page = (p: Point): Point => {
      const [x, y] = toScreen(p);
      return [box.left + x, box.top + y];
    };
    const keys = channels.flatMap((c) => c.keys.map((k) => page([k.time, componentOf(k, c.component)])));
    const handles = channels.flatMap((c) =>
      c.keys.flatMap((_, i) =>
        selected(c, i, animateState.selection) ? (spanOf(c, i)?.controls ?? []).map(page) : [],
      ),
    );
    return { keys, handles };
  };
  refresh();
  return { refresh, points };
}

/** 1, 2 or 5 × 10ⁿ, at least `raw`. */
function niceStep(raw: number): number {
  if (!(raw > 0)) return 1;
  const power = 10 ** Math.floor(Math.log10(raw));
  const scaled = raw / power;
  return (scaled <= 1 ? 1 : scaled <= 2 ? 2 : scaled <= 5 ? 5 : 10) * power;
}

function formatValue(v: number): string {
  return Math.abs(v) < 1e-9 ? "0" : String(Math.round(v * 100) / 100);
}

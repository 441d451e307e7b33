// Onion skin: ghosts of the frames before (red) and after (green) the current time of
// layer 0's animation, drawn by the core's renderer under the character (addGhost). A
// second character is posed at each ghost's time; the ghosts are rebuilt only when the
// time, the animation, the settings or the document change, so a paused viewport costs
// nothing. Session state: the toggle and settings are never in the document.
import type { CanvasRenderer, Character, Project } from "@gelenk/core";
import { el } from "./dom.js";
import { shortcut } from "./keys.js";
import "./onion-skin.css";

/** What the ghosts follow: the timeline's (or the preview's) layer-0 animation and time. */
export interface OnionSource {
  /** The animation on layer 0; undefined (or a blend space) shows no ghosts. */
  animation(): string | undefined;
  /** Layer 0's time in seconds. */
  time(): number;
  /** Frames per second of the frame grid the step counts in. */
  fps(): number;
}

export interface OnionSettings {
  /** "frames": ghosts every `step` frames; "keys": at the animation's neighbouring keys. */
  mode: "frames" | "keys";
  before: number;
  after: number;
  /** Frames between two ghosts. */
  step: number;
  /** `#rrggbb` tints of the ghosts before and after the current time. */
  beforeColor: string;
  afterColor: string;
  /** Opacity of the nearest ghost; farther ones fade linearly towards 0. */
  opacity: number;
}

export const DEFAULT_ONION: OnionSettings = {
  mode: "frames",
  before: 2,
  after: 2,
  step: 3,
  beforeColor: "#ff3b30",
  afterColor: "#34e05a",
  opacity: 0.5,
};

export const MAX_GHOSTS = 10;

export interface OnionOptions {
  project(): Project;
  /** A fresh character of the current document (the ghosts' poser). */
  newCharacter(): Character;
  /** The skin the viewport shows. */
  skin?(): string | undefined;
  /** False while the viewport shows no animation (setup mode): no ghosts. */
  active?(): boolean;
  source: OnionSource;
  /** The times of an animation's keys (any timeline), for the "keys" mode. */
  keyTimes?(animation: string): number[] | undefined;
}

/** One ghost: its time in seconds (before wrapping) and its straight RGBA tint. */
export interface Ghost {
  time: number;
  tint: [number, number, number, number];
}

/**
 * The ghosts to draw around `time`, farthest first so the nearest lie on top: every
 * `step` frames, or (with `keys`, the animation's key times) at the neighbouring keys.
 */
export function ghostPlan(settings: OnionSettings, fps: number, time: number, keys?: number[]): Ghost[] {
  const frame = settings.step / (fps > 0 ? fps : 30);
  // Within a thousandth of a frame a key is the current time, not a neighbour.
  const epsilon = 1e-3 / (fps > 0 ? fps : 30);
  const sorted = keys ? [...new Set(keys)].sort((a, b) => a - b) : undefined;
  const earlier = sorted?.filter((t) => t < time - epsilon).reverse();
  const later = sorted?.filter((t) => t > time + epsilon);
  const side = (count: number, sign: number, color: string, neighbours: number[] | undefined): Ghost[] => {
    const [r, g, b] = hexColor(color);
    const times = neighbours
      ? neighbours.slice(0, count)
      : Array.from({ length: count }, (_, i) => time + sign * (i + 1) * frame);
    // Nearest at full opacity, then linearly fainter (the one after the last would be 0).
    return times
      .map((t, i): Ghost => ({ time: t, tint: [r, g, b, (settings.opacity * (count - i)) / count] }))
      .reverse();
  };
  const before = side(settings.before, -1, settings.beforeColor, earlier);
  const after = side(settings.after, 1, settings.afterColor, later);
  // Interleaved from the farthest, so neither side always covers the other.
  const plan: Ghost[] = [];
  for (let i = Math.max(before.length, after.length); i > 0; i--) {
    const b = before[before.length - i];
    const a = after[after.length - i];
    if (b) plan.push(b);
    if (a) plan.push(a);
  }
  return plan;
}

/** Every key time in an animation's JSON (docs/format.md: each key has a "time"). */
export function keyTimesOf(json: string): number[] {
  const times: number[] = [];
  const visit = (value: unknown): void => {
    if (Array.isArray(value)) value.forEach(visit);
    else if (value !== null && typeof value === "object") {
      for (const [key, inner] of Object.entries(value)) {
        if (key === "time" && typeof inner === "number") times.push(inner);
        else visit(inner);
      }
    }
  };
  visit(JSON.parse(json));
  return times;
}

function hexColor(hex: string): [number, number, number] {
  const m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(hex);
  if (!m) return [1, 1, 1];
  return [Number.parseInt(m[1], 16) / 255, Number.parseInt(m[2], 16) / 255, Number.parseInt(m[3], 16) / 255];
}

/** The ghosts' state and their per-frame hook (`Player.beforeDraw`). */
export class OnionSkin {
  private on = false;
  private settings: OnionSettings = { ...DEFAULT_ONION };
  private ghost: Character | undefined;
  private ghostAnimation: string | undefined;
  private ghostSkin: string | undefined;
  /** What the renderer's ghosts were built for ("" when it has none). */
  private built = "";
  private version = 0;
  private readonly keyCache = new Map<string, number[]>();
  private readonly listeners: (() => void)[] = [];

  constructor(private readonly options: OnionOptions) {}

  get enabled(): boolean {
    return this.on;
  }

  setEnabled(on: boolean): void {
    this.on = on;
    for (const listener of this.listeners) listener();
  }

  get current(): OnionSettings {
    return { ...this.settings };
  }

  update(change: Partial<OnionSettings>): void {
    const next = { ...this.settings, ...change };
    const count = (v: number) => (Number.isFinite(v) ? Math.round(Math.min(MAX_GHOSTS, Math.max(0, v))) : 0);
    next.before = count(next.before);
    next.after = count(next.after);
    next.step = Number.isFinite(next.step) ? Math.round(Math.min(30, Math.max(1, next.step))) : 1;
    next.opacity = Number.isFinite(next.opacity) ? Math.min(1, Math.max(0, next.opacity)) : DEFAULT_ONION.opacity;
    this.settings = next;
    for (const listener of this.listeners) listener();
  }

  onChange(listener: () => void): void {
    this.listeners.push(listener);
  }

  /** The document (or the shown copy of it) changed: pose the ghosts on it anew. */
  invalidate(): void {
    this.ghost?.free();
    this.ghost = undefined;
    this.ghostAnimation = undefined;
    this.keyCache.clear();
    this.version++;
  }

  /** Every frame, before the character is drawn: rebuilds the ghosts when what they show changed. */
  readonly beforeDraw = (renderer: CanvasRenderer): void => {
    const { source } = this.options;
    const name = this.on && (this.options.active?.() ?? true) ? source.animation() : undefined;
    const duration = name === undefined ? undefined : this.options.project().animationDuration(name);
    if (name === undefined || duration === undefined) {
      this.clear(renderer);
      return;
    }
    const time = source.time();
    const fps = source.fps();
    const key = JSON.stringify([name, time, fps, this.settings, this.options.skin?.(), this.version]);
    if (key === this.built) return;
    renderer.clearGhosts();
    this.built = key;
    try {
      // Keys are looked up in the current loop, where the time was wrapped into.
      const wrap = (t: number) => (duration > 0 ? ((t % duration) + duration) % duration : 0);
      const keys = this.settings.mode === "keys" ? this.keys(name) : undefined;
      const start = keys ? time - wrap(time) : 0;
      const plan = ghostPlan(this.settings, fps, keys ? wrap(time) : time, keys);
      const ghost = this.poser();
      if (this.ghostAnimation !== name) {
        ghost.setAnimation(name, true);
        this.ghostAnimation = name;
      }
      for (const { time: t, tint } of plan) {
        // Looping, as the viewport plays: ghosts past either end wrap around.
        ghost.setTime(wrap(start + t));
        ghost.update();
        // Cloth at rest on each ghost's pose, not simulated across the jumps between them.
        ghost.resetCloth();
        renderer.addGhost(ghost, tint[0], tint[1], tint[2], tint[3]);
      }
    } catch {
      // A document the ghosts cannot pose (mid-change) shows none; the next change retries.
      renderer.clearGhosts();
    }
  };

  private clear(renderer: CanvasRenderer): void {
    if (this.built !== "") renderer.clearGhosts();
    this.built = "";
  }

  /** The animation's key times, cached until the document changes. */
  private keys(name: string): number[] {
    let times = this.keyCache.get(name);
    if (!times) {
      times = this.options.keyTimes?.(name) ?? [];
      this.keyCache.set(name, times);
    }
    return times;
  }

  private poser(): Character {
    const skin = this.options.skin?.();
    if (!this.ghost) {
      this.ghost = this.options.newCharacter();
      this.ghostSkin = undefined;
    }
    if (skin !== this.ghostSkin) {
      this.ghost.setSkin(skin);
      this.ghostSkin = skin;
    }
    return this.ghost;
  }
}

/**
 * The toolbar's "Onion skin" toggle (O) and its settings popover, for `onion`.
 * Returns the elements to place in the toolbar.
 */
export function onionControls(onion: OnionSkin): HTMLElement {
  const toggle = el("button", {
    type: "button",
    id: "onion-toggle",
    "aria-pressed": "false",
    title: "Onion skin: ghosts of the frames before (red) and after (green) the current time (O)",
  });
  // An icon (a figure between a red and a green ghost) keeps the viewport bar on one line
  // at small widths; the accessible name and the tooltip say it in full.
  toggle.setAttribute("aria-label", "Onion skin");
  toggle.append(onionIcon());
  toggle.addEventListener("click", () => onion.setEnabled(!onion.enabled));
  const more = el("button", {
    type: "button",
    id: "onion-settings-toggle",
    class: "onion-more",
    "aria-expanded": "false",
    "aria-controls": "onion-settings",
    title: "Onion skin settings",
    "aria-label": "Onion skin settings",
  });
  more.textContent = "▾";
  const popover = onionSettings(onion);
  const place = () => {
    const rect = more.getBoundingClientRect();
    popover.style.top = `${rect.bottom + 4}px`;
    popover.style.left = `${Math.max(8, rect.right - popover.offsetWidth)}px`;
  };
  const setOpen = (open: boolean) => {
    popover.hidden = !open;
    more.setAttribute("aria-expanded", String(open));
    if (open) place();
  };
  more.addEventListener("click", () => setOpen(popover.hidden));
  document.addEventListener("pointerdown", (event) => {
    const target = event.target as Node;
    if (!popover.hidden && !popover.contains(target) && !more.contains(target)) setOpen(false);
  });
  window.addEventListener("keydown", (event) => {
    if (event.key === "Escape" && !popover.hidden) setOpen(false);
    if ((event.key === "o" || event.key === "O") && shortcut(event) && !event.shiftKey) {
      event.preventDefault();
      onion.setEnabled(!onion.enabled);
    }
  });
  onion.onChange(() => toggle.setAttribute("aria-pressed", String(onion.enabled)));
  document.body.append(popover);
  return el("div", { class: "onion-controls", role: "group", "aria-label": "Onion skin" }, toggle, more);
}

function onionIcon(): SVGSVGElement {
  const ns = "http://www.w3.org/2000/svg";
  const icon = document.createElementNS(ns, "svg");
  icon.setAttribute("viewBox", "0 0 22 14");
  icon.setAttribute("class", "onion-icon");
  icon.setAttribute("aria-hidden", "true");
  for (const [cx, cls] of [
    ["5", "onion-icon-before"],
    ["17", "onion-icon-after"],
    ["11", "onion-icon-now"],
  ]) {
    const circle = document.createElementNS(ns, "circle");
    circle.setAttribute("cx", cx);
    circle.setAttribute("cy", "7");
    circle.setAttribute("r", "5");
    circle.setAttribute("class", cls);
    icon.append(circle);
  }
  return icon;
}

function onionSettings(onion: OnionSkin): HTMLElement {
  const s = onion.current;
  const number = (
    id: string,
    label: string,
    value: number,
    min: number,
    max: number,
    key: "before" | "after" | "step",
  ) => {
    const input = el("input", {
      type: "number",
      id,
      min: String(min),
      max: String(max),
      step: "1",
      value: String(value),
    });
    input.addEventListener("input", () => {
      if (Number.isFinite(input.valueAsNumber)) onion.update({ [key]: input.valueAsNumber });
    });
    input.addEventListener("change", () => {
      input.value = String(onion.current[key]);
    });
    return el("div", { class: "field field-row" }, el("label", { for: id }, label), input);
  };
  const color = (id: string, label: string, value: string, key: "beforeColor" | "afterColor") => {
    const input = el("input", { type: "color", id, value });
    input.addEventListener("input", () => onion.update({ [key]: input.value }));
    return el("div", { class: "field field-row" }, el("label", { for: id }, label), input);
  };
  const opacity = el("input", {
    type: "range",
    id: "onion-opacity",
    min: "0",
    max: "1",
    step: "0.05",
    value: String(s.opacity),
  });
  opacity.addEventListener("input", () => onion.update({ opacity: opacity.valueAsNumber }));
  const mode = el(
    "select",
    { id: "onion-mode" },
    el("option", { value: "frames", selected: s.mode === "frames" }, "Every few frames"),
    el("option", { value: "keys", selected: s.mode === "keys" }, "At keys"),
  );
  const step = number("onion-step", "Step (frames)", s.step, 1, 30, "step");
  const showMode = () => {
    step.hidden = onion.current.mode === "keys";
  };
  mode.addEventListener("change", () => {
    onion.update({ mode: mode.value === "keys" ? "keys" : "frames" });
    showMode();
  });
  showMode();
  return el(
    "div",
    {
      class: "onion-settings",
      id: "onion-settings",
      role: "dialog",
      "aria-label": "Onion skin settings",
      hidden: true,
    },
    el("div", { class: "field field-row" }, el("label", { for: mode.id }, "Ghosts"), mode),
    number("onion-before", "Before", s.before, 0, MAX_GHOSTS, "before"),
    number("onion-after", "After", s.after, 0, MAX_GHOSTS, "after"),
    step,
    color("onion-before-color", "Before tint", s.beforeColor, "beforeColor"),
    color("onion-after-color", "After tint", s.afterColor, "afterColor"),
    el("div", { class: "field" }, el("label", { for: opacity.id }, "Nearest ghost's opacity"), opacity),
    el("p", { class: "hint" }, "Ghosts show layer 0's animation, fading with distance, without blend modes or blur."),
  );
}

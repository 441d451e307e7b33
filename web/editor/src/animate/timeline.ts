// The dopesheet of the timeline panel: a frame ruler, one row per bone with keys (▸ opens
// it into rotate, translate, scale and shear rows), keys as diamonds, the playhead. Press
// on the ruler and drag to scrub (the pose follows live); click a diamond to
// select it (Shift adds; a bone row's diamond is all that bone's keys at that frame); drag
// selected diamonds to move them in time, snapped to frames, one undo step per drag
// (Escape puts them back). A drag on a track's empty space draws a box that selects the
// diamonds it touches (Shift adds); a click there clears the selection and moves the
// playhead. The events row above the bones shows the event keys as markers (click one to
// select it; Delete removes it).
import { el } from "../dom.js";
import type { EditSession } from "../session.js";
import { writeAnimation } from "./doc.js";
import type { AnimateMode } from "./mode.js";
import {
  type AnimationJson,
  BONE_PROPERTIES,
  type BoneProperty,
  durationOf,
  type KeyRef,
  moveKeys,
  sameKey,
  sameTime,
} from "./model.js";
import { animateState } from "./state.js";

/** Left padding of the tracks, so frame 0's diamond shows whole (px). */
const PAD = 10;
const CLICK_SLOP = 3;

interface Row {
  bone: string;
  property: BoneProperty | undefined;
  keys: KeyRef[];
}

export interface Dopesheet {
  /** The x of a frame in the track area, relative to the dopesheet's element (for tests and the ruler). */
  frameX(frame: number): number;
}

export function createDopesheet(root: HTMLElement, session: EditSession, mode: AnimateMode): Dopesheet {
  const ruler = el("div", { class: "dopesheet-ruler", id: "timeline-ruler" });
  const rows = el("div", { class: "dopesheet-rows", id: "dopesheet-rows" });
  const playhead = el("div", { class: "dopesheet-playhead", id: "timeline-playhead" });
  const events = el("div", { class: "dopesheet-events", id: "timeline-events", "aria-label": "Events" });
  const tracks = el("div", { class: "dopesheet-tracks" }, ruler, events, rows, playhead);
  const sheet = el("div", { class: "dopesheet", id: "dopesheet" }, tracks);
  /** The row labels' width (the CSS's --label-width). */
  const labelWidth = 110;
  sheet.style.setProperty("--label-width", `${labelWidth}px`);
  root.append(sheet);

  let perFrame = 8;
  let frames = 30;
  let built = "";
  /** The keys each diamond stands for (for the box). */
  const diamondKeys = new WeakMap<HTMLElement, KeyRef[]>();

  const frameAt = (clientX: number) => {
    const rect = ruler.getBoundingClientRect();
    return Math.round((clientX - rect.left - PAD) / perFrame);
  };
  const xOf = (frame: number) => PAD + frame * perFrame;

  const rowsOf = (a: AnimationJson): Row[] => {
    const order = session.bones().map((b) => b.name);
    const names = Object.keys(a.bones ?? {}).sort((p, q) => order.indexOf(p) - order.indexOf(q));
    const out: Row[] = [];
    for (const bone of names) {
      const timelines = a.bones?.[bone] ?? {};
      const refs = (p: BoneProperty): KeyRef[] =>
        (timelines[p] ?? []).map((k) => ({ bone, property: p, time: k.time }));
      out.push({ bone, property: undefined, keys: BONE_PROPERTIES.flatMap(refs) });
      if (animateState.expanded.has(bone)) {
        for (const p of BONE_PROPERTIES)
          if ((timelines[p]?.length ?? 0) > 0) out.push({ bone, property: p, keys: refs(p) });
      }
    }
    return out;
  };

  const selected = (ref: KeyRef) => animateState.selection.some((s) => sameKey(s, ref));

  const render = () => {
    const a = mode.animation();
    const fps = animateState.fps;
    const width = tracks.clientWidth;
    const duration = a ? durationOf(a) : 0;
    let last = Math.round(duration * fps);
    const all = a ? rowsOf(a) : [];
    for (const row of all) for (const k of row.keys) last = Math.max(last, Math.round(k.time * fps));
    frames = Math.max(last, 1);
    perFrame = Math.max(3, (width - labelWidth - 2 * PAD) / frames);
    const key = JSON.stringify([
      session.editor.version,
      animateState.animation,
      animateState.selection,
      [...animateState.expanded],
      width,
      session.selectedBone()?.name,
      animateState.selectedEvent,
    ]);
    if (key !== built) {
      built = key;
      // The ruler: a tick per frame where they fit, a number every 5 or 10 frames.
      const ticks: HTMLElement[] = [];
      const every = perFrame >= 14 ? 5 : 10;
      for (let f = 0; f <= frames; f++) {
        const major = f % every === 0;
        if (!major && perFrame < 5) continue;
        const tick = el("span", { class: major ? "tick major" : "tick" });
        tick.style.left = `${xOf(f)}px`;
        if (major) tick.textContent = String(f);
        ticks.push(tick);
      }
      const end = el("span", { class: "ruler-end" });
      end.style.left = `${xOf(Math.round(duration * fps))}px`;
      ruler.replaceChildren(...ticks, end);
      events.replaceChildren(
        ...(a?.events ?? []).map((e) => {
          const frame = Math.round(e.time * fps);
          const chosen = animateState.selectedEvent;
          const on = chosen !== undefined && chosen.name === e.name && sameTime(chosen.time, e.time);
          const marker = el("span", {
            class: on ? "event-marker selected" : "event-marker",
            role: "button",
            "aria-pressed": String(on),
            "aria-label": `Event ${e.name} at frame ${frame}`,
            "data-name": e.name,
            "data-frame": String(frame),
          });
          marker.title = `${e.name} · frame ${frame}`;
          marker.style.left = `${xOf(frame)}px`;
          marker.addEventListener("pointerdown", (event) => {
            event.stopPropagation();
            event.preventDefault();
            animateState.selectedEvent = { name: e.name, time: e.time };
            animateState.selection = [];
            animateState.changed();
          });
          return marker;
        }),
      );
      const selectedBone = session.selectedBone()?.name;
      rows.replaceChildren(
        ...all.map((row) => {
          const toggle = el(
            "button",
            {
              type: "button",
              class: "row-toggle",
              "aria-expanded": String(animateState.expanded.has(row.bone)),
              "aria-label": `Show ${row.bone}'s properties`,
            },
            animateState.expanded.has(row.bone) ? "▾" : "▸",
          );
          toggle.addEventListener("click", () => {
            if (animateState.expanded.has(row.bone)) animateState.expanded.delete(row.bone);
            else animateState.expanded.add(row.bone);
            animateState.changed();
          });
          const name = el("span", { class: "row-name" });
          name.textContent = row.property ?? row.bone;
          const label = el("div", { class: "row-label", title: row.bone }, ...(row.property ? [] : [toggle]), name);
          label.addEventListener("click", (event) => {
            if (event.target === toggle) return;
            const bone = session.bones().find((b) => b.name === row.bone);
            if (bone) session.selectBone(bone.id, event.shiftKey);
          });
          const track = el("div", { class: "row-track" });
          // A bone row's diamond per frame stands for all that bone's keys there.
          const byFrame = new Map<number, KeyRef[]>();
          for (const k of row.keys) {
            const f = Math.round(k.time * fps);
            byFrame.set(f, [...(byFrame.get(f) ?? []), k]);
          }
          for (const [frame, refs] of byFrame) {
            const on = refs.every(selected);
            const diamond = el("span", {
              class: on ? "key selected" : "key",
              role: "button",
              "aria-pressed": String(on),
              "aria-label": `${row.bone} ${row.property ?? "keys"} at frame ${frame}`,
              "data-bone": row.bone,
              "data-property": row.property ?? "all",
              "data-frame": String(frame),
            });
            diamond.style.left = `${xOf(frame)}px`;
            diamond.addEventListener("pointerdown", (event) => press(event, refs));
            diamondKeys.set(diamond, refs);
            track.append(diamond);
          }
          return el(
            "div",
            {
              class: `dopesheet-row${row.property ? " property" : ""}${row.bone === selectedBone ? " bone-selected" : ""}`,
              "data-bone": row.bone,
              "data-property": row.property ?? "all",
            },
            label,
            track,
          );
        }),
      );
      if (all.length === 0) {
        rows.append(
          el(
            "p",
            { class: "hint dopesheet-empty" },
            a ? "No keys yet: pose a bone (auto-key) or press K." : "No animation: press New.",
          ),
        );
      }
    }
    playhead.style.left = `${labelWidth + xOf(animateState.frame)}px`;
    playhead.hidden = !a;
  };

  // Scrubbing: on the ruler or the events row. On a track's empty space: a box.
  let scrub: number | undefined;
  let box:
    | { pointer: number; x: number; y: number; additive: boolean; moved: boolean; element: HTMLElement }
    | undefined;
  const scrubTo = (clientX: number) => mode.seek(Math.max(0, Math.min(frames, frameAt(clientX))) / animateState.fps);
  tracks.addEventListener("pointerdown", (event) => {
    const target = event.target as HTMLElement;
    if (event.button !== 0 || target.closest(".key, .row-label, .event-marker")) return;
    event.preventDefault();
    tracks.setPointerCapture(event.pointerId);
    if (target.closest(".row-track")) {
      const element = el("div", { class: "box-select", id: "key-box" });
      box = {
        pointer: event.pointerId,
        x: event.clientX,
        y: event.clientY,
        additive: event.shiftKey,
        moved: false,
        element,
      };
      return;
    }
    scrub = event.pointerId;
    scrubTo(event.clientX);
  });
  tracks.addEventListener("pointermove", (event) => {
    if (scrub === event.pointerId) scrubTo(event.clientX);
    const b = box;
    if (!b || b.pointer !== event.pointerId) return;
    if (!b.moved && Math.hypot(event.clientX - b.x, event.clientY - b.y) < CLICK_SLOP) return;
    b.moved = true;
    const origin = tracks.getBoundingClientRect();
    const [left, right] = [Math.min(b.x, event.clientX), Math.max(b.x, event.clientX)];
    const [top, bottom] = [Math.min(b.y, event.clientY), Math.max(b.y, event.clientY)];
    Object.assign(b.element.style, {
      left: `${left - origin.left}px`,
      top: `${top - origin.top}px`,
      width: `${right - left}px`,
      height: `${bottom - top}px`,
    });
    if (!b.element.isConnected) tracks.append(b.element);
  });
  const endBox = (event: PointerEvent) => {
    const b = box;
    if (!b || b.pointer !== event.pointerId) return;
    box = undefined;
    b.element.remove();
    if (!b.moved) {
      // A click on empty track: nothing selected, the playhead there.
      animateState.selection = [];
      animateState.selectedEvent = undefined;
      scrubTo(event.clientX);
      animateState.changed();
      return;
    }
    const [left, right] = [Math.min(b.x, event.clientX), Math.max(b.x, event.clientX)];
    const [top, bottom] = [Math.min(b.y, event.clientY), Math.max(b.y, event.clientY)];
    const hit: KeyRef[] = [];
    for (const d of rows.querySelectorAll<HTMLElement>(".key")) {
      const r = d.getBoundingClientRect();
      if (r.right < left || r.left > right || r.bottom < top || r.top > bottom) continue;
      hit.push(...(diamondKeys.get(d) ?? []));
    }
    const base = b.additive ? animateState.selection : [];
    animateState.selection = [...base, ...hit.filter((k) => !base.some((s) => sameKey(s, k)))];
    animateState.changed();
  };
  const endScrub = (event: PointerEvent) => {
    if (scrub === event.pointerId) scrub = undefined;
    endBox(event);
  };
  tracks.addEventListener("pointerup", endScrub);
  tracks.addEventListener("pointercancel", endScrub);

  // Key drags.
  let drag:
    | {
        pointer: number;
        x: number;
        start: AnimationJson;
        keys: KeyRef[];
        frames: number;
        open: boolean;
        /** A plain click on a key already selected selects it alone (on release, so a drag moves them all). */
        alone: KeyRef[] | undefined;
      }
    | undefined;
  const press = (event: PointerEvent, refs: KeyRef[]) => {
    if (event.button !== 0) return;
    event.preventDefault();
    event.stopPropagation();
    const all = refs.every(selected);
    if (event.shiftKey) {
      animateState.selection = all
        ? animateState.selection.filter((s) => !refs.some((r) => sameKey(r, s)))
        : [...animateState.selection, ...refs.filter((r) => !selected(r))];
    } else if (!all) animateState.selection = [...refs];
    animateState.changed();
    const start = mode.animation();
    if (!start || animateState.selection.length === 0) return;
    // The rows are rebuilt as the keys move: the sheet holds the capture, the window listens.
    sheet.setPointerCapture(event.pointerId);
    drag = {
      pointer: event.pointerId,
      x: event.clientX,
      start,
      keys: [...animateState.selection],
      frames: 0,
      open: false,
      alone: all && !event.shiftKey && animateState.selection.length > refs.length ? refs : undefined,
    };
  };
  const move = (event: PointerEvent) => {
    const d = drag;
    if (!d || event.pointerId !== d.pointer) return;
    const dx = event.clientX - d.x;
    if (!d.open && Math.abs(dx) < CLICK_SLOP) return;
    // The earliest selected key stops at frame 0 (the keys keep their spacing).
    const first = Math.min(...d.keys.map((k) => Math.round(k.time * animateState.fps)));
    const shift = Math.max(-first, Math.round(dx / perFrame));
    if (shift === d.frames && d.open) return;
    if (!d.open) {
      d.open = true;
      session.begin(`Move ${d.keys.length === 1 ? "key" : `${d.keys.length} keys`}`);
    }
    d.frames = shift;
    const fps = animateState.fps;
    const { animation, moved } = moveKeys(d.start, d.keys, shift / fps, fps);
    writeAnimation(session, animation);
    animateState.selection = moved;
    animateState.changed();
  };
  const finish = (cancelled: boolean) => {
    const d = drag;
    if (!d) return;
    drag = undefined;
    if (!d.open) {
      if (d.alone && !cancelled) {
        animateState.selection = [...d.alone];
        animateState.changed();
      }
      return;
    }
    if (cancelled) {
      session.cancel();
      animateState.selection = d.keys;
    } else session.commit();
    animateState.changed();
  };
  const release = (event: PointerEvent) => {
    if (drag && event.pointerId === drag.pointer) finish(event.type === "pointercancel");
  };
  window.addEventListener("pointermove", move);
  window.addEventListener("pointerup", release);
  window.addEventListener("pointercancel", release);
  window.addEventListener("keydown", (event) => {
    if (drag && event.key === "Escape") {
      event.preventDefault();
      event.stopImmediatePropagation();
      finish(true);
    }
  });

  const refresh = () => render();
  new ResizeObserver(() => {
    built = "";
    refresh();
  }).observe(tracks);
  animateState.onChange(refresh);
  session.onChange(refresh);
  refresh();
  return { frameX: (frame) => labelWidth + xOf(frame) };
}

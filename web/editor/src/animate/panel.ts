// The timeline panel under the viewport (shown in animate mode): the Animations list on
// the left, with the playback speed, the play range and events under it; on the right a
// bar of one row (frame stepping, play, the frame, loop, auto-key, Key, copy and paste;
// it scrolls sideways where the panel is narrower), the key inspector's row while keys
// are selected, and the dopesheet. The keyboard: K keys the selected bones, `,` and `.`
// step a frame, Delete removes the selected keys, Ctrl/Cmd+C copies them, Ctrl/Cmd+V
// pastes at the playhead, Shift+Ctrl/Cmd+V pastes mirrored.
import "./animate.css";
import { el } from "../dom.js";
import { shortcut, typing } from "../keys.js";
import { swapSide } from "../mirror.js";
import { createAnimationsPanel, type StatusSink } from "./animations-panel.js";
import { AUTO_KEY_OFF, dropPending, keyBones, setEditStatus } from "./bone-edit.js";
import { addEvent, eventNames, writeAnimation, writeStep } from "./doc.js";
import { createKeyInspector } from "./key-inspector.js";
import { type AnimateMode, type AnimateModeOptions, createAnimateMode } from "./mode.js";
import {
  addEventKey,
  type ClipboardKey,
  copyKeys,
  deleteEventKey,
  deleteKeys,
  durationOf,
  keyAt,
  pasteKeys,
} from "./model.js";
import { animateState } from "./state.js";
import { createDopesheet } from "./timeline.js";

export interface TimelineOptions extends AnimateModeOptions {
  status: StatusSink;
  /** The bones selected in the viewport and the tree (by index into session.bones()). */
  selection(): readonly number[];
}

/**
 * A one-row bar wider than its panel scrolls sideways: by its scrollbar, a sideways wheel
 * or touchpad, and (over it) the plain wheel too.
 */
function scrollsSideways(row: HTMLElement): void {
  row.addEventListener(
    "wheel",
    (event) => {
      if (event.ctrlKey || event.deltaX !== 0 || row.scrollWidth <= row.clientWidth) return;
      event.preventDefault();
      row.scrollLeft += event.deltaY;
    },
    { passive: false },
  );
}

export const FRAME_BACK_KEY = ",";
export const FRAME_NEXT_KEY = ".";

export function createTimeline(root: HTMLElement, options: TimelineOptions): AnimateMode {
  const { session, status } = options;
  const mode = createAnimateMode(options);
  setEditStatus(status);
  const side = el("div", { class: "timeline-side" });
  const bar = el("div", { class: "timeline-bar", role: "toolbar", "aria-label": "Timeline" });
  const main = el("div", { class: "timeline-main" }, bar);
  root.append(side, main);
  root.hidden = true;
  createAnimationsPanel(side, session, mode, status);

  const button = (id: string, text: string, title: string, action: () => void) => {
    const b = el("button", { type: "button", id, title }, text);
    b.addEventListener("click", action);
    return b;
  };
  const step = (frames: number) => {
    const a = mode.animation();
    if (!a) return;
    mode.seek(Math.max(0, Math.min(durationOf(a), (animateState.frame + frames) / animateState.fps)));
  };
  const frame = el("input", {
    type: "text",
    id: "timeline-frame",
    class: "text-input frame-input",
    inputmode: "numeric",
    autocomplete: "off",
    "aria-label": "Frame",
  });
  frame.addEventListener("keydown", (event) => {
    if (event.key !== "Enter") return;
    const f = Number(frame.value);
    if (Number.isFinite(f)) mode.seek(f / animateState.fps);
    frame.select();
  });
  frame.addEventListener("blur", () => (frame.value = String(animateState.frame)));
  const total = el("span", { class: "frame-total", id: "timeline-total" });
  const toggle = (id: string, text: string, title: string, get: () => boolean, set: (on: boolean) => void) => {
    const b = el("button", { type: "button", id, title, class: "toggle", "aria-pressed": String(get()) }, text);
    b.addEventListener("click", () => {
      set(!get());
      animateState.changed();
    });
    return b;
  };
  const loop = toggle(
    "timeline-loop",
    "Loop",
    "Loop playback (view state, not saved)",
    () => animateState.loop,
    (on) => {
      animateState.loop = on;
      session.refreshView();
    },
  );
  const autoKey = toggle(
    "auto-key",
    "Auto-key",
    "Edits write keys at once (off: they wait until K)",
    () => animateState.autoKey,
    (on) => {
      animateState.autoKey = on;
      if (on) dropPending(session);
    },
  );
  const play = button("timeline-play", "Play", "Play / pause (Space)", () => mode.togglePlay());
  // Speed and play range: view state, as Spine's.
  const small = (id: string, label: string, title: string, apply: (value: string) => void) => {
    const input = el("input", {
      type: "text",
      id,
      class: "text-input frame-input range-field",
      inputmode: "decimal",
      autocomplete: "off",
      "aria-label": label,
      title,
    });
    const commit = () => apply(input.value.trim());
    input.addEventListener("keydown", (event) => {
      if (event.key === "Enter") commit();
    });
    input.addEventListener("blur", commit);
    return input;
  };
  const speed = small("timeline-speed", "Speed", "Playback speed (1: as keyed)", (v) => {
    const n = Number(v);
    if (v !== "" && Number.isFinite(n) && n > 0) animateState.speed = n;
    if (animateState.playing) options.player.speed = animateState.speed;
    animateState.changed();
  });
  const frameOrNone = (v: string) =>
    v === "" || !Number.isFinite(Number(v)) ? undefined : Math.max(0, Math.round(Number(v)));
  const rangeIn = small("range-in", "Play from frame", "Play range: first frame (empty: the start)", (v) => {
    animateState.rangeIn = frameOrNone(v);
    animateState.changed();
  });
  const rangeOut = small("range-out", "Play to frame", "Play range: last frame (empty: the end)", (v) => {
    animateState.rangeOut = frameOrNone(v);
    animateState.changed();
  });
  const eventName = el("input", {
    type: "text",
    id: "event-name",
    class: "text-input event-name-input",
    autocomplete: "off",
    spellcheck: "false",
    placeholder: "event",
    "aria-label": "Event name",
  });
  const addEventAt = () => {
    const a = mode.animation();
    const name = eventName.value.trim();
    if (!a || name === "") {
      status.error("Add event: name it first");
      return;
    }
    // A new name is defined in the same undo step as its key.
    session.begin(`Add event ${name}`);
    const defined = eventNames(session.editor).includes(name) || addEvent(session, name) !== undefined;
    if (defined) writeAnimation(session, addEventKey(a, name, animateState.time));
    session.commit();
    if (defined) {
      animateState.selectedEvent = { name, time: animateState.time };
      animateState.changed();
    }
  };
  eventName.addEventListener("keydown", (event) => {
    if (event.key === "Enter") addEventAt();
  });
  bar.append(
    button("frame-prev", "◀", `Previous frame (${FRAME_BACK_KEY})`, () => step(-1)),
    play,
    button("frame-next", "▶", `Next frame (${FRAME_NEXT_KEY})`, () => step(1)),
    el("label", { class: "field-label frame-label", for: frame.id }, "Frame"),
    frame,
    total,
    loop,
    autoKey,
    button("key-bones", "Key", "Key the selected bones at the playhead (K)", () => key()),
    button("keys-copy", "Copy", "Copy the selected keys (Ctrl/⌘+C)", () => copy()),
    button("keys-paste", "Paste", "Paste at the playhead onto the selected bones (Ctrl/⌘+V)", () => paste(false)),
    button(
      "keys-paste-mirrored",
      "Paste mirrored",
      "Paste onto the other side's bones, values mirrored (Shift+Ctrl/⌘+V)",
      () => paste(true),
    ),
  );
  // Playback settings and events under the Animations list (the bar stays one line).
  side.append(
    el(
      "div",
      { class: "timeline-settings" },
      el("h3", { class: "timeline-heading" }, "Playback"),
      el("div", { class: "settings-row" }, el("label", { class: "field-label", for: speed.id }, "Speed"), speed),
      el(
        "div",
        { class: "settings-row" },
        el("label", { class: "field-label", for: rangeIn.id }, "Range"),
        rangeIn,
        el("span", { class: "frame-total" }, "–"),
        rangeOut,
      ),
      el("h3", { class: "timeline-heading" }, "Events"),
      el(
        "div",
        { class: "settings-row" },
        eventName,
        button("event-add", "Add", "Add the named event at the playhead (defined if new)", addEventAt),
      ),
    ),
  );
  // The key inspector is a row of its own under the bar (shown while keys are selected).
  createKeyInspector(main, session, mode);
  createDopesheet(main, session, mode);
  for (const row of main.querySelectorAll<HTMLElement>(".timeline-bar, .key-inspector")) scrollsSideways(row);

  const selectedBones = () => options.selection().flatMap((i) => session.bones()[i] ?? []);
  const report = (r: { message?: string; error?: boolean }) => {
    if (r.message) (r.error ? status.error : status.info)(r.message);
  };
  const key = () => report(keyBones(session, selectedBones()));

  let clipboard: ClipboardKey[] = [];
  /** Copies the selected keys, or else the selected bones' keys at the playhead. */
  const copy = () => {
    const a = mode.animation();
    if (!a) return;
    let refs = animateState.selection;
    if (refs.length === 0) {
      const names = new Set(selectedBones().map((b) => b.name));
      refs = (["rotate", "translate", "scale", "shear"] as const).flatMap((property) =>
        [...names].flatMap((bone) => {
          const ref = { bone, property, time: animateState.time };
          return keyAt(a, ref) ? [ref] : [];
        }),
      );
    }
    clipboard = copyKeys(a, refs);
    if (clipboard.length === 0) status.error("Copy: select keys (or bones with keys at the playhead) first");
    else status.info(`Copied ${clipboard.length === 1 ? "1 key" : `${clipboard.length} keys`}`);
  };
  const paste = (mirrored: boolean) => {
    const a = mode.animation();
    if (!a || clipboard.length === 0) {
      status.error("Paste: copy keys first");
      return;
    }
    const names = session.bones().map((b) => b.name);
    const from = new Set(clipboard.map((k) => k.bone));
    const targets = selectedBones().map((b) => b.name);
    // Mirrored: each copied bone's other side (the same bone when its name has no side).
    // Plain: the copied bone's keys onto each selected bone when one bone was copied,
    // else onto the same bones.
    const target = (bone: string): readonly string[] => {
      if (mirrored) {
        const other = swapSide(bone) ?? bone;
        return names.includes(other) ? [other] : [];
      }
      return from.size === 1 && targets.length > 0 ? targets : [bone];
    };
    const { animation, written } = pasteKeys(a, clipboard, animateState.time, animateState.fps, target, mirrored);
    if (written.length === 0) {
      status.error("Paste: no bone to paste onto");
      return;
    }
    session.begin(mirrored ? "Paste keys mirrored" : "Paste keys");
    writeAnimation(session, animation);
    session.commit();
    animateState.selection = written;
    animateState.changed();
    status.info(`Pasted ${written.length === 1 ? "1 key" : `${written.length} keys`}${mirrored ? " mirrored" : ""}`);
  };
  const removeKeys = () => {
    const a = mode.animation();
    if (!a) return;
    const chosen = animateState.selectedEvent;
    if (animateState.selection.length === 0 && chosen) {
      writeStep(session, `Delete event ${chosen.name}`, deleteEventKey(a, chosen.name, chosen.time));
      animateState.selectedEvent = undefined;
      animateState.changed();
      return;
    }
    const count = animateState.selection.length;
    session.begin(count === 1 ? "Delete key" : `Delete ${count} keys`);
    writeAnimation(session, deleteKeys(a, animateState.selection));
    session.commit();
    animateState.selection = [];
    animateState.changed();
  };

  // Before the editor's own Delete (the bone) and the window's other keys.
  window.addEventListener(
    "keydown",
    (event) => {
      if (!mode.active || typing(event.target) || document.querySelector("dialog[open]")) return;
      const mod = event.ctrlKey || event.metaKey;
      const k = event.key.toLowerCase();
      const deletable = animateState.selection.length > 0 || animateState.selectedEvent !== undefined;
      if ((event.key === "Delete" || event.key === "Backspace") && !mod && deletable) {
        event.preventDefault();
        event.stopImmediatePropagation();
        removeKeys();
      } else if (mod && !event.altKey && k === "c" && !event.shiftKey) {
        event.preventDefault();
        copy();
      } else if (mod && !event.altKey && k === "v") {
        event.preventDefault();
        paste(event.shiftKey);
      } else if (shortcut(event) && k === "k") {
        event.preventDefault();
        key();
      } else if (shortcut(event) && (event.key === FRAME_BACK_KEY || event.key === FRAME_NEXT_KEY)) {
        event.preventDefault();
        step(event.key === FRAME_BACK_KEY ? -1 : 1);
      }
    },
    { capture: true },
  );

  const update = () => {
    root.hidden = !mode.active;
    const a = mode.animation();
    if (document.activeElement !== frame) frame.value = String(animateState.frame);
    total.textContent = a ? `/ ${Math.round(durationOf(a) * animateState.fps)}` : "";
    play.textContent = animateState.playing ? "Pause" : "Play";
    const show = (input: HTMLInputElement, value: string) => {
      if (document.activeElement !== input) input.value = value;
    };
    show(speed, String(animateState.speed));
    show(rangeIn, animateState.rangeIn === undefined ? "" : String(animateState.rangeIn));
    show(rangeOut, animateState.rangeOut === undefined ? "" : String(animateState.rangeOut));
    if (animateState.selectedEvent && !a?.events?.some((e) => e.name === animateState.selectedEvent?.name)) {
      animateState.selectedEvent = undefined;
    }
    loop.setAttribute("aria-pressed", String(animateState.loop));
    autoKey.setAttribute("aria-pressed", String(animateState.autoKey));
    root.classList.toggle("pending", animateState.pending.size > 0);
    if (animateState.pending.size > 0) root.title = AUTO_KEY_OFF;
    else root.removeAttribute("title");
  };
  animateState.onChange(update);
  update();
  return mode;
}

// The Animations list (the timeline panel's left column): the document's animations,
// click one to put it on the timeline; New, Duplicate, Delete; the chosen one's name
// (renamed on Enter or blur), length in seconds and frame rate. Each change is one undo
// step. Names are text, never HTML.
import { el } from "../dom.js";
import { numberField } from "../number-field.js";
import type { EditSession } from "../session.js";
import { animationNames, deleteAnimation, readAnimation, renameAnimation, writeAnimation, writeStep } from "./doc.js";
import type { AnimateMode } from "./mode.js";
import { type AnimationJson, durationOf, fpsOf } from "./model.js";
import { animateState } from "./state.js";

export interface StatusSink {
  info(text: string): void;
  error(text: string): void;
}

function freeName(taken: readonly string[], base: string): string {
  if (!taken.includes(base)) return base;
  for (let i = 2; ; i++) if (!taken.includes(`${base} ${i}`)) return `${base} ${i}`;
}

export function createAnimationsPanel(
  root: HTMLElement,
  session: EditSession,
  mode: AnimateMode,
  status: StatusSink,
): void {
  const list = el("ul", { class: "animation-list", id: "animation-list", role: "listbox", "aria-label": "Animations" });
  const add = el(
    "button",
    { type: "button", id: "animation-new", title: "A new, empty animation (1 s, 30 fps)" },
    "New",
  );
  const duplicate = el("button", { type: "button", id: "animation-duplicate" }, "Duplicate");
  const remove = el("button", { type: "button", id: "animation-delete" }, "Delete");
  const name = el("input", {
    type: "text",
    id: "animation-name",
    class: "text-input",
    autocomplete: "off",
    spellcheck: "false",
    "aria-label": "Animation name",
  });

  const chosen = () => mode.animation();
  /** Writes the chosen animation changed by `change` (one undo step). */
  const edit = (change: (a: AnimationJson) => void) => {
    const chosenNow = chosen();
    if (!chosenNow) return;
    const a = structuredClone(chosenNow);
    change(a);
    writeAnimation(session, a);
  };
  const length = numberField({
    id: "animation-length",
    label: "Length",
    step: 0.01,
    digits: 3,
    title: "The animation's length in seconds (drag to change)",
    begin: () => session.begin("Animation length"),
    apply: (v) => edit((a) => (a.duration = Math.max(0, v))),
    end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
    commit: (v) => {
      session.begin("Animation length");
      edit((a) => (a.duration = Math.max(0, v)));
      session.commit();
    },
  });
  const fps = numberField({
    id: "animation-fps",
    label: "FPS",
    step: 0.1,
    digits: 0,
    title: "Frames per second of the timeline's grid (the player ignores it)",
    begin: () => session.begin("Animation frame rate"),
    apply: (v) => edit((a) => (a.fps = Math.max(1, Math.round(v)))),
    end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
    commit: (v) => {
      session.begin("Animation frame rate");
      edit((a) => (a.fps = Math.max(1, Math.round(v))));
      session.commit();
    },
  });

  add.addEventListener("click", () => {
    const fresh = freeName(animationNames(session), "animation");
    if (writeStep(session, `New animation ${fresh}`, { name: fresh, duration: 1, fps: 30 })) {
      mode.choose(fresh);
      status.info(`New animation ${fresh}`);
    }
  });
  duplicate.addEventListener("click", () => {
    const a = chosen();
    if (!a) return;
    const copy = { ...a, name: freeName(animationNames(session), `${a.name} copy`) };
    if (writeStep(session, `Duplicate ${a.name}`, copy)) mode.choose(copy.name);
  });
  remove.addEventListener("click", () => {
    const a = chosen();
    if (!a) return;
    if (deleteAnimation(session, a.name)) mode.choose(animationNames(session)[0]);
  });
  const rename = () => {
    const a = chosen();
    const next = name.value.trim();
    if (!a || next === a.name) return;
    if (next === "") {
      name.value = a.name;
      return;
    }
    if (renameAnimation(session, a.name, next)) mode.choose(next);
    else name.value = a.name;
  };
  name.addEventListener("keydown", (event) => {
    if (event.key === "Enter") rename();
    if (event.key === "Escape") {
      name.value = chosen()?.name ?? "";
      name.blur();
    }
  });
  name.addEventListener("blur", rename);

  root.append(
    el("div", { class: "timeline-side-head" }, el("h3", { class: "timeline-heading" }, "Animations"), add),
    list,
    el(
      "div",
      { class: "animation-props" },
      el("div", { class: "field" }, el("label", { class: "field-label", for: name.id }, "Name"), name),
      el("div", { class: "number-grid" }, length.element, fps.element),
      el("div", { class: "button-row" }, duplicate, remove),
    ),
  );

  const update = () => {
    const names = animationNames(session);
    const selected = animateState.animation;
    const rows = names.map((n) => {
      const row = el("li", {
        role: "option",
        class: "animation-row",
        "aria-selected": String(n === selected),
        tabindex: "0",
      });
      row.textContent = n;
      row.dataset.name = n;
      row.addEventListener("click", () => mode.choose(n));
      row.addEventListener("keydown", (event) => {
        if (event.key === "Enter" || event.key === " ") {
          event.preventDefault();
          mode.choose(n);
        }
      });
      return row;
    });
    const same =
      list.children.length === rows.length &&
      rows.every((r, i) => {
        const old = list.children[i] as HTMLElement | undefined;
        return (
          old?.dataset.name === r.dataset.name && old?.getAttribute("aria-selected") === r.getAttribute("aria-selected")
        );
      });
    if (!same) list.replaceChildren(...rows);
    const a = selected === undefined ? undefined : readAnimation(session.editor, selected);
    if (document.activeElement !== name) name.value = a?.name ?? "";
    name.disabled = !a;
    duplicate.disabled = !a;
    remove.disabled = !a;
    length.show(a ? durationOf(a) : undefined);
    fps.show(a ? fpsOf(a) : undefined);
  };
  animateState.onChange(update);
  update();
}

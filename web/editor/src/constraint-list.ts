// What the IK and transform sections of the Constraints panel share: reading a bone
// selection as the bones to constrain and their target, the list of constraints (a
// listbox: click or arrows select one, names are text, never markup), a scrubbing number
// field whose drag or typed value is one undo step, and how a mix reads.
import type { EditorBone } from "@gelenk/core";
import { el } from "./dom.js";
import { type NumberField, numberField } from "./number-field.js";
import type { EditSession } from "./session.js";

/** Where a section reports what its Add button did or why it did nothing (the status bar). */
export interface ConstraintsStatus {
  info(text: string): void;
  error(text: string): void;
}

/** How an Add button names itself and what it asks for, in its error messages. */
export interface AddWording {
  /** "Add IK" */
  action: string;
  /** "the chain and then its target" */
  needs: string;
  /** "the chain’s bones" */
  members: string;
}

/**
 * A bone selection (indices into `bones`, in the order they were selected) as the bones to
 * constrain and their target (selected last), or why it is not one.
 */
export function membersAndTarget(
  bones: readonly EditorBone[],
  selection: readonly number[],
  wording: AddWording,
): { members: EditorBone[]; target: EditorBone } | { error: string } {
  const picked = selection.flatMap((i) => bones[i] ?? []);
  const target = picked.at(-1);
  if (!target || picked.length < 2) {
    const { action, needs, members } = wording;
    return {
      error:
        picked.length === 1
          ? `${action} needs ${needs}: select ${members}, then Shift-click the target “${target?.name}” last`
          : `${action} needs a selection: select ${members}, then Shift-click the target bone last`,
    };
  }
  return { members: picked.slice(0, -1), target };
}

/** The first of `members` that `target` hangs below (it would chase itself), if any. */
export function memberAbove(
  bones: readonly EditorBone[],
  target: EditorBone,
  members: readonly EditorBone[],
): EditorBone | undefined {
  const ids = new Set(members.map((b) => b.id));
  const byId = new Map(bones.map((b) => [b.id, b]));
  for (let up = target.parent; up !== undefined; up = byId.get(up)?.parent) {
    if (ids.has(up)) return byId.get(up);
  }
  return undefined;
}

/** What every constraint in a list has. */
export interface Listed {
  id: number;
  name: string;
}

export interface ConstraintListOptions<T extends Listed> {
  /** The list element's id; each row gets `data-constraint-id`. */
  id: string;
  label: string;
  /** The icon's class (beside `tree-icon`). */
  icon: string;
  items(): T[];
  /** The text after the name, and the row's tooltip. */
  detail(item: T): string;
  title(item: T): string;
  /** A row was picked (click, Enter, Space, ↑/↓). */
  choose(id: number): void;
}

export interface ConstraintList {
  readonly element: HTMLUListElement;
  /** Redraws the rows, `selected` highlighted (and the one keyboard focus enters). */
  show(selected: number | undefined): void;
}

export function constraintList<T extends Listed>(options: ConstraintListOptions<T>): ConstraintList {
  const list = el("ul", { class: "constraints", id: options.id, role: "listbox", "aria-label": options.label });
  const row = (item: T, selected: number | undefined, first: boolean): HTMLElement => {
    const li = el("li", {
      class: "constraint",
      role: "option",
      tabindex: item.id === selected || (selected === undefined && first) ? "0" : "-1",
      "data-constraint-id": String(item.id),
      "aria-selected": String(item.id === selected),
    });
    const name = el("span", { class: "constraint-name" });
    name.textContent = item.name;
    const detail = el("span", { class: "constraint-detail" });
    detail.textContent = options.detail(item);
    li.append(el("span", { class: `tree-icon ${options.icon}`, "aria-hidden": "true" }), name, detail);
    li.title = options.title(item);
    li.addEventListener("click", () => options.choose(item.id));
    li.addEventListener("keydown", (event) => {
      const all = options.items();
      const at = all.findIndex((k) => k.id === item.id);
      const to = event.key === "ArrowDown" ? all[at + 1] : event.key === "ArrowUp" ? all[at - 1] : undefined;
      const next = event.key === "Enter" || event.key === " " ? item : to;
      if (!next) return;
      event.preventDefault();
      options.choose(next.id);
      list.querySelector<HTMLElement>(`[data-constraint-id="${next.id}"]`)?.focus();
    });
    return li;
  };
  const show = (selected: number | undefined) => {
    list.replaceChildren(...options.items().map((item, i) => row(item, selected, i === 0)));
  };
  return { element: list, show };
}

export interface StepFieldOptions {
  id: string;
  label: string;
  step: number;
  digits: number;
  title?: string;
  /** The undo step's label for the selected constraint, or undefined when none is selected. */
  undoLabel(): string | undefined;
  /** Applies a value (clamp it here if it has a range). */
  set(value: number): void;
}

/** A scrubbing field on a constraint: a drag, or a typed value, is one undo step. */
export function stepField(session: EditSession, options: StepFieldOptions): NumberField {
  return numberField({
    id: options.id,
    label: options.label,
    step: options.step,
    digits: options.digits,
    title: options.title,
    begin: () => {
      const label = options.undoLabel();
      if (label) session.begin(label);
    },
    apply: (value) => {
      if (options.undoLabel()) options.set(value);
    },
    end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
    commit: (value) => {
      const label = options.undoLabel();
      if (!label) return;
      session.begin(label);
      options.set(value);
      session.commit();
    },
  });
}

export const clampMix = (value: number): number => Math.min(1, Math.max(0, value));

/** A mix as the lists show it: "1", "0.5", "0.25". */
export function formatMix(mix: number): string {
  return Number.isInteger(mix) ? String(mix) : mix.toFixed(2).replace(/0+$/, "");
}

// The Constraints panel: the document's IK constraints (name, type, mix, bend), the
// selected one's fields, and "Add IK", which makes a constraint from the bone selection.
// The convention: select the chain's bones (each the child of the one before; in any
// order), then Shift-click the target bone last. One chain bone makes an aim IK, two a
// two-bone IK, three or more a CCD chain. Every change goes through the session, so it is
// one undo step (a mix scrub too).
import type { EditorBone, EditorIk } from "@gelenk/core";
import { freeName } from "./bone-tool.js";
import { el, renameField } from "./dom.js";
import { numberField } from "./number-field.js";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";

type IkKind = EditorIk["kind"];
type Bend = EditorIk["bend"];

/** Where the panel reports what "Add IK" did or why it did nothing (the status bar). */
export interface ConstraintsStatus {
  info(text: string): void;
  error(text: string): void;
}

const KIND_LABELS: Record<string, string> = {
  aim: "Aim",
  twoBone: "Two-bone",
  ccd: "CCD",
  fabrik: "FABRIK",
};

const kindLabel = (kind: string): string => KIND_LABELS[kind] ?? kind;

export const ADD_IK_HINT =
  "Select the chain (bones one below the other), then Shift-click the target last and Add IK: " +
  "1 bone aims, 2 make a two-bone IK, 3 or more a CCD chain.";

/** An IK to make from a selection: the chain parent first, the target, the kind. */
export interface IkPlan {
  chain: EditorBone[];
  target: EditorBone;
  kind: IkKind;
}

/**
 * The IK a bone selection (indices into `bones`, in the order they were selected) asks
 * for: the last selected bone is the target, the others form the chain, which must be one
 * parent-to-child line (selected in any order) that the target does not hang below.
 */
export function ikFromSelection(
  bones: readonly EditorBone[],
  selection: readonly number[],
): IkPlan | { error: string } {
  const picked = selection.flatMap((i) => bones[i] ?? []);
  const target = picked.at(-1);
  if (!target || picked.length < 2) {
    return {
      error:
        picked.length === 1
          ? `Add IK needs the chain and then its target: select the chain’s bones, then Shift-click the target “${target?.name}” last`
          : "Add IK needs a selection: select the chain’s bones, then Shift-click the target bone last",
    };
  }
  const members = picked.slice(0, -1);
  const ids = new Set(members.map((b) => b.id));
  // The chain's top is the one bone whose parent is not in it; from there each bone has
  // exactly one child in the chain.
  const tops = members.filter((b) => b.parent === undefined || !ids.has(b.parent));
  const chain: EditorBone[] = [];
  let next = tops.length === 1 ? tops[0] : undefined;
  while (next) {
    chain.push(next);
    const at: EditorBone = next;
    const children = members.filter((b) => b.parent === at.id);
    next = children.length === 1 ? children[0] : undefined;
  }
  if (chain.length !== members.length) {
    const names = members.map((b) => `“${b.name}”`).join(", ");
    return {
      error: `The chain ${names} is not one line of bones: select bones that hang one below the other (then the target last)`,
    };
  }
  // The target must not move with the chain (the solve would chase its own target).
  const byId = new Map(bones.map((b) => [b.id, b]));
  for (let up = target.parent; up !== undefined; up = byId.get(up)?.parent) {
    if (ids.has(up)) {
      return {
        error: `The target “${target.name}” hangs below the chain’s “${byId.get(up)?.name}”: pick a target outside the chain (e.g. a child of the root)`,
      };
    }
  }
  const kind: IkKind = chain.length === 1 ? "aim" : chain.length === 2 ? "twoBone" : "ccd";
  return { chain, target, kind };
}

/** Fills `root` (below its title) with the constraint list, the selected one's fields and Add IK. */
export function createConstraintsPanel(
  root: HTMLElement,
  session: EditSession,
  view: OverlayView,
  status: ConstraintsStatus,
): void {
  const addButton = el(
    "button",
    { type: "button", id: "add-ik", class: "panel-action", title: `Add IK: ${ADD_IK_HINT}` },
    "Add IK",
  );
  root.querySelector(".sidebar-title")?.append(addButton);
  const hint = el("p", { class: "hint", id: "constraints-hint" }, ADD_IK_HINT);
  const list = el("ul", { class: "constraints", id: "ik-list", role: "listbox", "aria-label": "IK constraints" });
  const empty = el("p", { class: "hint", id: "constraints-empty" }, "No constraints yet.");

  let selectedId: number | undefined;
  const iks = (): EditorIk[] => session.editor.iks();
  const selected = (): EditorIk | undefined => iks().find((k) => k.id === selectedId);

  const nameInput = el("input", {
    type: "text",
    id: "ik-name",
    class: "text-input",
    autocomplete: "off",
    spellcheck: "false",
    "aria-label": "Constraint name",
  });
  renameField(
    nameInput,
    selected,
    (ik, name) => session.run((e) => e.renameIk(ik.id, name)),
    () => update(),
  );

  const clampMix = (value: number) => Math.min(1, Math.max(0, value));
  const mix = numberField({
    id: "ik-mix",
    label: "Mix",
    step: 0.01,
    digits: 2,
    title: "Drag to change the mix: 0 keeps the bones’ own pose, 1 is the full solve (Shift ×10, Alt ×0.1)",
    begin: () => {
      const ik = selected();
      if (ik) session.begin(`Set mix of ${ik.name}`);
    },
    apply: (value) => {
      const ik = selected();
      if (ik) session.run((e) => e.setIkMix(ik.id, clampMix(value)));
    },
    end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
    commit: (value) => {
      const ik = selected();
      if (!ik) return;
      session.begin(`Set mix of ${ik.name}`);
      session.run((e) => e.setIkMix(ik.id, clampMix(value)));
      session.commit();
      update();
    },
  });

  const bend = el(
    "select",
    { id: "ik-bend", class: "select", title: "Which way the middle joint of a two-bone IK bends" },
    el("option", { value: "positive" }, "Positive"),
    el("option", { value: "negative" }, "Negative"),
  );
  bend.addEventListener("change", () => {
    const ik = selected();
    const value: Bend | undefined =
      bend.value === "negative" ? "negative" : bend.value === "positive" ? "positive" : undefined;
    if (!ik || !value || value === ik.bend) return;
    session.begin(`Set bend of ${ik.name}`);
    session.run((e) => e.setIkBend(ik.id, value));
    session.commit();
  });

  const chainLine = el("p", { class: "hint constraint-chain", id: "ik-chain" });
  const body = el(
    "div",
    { class: "inspector-body constraint-body", id: "ik-fields" },
    el("div", { class: "field" }, el("label", { class: "field-label", for: nameInput.id }, "Name"), nameInput),
    chainLine,
    el("div", { class: "number-grid" }, mix.element),
    el("div", { class: "field" }, el("label", { class: "field-label", for: bend.id }, "Bend"), bend),
  );
  root.append(hint, list, empty, body);

  const choose = (id: number | undefined) => {
    selectedId = id;
    update();
  };

  const row = (ik: EditorIk, first: boolean): HTMLElement => {
    const item = el("li", {
      class: "constraint",
      role: "option",
      tabindex: ik.id === selectedId || (selectedId === undefined && first) ? "0" : "-1",
      "data-ik-id": String(ik.id),
      "aria-selected": String(ik.id === selectedId),
    });
    // Names are text, never markup.
    const name = el("span", { class: "constraint-name" });
    name.textContent = ik.name;
    const detail = el("span", { class: "constraint-detail" });
    const bendText = ik.kind === "twoBone" ? ` · ${ik.bend === "negative" ? "−" : "+"}` : "";
    detail.textContent = `${kindLabel(ik.kind)} · ${formatMix(ik.mix)}${bendText}`;
    item.append(el("span", { class: "tree-icon ik-icon", "aria-hidden": "true" }), name, detail);
    item.title = `${ik.name}: ${ik.bones.join(" → ")} reach for ${ik.target}`;
    item.addEventListener("click", () => choose(ik.id));
    item.addEventListener("keydown", (event) => {
      const all = iks();
      const at = all.findIndex((k) => k.id === ik.id);
      const to = event.key === "ArrowDown" ? all[at + 1] : event.key === "ArrowUp" ? all[at - 1] : undefined;
      if (event.key === "Enter" || event.key === " ") choose(ik.id);
      else if (to) choose(to.id);
      else return;
      event.preventDefault();
      list.querySelector<HTMLElement>(`[data-ik-id="${selectedId}"]`)?.focus();
    });
    return item;
  };

  const update = () => {
    const all = iks();
    if (selectedId !== undefined && !all.some((k) => k.id === selectedId)) selectedId = undefined;
    list.replaceChildren(...all.map((ik, i) => row(ik, i === 0)));
    empty.hidden = all.length > 0;
    const ik = selected();
    body.hidden = !ik;
    if (document.activeElement !== nameInput) nameInput.value = ik?.name ?? "";
    chainLine.textContent = ik ? `${kindLabel(ik.kind)}: ${ik.bones.join(" → ")} reach for ${ik.target}` : "";
    mix.show(ik?.mix);
    if (ik) bend.value = ik.bend;
    bend.disabled = ik?.kind !== "twoBone";
  };

  addButton.addEventListener("click", () => {
    const plan = ikFromSelection(session.bones(), view.selection);
    if ("error" in plan) {
      status.error(plan.error);
      return;
    }
    const name = freeName(
      "ik",
      iks().map((k) => k.name),
    );
    const change = session.run((e) =>
      e.addIk(
        name,
        plan.kind,
        plan.chain.map((b) => b.id),
        plan.target.id,
      ),
    );
    if (!change) return;
    selectedId = change.created;
    // The target alone stays selected, ready to be dragged (the chain follows it).
    session.selectBone(plan.target.id);
    update();
    const chain = plan.chain.map((b) => b.name).join(" → ");
    status.info(`Added ${kindLabel(plan.kind)} IK “${name}”: ${chain} reach for “${plan.target.name}”`);
  });

  session.onChange((change) => {
    // Another document: its constraints are new ones.
    if (change === "reset") selectedId = undefined;
    update();
  });
  update();
}

function formatMix(mix: number): string {
  return Number.isInteger(mix) ? String(mix) : mix.toFixed(2).replace(/0+$/, "");
}

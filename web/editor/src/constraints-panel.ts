// The Constraints panel: the document's IK constraints (name, type, mix, bend, and
// Spine's stretch, compress, uniform and softness), the selected one's fields, and "Add IK", which makes a constraint from the bone selection.
// The convention: select the chain's bones (each the child of the one before; in any
// order), then Shift-click the target bone last. One chain bone makes an aim IK, two a
// two-bone IK, three or more a CCD chain. Every change goes through the session, so it is
// one undo step (a mix scrub too). The transform constraints' section below it is
// transform-constraints-panel.ts.
import type { EditorBone, EditorIk } from "@gelenk/core";
import { freeName } from "./bone-tool.js";
import {
  type ConstraintsStatus,
  clampMix,
  constraintList,
  formatMix,
  memberAbove,
  membersAndTarget,
  stepField,
} from "./constraint-list.js";
import { el, renameField } from "./dom.js";
import type { OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";
import { createTransformSection } from "./transform-constraints-panel.js";

export type { ConstraintsStatus } from "./constraint-list.js";

type IkKind = EditorIk["kind"];
type Bend = EditorIk["bend"];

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
  const picked = membersAndTarget(bones, selection, {
    action: "Add IK",
    needs: "the chain and then its target",
    members: "the chain’s bones",
  });
  if ("error" in picked) return picked;
  const { members, target } = picked;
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
  const above = memberAbove(bones, target, members);
  if (above) {
    return {
      error: `The target “${target.name}” hangs below the chain’s “${above.name}”: pick a target outside the chain (e.g. a child of the root)`,
    };
  }
  const kind: IkKind = chain.length === 1 ? "aim" : chain.length === 2 ? "twoBone" : "ccd";
  return { chain, target, kind };
}

/** Fills `root` (below its title) with the IK list, the selected one's fields and Add IK, then the transform section. */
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
  const empty = el("p", { class: "hint", id: "constraints-empty" }, "No IK constraints yet.");

  let selectedId: number | undefined;
  const iks = (): EditorIk[] => session.editor.iks();
  const selected = (): EditorIk | undefined => iks().find((k) => k.id === selectedId);
  const list = constraintList({
    id: "ik-list",
    label: "IK constraints",
    icon: "ik-icon",
    items: iks,
    detail: (ik) => {
      const bendText = ik.kind === "twoBone" ? ` · ${ik.bend === "negative" ? "−" : "+"}` : "";
      return `${kindLabel(ik.kind)} · ${formatMix(ik.mix)}${bendText}`;
    },
    title: (ik) => `${ik.name}: ${ik.bones.join(" → ")} reach for ${ik.target}`,
    choose: (id) => choose(id),
  });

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

  const mix = stepField(session, {
    id: "ik-mix",
    label: "Mix",
    step: 0.01,
    digits: 2,
    title: "Drag to change the mix: 0 keeps the bones’ own pose, 1 is the full solve (Shift ×10, Alt ×0.1)",
    undoLabel: () => {
      const ik = selected();
      return ik && `Set mix of ${ik.name}`;
    },
    set: (value) => {
      const ik = selected();
      if (ik) session.run((e) => e.setIkMix(ik.id, clampMix(value)));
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

  const softness = stepField(session, {
    id: "ik-softness",
    label: "Softness",
    step: 0.5,
    digits: 1,
    title:
      "Drag to change the softness: within this distance of full reach the chain slows as it straightens, " +
      "instead of snapping straight (0 is off; Shift ×10, Alt ×0.1)",
    undoLabel: () => {
      const ik = selected();
      return ik && `Set softness of ${ik.name}`;
    },
    set: (value) => {
      const ik = selected();
      if (ik) session.run((e) => e.setIkOptions(ik.id, { softness: Math.max(0, value) }));
    },
  });

  type Option = "stretch" | "compress" | "uniform";
  const option = (key: Option, label: string, title: string) => {
    const box = el("input", { type: "checkbox", id: `ik-${key}` });
    box.addEventListener("change", () => {
      const ik = selected();
      if (!ik) return;
      session.begin(`${box.checked ? "Turn on" : "Turn off"} ${key} of ${ik.name}`);
      session.run((e) => e.setIkOptions(ik.id, { [key]: box.checked }));
      session.commit();
    });
    return { key, box, row: el("label", { class: "field check", title }, box, label) };
  };
  const options = [
    option("stretch", "Stretch", "Scale the bones up so that the tip reaches a target out of reach"),
    option("compress", "Compress", "Scale the bones down for a target closer than they reach"),
    option("uniform", "Uniform", "Stretch and compress scale the bones’ width with their length"),
  ];

  const chainLine = el("p", { class: "hint constraint-chain", id: "ik-chain" });
  const body = el(
    "div",
    { class: "inspector-body constraint-body", id: "ik-fields" },
    el("div", { class: "field" }, el("label", { class: "field-label", for: nameInput.id }, "Name"), nameInput),
    chainLine,
    el("div", { class: "number-grid" }, mix.element, softness.element),
    el("div", { class: "field" }, el("label", { class: "field-label", for: bend.id }, "Bend"), bend),
    el("div", { class: "field-row ik-options" }, ...options.map((o) => o.row)),
  );
  root.append(hint, list.element, empty, body);

  const choose = (id: number | undefined) => {
    selectedId = id;
    update();
  };

  const update = () => {
    const all = iks();
    if (selectedId !== undefined && !all.some((k) => k.id === selectedId)) selectedId = undefined;
    list.show(selectedId);
    empty.hidden = all.length > 0;
    const ik = selected();
    body.hidden = !ik;
    if (document.activeElement !== nameInput) nameInput.value = ik?.name ?? "";
    chainLine.textContent = ik ? `${kindLabel(ik.kind)}: ${ik.bones.join(" → ")} reach for ${ik.target}` : "";
    mix.show(ik?.mix);
    if (ik) bend.value = ik.bend;
    const twoBone = ik?.kind === "twoBone";
    bend.disabled = !twoBone;
    softness.show(twoBone ? ik?.softness : undefined);
    softness.element.hidden = !twoBone;
    // Stretch, compress and uniform scale aim and two-bone chains.
    const scales = twoBone || ik?.kind === "aim";
    for (const o of options) {
      o.box.checked = ik?.[o.key] ?? false;
      o.box.disabled = !scales;
    }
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
  createTransformSection(root, session, view, status);
}

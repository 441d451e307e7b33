// The Constraints panel's Transform section: the document's transform constraints (Spine's:
// the constrained bones follow a target bone's rotation, position, scale and shear, each
// by a mix from 0 to 1, plus offsets, in world or local and absolute or relative mode),
// the selected one's fields, and "Add transform" from the bone selection: the bones
// selected first are constrained, the last selected (the primary selection) is the target,
// as for Add IK. Every edit goes through the session as one undo step (a slider drag and a
// scrub too), so the viewport re-poses at once.
import type { EditorBone, EditorTransform, EditorTransformProps } from "@gelenk/core";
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

export const ADD_TRANSFORM_HINT =
  "Select the bones to constrain, then Shift-click the target last and Add transform: " +
  "the last selected bone is the target, the others follow its rotation, position, scale and shear by the mixes.";

type MixKey = "mixRotate" | "mixX" | "mixY" | "mixScaleX" | "mixScaleY" | "mixShearY";
type OffsetKey = "rotation" | "x" | "y" | "scaleX" | "scaleY" | "shearY";

const MIXES: readonly { key: MixKey; label: string }[] = [
  { key: "mixRotate", label: "Rotate" },
  { key: "mixX", label: "X" },
  { key: "mixY", label: "Y" },
  { key: "mixScaleX", label: "Scale X" },
  { key: "mixScaleY", label: "Scale Y" },
  { key: "mixShearY", label: "Shear Y" },
];

const OFFSETS: readonly { key: OffsetKey; label: string; step: number; digits: number }[] = [
  { key: "rotation", label: "Rotate", step: 0.5, digits: 2 },
  { key: "shearY", label: "Shear Y", step: 0.5, digits: 2 },
  { key: "x", label: "X", step: 0.5, digits: 2 },
  { key: "y", label: "Y", step: 0.5, digits: 2 },
  { key: "scaleX", label: "Scale X", step: 0.01, digits: 3 },
  { key: "scaleY", label: "Scale Y", step: 0.01, digits: 3 },
];

/** A transform constraint to make from a selection. */
export interface TransformPlan {
  bones: EditorBone[];
  target: EditorBone;
}

/**
 * The transform constraint a bone selection (indices into `bones`, in the order they were
 * selected) asks for: the last selected bone is the target, the others are constrained (in
 * selection order); the target must not hang below any of them (it would chase itself).
 */
export function transformFromSelection(
  bones: readonly EditorBone[],
  selection: readonly number[],
): TransformPlan | { error: string } {
  const picked = membersAndTarget(bones, selection, {
    action: "Add transform",
    needs: "the bones to constrain and then the target",
    members: "the bones to constrain",
  });
  if ("error" in picked) return picked;
  const { members, target } = picked;
  const above = memberAbove(bones, target, members);
  if (above) {
    return {
      error: `The target “${target.name}” hangs below “${above.name}”, which it would move: pick a target that none of the constrained bones moves`,
    };
  }
  return { bones: members, target };
}

const modeText = (t: EditorTransform) => `${t.local ? "Local" : "World"}${t.relative ? " · relative" : ""}`;

/** Appends the Transform section to the Constraints panel `root`. */
export function createTransformSection(
  root: HTMLElement,
  session: EditSession,
  view: OverlayView,
  status: ConstraintsStatus,
): void {
  let selectedId: number | undefined;
  const transforms = (): EditorTransform[] => session.editor.transforms();
  const selected = (): EditorTransform | undefined => transforms().find((t) => t.id === selectedId);
  /** Sets properties of the selected constraint as one undo step (or a part of the open one). */
  const set = (props: EditorTransformProps) => {
    const t = selected();
    if (t) session.run((e) => e.setTransform(t.id, props));
  };
  const step = (label: string, props: EditorTransformProps) => {
    const t = selected();
    if (!t) return;
    session.begin(`Set ${label} of ${t.name}`);
    set(props);
    session.commit();
  };

  const addButton = el(
    "button",
    { type: "button", id: "add-transform", class: "panel-action", title: `Add transform: ${ADD_TRANSFORM_HINT}` },
    "Add transform",
  );
  const hint = el("p", { class: "hint", id: "transform-hint" }, ADD_TRANSFORM_HINT);
  const empty = el("p", { class: "hint", id: "transform-empty" }, "No transform constraints yet.");
  const list = constraintList({
    id: "transform-list",
    label: "Transform constraints",
    icon: "transform-icon",
    items: transforms,
    detail: (t) => `${modeText(t)} · ${formatMix(t.mixRotate)}`,
    title: (t) => `${t.name}: ${t.bones.join(", ")} follow ${t.target} (${modeText(t).toLowerCase()})`,
    choose: (id) => {
      selectedId = id;
      update();
    },
  });

  const nameInput = el("input", {
    type: "text",
    id: "transform-name",
    class: "text-input",
    autocomplete: "off",
    spellcheck: "false",
    "aria-label": "Transform constraint name",
  });
  renameField(
    nameInput,
    selected,
    (t, name) => session.run((e) => e.renameTransform(t.id, name)),
    () => update(),
  );
  const remove = el(
    "button",
    { type: "button", id: "transform-delete", title: "Delete this transform constraint (its keys go too)" },
    "Delete",
  );
  remove.addEventListener("click", () => {
    const t = selected();
    if (t && session.run((e) => e.deleteTransform(t.id))) status.info(`Deleted transform “${t.name}”`);
  });
  const bonesLine = el("p", { class: "hint constraint-chain", id: "transform-bones" });

  // Each mix: a slider (every step of a drag re-poses; the drag is one undo step) and a
  // typed value (one step), 0–1.
  let gesture = false;
  const mixes = MIXES.map(({ key, label }) => {
    const range = el("input", { type: "range", id: `transform-${key}`, min: "0", max: "1", step: "0.01" });
    const typed = el("input", {
      type: "number",
      id: `transform-${key}-value`,
      min: "0",
      max: "1",
      step: "0.05",
      "aria-label": `${label} mix`,
    });
    const props = (value: number): EditorTransformProps => {
      const p: EditorTransformProps = {};
      p[key] = clampMix(value);
      return p;
    };
    range.addEventListener("input", () => {
      const t = selected();
      if (!t) return;
      if (!gesture) {
        gesture = true;
        session.begin(`Set ${label.toLowerCase()} mix of ${t.name}`);
      }
      set(props(Number(range.value)));
    });
    let pointer = false;
    range.addEventListener("pointerdown", () => {
      pointer = true;
    });
    range.addEventListener("change", () => {
      // After a drag, Ctrl+Z must undo the document, not stay with the slider.
      if (pointer) range.blur();
      pointer = false;
      if (!gesture) return;
      gesture = false;
      session.commit();
    });
    typed.addEventListener("change", () => {
      const value = Number(typed.value);
      if (typed.value.trim() === "" || !Number.isFinite(value)) update();
      else step(`${label.toLowerCase()} mix`, props(value));
    });
    const row = el(
      "div",
      { class: "slider-field transform-mix", title: `How far the ${label.toLowerCase()} follows the target (0–1)` },
      el("label", { class: "field-label", for: range.id }, label),
      range,
      typed,
    );
    return { key, range, typed, row };
  });

  const offsets = OFFSETS.map(({ key, label, step: perPixel, digits }) => {
    const field = stepField(session, {
      id: `transform-${key}`,
      label,
      step: perPixel,
      digits,
      title: `Drag to change the ${label.toLowerCase()} offset added to the target’s (Shift ×10, Alt ×0.1)`,
      undoLabel: () => {
        const t = selected();
        return t && `Set ${label.toLowerCase()} offset of ${t.name}`;
      },
      set: (value) => {
        const p: EditorTransformProps = {};
        p[key] = value;
        set(p);
      },
    });
    return { key, field };
  });

  const checkbox = (key: "local" | "relative", label: string, title: string) => {
    const box = el("input", { type: "checkbox", id: `transform-${key}` });
    box.addEventListener("change", () =>
      step(key, key === "local" ? { local: box.checked } : { relative: box.checked }),
    );
    return { box, row: el("label", { class: "field check", title }, box, label) };
  };
  const local = checkbox("local", "Local", "Read and write the bones’ local transforms instead of world ones");
  const relative = checkbox("relative", "Relative", "Add the target’s transform instead of moving towards it");

  const body = el(
    "div",
    { class: "inspector-body constraint-body", id: "transform-fields" },
    el(
      "div",
      { class: "field" },
      el("label", { class: "field-label", for: nameInput.id }, "Name"),
      el("div", { class: "field-row" }, nameInput, remove),
    ),
    bonesLine,
    el("div", { class: "field" }, el("span", { class: "field-label" }, "Mix"), ...mixes.map((m) => m.row)),
    el(
      "div",
      { class: "field" },
      el("span", { class: "field-label" }, "Offset"),
      el("div", { class: "number-grid" }, ...offsets.map((o) => o.field.element)),
    ),
    el("div", { class: "field-row transform-modes" }, local.row, relative.row),
  );
  const title = el("h3", { class: "constraint-section-title", id: "transform-title" }, "Transform");
  root.append(
    el(
      "section",
      { class: "constraint-section", id: "transform-section", "aria-labelledby": title.id },
      el("div", { class: "constraint-section-head" }, title, addButton),
      hint,
      list.element,
      empty,
      body,
    ),
  );

  const update = () => {
    const all = transforms();
    if (selectedId !== undefined && !all.some((t) => t.id === selectedId)) selectedId = undefined;
    list.show(selectedId);
    empty.hidden = all.length > 0;
    const t = selected();
    body.hidden = !t;
    if (document.activeElement !== nameInput) nameInput.value = t?.name ?? "";
    bonesLine.textContent = t ? `${t.bones.join(", ")} follow ${t.target}` : "";
    for (const m of mixes) {
      const value = t?.[m.key];
      // f32 values come as their nearest double: show them as typed.
      const shown = value === undefined ? "" : String(Number(value.toFixed(4)));
      if (!gesture) m.range.value = shown || "0";
      if (document.activeElement !== m.typed) m.typed.value = shown;
      m.range.disabled = m.typed.disabled = !t;
    }
    for (const o of offsets) o.field.show(t?.[o.key]);
    local.box.checked = t?.local ?? false;
    relative.box.checked = t?.relative ?? false;
  };

  addButton.addEventListener("click", () => {
    const plan = transformFromSelection(session.bones(), view.selection);
    if ("error" in plan) {
      status.error(plan.error);
      return;
    }
    const name = freeName(
      "transform",
      transforms().map((t) => t.name),
    );
    const change = session.run((e) =>
      e.addTransform(name, Uint32Array.from(plan.bones.map((b) => b.id)), plan.target.id),
    );
    if (!change) return;
    selectedId = change.created;
    // The target alone stays selected, ready to be dragged (the bones follow it).
    session.selectBone(plan.target.id);
    update();
    const names = plan.bones.map((b) => `“${b.name}”`).join(", ");
    status.info(`Added transform “${name}”: ${names} follow “${plan.target.name}”`);
  });

  session.onChange((change) => {
    if (change === "reset") selectedId = undefined;
    update();
  });
  update();
}

// The inspector: the selected bone's name and setup-pose properties as fields. Dragging
// a label scrubs (one undo step per drag); typing commits on Enter or when leaving. In
// animate mode the fields show the bone's posed local values at the playhead (read from
// the runtime's pose) and edits become keys (animate/bone-edit.ts); length and inherit
// are the setup pose's and wait for setup or preview mode. Below,
// for a slot selected in the hierarchy, its properties (slot-panel.ts) and its mesh and
// weights (mesh-panel.ts).
import type { EditorBone } from "@gelenk/core";
import { boneValues, setBoneValue } from "./animate/bone-edit.js";
import { animateState } from "./animate/state.js";
import { el, renameField } from "./dom.js";
import { createMeshPanel, type MeshPanelOptions } from "./mesh-panel.js";
import { numberField } from "./number-field.js";
import type { EditSession } from "./session.js";
import { createSlotPanel } from "./slot-panel.js";

type NumericProperty = "x" | "y" | "rotation" | "scaleX" | "scaleY" | "shearX" | "shearY" | "length";
type Inherit = EditorBone["inherit"];

const PROPERTIES: readonly { key: NumericProperty; label: string; step: number; digits: number }[] = [
  { key: "x", label: "X", step: 0.5, digits: 2 },
  { key: "y", label: "Y", step: 0.5, digits: 2 },
  { key: "rotation", label: "Rotation", step: 0.5, digits: 2 },
  { key: "length", label: "Length", step: 0.5, digits: 2 },
  { key: "scaleX", label: "Scale X", step: 0.01, digits: 3 },
  { key: "scaleY", label: "Scale Y", step: 0.01, digits: 3 },
  { key: "shearX", label: "Shear X", step: 0.5, digits: 2 },
  { key: "shearY", label: "Shear Y", step: 0.5, digits: 2 },
];

const INHERIT: readonly { value: Inherit; label: string }[] = [
  { value: "normal", label: "Normal" },
  { value: "onlyTranslation", label: "Only translation" },
  { value: "noRotationOrReflection", label: "No rotation or reflection" },
  { value: "noScale", label: "No scale" },
  { value: "noScaleOrReflection", label: "No scale or reflection" },
];

const LABELS: Record<NumericProperty, string> = {
  x: "Move",
  y: "Move",
  rotation: "Rotate",
  length: "Set length of",
  scaleX: "Scale",
  scaleY: "Scale",
  shearX: "Shear",
  shearY: "Shear",
};

/** Fills `root` (below its title) with the inspector; it follows the selection and every change. */
export function createInspector(
  root: HTMLElement,
  session: EditSession,
  onSelectionChange: (f: () => void) => void,
  mesh?: MeshPanelOptions,
): void {
  const heading = el("p", { class: "inspector-target", id: "inspector-target" });
  const nameInput = el("input", {
    type: "text",
    id: "inspector-name",
    class: "text-input",
    autocomplete: "off",
    spellcheck: "false",
    "aria-label": "Bone name",
  });
  const selected = () => session.selectedBone();
  renameField(
    nameInput,
    selected,
    (bone, name) => session.run((e) => e.renameBone(bone.id, name)),
    () => update(),
  );

  // Setup values outside animate mode; keys (or the pending pose) in it. Length is never keyed.
  const set = (bone: EditorBone, key: NumericProperty, value: number) => {
    if (key === "length") session.run((e) => e.setBone(bone.id, key, value));
    else setBoneValue(session, bone, key, value);
  };
  const fields = PROPERTIES.map((p) => {
    const field = numberField({
      id: `inspector-${p.key}`,
      label: p.label,
      step: p.step,
      digits: p.digits,
      begin: () => {
        const bone = selected();
        if (bone) session.begin(`${LABELS[p.key]} ${bone.name}`);
      },
      apply: (value) => {
        const bone = selected();
        if (bone) set(bone, p.key, value);
      },
      end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
      commit: (value) => {
        const bone = selected();
        if (!bone) return;
        session.begin(`${LABELS[p.key]} ${bone.name}`);
        set(bone, p.key, value);
        session.commit();
      },
    });
    return { key: p.key, field };
  });

  const inherit = el(
    "select",
    { id: "inspector-inherit", class: "select" },
    ...INHERIT.map((o) => el("option", { value: o.value }, o.label)),
  );
  inherit.addEventListener("change", () => {
    const bone = selected();
    const value = INHERIT.find((o) => o.value === inherit.value)?.value;
    if (bone && value) session.run((e) => e.setBoneInherit(bone.id, value));
  });

  const body = el(
    "div",
    { class: "inspector-body" },
    el("div", { class: "field" }, el("label", { class: "field-label", for: nameInput.id }, "Name"), nameInput),
    el("div", { class: "number-grid" }, ...fields.map((f) => f.field.element)),
    el("div", { class: "field" }, el("label", { class: "field-label", for: inherit.id }, "Inherit"), inherit),
  );
  const empty = el("p", { class: "hint" }, "Select a bone in the hierarchy or the viewport.");
  root.append(heading, empty, body);
  // The skin shown and the selected slot's properties and draw order (slot-panel.ts), then
  // its mesh and weights, below the bone.
  createSlotPanel(root, session);
  if (mesh) createMeshPanel(root, session, mesh);

  const update = () => {
    const bone = selected();
    body.hidden = !bone;
    empty.hidden = !!bone;
    heading.textContent = bone ? `Bone · ${bone.name}` : "Nothing selected";
    if (document.activeElement !== nameInput) nameInput.value = bone?.name ?? "";
    const animating = animateState.active;
    const values = bone ? boneValues(session, bone) : undefined;
    for (const { key, field } of fields) {
      field.show(!bone || !values ? undefined : key === "length" ? (animating ? undefined : bone.length) : values[key]);
    }
    if (bone) inherit.value = bone.inherit;
    inherit.disabled = animating;
  };
  session.onChange(update);
  animateState.onChange(update);
  onSelectionChange(update);
  update();
}

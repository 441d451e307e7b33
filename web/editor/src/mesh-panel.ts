// The inspector's Mesh section for the selected slot: convert its image to a mesh and tune
// the generation live (alpha threshold, padding, detail, density: every slider step
// regenerates the mesh, the wireframe follows, and a whole drag is one undo step), bind it
// to bones with auto weights, and edit the weights: the weight brush (mode, size,
// strength, falloff), Normalize and Prune. The bones the mesh follows are listed; click one
// to select it (the brush paints the selected bone, the heat map shows it).
import { el } from "./dom.js";
import type { OverlayLayer, OverlayView } from "./overlays.js";
import type { EditSession } from "./session.js";
import type { BrushMode, WeightBrush } from "./weight-brush.js";

export interface MeshPanelOptions {
  view: OverlayView;
  brush: WeightBrush;
  /** Turns an overlay layer on (the wireframe while meshing, the heat map for weights). */
  show(layer: OverlayLayer): void;
  /** More controls for a mesh, above the weights (the vertex tool's, vertex-tool.ts). */
  extra?: HTMLElement[];
}

interface MeshSettings {
  threshold: number;
  padding: number;
  detail: number;
  density: number;
}

type MeshKey = keyof MeshSettings;

/** The mesh generator's defaults (`gelenk_mesh::generate::Params`). */
const DEFAULTS: MeshSettings = { threshold: 0, padding: 2, detail: 2, density: 0 };

const SLIDERS: readonly { key: MeshKey; label: string; min: number; max: number; step: number; title: string }[] = [
  {
    key: "threshold",
    label: "Alpha threshold",
    min: 0,
    max: 254,
    step: 1,
    title: "A pixel is inside the mesh when its alpha is above this (0: anything not fully transparent)",
  },
  {
    key: "padding",
    label: "Padding",
    min: 0,
    max: 32,
    step: 0.5,
    title: "How far (px) the mesh reaches beyond the visible pixels",
  },
  {
    key: "detail",
    label: "Detail",
    min: 0,
    max: 16,
    step: 0.25,
    title: "How far (px) the outline may stray from the pixels: larger gives fewer, longer edges",
  },
  {
    key: "density",
    label: "Density",
    min: 0,
    max: 64,
    step: 1,
    title: "Spacing (px) of the vertices inside: smaller bends more smoothly (0: automatic)",
  },
];

const MODES: readonly { value: BrushMode; label: string }[] = [
  { value: "add", label: "Add" },
  { value: "subtract", label: "Subtract" },
  { value: "smooth", label: "Smooth" },
  { value: "replace", label: "Replace" },
];

const format = (key: MeshKey, v: number) => (key === "density" && v === 0 ? "auto" : String(v));

function range(id: string, min: number, max: number, step: number, value: number): HTMLInputElement {
  return el("input", {
    type: "range",
    id,
    min: String(min),
    max: String(max),
    step: String(step),
    value: String(value),
  });
}

export function createMeshPanel(root: HTMLElement, session: EditSession, options: MeshPanelOptions): void {
  const { view, brush } = options;
  /** Generation settings per slot id (session state: the file keeps only the mesh). */
  const settings = new Map<number, MeshSettings>();
  const slotId = () => session.selectedSlot;
  const slot = () => {
    const id = slotId();
    return id === undefined ? undefined : session.editor.slots().find((s) => s.id === id);
  };
  const settingsOf = (id: number) => {
    let s = settings.get(id);
    if (!s) {
      s = { ...DEFAULTS };
      settings.set(id, s);
    }
    return s;
  };

  const heading = el("p", { class: "inspector-target", id: "mesh-slot" });
  const kind = el("p", { class: "hint", id: "mesh-kind" });
  const convert = el(
    "button",
    { type: "button", id: "mesh-convert", title: "Make a mesh from the image's alpha" },
    "Convert to mesh",
  );
  const triangles = el("p", { class: "mesh-count", id: "mesh-triangles", "aria-live": "polite" });

  /** Regenerates the selected slot's mesh from its settings (one command). */
  const regenerate = () => {
    const id = slotId();
    if (id === undefined) return;
    const s = settingsOf(id);
    session.run((e) => e.meshFromImage(id, s.threshold, s.padding, s.detail, s.density));
  };
  convert.addEventListener("click", () => {
    const id = slotId();
    if (id === undefined) return;
    options.show("meshes");
    regenerate();
  });

  let gesture = false;
  const sliders = SLIDERS.map((d) => {
    const input = range(`mesh-${d.key}`, d.min, d.max, d.step, DEFAULTS[d.key]);
    const output = el("output", { for: input.id, class: "slider-value", id: `mesh-${d.key}-value` });
    output.textContent = format(d.key, DEFAULTS[d.key]);
    // Every step of a drag regenerates; the drag (or one key press) is one undo step.
    input.addEventListener("input", () => {
      const id = slotId();
      const name = slot()?.name;
      if (id === undefined || name === undefined) return;
      const value = Number(input.value);
      settingsOf(id)[d.key] = value;
      output.textContent = format(d.key, value);
      if (!gesture) {
        gesture = true;
        options.show("meshes");
        session.begin(`Mesh ${d.label.toLowerCase()} of ${name}`);
      }
      regenerate();
    });
    let pointer = false;
    input.addEventListener("pointerdown", () => {
      pointer = true;
    });
    input.addEventListener("change", () => {
      // After a drag, Ctrl+Z must undo the document, not stay with the slider.
      if (pointer) input.blur();
      pointer = false;
      if (!gesture) return;
      gesture = false;
      session.commit();
    });
    const row = el(
      "div",
      { class: "slider-field", title: d.title },
      el("label", { class: "field-label", for: input.id }, d.label),
      input,
      output,
    );
    return { key: d.key, input, output, row };
  });

  const autoWeights = el(
    "button",
    {
      type: "button",
      id: "mesh-auto-weights",
      title:
        "Bind the mesh to bones with automatic weights: the bones selected (two or more, Shift-click), " +
        "else the slot's bone and the bones below it that start within the mesh",
    },
    "Auto weights",
  );
  autoWeights.addEventListener("click", () => {
    const id = slotId();
    if (id === undefined) return;
    const bones = session.bones();
    const picked = view.selection.length >= 2 ? view.selection.flatMap((i) => bones[i]?.id ?? []) : [];
    const change = session.run((e) => e.autoWeights(id, Uint32Array.from(picked)));
    if (change) options.show("weights");
  });
  const boneList = el("div", { class: "mesh-bones", id: "mesh-bones", role: "list", "aria-label": "Bones" });

  const paint = el(
    "button",
    {
      type: "button",
      id: "weight-brush",
      "aria-pressed": "false",
      title: "Paint the selected bone's weights on this mesh: drag in the viewport (Escape cancels a stroke)",
    },
    "Paint weights",
  );
  paint.addEventListener("click", () => brush.setActive(!brush.active));
  brush.onToggle((on) => paint.setAttribute("aria-pressed", String(on)));
  const mode = el(
    "select",
    { id: "brush-mode", class: "select", "aria-label": "Brush mode" },
    ...MODES.map((m) => el("option", { value: m.value }, m.label)),
  );
  mode.addEventListener("change", () => {
    brush.settings.mode = MODES.find((m) => m.value === mode.value)?.value ?? "add";
  });
  const brushSlider = (key: "size" | "strength" | "falloff", label: string, min: number, max: number, step: number) => {
    const input = range(`brush-${key}`, min, max, step, brush.settings[key]);
    const output = el("output", { for: input.id, class: "slider-value" });
    output.textContent = String(brush.settings[key]);
    input.addEventListener("input", () => {
      brush.settings[key] = Number(input.value);
      output.textContent = input.value;
    });
    return el(
      "div",
      { class: "slider-field" },
      el("label", { class: "field-label", for: input.id }, label),
      input,
      output,
    );
  };
  const normalize = el(
    "button",
    { type: "button", id: "weights-normalize", title: "Make every vertex's weights sum to 1" },
    "Normalize",
  );
  normalize.addEventListener("click", () => {
    const id = slotId();
    if (id !== undefined) session.run((e) => e.normalizeWeights(id));
  });
  const threshold = el("input", {
    type: "number",
    id: "prune-threshold",
    class: "text-input",
    min: "0",
    max: "1",
    step: "0.01",
    value: "0.05",
    "aria-label": "Prune threshold",
  });
  const prune = el(
    "button",
    { type: "button", id: "weights-prune", title: "Drop influences below the threshold and renormalize" },
    "Prune",
  );
  prune.addEventListener("click", () => {
    const id = slotId();
    const value = Number(threshold.value);
    if (id !== undefined && Number.isFinite(value)) session.run((e) => e.pruneWeights(id, value));
  });

  const weights = el(
    "div",
    { class: "mesh-weights", id: "mesh-weights" },
    ...(options.extra ?? []),
    el("div", { class: "button-row" }, autoWeights),
    boneList,
    el("div", { class: "button-row" }, paint, mode),
    brushSlider("size", "Brush size", 4, 300, 1),
    brushSlider("strength", "Strength", 0, 1, 0.01),
    brushSlider("falloff", "Falloff", 0, 1, 0.01),
    el("div", { class: "button-row" }, normalize, prune, threshold),
  );
  const section = el(
    "section",
    { class: "mesh-panel", id: "mesh-panel", "aria-label": "Mesh" },
    heading,
    kind,
    el("div", { class: "button-row" }, convert),
    ...sliders.map((s) => s.row),
    triangles,
    weights,
  );
  root.append(section);

  const markBones = () => {
    const selected = session.selectedBone()?.id;
    for (const button of boneList.querySelectorAll<HTMLElement>("[data-bone-id]")) {
      const on = Number(button.dataset.boneId) === selected;
      button.classList.toggle("selected", on);
      button.setAttribute("aria-pressed", String(on));
    }
  };
  let boneSignature = "";
  const update = () => {
    const s = slot();
    section.hidden = !s;
    if (!s) {
      brush.setActive(false);
      return;
    }
    heading.textContent = `Slot · ${s.name}`;
    const mesh = session.editor.slotMesh(s.id);
    const values = settingsOf(s.id);
    for (const { key, input, output } of sliders) {
      if (!gesture) input.value = String(values[key]);
      output.textContent = format(key, values[key]);
      input.disabled = s.attachment === undefined;
    }
    convert.hidden = !!mesh;
    convert.disabled = s.attachment === undefined;
    if (s.attachment === undefined) kind.textContent = "Shows nothing";
    else if (!mesh) kind.textContent = `Region · ${s.attachment}`;
    else kind.textContent = `Mesh · ${mesh.attachment}${mesh.weighted ? " · weighted" : ""}`;
    triangles.hidden = !mesh;
    triangles.textContent = mesh ? `${mesh.triangleCount} triangles · ${mesh.vertices.length / 2} vertices` : "";
    weights.hidden = !mesh;
    normalize.disabled = prune.disabled = !mesh?.weighted;
    const bones = session.bones();
    const own = bones.find((b) => b.id === s.bone);
    const bound = mesh?.weighted ? mesh.bones.flatMap((id) => bones.find((b) => b.id === id) ?? []) : own ? [own] : [];
    const next = JSON.stringify(bound.map((b) => [b.id, b.name]));
    if (next !== boneSignature) {
      boneSignature = next;
      boneList.replaceChildren(
        ...bound.map((b) => {
          const button = el("button", { type: "button", class: "mesh-bone", "data-bone-id": String(b.id) });
          button.textContent = b.name;
          button.addEventListener("click", () => {
            session.selectBone(b.id);
            options.show("weights");
          });
          return button;
        }),
      );
    }
    markBones();
  };
  session.onChange(update);
  session.onSlotSelect(update);
  view.onChange(markBones);
  update();
}

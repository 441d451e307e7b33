// The viewport's overlays (bones, mesh wireframes, weights, IK targets, cloth) and the
// bone selection they highlight: session state in TypeScript, drawn by the core's renderer
// over the character. The "View" toolbar group toggles the layers.
import { el } from "./dom.js";

export type OverlayLayer = "bones" | "meshes" | "weights" | "ik" | "cloth";

/** What the overlays need of the wasm `CanvasRenderer`; bones are indices into `boneNames()`. */
export interface OverlayTarget {
  setOverlays(bones: boolean, meshes: boolean, ik: boolean, cloth: boolean): void;
  setSelection(bones: Uint32Array): void;
  setHover(bone?: number): void;
  setWeightBone(bone?: number): void;
}

const LAYERS: readonly { layer: OverlayLayer; label: string; title: string }[] = [
  { layer: "bones", label: "Bones", title: "Show the skeleton; hover and click a bone to select it (Shift adds)" },
  { layer: "meshes", label: "Meshes", title: "Show the triangles of every mesh" },
  { layer: "weights", label: "Weights", title: "Show the selected bone's weights (blue 0 → red 1)" },
  { layer: "ik", label: "IK", title: "Show where each IK constraint aims" },
  { layer: "cloth", label: "Cloth", title: "Show the cloth's particles and its pins (red)" },
];

/** The overlay layers shown, the selected bones (last: the primary) and the hovered one. */
export class OverlayView {
  private readonly shown = new Set<OverlayLayer>();
  private selected: number[] = [];
  private hovered: number | undefined;
  private readonly listeners: (() => void)[] = [];
  private names: readonly string[];

  constructor(
    private readonly target: OverlayTarget,
    boneNames: readonly string[],
  ) {
    this.names = boneNames;
  }

  /** The document's bone names; selection, hover and picking are indices into them. */
  get boneNames(): readonly string[] {
    return this.names;
  }

  /** After an edit: the new names and the selection's new indices (bones may have moved). */
  setBoneNames(names: readonly string[], selection: readonly number[] = this.selected): void {
    this.names = names;
    this.selected = selection.filter((b) => b < names.length);
    if (this.hovered !== undefined && this.hovered >= names.length) this.hovered = undefined;
    this.changed();
  }

  isShown(layer: OverlayLayer): boolean {
    return this.shown.has(layer);
  }

  setShown(layer: OverlayLayer, on: boolean): void {
    if (on) this.shown.add(layer);
    else this.shown.delete(layer);
    // Hidden bones can be neither hovered nor clicked.
    if (layer === "bones" && !on) this.hovered = undefined;
    this.changed();
  }

  get selection(): readonly number[] {
    return this.selected;
  }

  get hover(): number | undefined {
    return this.hovered;
  }

  /** Selects `bone` alone, or with `additive` toggles it in the selection; undefined clears (unless additive). */
  select(bone: number | undefined, additive = false): void {
    if (bone === undefined) {
      if (!additive) this.selected = [];
    } else if (!additive) {
      this.selected = [bone];
    } else if (this.selected.includes(bone)) {
      this.selected = this.selected.filter((b) => b !== bone);
    } else {
      this.selected = [...this.selected, bone];
    }
    this.changed();
  }

  setHover(bone: number | undefined): void {
    if (bone === this.hovered) return;
    this.hovered = bone;
    this.changed();
  }

  /** Calls `listener` after every change. */
  onChange(listener: () => void): void {
    this.listeners.push(listener);
  }

  private changed(): void {
    const has = (layer: OverlayLayer) => this.shown.has(layer);
    this.target.setOverlays(has("bones"), has("meshes"), has("ik"), has("cloth"));
    this.target.setSelection(new Uint32Array(this.selected));
    this.target.setHover(this.hovered);
    this.target.setWeightBone(has("weights") ? this.selected.at(-1) : undefined);
    for (const listener of this.listeners) listener();
  }
}

/** A line for the toolbar: what is selected, or what to do next. */
export function selectionLabel(view: OverlayView): string {
  const names = view.selection.map((b) => view.boneNames[b] ?? `#${b}`);
  if (names.length === 0) {
    return view.isShown("weights") ? "Select a bone to see its weights" : "No bone selected";
  }
  return names.length === 1 ? `Selected: ${names[0]}` : `Selected: ${names.at(-1)} +${names.length - 1}`;
}

/** Fills `root` with the "View" checkboxes and the selection readout. */
export function createViewToolbar(root: HTMLElement, view: OverlayView): void {
  const readout = el("span", { class: "selection", id: "selection", "aria-live": "polite" });
  const inputs: [OverlayLayer, HTMLInputElement][] = [];
  const update = () => {
    readout.textContent = selectionLabel(view);
    // Tools may turn layers on (the mesh tools show wireframes and weights).
    for (const [layer, input] of inputs) input.checked = view.isShown(layer);
  };
  const toggles = LAYERS.map(({ layer, label, title }) => {
    const input = el("input", { type: "checkbox", "data-layer": layer, checked: view.isShown(layer) });
    input.addEventListener("change", () => view.setShown(layer, input.checked));
    inputs.push([layer, input]);
    return el("label", { class: "toggle", title }, input, label);
  });
  root.append(el("span", { class: "toolbar-label" }, "View"), ...toggles, readout);
  view.onChange(update);
  update();
}

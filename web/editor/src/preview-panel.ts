// The "Preview" side panel: picks a mixer mode (one animation, a masked layer on top, a
// blend space, crossfades) and its settings, and shows what each layer plays.
import type { Project } from "@gelenk/core";
import { el } from "./dom.js";
import {
  availableModes,
  DEMO_NAMES,
  type LayerInfo,
  MAX_MIX_SECONDS,
  type MixerTarget,
  PreviewMixer,
  type PreviewMode,
  type PreviewNames,
} from "./preview-mixer.js";

export interface PreviewPanelOptions {
  names?: PreviewNames;
  /** Called after every change the panel makes to the mixer. */
  onChange?: (mixer: PreviewMixer) => void;
}

interface ModeChoice {
  mode: PreviewMode;
  label: string;
  hint: (names: PreviewNames) => string;
}

const MODES: readonly ModeChoice[] = [
  { mode: "walk", label: "Walk", hint: (n) => `Layer 0 plays “${n.walk}”.` },
  {
    mode: "layered",
    label: "Walk + wave (layered)",
    hint: (n) => `Layer 1 plays “${n.wave}” on ${n.maskBone} and its children, over “${n.walk}” on layer 0.`,
  },
  {
    mode: "blend",
    label: "Walk ↔ run (blend)",
    hint: (n) => `Layer 0 plays the blend space “${n.blendSpace}”: ${n.walk} at 0, ${n.run} at 1.`,
  },
  { mode: "crossfade", label: "Crossfade", hint: () => "Switches layer 0, fading over the mix duration." },
];

export function modeLabel(mode: PreviewMode): string {
  return MODES.find((choice) => choice.mode === mode)?.label ?? mode;
}

/**
 * Fills `root` (below its title) with the panel and returns the mixer it drives, or
 * undefined (with a note in the panel) when the project lacks the walk every mode starts from.
 */
export function createPreviewPanel(
  root: HTMLElement,
  character: MixerTarget,
  project: Project,
  options: PreviewPanelOptions = {},
): PreviewMixer | undefined {
  const names = options.names ?? DEMO_NAMES;
  const available = availableModes(project, names);
  if (!available.has("walk")) {
    root.append(el("p", { class: "hint" }, `The preview needs an animation named “${names.walk}”.`));
    return undefined;
  }
  const mixer = new PreviewMixer(character, names);
  const readout = layerReadout(names);
  const sections = new Map<PreviewMode, HTMLElement>();
  const refreshers: (() => void)[] = [];
  const changed = () => {
    for (const [mode, section] of sections) section.hidden = mode !== mixer.mode;
    for (const refresh of refreshers) refresh();
    readout.update(mixer.layers(), mixer.parameterValue);
    options.onChange?.(mixer);
  };
  const controls: Record<PreviewMode, HTMLElement[]> = {
    walk: [],
    layered: layeredControls(mixer, changed),
    blend: [
      rangeField("preview-speed", names.parameter, mixer.parameterValue, (v) => mixer.setParameterValue(v), changed),
    ],
    crossfade: crossfadeControls(mixer, project.animationNames(), changed, refreshers),
  };
  for (const choice of MODES) {
    sections.set(choice.mode, modeSection(choice, names, controls[choice.mode]));
  }
  root.append(modeChooser(available, mixer, changed), ...sections.values(), readout.element);
  changed();
  return mixer;
}

function modeChooser(available: Set<PreviewMode>, mixer: PreviewMixer, changed: () => void): HTMLFieldSetElement {
  const options = MODES.map(({ mode, label }) => {
    const input = el("input", {
      type: "radio",
      name: "preview-mode",
      value: mode,
      checked: mode === mixer.mode,
      disabled: !available.has(mode),
    });
    input.addEventListener("change", () => {
      if (!input.checked) return;
      mixer.setMode(mode);
      changed();
    });
    return el("label", { class: "mode-option" }, input, el("span", {}, label));
  });
  return el("fieldset", { class: "field modes" }, el("legend", {}, "Mode"), ...options);
}

function modeSection(choice: ModeChoice, names: PreviewNames, controls: HTMLElement[]): HTMLElement {
  return el(
    "section",
    { class: "mode-settings", "aria-label": `${choice.label} settings`, "data-mode": choice.mode },
    el("p", { class: "hint" }, choice.hint(names)),
    ...controls,
  );
}

function layeredControls(mixer: PreviewMixer, changed: () => void): HTMLElement[] {
  const weight = rangeField("preview-weight", "Layer 1 weight", mixer.weight, (v) => mixer.setWeight(v), changed);
  const additive = el("input", { type: "checkbox", id: "preview-additive", checked: mixer.additive });
  additive.addEventListener("change", () => {
    mixer.setAdditive(additive.checked);
    changed();
  });
  const additiveField = el("div", { class: "field check" }, additive, el("label", { for: additive.id }, "Additive"));
  return [weight, additiveField];
}

/** A 0–1 slider with its value shown beside the label; `apply` runs live while dragging. */
function rangeField(
  id: string,
  label: string,
  value: number,
  apply: (value: number) => void,
  changed: () => void,
): HTMLElement {
  const input = el("input", { type: "range", id, min: "0", max: "1", step: "0.01", value: String(value) });
  const output = el("output", { for: id, "aria-live": "off" }, value.toFixed(2));
  input.addEventListener("input", () => {
    const v = input.valueAsNumber;
    apply(v);
    output.textContent = v.toFixed(2);
    changed();
  });
  return el(
    "div",
    { class: "field" },
    el("div", { class: "field-row" }, el("label", { for: id }, label), output),
    input,
  );
}

function crossfadeControls(
  mixer: PreviewMixer,
  animations: string[],
  changed: () => void,
  refreshers: (() => void)[],
): HTMLElement[] {
  const mix = el("input", {
    type: "number",
    id: "preview-mix",
    min: "0",
    max: String(MAX_MIX_SECONDS),
    step: "0.05",
    value: String(mixer.mix),
  });
  mix.addEventListener("input", () => mixer.setMix(mix.valueAsNumber));
  mix.addEventListener("change", () => {
    mixer.setMix(mix.valueAsNumber);
    mix.value = String(mixer.mix);
  });
  const mixField = el("div", { class: "field field-row" }, el("label", { for: mix.id }, "Mix duration (s)"), mix);
  const buttons = animations.map((name) => {
    const button = el("button", { type: "button", "aria-pressed": "false" }, name);
    button.addEventListener("click", () => {
      mixer.crossfade(name);
      changed();
    });
    refreshers.push(() => button.setAttribute("aria-pressed", String(mixer.crossfadeAnimation === name)));
    return button;
  });
  const group = el("div", { class: "button-row", role: "group", "aria-label": "Play on layer 0" }, ...buttons);
  return [mixField, el("div", { class: "field" }, el("span", { class: "field-label" }, "Play on layer 0"), group)];
}

function layerReadout(names: PreviewNames): {
  element: HTMLElement;
  update: (layers: LayerInfo[], value: number) => void;
} {
  const list = el("ol", { class: "layers", "aria-label": "Layers" });
  const element = el("div", { class: "field" }, el("span", { class: "field-label" }, "Layers"), list);
  const update = (layers: LayerInfo[], value: number) => {
    list.replaceChildren(
      ...layers.map((layer, index) => {
        const source =
          layer.source === names.blendSpace ? `${layer.source} (${names.parameter} ${value.toFixed(2)})` : layer.source;
        return el(
          "li",
          {},
          el("span", { class: "layer-index" }, String(index)),
          el("span", { class: "layer-source" }, source),
          ...layerDetails(layer).map((line) => el("span", { class: "layer-detail" }, line)),
        );
      }),
    );
  };
  return { element, update };
}

/** One line per fact: weight and blending, then the mask (a bone name can be long). */
function layerDetails(layer: LayerInfo): string[] {
  const blending = [`weight ${layer.weight.toFixed(2)}`];
  if (layer.additive) blending.push("additive");
  const lines = [blending.join(" · ")];
  if (layer.mask) lines.push(`mask ${layer.mask} + children`);
  return lines;
}

// The "Preview" side panel, the mixer: a list of layers (each an animation or blend space
// with its weight, bone mask and additive flag), a blend space's parameters (a slider in
// 1D, a pad with the space's animations as dots in 2D), a crossfade test on layer 0, and
// the demo's set-ups as presets.
import type { Project } from "@gelenk/core";
import { el } from "./dom.js";
import {
  availablePresets,
  axisRange,
  type BlendSpaceInfo,
  blendSpaceInfo,
  clamp,
  DEMO_NAMES,
  MAX_MIX_SECONDS,
  MAX_PANEL_LAYERS,
  type MixerLayer,
  type MixerProject,
  type MixerTarget,
  PRESETS,
  type Preset,
  PreviewMixer,
  type PreviewNames,
} from "./preview-mixer.js";
import "./preview-panel.css";

export interface PreviewPanelOptions {
  names?: PreviewNames;
  /** Called after every change the panel makes to the mixer. */
  onChange?: (mixer: PreviewMixer) => void;
  /** The bones selected in the tree and viewport, for "Mask to selected bones". */
  selectedBones?: () => string[];
  /** Reports a refused change (e.g. a mask bone the document lacks). */
  error?: (message: string) => void;
}

export function modeLabel(mode: Preset | "custom"): string {
  return PRESETS.find((p) => p.preset === mode)?.label ?? "custom mix";
}

/** Fills `root` (below its title) with the mixer panel and returns the mixer it drives. */
export function createPreviewPanel(
  root: HTMLElement,
  character: MixerTarget,
  project: Project,
  options: PreviewPanelOptions = {},
): PreviewMixer {
  const names = options.names ?? DEMO_NAMES;
  const mixer = new PreviewMixer(character, project, names);
  const presetRow = el("div", { class: "button-row mixer-presets", role: "group", "aria-label": "Presets" });
  const list = el("ol", { class: "mixer-layers", "aria-label": "Layers" });
  const addButton = el("button", { type: "button", id: "mixer-add-layer" }, "Add layer");
  const crossfade = el("div", { class: "field mixer-crossfade" });
  /** The crossfade's pick, kept across rebuilds. */
  const next: { name?: string } = {};
  const attempt = (call: () => void) => {
    try {
      call();
    } catch (error) {
      options.error?.(error instanceof Error ? error.message : String(error));
    }
  };
  /** A value changed (the controls already show it). */
  const changed = () => {
    for (const button of presetRow.querySelectorAll("button")) {
      button.setAttribute("aria-pressed", String(button.dataset.preset === mixer.mode));
    }
    options.onChange?.(mixer);
  };
  /** The layers or the document changed: rebuild the controls. */
  const rebuild = () => {
    const presets = availablePresets(project, names);
    presetRow.replaceChildren(
      ...PRESETS.map(({ preset, label }) => {
        const button = el("button", { type: "button", "data-preset": preset, disabled: !presets.has(preset) }, label);
        button.addEventListener("click", () => {
          attempt(() => mixer.preset(preset));
          rebuild();
        });
        return button;
      }),
    );
    const sources = { animations: project.animationNames(), spaces: project.blendSpaceNames() };
    list.replaceChildren(
      ...mixer.layers.map((layer, index) =>
        layerEditor(mixer, project, layer, index, sources, options, attempt, rebuild, changed),
      ),
    );
    addButton.disabled = mixer.layers.length >= MAX_PANEL_LAYERS;
    crossfade.replaceChildren(...crossfadeControls(mixer, sources, next, attempt, rebuild));
    changed();
  };
  addButton.addEventListener("click", () => {
    mixer.addLayer();
    rebuild();
  });
  // After an edit the document's names may differ: the controls follow.
  mixer.onReapply(rebuild);
  root.append(
    el("div", { class: "field" }, el("span", { class: "field-label" }, "Presets"), presetRow),
    el("div", { class: "field" }, el("span", { class: "field-label" }, "Layers"), list, addButton),
    crossfade,
  );
  rebuild();
  return mixer;
}

interface Sources {
  animations: string[];
  spaces: string[];
}

function sourceSelect(id: string, label: string, value: string | undefined, sources: Sources, empty: boolean) {
  const select = el("select", { id, "aria-label": label });
  if (empty) select.append(el("option", { value: "" }, "(nothing)"));
  const group = (title: string, items: string[]) =>
    items.length === 0
      ? []
      : [el("optgroup", { label: title }, ...items.map((n) => el("option", { value: n, selected: n === value }, n)))];
  select.append(...group("Animations", sources.animations), ...group("Blend spaces", sources.spaces));
  select.value = value ?? "";
  return select;
}

function layerEditor(
  mixer: PreviewMixer,
  project: MixerProject,
  layer: Readonly<MixerLayer>,
  index: number,
  sources: Sources,
  options: PreviewPanelOptions,
  attempt: (call: () => void) => void,
  rebuild: () => void,
  changed: () => void,
): HTMLElement {
  const title = `Layer ${index}`;
  const header = el("div", { class: "field-row mixer-layer-head" }, el("span", { class: "layer-index" }, title));
  if (index > 0) {
    const remove = el("button", { type: "button", class: "small", "aria-label": `Remove layer ${index}` }, "Remove");
    remove.addEventListener("click", () => {
      mixer.removeLayer(index);
      rebuild();
    });
    header.append(remove);
  }
  const source = sourceSelect(`mixer-source-${index}`, `${title} plays`, layer.source, sources, true);
  source.addEventListener("change", () => {
    attempt(() => mixer.setSource(index, source.value === "" ? undefined : source.value));
    rebuild();
  });
  const weight = rangeField(`mixer-weight-${index}`, `${title} weight`, layer.weight, [0, 1], (v) => {
    mixer.setWeight(index, v);
    changed();
  });
  const additive = el("input", {
    type: "checkbox",
    id: `mixer-additive-${index}`,
    "aria-label": `${title} additive`,
    checked: layer.additive,
  });
  additive.addEventListener("change", () => {
    mixer.setAdditive(index, additive.checked);
    changed();
  });
  const additiveField = el("div", { class: "field check" }, additive, el("label", { for: additive.id }, "Additive"));
  const section = el(
    "li",
    { class: "mixer-layer", "aria-label": title },
    header,
    source,
    weight,
    additiveField,
    maskControls(mixer, layer, index, options, attempt, rebuild),
  );
  const space = layer.source === undefined ? undefined : blendSpaceInfo(project, layer.source);
  if (space) section.append(parameterControls(mixer, space, index, changed));
  return section;
}

function maskControls(
  mixer: PreviewMixer,
  layer: Readonly<MixerLayer>,
  index: number,
  options: PreviewPanelOptions,
  attempt: (call: () => void) => void,
  rebuild: () => void,
): HTMLElement {
  const shown =
    layer.mask.length === 0 ? "all bones" : `${layer.mask.join(", ")}${layer.recursive ? " + children" : " only"}`;
  const text = el("span", { class: "mixer-mask", id: `mixer-mask-${index}` }, `Mask: ${shown}`);
  const take = el(
    "button",
    { type: "button", class: "small", "aria-label": `Mask layer ${index} to the selected bones` },
    "Mask to selected",
  );
  take.addEventListener("click", () => {
    const bones = options.selectedBones?.() ?? [];
    if (bones.length === 0) {
      options.error?.("Mask: select the bones in the hierarchy or the viewport first");
      return;
    }
    attempt(() => mixer.setMask(index, bones));
    rebuild();
  });
  const recursive = el("input", {
    type: "checkbox",
    id: `mixer-recursive-${index}`,
    "aria-label": `Layer ${index} mask includes children`,
    checked: layer.recursive,
  });
  recursive.addEventListener("change", () => {
    attempt(() => mixer.setMask(index, [...layer.mask], recursive.checked));
    rebuild();
  });
  const clear = el(
    "button",
    { type: "button", class: "small", "aria-label": `Clear layer ${index}'s mask`, disabled: layer.mask.length === 0 },
    "Clear",
  );
  clear.addEventListener("click", () => {
    attempt(() => mixer.setMask(index, []));
    rebuild();
  });
  return el(
    "div",
    { class: "field mixer-mask-field" },
    text,
    el("div", { class: "field-row" }, take, el("label", { class: "check" }, recursive, "Children"), clear),
  );
}

function parameterControls(
  mixer: PreviewMixer,
  space: BlendSpaceInfo,
  index: number,
  changed: () => void,
): HTMLElement {
  const [px, py] = space.parameters;
  if (py === undefined) {
    const range = axisRange(space, 0);
    const slider = rangeField(`mixer-param-${index}-${px}`, px, mixer.parameter(px), range, (v) => {
      mixer.setParameter(px, v);
      changed();
    });
    const ticks = el(
      "div",
      { class: "mixer-ticks", "aria-hidden": "true" },
      ...space.points.map((p) => {
        const tick = el("span", {}, p.animation);
        tick.style.left = `${((p.at[0] - range[0]) / (range[1] - range[0])) * 100}%`;
        return tick;
      }),
    );
    slider.append(ticks);
    return slider;
  }
  return blendPad(mixer, space, index, px, py, changed);
}

const SVG = "http://www.w3.org/2000/svg";

function svg<K extends keyof SVGElementTagNameMap>(
  tag: K,
  attributes: Record<string, string>,
): SVGElementTagNameMap[K] {
  const element = document.createElementNS(SVG, tag);
  for (const [name, value] of Object.entries(attributes)) element.setAttribute(name, value);
  return element;
}

/** A 2D blend space's pad: its animations as dots, the parameters as a point to drag. */
function blendPad(
  mixer: PreviewMixer,
  space: BlendSpaceInfo,
  index: number,
  px: string,
  py: string,
  changed: () => void,
): HTMLElement {
  const [x0, x1] = axisRange(space, 0);
  const [y0, y1] = axisRange(space, 1);
  // Pad coordinates 0–100 with 8 units of margin; y up as in parameter space.
  const toPad = (x: number, y: number): [number, number] => [
    8 + ((x - x0) / (x1 - x0)) * 84,
    92 - ((y - y0) / (y1 - y0)) * 84,
  ];
  const fromPad = (u: number, v: number): [number, number] => [
    clamp(x0 + ((u - 8) / 84) * (x1 - x0), x0, x1),
    clamp(y0 + ((92 - v) / 84) * (y1 - y0), y0, y1),
  ];
  const pad = svg("svg", {
    viewBox: "0 0 100 100",
    class: "mixer-pad",
    id: `mixer-pad-${index}`,
    tabindex: "0",
    role: "application",
    "aria-label": `${px} and ${py} pad`,
  });
  pad.append(svg("rect", { x: "8", y: "8", width: "84", height: "84", class: "mixer-pad-area" }));
  for (const point of space.points) {
    const [u, v] = toPad(point.at[0], point.at[1]);
    const dot = svg("circle", { cx: String(u), cy: String(v), r: "2.5", class: "mixer-pad-dot" });
    const label = svg("text", {
      x: String(clamp(u, 14, 86)),
      y: String(v > 50 ? v - 4 : v + 8),
      class: "mixer-pad-label",
      "text-anchor": "middle",
    });
    label.textContent = point.animation;
    pad.append(dot, label);
  }
  const handle = svg("circle", { r: "4", class: "mixer-pad-handle" });
  pad.append(handle);
  const output = el("output", { for: pad.id, "aria-live": "off" });
  const show = () => {
    const [x, y] = [mixer.parameter(px), mixer.parameter(py)];
    const [u, v] = toPad(clamp(x, x0, x1), clamp(y, y0, y1));
    handle.setAttribute("cx", String(u));
    handle.setAttribute("cy", String(v));
    output.textContent = `${px} ${x.toFixed(2)} · ${py} ${y.toFixed(2)}`;
  };
  const set = (x: number, y: number) => {
    mixer.setParameter(px, x);
    mixer.setParameter(py, y);
    show();
    changed();
  };
  const at = (event: PointerEvent) => {
    const rect = pad.getBoundingClientRect();
    const [x, y] = fromPad(
      ((event.clientX - rect.left) / rect.width) * 100,
      ((event.clientY - rect.top) / rect.height) * 100,
    );
    set(x, y);
  };
  pad.addEventListener("pointerdown", (event) => {
    pad.setPointerCapture(event.pointerId);
    at(event);
  });
  pad.addEventListener("pointermove", (event) => {
    if (pad.hasPointerCapture(event.pointerId)) at(event);
  });
  pad.addEventListener("keydown", (event) => {
    const step = event.shiftKey ? 0.25 : 0.05;
    const moves: Record<string, [number, number]> = {
      ArrowLeft: [-step * (x1 - x0), 0],
      ArrowRight: [step * (x1 - x0), 0],
      ArrowUp: [0, step * (y1 - y0)],
      ArrowDown: [0, -step * (y1 - y0)],
    };
    const move = moves[event.key];
    if (!move) return;
    event.preventDefault();
    set(clamp(mixer.parameter(px) + move[0], x0, x1), clamp(mixer.parameter(py) + move[1], y0, y1));
  });
  show();
  return el(
    "div",
    { class: "field" },
    el("div", { class: "field-row" }, el("span", { class: "field-label" }, `${px} × ${py}`), output),
    pad,
  );
}

/** A slider with its value shown beside the label; `apply` runs live while dragging. */
function rangeField(
  id: string,
  label: string,
  value: number,
  [min, max]: [number, number],
  apply: (value: number) => void,
): HTMLElement {
  const step = String((max - min) / 100);
  const input = el("input", { type: "range", id, min: String(min), max: String(max), step, value: String(value) });
  const output = el("output", { for: id, "aria-live": "off" }, value.toFixed(2));
  input.addEventListener("input", () => {
    const v = input.valueAsNumber;
    apply(v);
    output.textContent = v.toFixed(2);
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
  sources: Sources,
  picked: { name?: string },
  attempt: (call: () => void) => void,
  rebuild: () => void,
): HTMLElement[] {
  const next = sourceSelect("mixer-next", "Next animation", picked.name ?? sources.animations[0], sources, false);
  next.addEventListener("change", () => {
    picked.name = next.value;
  });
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
  const go = el("button", { type: "button", id: "mixer-switch" }, "Switch");
  go.addEventListener("click", () => {
    if (next.value === "") return;
    attempt(() => mixer.crossfade(next.value));
    rebuild();
  });
  return [
    el("span", { class: "field-label" }, "Crossfade layer 0"),
    el("div", { class: "field-row" }, el("label", { for: next.id }, "Next"), next),
    el("div", { class: "field-row" }, el("label", { for: mix.id }, "Mix duration (s)"), mix),
    go,
  ];
}

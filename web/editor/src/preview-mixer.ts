// What the mixer panel does to the character's mixer, without any DOM: a list of layers
// (each an animation or blend space with a weight, a bone mask and an additive flag), the
// blend-space parameters, and crossfades on layer 0. The demo's set-ups are presets; the
// preset shown is whichever the layers match now, however they got so (none: a custom mix).
// Every layer the panel does not use is reset, so nothing is left behind.
import type { Character, Project } from "@gelenk/core";

/** The parts of a character the mixer drives. */
export type MixerTarget = Pick<
  Character,
  "setLayer" | "clearLayer" | "setLayerWeight" | "setLayerAdditive" | "setLayerMask" | "setParameter"
>;

/** What the mixer reads of the project (re-read after every edit). */
export type MixerProject = Pick<
  Project,
  | "animationNames"
  | "blendSpaceNames"
  | "boneNames"
  | "parameterNames"
  | "blendSpaceParameters"
  | "blendSpaceAnimations"
  | "blendSpacePositions"
>;

/** The animations, blend space, parameter and bone the presets use. */
export interface PreviewNames {
  walk: string;
  run: string;
  wave: string;
  blendSpace: string;
  parameter: string;
  /** The bone (with its descendants) that the layered preset's layer 1 is masked to. */
  maskBone: string;
}

/** The demo project's names (public/demo/hero/hero.json). */
export const DEMO_NAMES: PreviewNames = {
  walk: "walk",
  run: "run",
  wave: "wave",
  blendSpace: "locomotion",
  parameter: "speed",
  maskBone: "upper_arm_right",
};

/** One layer of the panel. */
export interface MixerLayer {
  /** An animation or blend space; undefined: the layer plays nothing. */
  source: string | undefined;
  weight: number;
  additive: boolean;
  /** Bones the layer is restricted to (empty: the whole skeleton). */
  mask: string[];
  /** Whether the mask takes the bones' descendants too. */
  recursive: boolean;
}

export type Preset = "walk" | "layered" | "blend";

export const PRESETS: readonly { preset: Preset; label: string }[] = [
  { preset: "walk", label: "Walk" },
  { preset: "layered", label: "Walk + wave (layered)" },
  { preset: "blend", label: "Walk ↔ run (blend)" },
];

/** A blend space as the panel draws it: its parameters and its points. */
export interface BlendSpaceInfo {
  parameters: string[];
  points: { animation: string; at: [number, number] }[];
}

export const MAX_MIX_SECONDS = 5;
/** Layers the panel offers (the core has 64). */
export const MAX_PANEL_LAYERS = 8;

export function clamp(value: number, min: number, max: number): number {
  return Math.min(max, Math.max(min, value));
}

/** The presets the project has everything for. */
export function availablePresets(project: MixerProject, names: PreviewNames): Set<Preset> {
  const animations = new Set(project.animationNames());
  const has = (...wanted: string[]) => wanted.every((name) => animations.has(name));
  const presets = new Set<Preset>();
  if (has(names.walk)) presets.add("walk");
  if (has(names.walk, names.wave) && project.boneNames().includes(names.maskBone)) presets.add("layered");
  if (project.blendSpaceNames().includes(names.blendSpace) && project.parameterNames().includes(names.parameter)) {
    presets.add("blend");
  }
  return presets;
}

export function blendSpaceInfo(project: MixerProject, name: string): BlendSpaceInfo | undefined {
  const parameters = project.blendSpaceParameters(name);
  const animations = project.blendSpaceAnimations(name);
  const positions = project.blendSpacePositions(name);
  if (!parameters || !animations || !positions) return undefined;
  const points = animations.map((animation, i) => ({
    animation,
    at: [positions[2 * i] ?? 0, positions[2 * i + 1] ?? 0] as [number, number],
  }));
  return { parameters, points };
}

/** The range a parameter's control spans: its points' extent on that axis (0–1 when flat). */
export function axisRange(space: BlendSpaceInfo, axis: 0 | 1): [number, number] {
  const values = space.points.map((p) => p.at[axis]);
  const min = Math.min(...values);
  const max = Math.max(...values);
  return Number.isFinite(min) && Number.isFinite(max) && max > min ? [min, max] : [0, 1];
}

function defaultLayer(source?: string): MixerLayer {
  return { source, weight: 1, additive: false, mask: [], recursive: true };
}

/** The layers a preset plays. */
function presetLayers(preset: Preset, n: PreviewNames): MixerLayer[] {
  switch (preset) {
    case "walk":
      return [defaultLayer(n.walk)];
    case "layered":
      return [defaultLayer(n.walk), { ...defaultLayer(n.wave), mask: [n.maskBone] }];
    case "blend":
      return [defaultLayer(n.blendSpace)];
  }
}

/** Whether two layers play the same (without a mask, recursive does not matter). */
function sameLayer(a: Readonly<MixerLayer>, b: Readonly<MixerLayer>): boolean {
  const masks = new Set(a.mask);
  return (
    a.source === b.source &&
    a.weight === b.weight &&
    a.additive === b.additive &&
    masks.size === new Set(b.mask).size &&
    b.mask.every((bone) => masks.has(bone)) &&
    (a.mask.length === 0 || a.recursive === b.recursive)
  );
}

/** Drives the character's layers from the panel's list. */
export class PreviewMixer {
  private list: MixerLayer[] = [defaultLayer()];
  /** What each character layer was last set to play (undefined: must be set again). */
  private playing: (string | undefined)[] = [];
  /** Character layers the mixer set, to reset when the list shrinks. */
  private used = 0;
  private readonly parameters = new Map<string, number>();
  private mixSeconds = 0.3;
  private readonly reapplied: (() => void)[] = [];

  constructor(
    private readonly target: MixerTarget,
    private readonly project: MixerProject,
    readonly names: PreviewNames = DEMO_NAMES,
  ) {
    const presets = availablePresets(project, names);
    if (presets.has("walk")) this.preset("walk");
    else {
      this.list = [defaultLayer(project.animationNames()[0] ?? project.blendSpaceNames()[0])];
      this.apply();
    }
  }

  /**
   * The preset whose layers these are now (chosen, or edited back into it by hand), or
   * "custom" when they match none (a preset's parameter values do not count).
   */
  get mode(): Preset | "custom" {
    const available = availablePresets(this.project, this.names);
    const match = PRESETS.find(({ preset }) => {
      const layers = presetLayers(preset, this.names);
      return (
        available.has(preset) &&
        layers.length === this.list.length &&
        layers.every((layer, i) => {
          const own = this.list[i];
          return own !== undefined && sameLayer(own, layer);
        })
      );
    });
    return match?.preset ?? "custom";
  }

  get layers(): readonly Readonly<MixerLayer>[] {
    return this.list;
  }

  /** What layer 0 plays (an animation or blend space), for the onion skin. */
  get layer0Source(): string | undefined {
    return this.list[0]?.source;
  }

  get mix(): number {
    return this.mixSeconds;
  }

  /** The crossfade's mix duration in seconds. */
  setMix(seconds: number): void {
    if (Number.isFinite(seconds)) this.mixSeconds = clamp(seconds, 0, MAX_MIX_SECONDS);
  }

  /** A blend-space parameter's value (0 until set). */
  parameter(name: string): number {
    return this.parameters.get(name) ?? 0;
  }

  setParameter(name: string, value: number): void {
    if (!Number.isFinite(value)) return;
    this.parameters.set(name, value);
    this.target.setParameter(name, value);
  }

  /** Replaces the layers with one of the demo's set-ups, at once (a paused preview shows it). */
  preset(preset: Preset): void {
    this.list = presetLayers(preset, this.names);
    const parameter = this.names.parameter;
    if (preset === "blend" && !this.parameters.has(parameter)) this.parameters.set(parameter, 0);
    this.apply();
  }

  /** Adds an empty layer on top; returns its index (undefined at the panel's limit). */
  addLayer(): number | undefined {
    if (this.list.length >= MAX_PANEL_LAYERS) return undefined;
    this.list.push(defaultLayer());
    this.apply();
    return this.list.length - 1;
  }

  /** Removes a layer above 0; the ones above it move down. */
  removeLayer(index: number): void {
    if (index <= 0 || index >= this.list.length) return;
    this.list.splice(index, 1);
    // The layers above moved: play them again on their new layer numbers.
    this.playing.length = index;
    this.apply();
  }

  /** Plays `source` on a layer (crossfading over `mix` seconds); undefined stops it. */
  setSource(index: number, source: string | undefined, mix = 0): void {
    const layer = this.list[index];
    if (!layer) return;
    layer.source = source;
    this.apply(index, mix);
  }

  /** Layer 0 fades to `animation` over the mix duration. */
  crossfade(animation: string): void {
    this.setSource(0, animation, this.mixSeconds);
  }

  setWeight(index: number, weight: number): void {
    const layer = this.list[index];
    if (!layer || !Number.isFinite(weight)) return;
    layer.weight = clamp(weight, 0, 1);
    this.target.setLayerWeight(index, layer.weight);
  }

  setAdditive(index: number, additive: boolean): void {
    const layer = this.list[index];
    if (!layer) return;
    layer.additive = additive;
    this.target.setLayerAdditive(index, additive);
  }

  /** Restricts a layer to `bones` (and, when recursive, their descendants); [] clears it. */
  setMask(index: number, bones: string[], recursive = this.list[index]?.recursive ?? true): void {
    const layer = this.list[index];
    if (!layer) return;
    this.target.setLayerMask(index, bones, recursive);
    layer.mask = [...bones];
    layer.recursive = recursive;
  }

  /**
   * Plays the layers again from scratch, onto a character whose mixer was reset (after an
   * edit). What no longer fits the document (a renamed animation or mask bone) is dropped;
   * layer 0 then plays the document's first animation (another project was opened), so
   * the preview never stands still unasked.
   */
  reapply(): void {
    const names = [...this.project.animationNames(), ...this.project.blendSpaceNames()];
    const animations = new Set(names);
    const bones = new Set(this.project.boneNames());
    this.list.forEach((layer, i) => {
      if (layer.source !== undefined && !animations.has(layer.source)) layer.source = i === 0 ? names[0] : undefined;
      layer.mask = layer.mask.filter((b) => bones.has(b));
    });
    this.playing = [];
    this.apply();
    for (const listener of this.reapplied) listener();
  }

  /** Calls `listener` after every `reapply` (the document's names may have changed). */
  onReapply(listener: () => void): void {
    this.reapplied.push(listener);
  }

  /** Puts the list on the character; `index` crossfades over `mix` (the others cut). */
  private apply(index?: number, mix = 0): void {
    for (const [name, value] of this.parameters) {
      if (this.project.parameterNames().includes(name)) this.target.setParameter(name, value);
    }
    this.list.forEach((layer, i) => {
      if (layer.source === undefined) this.target.clearLayer(i);
      else if (this.playing[i] !== layer.source) {
        this.target.setLayer(i, layer.source, true, i === index ? mix : 0, 1);
      }
      this.playing[i] = layer.source;
      this.target.setLayerMask(i, layer.mask, layer.recursive);
      this.target.setLayerWeight(i, layer.weight);
      this.target.setLayerAdditive(i, layer.additive);
    });
    for (let i = this.list.length; i < this.used; i++) resetLayer(this.target, i);
    this.playing.length = this.list.length;
    this.used = this.list.length;
  }
}

/** Empties a layer and gives it back the defaults: no mask, weight 1, not additive. */
function resetLayer(target: MixerTarget, layer: number): void {
  target.clearLayer(layer);
  target.setLayerMask(layer, [], false);
  target.setLayerWeight(layer, 1);
  target.setLayerAdditive(layer, false);
}

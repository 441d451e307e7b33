// What the preview panel does to the character's mixer, without any DOM: each mode sets
// the layers it uses and resets the ones it does not, so switching modes never leaves a
// mask, weight or additive flag behind.
import type { Character, Project } from "@gelenk/core";

export type PreviewMode = "walk" | "layered" | "blend" | "crossfade";

/** The parts of a character the preview drives. */
export type MixerTarget = Pick<
  Character,
  "setLayer" | "clearLayer" | "setLayerWeight" | "setLayerAdditive" | "setLayerMask" | "setParameter"
>;

/** The animations, blend space, parameter and bone the modes use. */
export interface PreviewNames {
  walk: string;
  run: string;
  wave: string;
  blendSpace: string;
  parameter: string;
  /** The bone (with its descendants) that the layered mode's layer 1 is masked to. */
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

/** What one layer plays, for the panel's read-out. */
export interface LayerInfo {
  source: string;
  weight: number;
  additive: boolean;
  mask?: string;
}

const BASE = 0;
const OVERLAY = 1;
export const MAX_MIX_SECONDS = 5;

/** The modes the project has everything for. */
export function availableModes(project: Project, names: PreviewNames): Set<PreviewMode> {
  const animations = new Set(project.animationNames());
  const has = (...wanted: string[]) => wanted.every((name) => animations.has(name));
  const modes = new Set<PreviewMode>();
  if (has(names.walk)) modes.add("walk");
  if (has(names.walk, names.wave) && project.boneNames().includes(names.maskBone)) modes.add("layered");
  if (project.blendSpaceNames().includes(names.blendSpace) && project.parameterNames().includes(names.parameter)) {
    modes.add("blend");
  }
  if (animations.size > 0) modes.add("crossfade");
  return modes;
}

export function clamp(value: number, min: number, max: number): number {
  return Math.min(max, Math.max(min, value));
}

/** Drives layers 0 and 1 of a character for the preview modes. */
export class PreviewMixer {
  private current: PreviewMode = "walk";
  /** What layer 0 plays now (undefined: not set by the preview yet). */
  private base: string | undefined;
  private overlayWeight = 1;
  private overlayAdditive = false;
  private speed = 0;
  private mixSeconds = 0.3;
  private crossfadeTarget: string;

  constructor(
    private readonly target: MixerTarget,
    readonly names: PreviewNames,
  ) {
    this.crossfadeTarget = names.walk;
    resetLayer(target, BASE);
    this.setMode("walk");
  }

  get mode(): PreviewMode {
    return this.current;
  }

  get weight(): number {
    return this.overlayWeight;
  }

  get additive(): boolean {
    return this.overlayAdditive;
  }

  get parameterValue(): number {
    return this.speed;
  }

  get mix(): number {
    return this.mixSeconds;
  }

  /** The animation that crossfade mode plays (or fades to) on layer 0. */
  get crossfadeAnimation(): string {
    return this.crossfadeTarget;
  }

  /** Switches mode at once (no crossfade), so a paused preview shows the new mode. */
  setMode(mode: PreviewMode): void {
    this.current = mode;
    switch (mode) {
      case "walk":
        this.playBase(this.names.walk, 0);
        resetLayer(this.target, OVERLAY);
        break;
      case "layered":
        this.playBase(this.names.walk, 0);
        this.playOverlay();
        break;
      case "blend":
        this.playBase(this.names.blendSpace, 0);
        this.target.setParameter(this.names.parameter, this.speed);
        resetLayer(this.target, OVERLAY);
        break;
      case "crossfade":
        this.playBase(this.crossfadeTarget, 0);
        resetLayer(this.target, OVERLAY);
        break;
    }
  }

  /**
   * Plays the mode again from scratch, onto a character whose mixer was reset (after an
   * edit). A layer that no longer fits the document (a renamed mask bone) is left out.
   */
  reapply(): void {
    this.base = undefined;
    try {
      this.setMode(this.current);
    } catch {
      resetLayer(this.target, OVERLAY);
    }
  }

  /** Layer 1's weight in the layered mode (0–1). */
  setWeight(weight: number): void {
    this.overlayWeight = clamp(weight, 0, 1);
    if (this.current === "layered") this.target.setLayerWeight(OVERLAY, this.overlayWeight);
  }

  /** Whether layer 1 adds to layer 0 in the layered mode instead of replacing it. */
  setAdditive(additive: boolean): void {
    this.overlayAdditive = additive;
    if (this.current === "layered") this.target.setLayerAdditive(OVERLAY, additive);
  }

  /** The blend-space parameter (0: walk, 1: run in the demo). */
  setParameterValue(value: number): void {
    this.speed = clamp(value, 0, 1);
    if (this.current === "blend") this.target.setParameter(this.names.parameter, this.speed);
  }

  /** The crossfade mode's mix duration in seconds. */
  setMix(seconds: number): void {
    if (Number.isFinite(seconds)) this.mixSeconds = clamp(seconds, 0, MAX_MIX_SECONDS);
  }

  /** Fades layer 0 to `animation` over the mix duration (crossfade mode only). */
  crossfade(animation: string): void {
    this.crossfadeTarget = animation;
    if (this.current === "crossfade") this.playBase(animation, this.mixSeconds);
  }

  /** What layers 0 and 1 play now. */
  layers(): LayerInfo[] {
    const base: LayerInfo = { source: this.base ?? "—", weight: 1, additive: false };
    if (this.current !== "layered") return [base];
    const overlay: LayerInfo = {
      source: this.names.wave,
      weight: this.overlayWeight,
      additive: this.overlayAdditive,
      mask: this.names.maskBone,
    };
    return [base, overlay];
  }

  private playBase(source: string, mix: number): void {
    if (this.base === source) return;
    this.target.setLayer(BASE, source, true, mix, 1);
    this.base = source;
  }

  private playOverlay(): void {
    this.target.setLayer(OVERLAY, this.names.wave, true, 0, 1);
    this.target.setLayerMask(OVERLAY, [this.names.maskBone], true);
    this.target.setLayerWeight(OVERLAY, this.overlayWeight);
    this.target.setLayerAdditive(OVERLAY, this.overlayAdditive);
  }
}

/** Empties a layer and gives it back the defaults: no mask, weight 1, not additive. */
function resetLayer(target: MixerTarget, layer: number): void {
  target.clearLayer(layer);
  target.setLayerMask(layer, [], false);
  target.setLayerWeight(layer, 1);
  target.setLayerAdditive(layer, false);
}

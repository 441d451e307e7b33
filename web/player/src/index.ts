export { parseBackground } from "./background.js";
export { GelenkPlayerElement, type GelenkPlayerElementEvents } from "./element.js";
export type { AnimationEvent, CompleteEvent, PlayerEvents, PlayerEventType } from "./events.js";
export type { Fit } from "./fit.js";
export {
  type AddAnimationOptions,
  type DebugOverlays,
  Player,
  type PlayerCanvas,
  type PlayerOptions,
  type ScreenRect,
  type SetAnimationOptions,
} from "./player.js";

// `@gelenk/player/worker`: the Player without the `<gelenk-player>` element (a worker has
// no DOM to define it in), for an OffscreenCanvas in a worker (WebGPU only).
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

import {
  type CanvasRenderer,
  type Character,
  type Core,
  type Flavor,
  type Gpu,
  loadCore,
  type Project,
  sharedGpu,
} from "@gelenk/core";
import { parseBackground } from "./background.js";
import { Emitter, type PlayerEvents, type PlayerEventType, parseMixerEvent, toError } from "./events.js";
import { type Fit, fitView, isFit, type View } from "./fit.js";
import { acquireProject, sizeToElement } from "./load.js";
import { type VisibilityWatch, watchVisibility } from "./visibility.js";

/** Frames `frameTime` takes its median over. */
const FRAME_TIMES = 60;

/** Which editor overlays `debug` draws over the character. */
export interface DebugOverlays {
  bones?: boolean;
  meshes?: boolean;
  ik?: boolean;
  cloth?: boolean;
}

export interface PlayerOptions {
  /** URL of a .gelenk file. One of `src` or `data` is required. */
  src?: string;
  /** The bytes of a .gelenk file. */
  data?: Uint8Array;
  /** Animation (or blend space) to play on layer 0; default: the first in the file (none: the setup pose). */
  animation?: string;
  /** Skin to show; default: the file's default skin. */
  skin?: string;
  /** Loop the animation; default true. */
  loop?: boolean;
  /** Start playing at once; default true. */
  autoplay?: boolean;
  /** Playback speed factor; default 1. */
  speed?: number;
  /** How the character is framed: "contain" (default), "cover" or "none" (1 world unit = 1 CSS px). */
  fit?: Fit;
  /** CSS pixels kept free around the character (its setup pose and every animation); default 16. */
  padding?: number;
  /** "transparent" (default), "#rgb" or "#rrggbb". */
  background?: string;
  /** Draws bones and IK targets (`true`) or the chosen overlays over the character; default false. */
  debug?: boolean | DebugOverlays;
  /** Force a wasm build ("webgpu" or "webgl"); default: WebGPU when available. */
  flavor?: Flavor;
  /**
   * A core the page loaded itself (`loadCore`, or `loadEditorCore` for a page that also
   * edits); default: the player's core of `flavor`, loaded once per page.
   */
  core?: Core;
  /**
   * Default true: the canvas holds premultiplied colour, as the player draws end to end.
   * false asks for a straight-alpha canvas, which browsers do not offer (WebGPU canvases
   * are premultiplied or opaque): the player stays premultiplied and says so on `on("error")`.
   */
  premultipliedAlpha?: boolean;
  /**
   * Canvas pixels per CSS pixel for an OffscreenCanvas (a page's canvas follows its
   * element and `window.devicePixelRatio`); default: `devicePixelRatio` where the scope
   * has one, else 1. Used for `padding` and the CSS-pixel coordinates of the methods.
   */
  devicePixelRatio?: number;
}

/** What a player draws into: a page's canvas, or an OffscreenCanvas (WebGPU only; e.g. in a worker). */
export type PlayerCanvas = HTMLCanvasElement | OffscreenCanvas;

/** A rectangle in CSS pixels relative to the canvas's top-left corner. */
export interface ScreenRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface SetAnimationOptions {
  /** Default true. */
  loop?: boolean;
  /** Crossfade from what the layer played, in seconds; default 0 (a cut). */
  mix?: number;
  /** This layer's speed factor; default 1. */
  speed?: number;
}

export interface AddAnimationOptions {
  /** Default true. */
  loop?: boolean;
  /** Seconds into the current entry to start; default: when its play-through ends. */
  delay?: number;
  /** Crossfade seconds; default 0. */
  mix?: number;
}

/**
 * Plays one .gelenk file in a canvas: loads, fits the character, runs the frame loop.
 * Every player of a page draws on one GPU device (`sharedGpu`), and players of the same
 * file (the same `src` URL, or the same `data` array) share its loaded project and its
 * textures on the GPU. Methods never throw for names the file may lack (animations,
 * skins, bones, parameters, IK constraints): they report to `on("error")` and return false.
 */
export class Player<C extends PlayerCanvas = HTMLCanvasElement> {
  /** Frames drawn so far. */
  frames = 0;
  private lastDrawCalls = 0;
  private readonly emitter = new Emitter();
  private readonly beforeDrawHandlers: ((renderer: CanvasRenderer) => void)[] = [];
  private playing: boolean;
  private lastTimestamp: number | undefined;
  private frameRequest = 0;
  /** Page canvases only: an OffscreenCanvas has no element to observe. */
  private readonly resizeObserver: ResizeObserver | undefined;
  private readonly visibility: VisibilityWatch | undefined;
  private view: View = { centerX: 0, centerY: 0, pixelsPerUnit: 1 };
  private disposed = false;
  private failed = false;
  /** The setup pose and every animation fit inside this box (world units). */
  private readonly contentBounds: Float32Array;
  private fitMode: Fit;
  private clear: [number, number, number, number];
  private playSpeed: number;
  /** Milliseconds spent in each of the last FRAME_TIMES frame callbacks (a ring). */
  private readonly frameTimes = new Float64Array(FRAME_TIMES);

  private constructor(
    readonly canvas: C,
    readonly core: Core,
    readonly project: Project,
    readonly character: Character,
    /** The page's GPU this player draws with (shared by every player of the page). */
    readonly gpu: Gpu,
    private readonly renderer: CanvasRenderer,
    private readonly releaseProject: () => void,
    private readonly settings: {
      autoplay: boolean;
      speed: number;
      fit: Fit;
      padding: number;
      clear: Clear;
      /** An OffscreenCanvas's canvas pixels per CSS pixel. */
      dpr: number;
    },
    /** Name errors found while creating, reported once the caller could subscribe. */
    startErrors: Error[],
    /** The canvas the player made inside a container element (removed by `dispose`). */
    private readonly ownCanvas: boolean,
  ) {
    this.playing = settings.autoplay;
    this.playSpeed = settings.speed;
    this.fitMode = settings.fit;
    this.clear = settings.clear;
    const bounds = project.contentBounds();
    // A project that shows nothing has no bounds: frame the origin instead.
    this.contentBounds = bounds.every(Number.isFinite) ? bounds : new Float32Array([-1, -1, 1, 1]);
    if (!isOffscreen(canvas)) {
      this.resizeObserver = new ResizeObserver(() => this.resize());
      this.resizeObserver.observe(canvas);
      this.visibility = watchVisibility(canvas, (visible) => this.visibilityChanged(visible));
    }
    this.resize();
    if (startErrors.length > 0) setTimeout(() => startErrors.forEach((e) => this.emitter.emit("error", e)), 0);
    this.schedule();
  }

  /**
   * Loads the file and starts the player in `target`: a canvas, or an element the player
   * fills with a canvas of its own, or an OffscreenCanvas (WebGPU only: in a worker, or
   * from `transferControlToOffscreen`; import `@gelenk/player/worker` there, which has no
   * element). Rejects when the file cannot be loaded (an HTTP or
   * network error, a corrupt or refused file) or an option is invalid, with a message that
   * names the problem; nothing is drawn then. Unknown `animation` or `skin` names go to
   * `on("error")` (right after this resolves) and the player shows the setup pose or skin.
   */
  static create(target: HTMLCanvasElement | HTMLElement, options: PlayerOptions): Promise<Player>;
  static create(target: OffscreenCanvas, options: PlayerOptions): Promise<Player<OffscreenCanvas>>;
  static async create(target: HTMLElement | OffscreenCanvas, options: PlayerOptions): Promise<Player<PlayerCanvas>> {
    const clear = parseBackground(options.background ?? "transparent");
    const fit = options.fit ?? "contain";
    if (!isFit(fit)) throw new Error(`fit "${fit}" is not "contain", "cover" or "none"`);
    const speed = finite("speed", options.speed ?? 1);
    const padding = finite("padding", options.padding ?? 16);
    const dpr = finite("devicePixelRatio", options.devicePixelRatio ?? (globalThis.devicePixelRatio || 1));
    const core = options.core ?? (await loadCore(options.flavor));
    if (isOffscreen(target) && core.flavor === "webgl") {
      throw new Error(
        "an OffscreenCanvas needs WebGPU, which this browser lacks (the WebGL2 fallback draws into page canvases only)",
      );
    }
    const shared = acquireProject(core, options);
    const offscreen = isOffscreen(target);
    const ownCanvas = !offscreen && !(target instanceof HTMLCanvasElement);
    let canvas: PlayerCanvas | undefined;
    let character: Character | undefined;
    let renderer: CanvasRenderer | undefined;
    const startErrors: Error[] = [];
    try {
      const project = await shared.project;
      const gpu = await sharedGpu(core);
      character = new core.wasm.Character(project);
      const animation = options.animation ?? project.animationNames()[0];
      if (animation !== undefined) {
        try {
          character.setAnimation(animation, options.loop ?? true);
        } catch (error) {
          startErrors.push(toError(error));
        }
      }
      if (options.skin !== undefined) {
        try {
          character.setSkin(options.skin);
        } catch (error) {
          startErrors.push(toError(error));
        }
      }
      if (offscreen) {
        canvas = target;
        renderer = gpu.createOffscreenRenderer(target);
      } else {
        const page = target instanceof HTMLCanvasElement ? target : createCanvas(target);
        canvas = page;
        sizeToElement(page);
        renderer = gpu.createRenderer(page);
      }
      renderer.setProject(project);
      if (options.premultipliedAlpha === false && renderer.alphaMode !== "postmultiplied") {
        startErrors.push(
          new Error(
            `premultipliedAlpha: false is not available (${renderer.backend} canvases composite premultiplied or opaque pixels): drawing premultiplied`,
          ),
        );
      }
      if (options.debug) setOverlays(renderer, options.debug);
      return new Player(
        canvas,
        core,
        project,
        character,
        gpu,
        renderer,
        shared.release,
        { autoplay: options.autoplay ?? true, speed, fit, padding, clear, dpr },
        startErrors,
        ownCanvas,
      );
    } catch (error) {
      // Nothing is left behind in wasm memory (or the page) when loading fails half-way.
      renderer?.free();
      character?.free();
      if (ownCanvas) (canvas as HTMLCanvasElement | undefined)?.remove();
      shared.release();
      throw error;
    }
  }

  /** Calls `handler` on each `type` event; returns the function that unsubscribes it. */
  on<K extends PlayerEventType>(type: K, handler: (event: PlayerEvents[K]) => void): () => void {
    return this.emitter.on(type, handler);
  }

  /**
   * Calls `handler` every frame after the character is posed and before it is drawn,
   * with the canvas renderer: e.g. to add onion-skin ghosts (`addGhost`), which it
   * draws under the character until `clearGhosts`. Returns the function that unsubscribes it.
   */
  beforeDraw(handler: (renderer: CanvasRenderer) => void): () => void {
    this.beforeDrawHandlers.push(handler);
    return () => {
      const index = this.beforeDrawHandlers.indexOf(handler);
      if (index >= 0) this.beforeDrawHandlers.splice(index, 1);
    };
  }

  /** "WebGPU" or "WebGL2/GL". */
  get backend(): string {
    return this.renderer.backend;
  }

  /**
   * Whether the canvas holds premultiplied colour: true wherever the browser composites
   * premultiplied canvases (every WebGPU and WebGL2 browser), whatever `premultipliedAlpha` asked.
   */
  get premultipliedAlpha(): boolean {
    return this.renderer.alphaMode !== "postmultiplied";
  }

  /** Layer 0's time (seconds, or cycles for a blend space). */
  get time(): number {
    return this.character.time;
  }

  /** The character's draw calls in the last frame (one per batch sharing an image and blend mode; overlays not counted). */
  get drawCalls(): number {
    return this.lastDrawCalls;
  }

  /**
   * CPU time of one frame in milliseconds: the median time spent in the player's frame
   * callback (advance, events, pose, draw list, GPU submission) over the last 60 frames;
   * 0 before the first frame. GPU work that runs after the callback is not counted.
   */
  get frameTime(): number {
    const count = Math.min(this.frames, FRAME_TIMES);
    if (count === 0) return 0;
    const sorted = this.frameTimes.slice(0, count).sort();
    return sorted[Math.floor(count / 2)];
  }

  /** Whether the animations advance (the player still draws while paused, e.g. IK targets). */
  get paused(): boolean {
    return !this.playing;
  }

  /** Whether the frame loop runs: false while off screen, in a hidden tab, after a failed frame or dispose. */
  get running(): boolean {
    return this.frameRequest !== 0;
  }

  play(): void {
    this.playing = true;
  }

  pause(): void {
    this.playing = false;
  }

  /**
   * Moves every layer forward by `seconds` now, firing the events it crosses (the next
   * frame draws the result). With `pause()`, a page drives the player from its own clock.
   */
  advance(seconds: number): void {
    if (!Number.isFinite(seconds)) {
      this.fail(`advance: ${seconds} is not a finite time`);
      return;
    }
    if (this.attempt(() => this.character.advance(seconds))) this.dispatchMixerEvents();
  }

  /** Jumps layer 0 to `seconds` without firing events. */
  seek(seconds: number): void {
    if (Number.isFinite(seconds)) this.character.setTime(seconds);
    else this.fail(`seek: ${seconds} is not a finite time`);
  }

  get speed(): number {
    return this.playSpeed;
  }

  /** The playback speed factor of every layer (0 freezes time, crossfades included). */
  set speed(value: number) {
    if (Number.isFinite(value)) this.playSpeed = value;
    else this.fail(`speed ${value} is not a finite number`);
  }

  get fit(): Fit {
    return this.fitMode;
  }

  set fit(value: Fit) {
    if (!isFit(value)) {
      this.fail(`fit "${value}" is not "contain", "cover" or "none"`);
      return;
    }
    this.fitMode = value;
    this.resize();
  }

  /** "transparent", "#rgb" or "#rrggbb"; anything else goes to `on("error")`. */
  set background(text: string) {
    this.attempt(() => {
      this.clear = parseBackground(text);
    });
  }

  /** Overlays drawn over the character: `true` for bones and IK targets, or a choice. */
  set debug(value: boolean | DebugOverlays) {
    setOverlays(this.renderer, value);
  }

  /**
   * Plays `name` (an animation or blend space) on `layer` (0 is the base; higher layers
   * play over it), crossfading over `mix` seconds from what the layer played.
   */
  setAnimation(layer: number, name: string, options: SetAnimationOptions = {}): boolean {
    const { loop = true, mix = 0, speed = 1 } = options;
    return this.attempt(() => this.character.setLayer(checkLayer(layer), name, loop, mix, speed));
  }

  /** Queues `name` on `layer` after `delay` seconds of the current entry (default: when it ends). */
  addAnimation(layer: number, name: string, options: AddAnimationOptions = {}): boolean {
    const { loop = true, delay, mix = 0 } = options;
    return this.attempt(() => this.character.addLayer(checkLayer(layer), name, loop, mix, delay));
  }

  /** Stops what `layer` plays (and what is queued on it). */
  clearAnimation(layer: number): boolean {
    return this.attempt(() => this.character.clearLayer(checkLayer(layer)));
  }

  /** How much `layer` shows over the layers below it, 0–1. */
  setLayerWeight(layer: number, weight: number): boolean {
    return this.attempt(() => this.character.setLayerWeight(checkLayer(layer), weight));
  }

  /** Adds `layer`'s offsets from the setup pose instead of replacing the pose below. */
  setLayerAdditive(layer: number, additive: boolean): boolean {
    return this.attempt(() => this.character.setLayerAdditive(checkLayer(layer), additive));
  }

  /** Restricts `layer` to the named bones (and their descendants); an empty list removes the mask. */
  setLayerMask(layer: number, bones: string[], recursive = true): boolean {
    return this.attempt(() => this.character.setLayerMask(checkLayer(layer), bones, recursive));
  }

  /** Sets a blend-space parameter (e.g. the demo's "speed": 0 walks, 1 runs). */
  setParameter(name: string, value: number): boolean {
    return this.attempt(() => this.character.setParameter(name, value));
  }

  /** Shows the named skin; undefined returns to the default skin. */
  setSkin(name: string | undefined): boolean {
    return this.attempt(() => this.character.setSkin(name));
  }

  /**
   * Aims the named IK constraint at (x, y) in CSS pixels from the canvas's top left (a
   * pointer position), at `mix` (default 1: fully; `null` keeps the animation's mix).
   */
  setIkTarget(name: string, x: number, y: number, options: { mix?: number | null } = {}): boolean {
    const { mix = 1 } = options;
    const [wx, wy] = this.toWorld(x, y);
    return this.attempt(() => {
      this.character.setIkTarget(name, wx, wy);
      this.character.setIkMix(name, mix ?? undefined);
    });
  }

  /** Returns the named IK constraint to its target bone and its animated mix. */
  clearIkTarget(name: string): boolean {
    return this.attempt(() => {
      this.character.clearIkTarget(name);
      this.character.setIkMix(name, undefined);
    });
  }

  /** `[x, y]` of a bone's origin in world units as of the last frame (`toScreen` converts it). */
  boneWorldPosition(name: string): [number, number] | undefined {
    const position = this.character.boneWorldPosition(name);
    if (!position) {
      this.fail(`no bone named '${name}'`);
      return undefined;
    }
    return [position[0], position[1]];
  }

  /** Where the character's setup pose lies on the canvas, in CSS pixels. */
  characterRect(): ScreenRect {
    const [minX, minY, maxX, maxY] = this.project.setupBounds();
    const [left, top] = this.toScreen(minX, maxY);
    const [right, bottom] = this.toScreen(maxX, minY);
    return { x: left, y: top, width: right - left, height: bottom - top };
  }

  /** A world point (y up) in CSS pixels from the canvas's top left. */
  toScreen(x: number, y: number): [number, number] {
    const dpr = this.cssScale();
    return [
      (this.canvas.width / 2 + (x - this.view.centerX) * this.view.pixelsPerUnit) / dpr,
      (this.canvas.height / 2 - (y - this.view.centerY) * this.view.pixelsPerUnit) / dpr,
    ];
  }

  /** The world point under CSS pixel (x, y) from the canvas's top left (e.g. the pointer). */
  toWorld(x: number, y: number): [number, number] {
    const dpr = this.cssScale();
    return [
      this.view.centerX + (x * dpr - this.canvas.width / 2) / this.view.pixelsPerUnit,
      this.view.centerY - (y * dpr - this.canvas.height / 2) / this.view.pixelsPerUnit,
    ];
  }

  /**
   * Sets an OffscreenCanvas's drawing buffer to `width × height` canvas pixels (a page's
   * canvas follows its element instead: this does nothing there) and refits the view.
   */
  setCanvasSize(width: number, height: number): void {
    if (!isOffscreen(this.canvas)) return;
    this.canvas.width = Math.max(1, Math.round(width));
    this.canvas.height = Math.max(1, Math.round(height));
    this.resize();
  }

  /** Canvas pixels per CSS pixel. */
  private cssScale(): number {
    if (isOffscreen(this.canvas)) return this.settings.dpr;
    return this.canvas.width / Math.max(1, this.canvas.clientWidth);
  }

  /**
   * Stops the loop and frees the wasm objects and what they hold on the GPU (the
   * renderer's buffers and textures, the canvas's surface, and the project's textures
   * when no other player draws the project); the player cannot be used afterwards.
   */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    cancelAnimationFrame(this.frameRequest);
    this.frameRequest = 0;
    this.resizeObserver?.disconnect();
    this.visibility?.stop();
    this.renderer.free();
    this.character.free();
    this.releaseProject();
    this.emitter.clear();
    if (this.ownCanvas && !isOffscreen(this.canvas)) this.canvas.remove();
  }

  /** Runs a call into wasm; a thrown error goes to `on("error")` instead. */
  private attempt(call: () => void): boolean {
    if (this.disposed) return false;
    try {
      call();
      return true;
    } catch (error) {
      this.emitter.emit("error", toError(error));
      return false;
    }
  }

  private fail(message: string): void {
    this.emitter.emit("error", new Error(message));
  }

  private resize(): void {
    if (this.disposed) return;
    if (!isOffscreen(this.canvas)) sizeToElement(this.canvas);
    this.renderer.resize(this.canvas.width, this.canvas.height);
    const dpr = isOffscreen(this.canvas) ? this.settings.dpr : window.devicePixelRatio || 1;
    const { width, height } = this.canvas;
    this.view = fitView(this.contentBounds, this.fitMode, width, height, this.settings.padding * dpr, dpr);
  }

  private schedule(): void {
    if (this.frameRequest === 0 && !this.disposed && !this.failed && (this.visibility?.visible ?? true)) {
      this.frameRequest = requestAnimationFrame(this.frame);
    }
  }

  private visibilityChanged(visible: boolean): void {
    if (visible) {
      // Time stood still while hidden: no jump on return.
      this.lastTimestamp = undefined;
      this.schedule();
    } else {
      cancelAnimationFrame(this.frameRequest);
      this.frameRequest = 0;
    }
  }

  private readonly frame = (timestamp: number): void => {
    this.frameRequest = 0;
    if (this.disposed) return;
    const dt = this.lastTimestamp === undefined ? 0 : Math.min(0.25, (timestamp - this.lastTimestamp) / 1000);
    this.lastTimestamp = timestamp;
    const start = performance.now();
    try {
      if (this.playing) {
        this.character.advance(dt * this.playSpeed);
        this.dispatchMixerEvents();
        // A handler may have disposed the player.
        if (this.disposed) return;
      }
      this.character.update();
      for (const handler of this.beforeDrawHandlers) handler(this.renderer);
      const [r, g, b, a] = this.clear;
      const { centerX, centerY, pixelsPerUnit } = this.view;
      this.lastDrawCalls = this.renderer.render(this.character, centerX, centerY, pixelsPerUnit, r, g, b, a);
    } catch (error) {
      // A frame never throws: the loop stops and the error goes to on("error").
      this.failed = true;
      this.emitter.emit("error", toError(error));
      return;
    }
    this.frameTimes[this.frames % FRAME_TIMES] = performance.now() - start;
    this.frames++;
    if (this.frames === 1) this.emitter.emit("loaded", undefined);
    this.schedule();
  };

  private dispatchMixerEvents(): void {
    if (this.character.eventCount() === 0) return;
    for (const raw of this.character.takeEvents()) {
      const parsed = parseMixerEvent(raw);
      if (parsed?.type === "event") this.emitter.emit("event", parsed.event);
      else if (parsed?.type === "complete") this.emitter.emit("complete", parsed.event);
    }
  }
}

type Clear = [number, number, number, number];

function finite(what: string, value: number): number {
  if (!Number.isFinite(value)) throw new Error(`${what} ${value} is not a finite number`);
  return value;
}

/** Layers are small non-negative integers; the core says which are in range. */
function checkLayer(layer: number): number {
  if (!Number.isInteger(layer) || layer < 0) throw new Error(`layer ${layer} is not a layer number (0, 1, 2…)`);
  return layer;
}

function setOverlays(renderer: CanvasRenderer, debug: boolean | DebugOverlays): void {
  const o: DebugOverlays = debug === true ? { bones: true, ik: true } : debug === false ? {} : debug;
  renderer.setOverlays(o.bones ?? false, o.meshes ?? false, o.ik ?? false, o.cloth ?? false);
}

/** True for an OffscreenCanvas (checked first: a worker has no HTMLCanvasElement to test against). */
function isOffscreen(canvas: unknown): canvas is OffscreenCanvas {
  return typeof OffscreenCanvas !== "undefined" && canvas instanceof OffscreenCanvas;
}

/** A canvas that fills `container` (the player sizes its drawing buffer to it). */
function createCanvas(container: HTMLElement): HTMLCanvasElement {
  const canvas = document.createElement("canvas");
  canvas.style.display = "block";
  canvas.style.width = "100%";
  canvas.style.height = "100%";
  container.append(canvas);
  return canvas;
}

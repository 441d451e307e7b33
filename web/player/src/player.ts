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

export interface PlayerOptions {
  /** URL of a .gelenk file. One of `src` or `data` is required. */
  src?: string;
  /** The bytes of a .gelenk file. */
  data?: Uint8Array;
  /** Animation to play; default: the first in the file (none: the setup pose). */
  animation?: string;
  /** Loop the animation; default true. */
  loop?: boolean;
  /** Start playing at once; default true. */
  autoplay?: boolean;
  /** Playback speed factor; default 1. */
  speed?: number;
  /** "transparent" (default), "#rgb" or "#rrggbb". */
  background?: string;
  /** CSS pixels kept free around the character (its setup pose and every animation); default 16. */
  padding?: number;
  /** Force a wasm build ("webgpu" or "webgl"); default: WebGPU when available. */
  flavor?: Flavor;
}

/** A rectangle in CSS pixels relative to the canvas's top-left corner. */
export interface ScreenRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** What a player reports: `error` when a frame fails (the loop stops; nothing is thrown). */
export interface PlayerEvents {
  error: Error;
}

/**
 * Plays one .gelenk file in a canvas: loads, fits the character, runs the frame loop.
 * Every player of a page draws on one GPU device (`sharedGpu`), and players of the same
 * file (the same `src` URL, or the same `data` array) share its loaded project and its
 * textures on the GPU.
 */
export class Player {
  /** Frames drawn so far. */
  frames = 0;
  private readonly listeners: { [K in keyof PlayerEvents]: Set<(event: PlayerEvents[K]) => void> } = {
    error: new Set(),
  };
  private playing: boolean;
  private lastTimestamp: number | undefined;
  private frameRequest = 0;
  private readonly resizeObserver: ResizeObserver;
  private view = { centerX: 0, centerY: 0, pixelsPerUnit: 1 };
  private disposed = false;
  /** The setup pose and every animation fit inside this box (world units). */
  private readonly contentBounds: Float32Array;

  private constructor(
    readonly canvas: HTMLCanvasElement,
    readonly core: Core,
    readonly project: Project,
    readonly character: Character,
    /** The page's GPU this player draws with (shared by every player of the page). */
    readonly gpu: Gpu,
    private readonly renderer: CanvasRenderer,
    private readonly releaseProject: () => void,
    private readonly options: Required<Omit<PlayerOptions, "src" | "data" | "flavor" | "animation" | "background">>,
    private readonly clear: [number, number, number, number],
  ) {
    this.playing = options.autoplay;
    const bounds = project.contentBounds();
    // A project that shows nothing has no bounds: frame the origin instead.
    this.contentBounds = bounds.every(Number.isFinite) ? bounds : new Float32Array([-1, -1, 1, 1]);
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(canvas);
    this.resize();
    this.frameRequest = requestAnimationFrame(this.frame);
  }

  static async create(canvas: HTMLCanvasElement, options: PlayerOptions): Promise<Player> {
    const clear = parseBackground(options.background ?? "transparent");
    const core = await loadCore(options.flavor);
    const shared = acquireProject(core, options);
    let project: Project | undefined;
    let character: Character | undefined;
    let renderer: CanvasRenderer | undefined;
    let gpu: Gpu;
    try {
      project = await shared.project;
      gpu = await sharedGpu(core);
      character = new core.wasm.Character(project);
      const animation = options.animation ?? project.animationNames()[0];
      if (animation !== undefined) character.setAnimation(animation, options.loop ?? true);
      sizeToElement(canvas);
      renderer = gpu.createRenderer(canvas);
      renderer.setProject(project);
    } catch (error) {
      // Nothing is left behind in wasm memory when loading fails half-way.
      renderer?.free();
      character?.free();
      shared.release();
      throw error;
    }
    return new Player(
      canvas,
      core,
      project,
      character,
      gpu,
      renderer,
      shared.release,
      {
        loop: options.loop ?? true,
        autoplay: options.autoplay ?? true,
        speed: options.speed ?? 1,
        padding: options.padding ?? 16,
      },
      clear,
    );
  }

  /** Calls `handler` on each `type` event; returns the function that unsubscribes it. */
  on<K extends keyof PlayerEvents>(type: K, handler: (event: PlayerEvents[K]) => void): () => void {
    this.listeners[type].add(handler);
    return () => this.listeners[type].delete(handler);
  }

  /** "WebGPU" or "WebGL2/GL". */
  get backend(): string {
    return this.renderer.backend;
  }

  get time(): number {
    return this.character.time;
  }

  play(): void {
    this.playing = true;
  }

  pause(): void {
    this.playing = false;
  }

  seek(seconds: number): void {
    this.character.setTime(seconds);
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
    const dpr = this.canvas.width / Math.max(1, this.canvas.clientWidth);
    return [
      (this.canvas.width / 2 + (x - this.view.centerX) * this.view.pixelsPerUnit) / dpr,
      (this.canvas.height / 2 - (y - this.view.centerY) * this.view.pixelsPerUnit) / dpr,
    ];
  }

  /** The world point under CSS pixel (x, y) from the canvas's top left (e.g. the pointer). */
  toWorld(x: number, y: number): [number, number] {
    const dpr = this.canvas.width / Math.max(1, this.canvas.clientWidth);
    return [
      this.view.centerX + (x * dpr - this.canvas.width / 2) / this.view.pixelsPerUnit,
      this.view.centerY - (y * dpr - this.canvas.height / 2) / this.view.pixelsPerUnit,
    ];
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
    this.resizeObserver.disconnect();
    this.renderer.free();
    this.character.free();
    this.releaseProject();
    this.listeners.error.clear();
  }

  private resize(): void {
    sizeToElement(this.canvas);
    this.renderer.resize(this.canvas.width, this.canvas.height);
    const [minX, minY, maxX, maxY] = this.contentBounds;
    const dpr = window.devicePixelRatio || 1;
    const pad = this.options.padding * dpr;
    const fit = Math.min(
      (this.canvas.width - 2 * pad) / Math.max(1e-6, maxX - minX),
      (this.canvas.height - 2 * pad) / Math.max(1e-6, maxY - minY),
    );
    this.view = { centerX: (minX + maxX) / 2, centerY: (minY + maxY) / 2, pixelsPerUnit: Math.max(1e-6, fit) };
  }

  private readonly frame = (timestamp: number): void => {
    if (this.disposed) return;
    const dt = this.lastTimestamp === undefined ? 0 : Math.min(0.25, (timestamp - this.lastTimestamp) / 1000);
    this.lastTimestamp = timestamp;
    try {
      if (this.playing) this.character.advance(dt * this.options.speed);
      this.character.update();
      const [r, g, b, a] = this.clear;
      const { centerX, centerY, pixelsPerUnit } = this.view;
      this.renderer.render(this.character, centerX, centerY, pixelsPerUnit, r, g, b, a);
    } catch (error) {
      // A frame never throws: the loop stops and the error goes to on("error").
      this.emit("error", error instanceof Error ? error : new Error(String(error)));
      return;
    }
    this.frames++;
    this.frameRequest = requestAnimationFrame(this.frame);
  };

  private emit<K extends keyof PlayerEvents>(type: K, event: PlayerEvents[K]): void {
    if (this.listeners[type].size === 0) console.error("gelenk player:", event);
    for (const handler of this.listeners[type]) handler(event);
  }
}

/** A loaded project shared by the players of one file, freed with its last player. */
interface SharedProject {
  readonly project: Promise<Project>;
  users: number;
}

/** Per wasm build: the projects in use, by URL or by the `data` array itself. */
const projects = new Map<Flavor, Map<string | Uint8Array, SharedProject>>();

/** The project of `options` (`src` or `data`), loaded once while players use it. */
function acquireProject(core: Core, options: PlayerOptions): { project: Promise<Project>; release: () => void } {
  let byKey = projects.get(core.flavor);
  if (!byKey) {
    byKey = new Map();
    projects.set(core.flavor, byKey);
  }
  const key = options.data ?? new URL(options.src ?? "", document.baseURI).href;
  let shared = byKey.get(key);
  if (!shared) {
    const data = options.data;
    const load = async () => core.wasm.Project.load(data ?? (await fetchBytes(options.src)));
    const entry: SharedProject = { project: load(), users: 0 };
    // A failed load is forgotten at once, so that the next player tries again.
    entry.project.catch(() => {
      if (byKey.get(key) === entry) byKey.delete(key);
    });
    byKey.set(key, entry);
    shared = entry;
  }
  const entry = shared;
  entry.users++;
  let released = false;
  const release = () => {
    if (released) return;
    released = true;
    entry.users--;
    if (entry.users > 0) return;
    if (byKey.get(key) === entry) byKey.delete(key);
    entry.project.then(
      (project) => project.free(),
      () => {},
    );
  };
  return { project: entry.project, release };
}

async function fetchBytes(src: string | undefined): Promise<Uint8Array> {
  if (!src) throw new Error("the player needs `src` (a URL) or `data` (the file's bytes)");
  const response = await fetch(src);
  if (!response.ok) throw new Error(`could not load ${src}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/** Gives the canvas a drawing buffer of its CSS size in device pixels (crisp on HiDPI). */
function sizeToElement(canvas: HTMLCanvasElement): void {
  const dpr = window.devicePixelRatio || 1;
  const width = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const height = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== width) canvas.width = width;
  if (canvas.height !== height) canvas.height = height;
}

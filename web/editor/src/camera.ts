// The viewport's camera: session state in TypeScript. The player keeps its camera in a
// private `view` (the world point at the canvas's centre and device pixels per unit) that
// its frame loop, `toScreen` and `toWorld` read and its resize writes. The editor takes
// that field over (the player has no camera hook yet): reads get the editor's camera,
// writes (a resize) re-fit it, or keep a navigated camera's centre and CSS zoom.
import type { Player } from "@gelenk/player";

interface View {
  centerX: number;
  centerY: number;
  pixelsPerUnit: number;
}

/** CSS pixels per world unit the wheel may reach. */
const MIN_ZOOM = 0.02;
const MAX_ZOOM = 64;

export class Camera {
  private current: View = { centerX: 0, centerY: 0, pixelsPerUnit: 1 };
  /** Until the user pans or zooms, the camera re-fits on every resize. */
  private fitted = true;
  private readonly listeners: (() => void)[] = [];

  constructor(
    private readonly player: Player,
    /** `[minX, minY, maxX, maxY]` of what Fit shows (world units). */
    private readonly bounds: () => ArrayLike<number>,
    /** CSS pixels kept free around the character by Fit. */
    private readonly padding: number,
  ) {
    // Fail loudly if the player's field is renamed: a silent miss would freeze the camera.
    if (!Object.hasOwn(player, "view")) throw new Error("the player has no camera field 'view' to take over");
    Object.defineProperty(player, "view", {
      configurable: true,
      get: () => this.current,
      set: (_: View) => this.resized(),
    });
    this.fit();
  }

  /** CSS pixels per world unit (1 = 100%). */
  get zoom(): number {
    return this.current.pixelsPerUnit / this.dpr();
  }

  /** The world point at the viewport's centre. */
  get center(): [number, number] {
    return [this.current.centerX, this.current.centerY];
  }

  /** Whether the camera shows the fitted view (no pan or zoom since the last Fit). */
  get isFitted(): boolean {
    return this.fitted;
  }

  onChange(listener: () => void): void {
    this.listeners.push(listener);
  }

  /** Frames the document's character (the empty origin when it shows nothing). */
  fit(): void {
    const raw = this.bounds();
    const b = [raw[0], raw[1], raw[2], raw[3]].every(Number.isFinite) ? raw : [-200, -200, 200, 200];
    const { width, height } = this.player.canvas;
    const dpr = this.dpr();
    const padding = this.padding * dpr;
    const w = Math.max(1e-6, b[2] - b[0]);
    const h = Math.max(1e-6, b[3] - b[1]);
    const scale = Math.min((width - 2 * padding) / w, (height - 2 * padding) / h);
    const zoom = clamp(scale / dpr, MIN_ZOOM, MAX_ZOOM);
    this.current = { centerX: (b[0] + b[2]) / 2, centerY: (b[1] + b[3]) / 2, pixelsPerUnit: zoom * dpr };
    this.fitted = true;
    this.changed();
  }

  /** Moves the view by (dx, dy) CSS pixels (the content follows the pointer). */
  pan(dx: number, dy: number): void {
    const z = this.zoom;
    this.current = { ...this.current, centerX: this.current.centerX - dx / z, centerY: this.current.centerY + dy / z };
    this.fitted = false;
    this.changed();
  }

  /** Zooms by `factor` keeping the world point under CSS pixel (x, y) in place. */
  zoomAt(x: number, y: number, factor: number): void {
    const [wx, wy] = this.player.toWorld(x, y);
    const dpr = this.dpr();
    const zoom = clamp(this.zoom * factor, MIN_ZOOM, MAX_ZOOM);
    const { width, height } = this.player.canvas;
    // Solve toWorld(x, y) === (wx, wy) for the centre at the new zoom.
    const ppu = zoom * dpr;
    this.current = {
      centerX: wx - (x * dpr - width / 2) / ppu,
      centerY: wy + (y * dpr - height / 2) / ppu,
      pixelsPerUnit: ppu,
    };
    this.fitted = false;
    this.changed();
  }

  private resized(): void {
    if (this.fitted) {
      this.fit();
      return;
    }
    // The canvas changed size or resolution: same centre, same size on screen.
    this.current = { ...this.current, pixelsPerUnit: this.zoomCss * this.dpr() };
    this.changed();
  }

  /** The zoom in CSS pixels as of before a resize (devicePixelRatio may have changed). */
  private get zoomCss(): number {
    return this.current.pixelsPerUnit / (this.lastDpr || 1);
  }

  private lastDpr = 0;

  private dpr(): number {
    const canvas = this.player.canvas;
    const dpr = canvas.clientWidth > 0 ? canvas.width / canvas.clientWidth : window.devicePixelRatio || 1;
    return dpr;
  }

  private changed(): void {
    this.lastDpr = this.dpr();
    for (const listener of this.listeners) listener();
  }
}

function clamp(value: number, min: number, max: number): number {
  return Math.min(max, Math.max(min, value));
}

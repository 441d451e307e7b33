import { type AnimationEvent, type CompleteEvent, toError } from "./events.js";
import { isFit } from "./fit.js";
import { Player } from "./player.js";

const STYLE =
  ":host{display:block;position:relative;width:300px;height:300px}canvas{width:100%;height:100%;display:block}";

/** Seconds of crossfade when `animation` changes and `mix` is not set. */
const DEFAULT_MIX = 0.2;

/**
 * `<gelenk-player src="hero.gelenk" animation="walk" autoplay loop fit="contain"
 * background="transparent" mix="0.2" skin="…" speed="1">`: plays a file in a canvas that
 * fills the element. Attributes are live: `src` reloads; `animation` crossfades over `mix`
 * seconds; `autoplay="false"` pauses, `loop`, `skin`, `fit`, `background`, `speed` apply at
 * once. Dispatches `loaded` (first frame drawn), `event` and `complete` (detail: the
 * player's event object) and `error` (detail: the message) as DOM CustomEvents.
 */
export class GelenkPlayerElement extends HTMLElement {
  static readonly observedAttributes = [
    "src",
    "animation",
    "autoplay",
    "loop",
    "fit",
    "background",
    "mix",
    "skin",
    "speed",
  ];
  player: Player | undefined;
  private readonly canvas = document.createElement("canvas");
  private loading = 0;

  constructor() {
    super();
    const root = this.attachShadow({ mode: "open" });
    // A constructed sheet needs no `style-src 'unsafe-inline'` under a strict CSP.
    if ("adoptedStyleSheets" in root && typeof CSSStyleSheet.prototype.replaceSync === "function") {
      const sheet = new CSSStyleSheet();
      sheet.replaceSync(STYLE);
      root.adoptedStyleSheets = [sheet];
    } else {
      const style = document.createElement("style");
      style.textContent = STYLE;
      root.append(style);
    }
    root.append(this.canvas);
  }

  connectedCallback(): void {
    void this.load();
  }

  disconnectedCallback(): void {
    this.loading++;
    this.player?.dispose();
    this.player = undefined;
  }

  attributeChangedCallback(name: string, oldValue: string | null, value: string | null): void {
    if (!this.isConnected || oldValue === value) return;
    const player = this.player;
    if (name === "src" || !player) {
      // Before the player exists, the load reads every attribute anyway.
      if (name === "src") void this.load();
      return;
    }
    switch (name) {
      case "animation":
      case "loop":
        if (this.animation) player.setAnimation(0, this.animation, { loop: this.loop, mix: this.mix });
        break;
      case "autoplay":
        if (this.autoplay) player.play();
        else player.pause();
        break;
      case "skin":
        player.setSkin(value ?? undefined);
        break;
      case "fit":
        player.fit = this.fitValue();
        break;
      case "background":
        player.background = value ?? "transparent";
        break;
      case "speed":
        player.speed = this.speed;
        break;
    }
  }

  /** Resumes playback (the `autoplay` attribute only sets how a load starts). */
  play(): void {
    this.player?.play();
  }

  pause(): void {
    this.player?.pause();
  }

  get animation(): string | undefined {
    return this.getAttribute("animation") ?? undefined;
  }

  /** Boolean attributes are on unless set to "false" (so `autoplay` and `loop` default to on). */
  private flag(name: string): boolean {
    return this.getAttribute(name) !== "false";
  }

  private get autoplay(): boolean {
    return this.flag("autoplay");
  }

  private get loop(): boolean {
    return this.flag("loop");
  }

  private get mix(): number {
    const mix = Number(this.getAttribute("mix") ?? DEFAULT_MIX);
    return Number.isFinite(mix) && mix >= 0 ? mix : DEFAULT_MIX;
  }

  private get speed(): number {
    const speed = Number(this.getAttribute("speed") ?? 1);
    return Number.isFinite(speed) ? speed : 1;
  }

  private fitValue(): "contain" | "cover" | "none" {
    const fit = this.getAttribute("fit") ?? "contain";
    if (isFit(fit)) return fit;
    this.fail(`fit "${fit}" is not "contain", "cover" or "none"`);
    return "contain";
  }

  private fail(message: string): void {
    this.dispatchEvent(new CustomEvent("error", { detail: message }));
  }

  private async load(): Promise<void> {
    const src = this.getAttribute("src");
    const ticket = ++this.loading;
    this.player?.dispose();
    this.player = undefined;
    if (!src) return;
    const animation = this.animation;
    try {
      const player = await Player.create(this.canvas, {
        src,
        animation,
        skin: this.getAttribute("skin") ?? undefined,
        loop: this.loop,
        autoplay: this.autoplay,
        speed: this.speed,
        fit: this.fitValue(),
        background: this.getAttribute("background") ?? "transparent",
      });
      if (ticket !== this.loading || !this.isConnected) {
        player.dispose();
        return;
      }
      this.player = player;
      player.on("error", (error) => this.fail(error.message));
      player.on("loaded", () => this.dispatchEvent(new CustomEvent("loaded")));
      player.on("event", (event) => this.dispatchEvent(new CustomEvent("event", { detail: event })));
      player.on("complete", (event) => this.dispatchEvent(new CustomEvent("complete", { detail: event })));
      // The attribute changed while loading.
      if (this.animation && this.animation !== animation) {
        player.setAnimation(0, this.animation, { loop: this.loop, mix: this.mix });
      }
    } catch (error) {
      if (ticket === this.loading) this.fail(toError(error).message);
    }
  }
}

/** The element's DOM events: `detail` is the player's event object, or the error message. */
export interface GelenkPlayerElementEvents {
  loaded: CustomEvent<undefined>;
  event: CustomEvent<AnimationEvent>;
  complete: CustomEvent<CompleteEvent>;
  error: CustomEvent<string>;
}

// Typed listeners for the events above (the DOM's own events keep their types).
export interface GelenkPlayerElement {
  addEventListener<K extends keyof GelenkPlayerElementEvents>(
    type: K,
    listener: (this: GelenkPlayerElement, event: GelenkPlayerElementEvents[K]) => void,
    options?: boolean | AddEventListenerOptions,
  ): void;
  addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
  removeEventListener<K extends keyof GelenkPlayerElementEvents>(
    type: K,
    listener: (this: GelenkPlayerElement, event: GelenkPlayerElementEvents[K]) => void,
    options?: boolean | EventListenerOptions,
  ): void;
  removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void;
}

declare global {
  interface HTMLElementTagNameMap {
    "gelenk-player": GelenkPlayerElement;
  }
}

if (!customElements.get("gelenk-player")) customElements.define("gelenk-player", GelenkPlayerElement);

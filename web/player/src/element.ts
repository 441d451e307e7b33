import { Player } from "./player.js";

/**
 * `<gelenk-player src="hero.gelenk" animation="walk" background="#fff">`: plays a file
 * in a canvas that fills the element. Set `src` to load; a failed load (or a failed frame,
 * which stops the loop) dispatches an `error` event whose `detail` is the message.
 */
export class GelenkPlayerElement extends HTMLElement {
  static readonly observedAttributes = ["src"];
  player: Player | undefined;
  private readonly canvas = document.createElement("canvas");
  private loading = 0;

  constructor() {
    super();
    const root = this.attachShadow({ mode: "open" });
    const style = document.createElement("style");
    style.textContent =
      ":host{display:block;position:relative;width:300px;height:300px}canvas{width:100%;height:100%;display:block}";
    root.append(style, this.canvas);
  }

  connectedCallback(): void {
    void this.load();
  }

  disconnectedCallback(): void {
    this.player?.dispose();
    this.player = undefined;
  }

  attributeChangedCallback(): void {
    if (this.isConnected) void this.load();
  }

  private async load(): Promise<void> {
    const src = this.getAttribute("src");
    if (!src) return;
    const ticket = ++this.loading;
    this.player?.dispose();
    this.player = undefined;
    try {
      const player = await Player.create(this.canvas, {
        src,
        animation: this.getAttribute("animation") ?? undefined,
        loop: this.getAttribute("loop") !== "false",
        background: this.getAttribute("background") ?? "transparent",
      });
      if (ticket !== this.loading || !this.isConnected) {
        player.dispose();
        return;
      }
      this.player = player;
      player.on("error", (error) => this.dispatchEvent(new CustomEvent("error", { detail: error.message })));
      this.dispatchEvent(new CustomEvent("loaded"));
    } catch (error) {
      this.dispatchEvent(new CustomEvent("error", { detail: error instanceof Error ? error.message : String(error) }));
    }
  }
}

if (!customElements.get("gelenk-player")) customElements.define("gelenk-player", GelenkPlayerElement);

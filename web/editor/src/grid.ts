// The viewport grid (G, off by default): lines behind the character, drawn by CSS on the
// canvas's container while the canvas clears to transparent (the renderer has no grid).
// The spacing is 1, 2 or 5 × 10ⁿ world units, whichever keeps lines at least 16 CSS px
// apart; every fifth line is stronger and the world axes are accented.
import type { Player } from "@gelenk/player";
import type { Camera } from "./camera.js";
import { el } from "./dom.js";
import { shortcut } from "./keys.js";

const BACKGROUND = "#2b2f37";
const MIN_SPACING = 16;

/** The grid step in world units for a zoom in CSS px per unit. */
export function gridStep(zoom: number): number {
  const raw = MIN_SPACING / zoom;
  const power = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) ?? raw;
}

export function attachGrid(bar: HTMLElement, area: HTMLElement, player: Player, camera: Camera): void {
  const input = el("input", { type: "checkbox", id: "grid-toggle" });
  const label = el("label", { class: "toggle", title: "Show a grid behind the character (G)" }, input, "Grid");
  bar.querySelector(".view-corner")?.prepend(label);
  area.style.background = BACKGROUND;

  const draw = () => {
    if (!input.checked) {
      area.style.backgroundImage = "";
      return;
    }
    const step = gridStep(camera.zoom) * camera.zoom;
    const [ox, oy] = player.toScreen(0, 0);
    const line = (color: string, angle: number) => `linear-gradient(${angle}deg, ${color} 0 1px, transparent 1px)`;
    const axis = (color: string, angle: number) =>
      `linear-gradient(${angle}deg, transparent calc(50% - 0.5px), ${color} calc(50% - 0.5px) calc(50% + 0.5px), transparent calc(50% + 0.5px))`;
    area.style.backgroundImage = [
      axis("rgb(79 179 169 / 45%)", 90),
      axis("rgb(79 179 169 / 45%)", 0),
      line("rgb(255 255 255 / 7%)", 90),
      line("rgb(255 255 255 / 7%)", 0),
      line("rgb(255 255 255 / 3.5%)", 90),
      line("rgb(255 255 255 / 3.5%)", 0),
    ].join(", ");
    const { width, height } = area.getBoundingClientRect();
    // The axes are one centred line in a box twice the area's size, moved onto the origin.
    area.style.backgroundSize = [
      `${2 * width}px 100%`,
      `100% ${2 * height}px`,
      `${5 * step}px ${5 * step}px`,
      `${5 * step}px ${5 * step}px`,
      `${step}px ${step}px`,
      `${step}px ${step}px`,
    ].join(", ");
    area.style.backgroundPosition = [
      `${ox - width}px 0`,
      `0 ${oy - height}px`,
      `${ox}px ${oy}px`,
      `${ox}px ${oy}px`,
      `${ox}px ${oy}px`,
      `${ox}px ${oy}px`,
    ].join(", ");
    area.style.backgroundRepeat = "no-repeat, no-repeat, repeat, repeat, repeat, repeat";
  };
  const set = (on: boolean) => {
    input.checked = on;
    // The canvas clears to transparent only while the grid shows, so without it every
    // pixel is exactly what the renderer drew.
    player.background = on ? "transparent" : BACKGROUND;
    player.canvas.style.background = on ? "transparent" : "";
    draw();
  };
  input.addEventListener("change", () => set(input.checked));
  window.addEventListener("keydown", (event) => {
    if (shortcut(event) && !event.shiftKey && event.key.toLowerCase() === "g") {
      event.preventDefault();
      set(!input.checked);
    }
  });
  camera.onChange(draw);
  new ResizeObserver(draw).observe(area);
}

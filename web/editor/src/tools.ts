// The viewport's bar above the canvas (so nothing covers the drawing): the tools (Select V,
// Bone B) and the Mirror command (M) on the left, the zoom, Fit and help on the right.
import type { BoneTool } from "./bone-tool.js";
import type { Camera } from "./camera.js";
import { el } from "./dom.js";
import { shortcut } from "./keys.js";

export type ToolName = "select" | "bone";

export interface ToolOptions {
  bone: BoneTool;
  /** The bone tool draws on the setup pose with the bones shown. */
  onBoneTool(): void;
  /** Mirrors the selected bones (mirror.ts). */
  mirror?(): void;
}

export function createToolStrip(bar: HTMLElement, canvas: HTMLCanvasElement, options: ToolOptions): void {
  const tools: { name: ToolName; key: string; label: string; title: string }[] = [
    {
      name: "select",
      key: "V",
      label: "Select",
      title:
        "Select tool (V): click a bone to select it, Shift adds; drag on empty space to box-select (Shift adds). On the setup pose drag a selected bone to move it (Shift: whole units), Ctrl+drag to rotate it (Shift: 15°); the gizmo's square moves, its ring rotates, its squares scale (Shift: 0.1 steps; Alt: shear). Escape cancels a drag",
    },
    { name: "bone", key: "B", label: "Bone", title: "Bone tool (B): drag to draw a bone from the selected one" },
  ];
  const buttons = tools.map((t) => {
    const button = el(
      "button",
      { type: "button", class: "tool", id: `tool-${t.name}`, title: t.title, "aria-pressed": "false" },
      el("span", { class: `tool-icon ${t.name}-tool-icon`, "aria-hidden": "true" }),
      el("span", { class: "tool-label" }, t.label),
    );
    button.addEventListener("click", () => use(t.name));
    return button;
  });
  const use = (name: ToolName) => {
    options.bone.active = name === "bone";
    if (name === "bone") options.onBoneTool();
    canvas.classList.toggle("bone-tool", name === "bone");
    buttons.forEach((b, i) => b.setAttribute("aria-pressed", String(tools[i]?.name === name)));
  };
  const actions: HTMLButtonElement[] = [];
  const mirror = options.mirror;
  if (mirror) {
    const button = el(
      "button",
      {
        type: "button",
        class: "tool tool-action",
        id: "mirror",
        title:
          "Mirror (M): copy the selected bones and the bones below them across their parent's vertical axis, left ↔ right in the names",
      },
      el("span", { class: "tool-label" }, "Mirror"),
    );
    button.addEventListener("click", () => mirror());
    actions.push(button);
  }
  // First in the bar, whichever part is made first.
  bar.prepend(el("div", { class: "tool-strip", role: "toolbar", "aria-label": "Tools" }, ...buttons, ...actions));
  window.addEventListener("keydown", (event) => {
    if (!shortcut(event) || event.shiftKey) return;
    if (mirror && event.key.toLowerCase() === "m") {
      event.preventDefault();
      mirror();
      return;
    }
    const t = tools.find((x) => x.key.toLowerCase() === event.key.toLowerCase());
    if (!t) return;
    event.preventDefault();
    use(t.name);
  });
  use("select");
}

export function createViewCorner(bar: HTMLElement, camera: Camera, help: () => void): void {
  const zoom = el("span", { class: "zoom", id: "zoom", "aria-live": "polite", title: "Zoom (wheel)" });
  const fit = el("button", { type: "button", id: "fit", title: "Fit the character in the view (F)" }, "Fit");
  const helpButton = el("button", { type: "button", id: "help-button", title: "Keyboard shortcuts (?)" }, "?");
  fit.addEventListener("click", () => camera.fit());
  helpButton.addEventListener("click", help);
  bar.append(el("span", { class: "spacer" }), el("div", { class: "view-corner" }, zoom, fit, helpButton));
  const update = () => {
    zoom.textContent = `${Math.round(camera.zoom * 100)}%`;
    fit.classList.toggle("fitted", camera.isFitted);
  };
  camera.onChange(update);
  update();
}

// The inspector's Cloth section for the selected slot's mesh: Add cloth (pinned along the
// mesh's top, as the demo's cape) or Remove it; gravity, wind, damping and iterations as
// scrubbing fields (one undo step per drag); the pin brush (Pin / Unpin, size); and
// "Simulate", which runs the cloth in the viewport while you tune it. The preview (not the
// setup pose) plays the animation and the cloth swings with it; on the setup pose,
// "Simulate" steps the cloth on the still rig. Every edit starts a new instance with the
// cloth at rest, so after a cloth edit the simulation is run on for a second at once: what
// shows is the cloth's motion under the new values, not a restart.
import type { Player } from "@gelenk/player";
import { el } from "./dom.js";
import { numberField } from "./number-field.js";
import type { OverlayLayer } from "./overlays.js";
import type { PinBrush, PinMode } from "./pin-brush.js";
import type { EditSession } from "./session.js";

export interface ClothPanelOptions {
  player: Player;
  brush: PinBrush;
  show(layer: OverlayLayer): void;
}

type ClothKey = "gravityX" | "gravityY" | "windX" | "damping" | "iterations";

const FIELDS: readonly { key: ClothKey; label: string; step: number; digits: number; title: string }[] = [
  { key: "gravityX", label: "Gravity X", step: 10, digits: 1, title: "Sideways pull (units/s²)" },
  {
    key: "gravityY",
    label: "Gravity Y",
    step: 10,
    digits: 1,
    title: "Downward pull is negative (units/s², default −1000)",
  },
  { key: "windX", label: "Wind X", step: 10, digits: 1, title: "Added to gravity (units/s²)" },
  { key: "damping", label: "Damping", step: 0.005, digits: 3, title: "Share of the velocity lost per second (0–1)" },
  {
    key: "iterations",
    label: "Stiffness",
    step: 0.1,
    digits: 0,
    title: "Relaxation sweeps per step (1–64): more keeps the cloth closer to its shape",
  },
];

/** Seconds of simulation run at once after a cloth edit (damping forgets the rest). */
const WARM_UP = 1;

export function createClothPanel(root: HTMLElement, session: EditSession, options: ClothPanelOptions): void {
  const { player, brush } = options;
  const slotId = () => session.selectedSlot;
  const cloth = () => {
    const id = slotId();
    return id === undefined ? undefined : session.editor.slotCloth(id);
  };
  const valueOf = (key: ClothKey): number | undefined => {
    const c = cloth();
    if (!c) return undefined;
    if (key === "gravityX") return c.gravity[0];
    if (key === "gravityY") return c.gravity[1];
    if (key === "windX") return c.wind[0];
    return c[key];
  };

  const add = el(
    "button",
    { type: "button", id: "cloth-add", title: "Simulate this mesh as cloth, pinned along its top" },
    "Add cloth",
  );
  add.addEventListener("click", () => {
    const id = slotId();
    if (id === undefined) return;
    if (session.run((e) => e.addCloth(id, undefined))) options.show("cloth");
  });
  const remove = el(
    "button",
    { type: "button", id: "cloth-remove", title: "The mesh is no longer cloth" },
    "Remove cloth",
  );
  remove.addEventListener("click", () => {
    const id = slotId();
    if (id !== undefined) session.run((e) => e.removeCloth(id));
  });
  const info = el("p", { class: "mesh-count", id: "cloth-info", "aria-live": "polite" });

  const clamp = (key: ClothKey, v: number) =>
    key === "damping"
      ? Math.min(Math.max(v, 0), 1)
      : key === "iterations"
        ? Math.min(Math.max(Math.round(v), 1), 64)
        : v;
  const set = (key: ClothKey, value: number) => {
    const id = slotId();
    if (id !== undefined) session.run((e) => e.setCloth(id, key, clamp(key, value)));
  };
  const fields = FIELDS.map((f) => {
    const field = numberField({
      id: `cloth-${f.key}`,
      label: f.label,
      step: f.step,
      digits: f.digits,
      title: `${f.title}. Drag to change (Shift ×10, Alt ×0.1)`,
      begin: () => session.begin(`Cloth ${f.label.toLowerCase()} of ${cloth()?.name ?? "cloth"}`),
      apply: (value) => set(f.key, value),
      end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
      commit: (value) => {
        session.begin(`Cloth ${f.label.toLowerCase()} of ${cloth()?.name ?? "cloth"}`);
        set(f.key, value);
        session.commit();
      },
    });
    return { key: f.key, field };
  });

  const paint = el(
    "button",
    {
      type: "button",
      id: "pin-brush",
      "aria-pressed": "false",
      title: "Paint pinned vertices in the viewport (Alt: the other mode; Escape cancels a stroke)",
    },
    "Paint pins",
  );
  paint.addEventListener("click", () => brush.setActive(!brush.active));
  brush.onToggle((on) => paint.setAttribute("aria-pressed", String(on)));
  const mode = el(
    "select",
    { id: "pin-mode", class: "select", "aria-label": "Pin brush mode" },
    el("option", { value: "pin" }, "Pin"),
    el("option", { value: "unpin" }, "Unpin"),
  );
  mode.addEventListener("change", () => {
    brush.settings.mode = (mode.value === "unpin" ? "unpin" : "pin") satisfies PinMode;
  });
  const size = el("input", {
    type: "range",
    id: "pin-size",
    min: "4",
    max: "200",
    step: "1",
    value: String(brush.settings.size),
  });
  const sizeValue = el("output", { for: size.id, class: "slider-value" }, String(brush.settings.size));
  size.addEventListener("input", () => {
    brush.settings.size = Number(size.value);
    sizeValue.textContent = size.value;
  });

  // The live simulation: on the setup pose the still rig is stepped here; the preview
  // steps it with the animation anyway.
  const simulate = el(
    "button",
    {
      type: "button",
      id: "cloth-simulate",
      "aria-pressed": "false",
      title: "Run the cloth in the viewport (on the setup pose too) while you tune it",
    },
    "Simulate",
  );
  let running = false;
  let frame = 0;
  let last: number | undefined;
  const tick = (now: number) => {
    frame = 0;
    if (!running) return;
    const dt = last === undefined ? 0 : Math.min((now - last) / 1000, 0.05);
    last = now;
    if (session.setupMode && dt > 0) player.character.advance(dt);
    frame = requestAnimationFrame(tick);
  };
  const setRunning = (on: boolean) => {
    running = on;
    simulate.setAttribute("aria-pressed", String(on));
    last = undefined;
    if (on && frame === 0) frame = requestAnimationFrame(tick);
    if (on) options.show("cloth");
  };
  simulate.addEventListener("click", () => setRunning(!running));
  const reset = el(
    "button",
    { type: "button", id: "cloth-reset", title: "Put the cloth back at rest on the pose shown" },
    "Reset",
  );
  reset.addEventListener("click", () => player.character.resetCloth());

  const body = el(
    "div",
    { class: "cloth-body", id: "cloth-body" },
    el("div", { class: "number-grid" }, ...fields.map((f) => f.field.element)),
    el("div", { class: "button-row" }, paint, mode),
    el(
      "div",
      { class: "slider-field" },
      el("label", { class: "field-label", for: size.id }, "Pin brush"),
      size,
      sizeValue,
    ),
    el("div", { class: "button-row" }, simulate, reset),
  );
  const section = el(
    "section",
    { class: "cloth-panel", id: "cloth-panel", "aria-label": "Cloth" },
    el("p", { class: "inspector-target" }, "Cloth"),
    el("div", { class: "button-row" }, add, remove),
    info,
    body,
  );
  root.append(section);

  /** Runs the cloth on for a second, so an edit shows its motion instead of a restart. */
  const warmUp = () => {
    const character = player.character;
    const steps = Math.round(WARM_UP * 60);
    if (!session.setupMode) character.setTime(Math.max(character.time - WARM_UP, 0));
    else if (!running) return;
    for (let i = 0; i < steps; i++) {
      character.advance(1 / 60);
      character.update();
    }
  };

  const update = () => {
    const id = slotId();
    const mesh = id === undefined ? undefined : session.editor.slotMesh(id);
    section.hidden = !mesh;
    if (!mesh) {
      brush.setActive(false);
      return;
    }
    const c = cloth();
    add.hidden = !!c;
    remove.hidden = !c;
    body.hidden = !c;
    if (!c) brush.setActive(false);
    info.textContent = c ? `${c.name} · ${c.pins.length} of ${mesh.vertices.length / 2} vertices pinned` : "Not cloth";
    for (const { key, field } of fields) field.show(valueOf(key));
  };
  session.onChange((change) => {
    if (change !== "reset" && change.sections.includes("cloth")) warmUp();
    update();
  });
  session.onSlotSelect(update);
  update();
}

// The vertex tool: while it is on (the setup pose, with the wireframes shown), the selected
// slot's mesh vertices show as dots. Click a vertex to select it (Shift adds or removes),
// drag on empty space for a box (Shift adds), drag a selected vertex to move the selection
// (one undo step per drag, Escape puts it back), Alt+click inside the mesh to add a vertex
// there, Delete (or Backspace) to remove the selected ones. With "Edit UVs" a drag moves
// only the UVs (the image slides under the vertices); otherwise the UVs follow the
// vertices, so the image stays where it is.
import type { Player } from "@gelenk/player";
import { canvasPoint, onCanvasPress, SVG, slotScreenVertices, type ViewportToolOptions } from "./brush.js";
import { el } from "./dom.js";
import { typing } from "./keys.js";
import type { EditSession } from "./session.js";

export interface VertexTool {
  readonly active: boolean;
  /** The selected vertex indices of the selected slot's mesh. */
  readonly selection: readonly number[];
  uvMode: boolean;
  setActive(on: boolean): void;
  onToggle(listener: (on: boolean) => void): void;
}

/** `onActivate`: main.ts shows the setup pose and the wireframes. */
export type VertexToolOptions = ViewportToolOptions;

/** How near (CSS px) a press must be to pick a vertex. */
const PICK = 8;

export function attachVertexTool(
  stage: HTMLElement,
  canvas: HTMLCanvasElement,
  player: Player,
  session: EditSession,
  options: VertexToolOptions,
): VertexTool {
  const toggles: ((on: boolean) => void)[] = [];
  let active = false;
  let selection: number[] = [];
  let uvMode = false;

  const layer = document.createElementNS(SVG, "svg");
  layer.classList.add("vertex-layer");
  layer.setAttribute("aria-hidden", "true");
  layer.style.display = "none";
  const box = document.createElementNS(SVG, "rect");
  box.classList.add("vertex-box");
  const dots = document.createElementNS(SVG, "g");
  layer.append(dots, box);
  (canvas.parentElement ?? stage).append(layer);

  const local = (event: PointerEvent) => canvasPoint(canvas, event);
  /** The mesh's vertices on screen (the pose shown). */
  const screenVertices = (): [number, number][] => {
    const id = session.selectedSlot;
    if (id === undefined || !session.editor.slotMesh(id)) return [];
    return slotScreenVertices(session, player, id) ?? [];
  };
  const nearest = (x: number, y: number): number | undefined => {
    let best: number | undefined;
    let bestD = PICK;
    screenVertices().forEach(([sx, sy], i) => {
      const d = Math.hypot(sx - x, sy - y);
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    });
    return best;
  };

  let frame = 0;
  const draw = () => {
    frame = 0;
    if (!active) return;
    const points = screenVertices();
    while (dots.childNodes.length < points.length) {
      const c = document.createElementNS(SVG, "circle");
      c.setAttribute("r", "3.5");
      dots.append(c);
    }
    while (dots.childNodes.length > points.length) dots.lastChild?.remove();
    points.forEach(([x, y], i) => {
      const c = dots.childNodes[i] as SVGCircleElement;
      c.setAttribute("cx", x.toFixed(1));
      c.setAttribute("cy", y.toFixed(1));
      c.classList.toggle("selected", selection.includes(i));
    });
    frame = requestAnimationFrame(draw);
  };

  type Drag =
    | { kind: "move"; pointer: number; last: [number, number]; moved: boolean }
    | { kind: "box"; pointer: number; start: [number, number]; additive: boolean };
  let drag: Drag | undefined;

  const select = (indices: number[], additive: boolean) => {
    if (!additive) selection = [...new Set(indices)];
    else {
      const next = new Set(selection);
      for (const i of indices) {
        if (next.has(i)) next.delete(i);
        else next.add(i);
      }
      selection = [...next];
    }
    selection.sort((a, b) => a - b);
  };

  const press = (event: PointerEvent) => {
    const slot = session.selectedSlot;
    if (slot === undefined || !session.editor.slotMesh(slot)) {
      options.error("Select a slot with a mesh in the hierarchy to edit its vertices");
      return;
    }
    const [x, y] = local(event);
    if (event.altKey) {
      const [wx, wy] = player.toWorld(x, y);
      const change = session.run((e) => e.addVertex(slot, wx, wy));
      if (change?.created !== undefined) selection = [change.created];
      return;
    }
    const hit = nearest(x, y);
    canvas.setPointerCapture(event.pointerId);
    if (hit === undefined) {
      drag = { kind: "box", pointer: event.pointerId, start: [x, y], additive: event.shiftKey };
      return;
    }
    if (event.shiftKey) {
      select([hit], true);
      return;
    }
    if (!selection.includes(hit)) select([hit], false);
    drag = { kind: "move", pointer: event.pointerId, last: player.toWorld(x, y), moved: false };
  };
  onCanvasPress(stage, canvas, options, () => active, press);
  stage.addEventListener(
    "pointermove",
    (event) => {
      if (!active || !drag || event.pointerId !== drag.pointer) return;
      event.stopImmediatePropagation();
      const [x, y] = local(event);
      if (drag.kind === "box") {
        const [sx, sy] = drag.start;
        box.setAttribute("x", String(Math.min(x, sx)));
        box.setAttribute("y", String(Math.min(y, sy)));
        box.setAttribute("width", String(Math.abs(x - sx)));
        box.setAttribute("height", String(Math.abs(y - sy)));
        box.style.display = "";
        return;
      }
      const slot = session.selectedSlot;
      if (slot === undefined || selection.length === 0) return;
      const [wx, wy] = player.toWorld(x, y);
      const [lx, ly] = drag.last;
      if (wx === lx && wy === ly) return;
      if (!drag.moved) {
        drag.moved = true;
        session.begin(uvMode ? "Move UVs" : "Move vertices");
      }
      drag.last = [wx, wy];
      const picked = Uint32Array.from(selection);
      session.run((e) => e.moveVertices(slot, picked, wx - lx, wy - ly, uvMode));
    },
    { capture: true },
  );
  const finish = (event: PointerEvent | undefined, cancelled: boolean) => {
    const was = drag;
    if (!was || (event && event.pointerId !== was.pointer)) return;
    event?.stopImmediatePropagation();
    drag = undefined;
    box.style.display = "none";
    if (was.kind === "box") {
      if (cancelled || !event) return;
      const [x, y] = local(event);
      const [sx, sy] = was.start;
      const [x0, x1, y0, y1] = [Math.min(x, sx), Math.max(x, sx), Math.min(y, sy), Math.max(y, sy)];
      const inside = screenVertices().flatMap(([vx, vy], i) =>
        vx >= x0 && vx <= x1 && vy >= y0 && vy <= y1 ? [i] : [],
      );
      if (inside.length > 0 || !was.additive) select(inside, was.additive);
      return;
    }
    if (!was.moved) return;
    if (cancelled) session.cancel();
    else session.commit();
  };
  stage.addEventListener("pointerup", (event) => finish(event, false), { capture: true });
  stage.addEventListener("pointercancel", (event) => finish(event, false), { capture: true });
  // Before the bone shortcuts (Delete removes a bone otherwise).
  window.addEventListener(
    "keydown",
    (event) => {
      if (!active) return;
      if (drag && event.key === "Escape") {
        finish(undefined, true);
        return;
      }
      if ((event.key === "Delete" || event.key === "Backspace") && !typing(event.target) && selection.length > 0) {
        event.stopImmediatePropagation();
        event.preventDefault();
        const slot = session.selectedSlot;
        if (slot === undefined) return;
        const picked = Uint32Array.from(selection);
        if (session.run((e) => e.deleteVertices(slot, picked))) selection = [];
      }
    },
    { capture: true },
  );
  // Another slot, a new document or an undo that changes the vertex count: start afresh.
  session.onSlotSelect(() => {
    selection = [];
  });
  session.onChange(() => {
    const id = session.selectedSlot;
    const count = id === undefined ? 0 : (session.editor.slotMesh(id)?.vertices.length ?? 0) / 2;
    selection = selection.filter((i) => i < count);
  });

  return {
    get active() {
      return active;
    },
    get selection() {
      return selection;
    },
    get uvMode() {
      return uvMode;
    },
    set uvMode(on: boolean) {
      uvMode = on;
    },
    setActive(on: boolean) {
      if (on === active) return;
      if (!on) finish(undefined, true);
      active = on;
      canvas.classList.toggle("vertex-tool", on);
      layer.style.display = on ? "" : "none";
      if (on) {
        options.onActivate();
        if (frame === 0) frame = requestAnimationFrame(draw);
      }
      for (const listener of toggles) listener(on);
    },
    onToggle(listener) {
      toggles.push(listener);
    },
  };
}

/** The vertex tool's controls for the Mesh section: the toggle, "Edit UVs", a readout. */
export function vertexControls(tool: VertexTool): HTMLElement {
  const toggle = el(
    "button",
    {
      type: "button",
      id: "vertex-tool",
      "aria-pressed": "false",
      title:
        "Edit the mesh's vertices: click or box to select (Shift adds), drag to move, Alt+click to add, Delete to remove",
    },
    "Edit vertices",
  );
  toggle.addEventListener("click", () => tool.setActive(!tool.active));
  tool.onToggle((on) => toggle.setAttribute("aria-pressed", String(on)));
  const uv = el("input", { type: "checkbox", id: "vertex-uv-mode" });
  uv.addEventListener("change", () => {
    tool.uvMode = uv.checked;
  });
  return el(
    "div",
    { class: "button-row vertex-controls" },
    toggle,
    el(
      "label",
      { class: "toggle", title: "Drags move only the UVs: the image slides under the vertices" },
      uv,
      "Edit UVs",
    ),
  );
}

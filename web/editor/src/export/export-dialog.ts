// The Export dialog: a format (the runtime .gelenk, a ZIP of PNG frames, a sprite sheet,
// a WebM video), its settings, what it will make (frames, sizes), a progress bar with
// Cancel while frames render, and the result's size; the file downloads when done.
import { type Editor, type EditorCore, loadEditorCore } from "@gelenk/core";
import type { StatusBar } from "../assets.js";
import { el } from "../dom.js";
import {
  pngSequence,
  type SheetLayout,
  sheetFrames,
  sheetLayout,
  spriteSheet,
  videoType,
  webmVideo,
} from "./formats.js";
import { type Clear, type FramePlan, FrameRenderer } from "./frames.js";
import "./export.css";

export type Format = "runtime" | "png" | "sheet" | "webm";

const FORMATS: [Format, string][] = [
  ["runtime", "Runtime .gelenk (for the player)"],
  ["png", "PNG sequence (.zip)"],
  ["sheet", "Sprite sheet (.png)"],
  ["webm", "WebM video"],
];

export interface ExportDialogOptions {
  /** The open document (read when the dialog opens: what it exports). */
  editor(): Editor;
  /** The project's name, for file names. */
  name(): string;
  status: StatusBar;
}

export interface ExportDialog {
  open(): Promise<void>;
}

export function formatBytes(n: number): string {
  if (n < 1024) return `${n} B`;
  if (n < 1024 * 1024) return `${(n / 1024).toFixed(1)} KB`;
  return `${(n / 1024 / 1024).toFixed(2)} MB`;
}

function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  el("a", { href: url, download: name }).click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** "#rrggbb" as a premultiplied opaque clear colour. */
function opaque(hex: string): Clear {
  const v = Number.parseInt(hex.slice(1), 16);
  return [((v >> 16) & 255) / 255, ((v >> 8) & 255) / 255, (v & 255) / 255, 1];
}

function message(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

/** A labelled row: the label text, then the control(s). */
function row(label: string, ...controls: (HTMLElement | string)[]): HTMLElement {
  return el("label", { class: "export-row" }, el("span", { class: "export-label" }, label), ...controls);
}

function numberInput(id: string, value: number, min: number, max: number, step = 1): HTMLInputElement {
  return el("input", {
    type: "number",
    id,
    value: String(value),
    min: String(min),
    max: String(max),
    step: String(step),
  });
}

/** A number field's value clamped to its range (an empty or bad field gives its default). */
function numberOf(input: HTMLInputElement, fallback: number): number {
  const v = Number(input.value);
  if (input.value === "" || !Number.isFinite(v)) return fallback;
  return Math.min(Number(input.max), Math.max(Number(input.min), v));
}

export function createExportDialog(options: ExportDialogOptions): ExportDialog {
  const format = el("select", { id: "export-format" });
  for (const [value, label] of FORMATS) format.append(el("option", { value }, label));

  // Runtime settings: the atlas.
  const atlasPadding = numberInput("export-atlas-padding", 2, 0, 64);
  const maxPage = el("select", { id: "export-max-page" });
  for (const size of [512, 1024, 2048, 4096, 8192]) maxPage.append(el("option", { value: String(size) }, `${size} px`));
  maxPage.value = "2048";
  const powerOfTwo = el("input", { type: "checkbox", id: "export-power-of-two" });
  const runtimeBox = el(
    "div",
    { class: "export-group", id: "export-runtime-settings" },
    row("Atlas padding", atlasPadding, "px"),
    row("Max page size", maxPage),
    el("label", { class: "export-check" }, powerOfTwo, "Power-of-two pages"),
  );

  // Frame settings.
  const animation = el("select", { id: "export-animation" });
  const fps = numberInput("export-fps", 30, 1, 120);
  const scale = numberInput("export-scale", 100, 1, 1000);
  const padding = numberInput("export-padding", 4, 0, 256);
  const background = el("select", { id: "export-background" });
  const transparent = el("option", { value: "transparent" }, "Transparent");
  background.append(transparent, el("option", { value: "color" }, "Colour"));
  const color = el("input", { type: "color", id: "export-background-color", value: "#ffffff" });
  const loop = el("input", { type: "checkbox", id: "export-loop", checked: true });
  const loopRow = el("label", { class: "export-check" }, loop, "Loop (leave out the last frame: it is the first)");
  const columns = numberInput("export-columns", 0, 0, 1000);
  const sheetJson = el("input", { type: "checkbox", id: "export-sheet-json" });
  const sheetBox = el(
    "div",
    { class: "export-group", id: "export-sheet-settings" },
    row("Columns", columns, el("span", { class: "export-hint" }, "0: as square as possible")),
    el("label", { class: "export-check" }, sheetJson, "Frame rects (.json) too"),
  );
  const videoNote = el("p", { class: "export-note", id: "export-video-note" });
  const framesBox = el(
    "div",
    { class: "export-group", id: "export-frame-settings" },
    row("Animation", animation),
    row("Frame rate", fps, "fps"),
    row("Scale", scale, "%"),
    row("Padding", padding, "px"),
    row("Background", background, color),
    loopRow,
    sheetBox,
    videoNote,
  );

  // One fieldset, so a running export locks every setting at once.
  const settings = el("fieldset", { class: "export-settings" }, row("Format", format), runtimeBox, framesBox);
  const summary = el("p", { class: "export-summary", id: "export-summary" });
  const progress = el("progress", { id: "export-progress", max: "1", value: "0" });
  const progressText = el("span", { class: "export-progress-text", id: "export-progress-text" });
  const progressRow = el("div", { class: "export-progress", hidden: true }, progress, progressText);
  const result = el("p", { class: "export-result", id: "export-result", role: "status" });
  const cancel = el("button", { type: "button", id: "export-cancel", hidden: true }, "Cancel");
  const close = el("button", { type: "button", id: "export-close" }, "Close");
  const run = el("button", { type: "button", id: "export-run", class: "primary" }, "Export");
  const title = el("h2", { class: "dialog-title", id: "export-title" }, "Export");
  const dialog = el(
    "dialog",
    { class: "dialog export-dialog", id: "export-dialog", "aria-labelledby": "export-title" },
    el("div", { class: "dialog-head" }, title),
    settings,
    summary,
    progressRow,
    result,
    el("div", { class: "button-row" }, cancel, close, run),
  );

  let core: EditorCore | undefined;
  let frames: FrameRenderer | undefined;
  let bytes: Uint8Array | undefined;
  let running: AbortController | undefined;
  let plan: FramePlan | undefined;
  let layout: SheetLayout | undefined;

  const current = (): Format => format.value as Format;
  const clear = (): Clear => (background.value === "color" ? opaque(color.value) : [0, 0, 0, 0]);
  const fileBase = () => `${options.name() || "project"}-${animation.value}`;

  /** Shows the settings of the chosen format and what it will make. */
  const refresh = () => {
    const f = current();
    runtimeBox.hidden = f !== "runtime";
    framesBox.hidden = f === "runtime";
    sheetBox.hidden = f !== "sheet";
    // A video plays the animation once, to its end.
    loopRow.hidden = f === "webm";
    const video = videoType();
    videoNote.hidden = f !== "webm";
    videoNote.textContent = video
      ? `Recorded in real time as ${video}; video has no transparency.`
      : "WebM video is not available in this browser.";
    // Video has no alpha: it always sits on the colour.
    transparent.disabled = f === "webm";
    if (f === "webm" && background.value === "transparent") background.value = "color";
    color.disabled = background.value !== "color";
    run.disabled = running !== undefined || (f === "webm" && !video) || (f !== "runtime" && !animation.value);
    plan = undefined;
    layout = undefined;
    if (f === "runtime") {
      summary.textContent = bytes ? `The editable file is ${formatBytes(bytes.length)}.` : "";
      return;
    }
    if (!frames || !animation.value) {
      summary.textContent = animation.value ? "" : "The project has no animation.";
      return;
    }
    try {
      plan = frames.plan({
        animation: animation.value,
        fps: numberOf(fps, 30),
        loop: f !== "webm" && loop.checked,
        scale: numberOf(scale, 100) / 100,
        padding: numberOf(padding, 4),
      });
    } catch (error) {
      summary.textContent = message(error);
      run.disabled = true;
      return;
    }
    let text = `${plan.count} frames at ${plan.fps} fps · ${plan.width} × ${plan.height} px`;
    if (f === "sheet") {
      layout = sheetLayout(plan, Math.round(numberOf(columns, 0)));
      text += ` · sheet ${layout.columns} × ${layout.rows} = ${layout.width} × ${layout.height} px`;
    }
    summary.textContent = text;
  };

  const setRunning = (controller: AbortController | undefined) => {
    running = controller;
    cancel.hidden = !controller;
    progressRow.hidden = !controller;
    settings.disabled = controller !== undefined;
    if (!controller) refresh();
    else run.disabled = true;
  };

  const showProgress = (done: number, total: number) => {
    progress.value = done / total;
    progressText.textContent = `${done} / ${total}`;
  };

  const exportRuntime = (c: EditorCore, source: Uint8Array) => {
    const out = c.wasm.exportRuntime(source, {
      padding: Math.round(numberOf(atlasPadding, 2)),
      maxPageSize: Number(maxPage.value),
      powerOfTwo: powerOfTwo.checked,
    });
    const pages = out.pageSizes.map(([w, h]) => `${w} × ${h}`).join(", ");
    const name = `${options.name() || "project"}.runtime.gelenk`;
    let text = `${name}: ${formatBytes(out.bytes.length)} (editable: ${formatBytes(source.length)}) · ${out.pageSizes.length} atlas page${out.pageSizes.length === 1 ? "" : "s"}: ${pages}`;
    if (out.unusedImages.length > 0) text += ` · left out unused images: ${out.unusedImages.join(", ")}`;
    result.textContent = text;
    result.dataset.bytes = String(out.bytes.length);
    download(new Blob([out.bytes as Uint8Array<ArrayBuffer>], { type: "application/octet-stream" }), name);
    options.status.info(`Exported ${name}`);
  };

  const exportFrames = async (f: Exclude<Format, "runtime">) => {
    // The renderer of this run: closing the dialog mid-way frees it only after the run stops.
    const fr = frames;
    if (!fr || !plan) return;
    const controller = new AbortController();
    const [p, l, fill] = [plan, layout, clear()];
    setRunning(controller);
    showProgress(0, p.count);
    result.textContent = "";
    try {
      const base = fileBase();
      const { signal } = controller;
      const files: [Blob, string][] = [];
      if (f === "png") files.push([await pngSequence(fr, p, fill, signal, showProgress), `${base}.zip`]);
      else if (f === "webm") files.push([await webmVideo(fr, p, fill, signal, showProgress), `${base}.webm`]);
      else if (l) {
        files.push([await spriteSheet(fr, p, l, fill, signal, showProgress), `${base}-sheet.png`]);
        if (sheetJson.checked) {
          const json = JSON.stringify(sheetFrames(p, l), null, 2);
          files.push([new Blob([json], { type: "application/json" }), `${base}-sheet.json`]);
        }
      }
      for (const [blob, name] of files) download(blob, name);
      const [main] = files;
      if (main) {
        result.textContent = `${main[1]}: ${formatBytes(main[0].size)}`;
        result.dataset.bytes = String(main[0].size);
        options.status.info(`Exported ${main[1]}`);
      }
    } catch (error) {
      if (controller.signal.aborted) {
        result.textContent = "Cancelled: nothing was exported.";
      } else {
        result.textContent = `Could not export: ${message(error)}`;
        options.status.error(`Could not export: ${message(error)}`);
      }
    } finally {
      if (fr !== frames) fr.dispose();
      setRunning(undefined);
    }
  };

  run.addEventListener("click", () => {
    if (!core || running) return;
    const f = current();
    result.textContent = "";
    delete result.dataset.bytes;
    if (f !== "runtime") {
      void exportFrames(f);
      return;
    }
    try {
      exportRuntime(core, bytes ?? options.editor().toGelenk());
    } catch (error) {
      result.textContent = `Could not export: ${message(error)}`;
      options.status.error(`Could not export: ${message(error)}`);
    }
  });
  cancel.addEventListener("click", () => running?.abort());
  close.addEventListener("click", () => dialog.close());
  // Escape cancels a running export first, and closes only when idle.
  dialog.addEventListener("cancel", (event) => {
    if (!running) return;
    event.preventDefault();
    running.abort();
  });
  dialog.addEventListener("close", () => {
    // A running export frees its renderer when it has stopped (between frames).
    if (running) running.abort();
    else frames?.dispose();
    frames = undefined;
    bytes = undefined;
  });
  for (const control of [format, animation, fps, scale, padding, background, color, loop, columns]) {
    control.addEventListener("input", refresh);
    control.addEventListener("change", refresh);
  }

  return {
    async open() {
      if (dialog.open) return;
      try {
        core ??= await loadEditorCore();
        const editor = options.editor();
        // A snapshot: what the dialog exports is the document as it was when it opened.
        bytes = editor.toGelenk();
        frames = await FrameRenderer.create(core, editor.project());
      } catch (error) {
        options.status.error(`Could not open the export: ${message(error)}`);
        return;
      }
      const names = frames.project.animationNames();
      const previous = animation.value;
      animation.replaceChildren(...names.map((n) => el("option", { value: n }, n)));
      animation.value = names.includes(previous) ? previous : (names[0] ?? "");
      result.textContent = "";
      if (!dialog.isConnected) document.body.append(dialog);
      dialog.showModal();
      refresh();
      format.focus();
    },
  };
}

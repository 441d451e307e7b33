// The editor shell: the viewport playing (or, in setup mode, showing the rig of) the open
// project, the hierarchy and history on the left, the inspector and the mixer preview on
// the right. The document and its undo history live in Rust (`Editor`, through
// session.ts); selection, tools, panels and autosave are TypeScript session state.
import type { CanvasRenderer, Editor } from "@gelenk/core";
import { Player } from "@gelenk/player";
import { Autosave } from "./autosave.js";
import { el } from "./dom.js";
import { createHierarchy } from "./hierarchy.js";
import { attachUndoKeys, createHistoryPanel, undoButtons } from "./history.js";
import { createInspector } from "./inspector.js";
import { createViewToolbar, OverlayView } from "./overlays.js";
import { createPreviewPanel, modeLabel } from "./preview-panel.js";
import { attachReachTool } from "./reach-tool.js";
import { offerRestore } from "./restore.js";
import { attachSelectTool } from "./select-tool.js";
import { EditSession } from "./session.js";

const DEMO_URL = "demo/hero.gelenk";

const status = document.getElementById("status") as HTMLElement;
const projectName = document.getElementById("project-name") as HTMLElement;
const playToggle = document.getElementById("play-toggle") as HTMLButtonElement;
const viewport = document.getElementById("viewport") as HTMLCanvasElement;
const previewPanel = document.getElementById("preview-panel") as HTMLElement;
const viewToggles = document.getElementById("view-toggles") as HTMLElement;
const editTools = document.getElementById("edit-tools") as HTMLElement;
const hierarchyPanel = document.getElementById("hierarchy-panel") as HTMLElement;
const historyPanel = document.getElementById("history-panel") as HTMLElement;
const inspectorPanel = document.getElementById("inspector-panel") as HTMLElement;
const stage = document.querySelector(".stage") as HTMLElement;

/**
 * The player's canvas renderer, which draws the overlays. The player keeps it private (it
 * owns the frame loop); the editor reaches in until the player offers overlays itself.
 */
function rendererOf(player: Player): CanvasRenderer {
  return player["renderer"];
}

async function fetchBytes(url: string): Promise<Uint8Array> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`could not load ${url}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

function download(bytes: Uint8Array, name: string): void {
  const url = URL.createObjectURL(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: "application/octet-stream" }));
  const link = el("a", { href: url, download: `${name || "project"}.gelenk` });
  link.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

async function start(): Promise<void> {
  const [bytes, autosave] = await Promise.all([fetchBytes(DEMO_URL), Autosave.open()]);
  const player = await Player.create(viewport, { data: bytes, background: "#2b2f37", padding: 32 });
  const editor: Editor = player.core.wasm.Editor.load(bytes);
  const view = new OverlayView(rendererOf(player), player.project.boneNames());
  let preview: ReturnType<typeof createPreviewPanel>;
  const session = new EditSession(
    editor,
    {
      project: player.project,
      character: player.character,
      renderer: rendererOf(player),
      replay: () => preview?.reapply(),
    },
    view,
  );
  window.gelenk = { player, view, session, autosave };

  const summary = () => `${player.backend} · ${session.bones().length} bones`;
  let mode = "";
  const showStatus = () => {
    status.classList.remove("error");
    status.textContent = session.setupMode ? `${summary()} · setup pose` : `${summary()} · preview: ${mode}`;
  };
  let errorTimer: ReturnType<typeof setTimeout> | undefined;
  session.onError((message) => {
    status.textContent = message;
    status.classList.add("error");
    clearTimeout(errorTimer);
    errorTimer = setTimeout(showStatus, 4000);
  });
  preview = createPreviewPanel(previewPanel, player.character, player.project, {
    onChange: (mixer) => {
      mode = modeLabel(mixer.mode);
      showStatus();
    },
  });
  createViewToolbar(viewToggles, view);
  const reach = attachReachTool(viewport, player);
  attachSelectTool(viewport, player, view, reach);
  createHierarchy(hierarchyPanel, session, view);
  createInspector(inspectorPanel, session, (update) => view.onChange(update));
  createHistoryPanel(historyPanel, session);
  attachUndoKeys(session);

  let playing = true;
  const setPlaying = (on: boolean) => {
    playing = on;
    if (playing) player.play();
    else player.pause();
    playToggle.textContent = playing ? "Pause" : "Play";
  };
  const toggle = () => {
    if (!session.setupMode) setPlaying(!playing);
  };
  playToggle.addEventListener("click", toggle);
  window.addEventListener("keydown", (event) => {
    if (event.code === "Space" && event.target === document.body) {
      event.preventDefault();
      toggle();
    }
  });

  // Setup mode shows the rig's setup pose, still, as Spine's setup mode does.
  const setup = el("button", {
    type: "button",
    id: "setup-toggle",
    "aria-pressed": "false",
    title: "Show the setup pose (the rig without animation) while editing",
  });
  setup.textContent = "Setup pose";
  let playingBefore = true;
  setup.addEventListener("click", () => {
    const on = !session.setupMode;
    if (on) playingBefore = playing;
    setPlaying(on ? false : playingBefore);
    playToggle.disabled = on;
    session.setSetupMode(on);
    setup.setAttribute("aria-pressed", String(on));
    showStatus();
  });
  const save = el("button", { type: "button", id: "save", title: "Save the project as a .gelenk file" }, "Save");
  save.addEventListener("click", () => {
    const out = session.editor.toGelenk();
    const name = player.project.name;
    download(out, name);
    void autosave.markSaved(out, name);
  });
  editTools.append(...undoButtons(session), setup, save);

  const snapshot = () => ({
    bytes: session.editor.toGelenk(),
    name: player.project.name,
    version: session.editor.version,
  });
  session.onChange((change) => {
    projectName.textContent = player.project.name;
    showStatus();
    // A gesture's end (a change with no sections) is written at once.
    autosave.changed(snapshot);
    if (change !== "reset" && change.sections.length === 0) void autosave.flush();
  });
  projectName.textContent = player.project.name;
  showStatus();
  await offerRestore(stage, autosave, (work) => {
    session.replace(player.core.wasm.Editor.load(work.bytes));
  });
}

start().catch((error: unknown) => {
  status.textContent = `Could not open the demo project: ${error instanceof Error ? error.message : String(error)}`;
  status.classList.add("error");
});

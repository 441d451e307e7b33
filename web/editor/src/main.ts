// The editor shell: the viewport playing (or, in setup mode, showing the rig of) the open
// project, the hierarchy and history on the left, the inspector and the mixer preview on
// the right. The document and its undo history live in Rust (`Editor`, through
// session.ts); selection, tools, panels and autosave are TypeScript session state.
import { type CanvasRenderer, type Editor, loadEditorCore } from "@gelenk/core";
import { Player } from "@gelenk/player";
import { createTimeline } from "./animate/panel.js";
import { animateState } from "./animate/state.js";
import { createAssets, type StatusBar } from "./assets.js";
import { Autosave } from "./autosave.js";
import { attachBoneTool } from "./bone-tool.js";
import { attachBoxSelect } from "./box-select.js";
import { Camera } from "./camera.js";
import { createClothPanel } from "./cloth-panel.js";
import { createConstraintsPanel } from "./constraints-panel.js";
import { createCurveEditor } from "./curves/curve-editor.js";
import { attachDeleteBone } from "./delete-bone.js";
import { el } from "./dom.js";
import { attachGizmo } from "./gizmo.js";
import { attachGrid } from "./grid.js";
import { createHelp } from "./help.js";
import { createHierarchy } from "./hierarchy.js";
import { attachUndoKeys, createHistoryPanel, undoButtons } from "./history.js";
import { createInspector } from "./inspector.js";
import { mirrorBones } from "./mirror.js";
import { attachNavigation } from "./navigate.js";
import { keyTimesOf, OnionSkin, onionControls } from "./onion-skin.js";
import { createViewToolbar, OverlayView } from "./overlays.js";
import { attachPinBrush } from "./pin-brush.js";
import { createPreviewPanel, modeLabel } from "./preview-panel.js";
import { createProjectFiles, isProjectFile } from "./project-file.js";
import { attachReachTool } from "./reach-tool.js";
import { offerRestore } from "./restore.js";
import { attachSelectTool } from "./select-tool.js";
import { EditSession } from "./session.js";
import { createSpineImport } from "./spine-import.js";
import { attachSplitters } from "./splitters.js";
import { createToolStrip, createViewCorner } from "./tools.js";
import { attachTransformTool } from "./transform-tool.js";
import { attachVertexTool, vertexControls } from "./vertex-tool.js";
import { attachWeightBrush } from "./weight-brush.js";

const DEMO_URL = "demo/hero.gelenk";

const status = document.getElementById("status") as HTMLElement;
const projectName = document.getElementById("project-name") as HTMLElement;
const playToggle = document.getElementById("play-toggle") as HTMLButtonElement;
const viewport = document.getElementById("viewport") as HTMLCanvasElement;
const previewPanel = document.getElementById("preview-panel") as HTMLElement;
const viewToggles = document.getElementById("view-toggles") as HTMLElement;
const editTools = document.getElementById("edit-tools") as HTMLElement;
const fileMenu = document.getElementById("file-menu-host") as HTMLElement;
const hierarchyPanel = document.getElementById("hierarchy-panel") as HTMLElement;
const assetsPanel = document.getElementById("assets-panel") as HTMLElement;
const historyPanel = document.getElementById("history-panel") as HTMLElement;
const inspectorPanel = document.getElementById("inspector-panel") as HTMLElement;
const constraintsPanel = document.getElementById("constraints-panel") as HTMLElement;
const stage = document.querySelector(".stage") as HTMLElement;
const viewportBar = document.getElementById("viewport-bar") as HTMLElement;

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

async function start(): Promise<void> {
  // The sidebars' widths first, so the viewport is laid out once.
  attachSplitters(document.querySelector(".workspace") as HTMLElement);
  const [bytes, autosave, core] = await Promise.all([fetchBytes(DEMO_URL), Autosave.open(), loadEditorCore()]);
  const player = await Player.create(viewport, { data: bytes, background: "#2b2f37", padding: 32, core });
  const editor: Editor = core.wasm.Editor.load(bytes);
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
  // The camera is the editor's (pan, zoom, Fit); it frames what the document shows now.
  const camera = new Camera(player, () => player.project.contentBounds(), 32);
  window.gelenk = { player, view, session, autosave, camera };

  const summary = () => `${player.backend} · ${session.bones().length} bones`;
  let mode = "";
  const showStatus = () => {
    status.classList.remove("error");
    status.textContent = session.setupMode
      ? `${summary()} · setup pose`
      : animateState.active
        ? `${summary()} · animate: ${animateState.animation ?? "no animation"}${animateState.pending.size > 0 ? " · Auto-key is off: press K to key" : ""}`
        : `${summary()} · preview: ${mode}`;
  };
  let messageTimer: ReturnType<typeof setTimeout> | undefined;
  const message = (text: string, error: boolean) => {
    status.textContent = text;
    status.classList.toggle("error", error);
    clearTimeout(messageTimer);
    messageTimer = setTimeout(showStatus, error ? 6000 : 3000);
  };
  const statusBar: StatusBar = { info: (t) => message(t, false), error: (t) => message(t, true) };
  session.onError(statusBar.error);
  preview = createPreviewPanel(previewPanel, player.character, player.project, {
    selectedBones: () => view.selection.flatMap((i) => session.bones()[i]?.name ?? []),
    error: (text) => statusBar.error(text),
    onChange: (mixer) => {
      mode = modeLabel(mixer.mode);
      showStatus();
    },
  });
  createViewToolbar(viewToggles, view);
  // Animate mode and the timeline panel under the viewport (animate/): edits become keys.
  let previewPlaying = true;
  const animate = createTimeline(document.getElementById("timeline-panel") as HTMLElement, {
    session,
    player,
    playToggle,
    status: statusBar,
    selection: () => view.selection,
    leaveSetup: () => {
      if (session.setupMode) setup.click();
    },
    pausePreview: () => {
      previewPlaying = playing;
      setPlaying(false);
    },
    resumePreview: () => setPlaying(previewPlaying),
    onModeChange: () => showStatus(),
  });
  // The curve editor under the timeline (curves/): the selected keys' curves with handles.
  window.gelenk.curves = createCurveEditor(document.getElementById("curves-panel") as HTMLElement, session);
  // Onion skin: ghosts of layer 0's animation around the current time; drawn by the
  // renderer under the character.
  const onion = new OnionSkin({
    project: () => player.project,
    newCharacter: () => new core.wasm.Character(player.project),
    skin: () => session.skin,
    active: () => !session.setupMode,
    // In animate mode the timeline's animation, playhead and frame rate; else the preview's layer 0.
    source: {
      animation: () => (animateState.active ? animateState.animation : preview?.layer0Source),
      time: () => (animateState.active ? animateState.time : player.time),
      fps: () => (animateState.active ? animateState.fps : 30),
    },
    keyTimes: (name) => {
      const json = session.editor.animation(name);
      return json === undefined ? undefined : keyTimesOf(json);
    },
  });
  player.beforeDraw(onion.beforeDraw);
  session.onChange(() => onion.invalidate());
  session.onViewStateChange(() => onion.invalidate());
  // Navigation and the bone tool listen on the stage before the canvas's own tools.
  const nav = attachNavigation(stage, viewport, camera, () => toggle());
  const boneTool = attachBoneTool(stage, viewport, player, session, view, nav);
  // The weight brush paints on the setup pose with the heat map shown (mesh-panel.ts).
  const brush = attachWeightBrush(stage, viewport, player, session, {
    spaceHeld: () => nav.spaceHeld,
    onActivate: () => {
      pinBrush.setActive(false);
      vertexTool.setActive(false);
      document.getElementById("tool-select")?.click();
      if (!session.setupMode) setup.click();
      view.setShown("meshes", true);
      view.setShown("weights", true);
    },
    error: (text) => statusBar.error(text),
  });
  // The pin brush (cloth-panel.ts) and the vertex tool (the Mesh section) work on the setup
  // pose too, one of the three brushes at a time.
  const pinBrush = attachPinBrush(stage, viewport, player, session, {
    spaceHeld: () => nav.spaceHeld,
    onActivate: () => {
      brush.setActive(false);
      vertexTool.setActive(false);
      document.getElementById("tool-select")?.click();
      if (!session.setupMode) setup.click();
      view.setShown("cloth", true);
    },
    error: (text) => statusBar.error(text),
  });
  const vertexTool = attachVertexTool(stage, viewport, player, session, {
    spaceHeld: () => nav.spaceHeld,
    onActivate: () => {
      brush.setActive(false);
      pinBrush.setActive(false);
      document.getElementById("tool-select")?.click();
      if (!session.setupMode) setup.click();
      view.setShown("meshes", true);
    },
    error: (text) => statusBar.error(text),
  });
  const reach = attachReachTool(viewport, player);
  attachSelectTool(viewport, player, view, reach, (index) => {
    const bone = session.bones()[index];
    return bone !== undefined && session.boneLocked(bone.id);
  });
  // Drags that start on empty space draw a selection box (after the reach tool's press).
  attachBoxSelect(viewport, player, session, view, reach, { enabled: () => !boneTool.active && !brush.active });
  // The primary selected bone's move, rotate and scale handles on the setup pose.
  const transforming = () =>
    !boneTool.active &&
    !brush.active &&
    !pinBrush.active &&
    !vertexTool.active &&
    (session.setupMode || animate.active) &&
    view.isShown("bones");
  const gizmo = attachGizmo(viewport, player, session, view, { enabled: transforming });
  // Dragging a selected bone (or a gizmo handle) on the setup pose moves (Ctrl: rotates) it;
  // before the reach and select tools see the press.
  attachTransformTool(stage, viewport, player, session, view, {
    gizmo,
    enabled: () => !boneTool.active && (session.setupMode || animate.active) && view.isShown("bones"),
    spaceHeld: () => nav.spaceHeld,
  });
  createHierarchy(hierarchyPanel, session, view);
  createInspector(inspectorPanel, session, (update) => view.onChange(update), {
    view,
    brush,
    show: (layer) => view.setShown(layer, true),
    extra: [vertexControls(vertexTool)],
  });
  createClothPanel(inspectorPanel, session, { player, brush: pinBrush, show: (layer) => view.setShown(layer, true) });
  createConstraintsPanel(constraintsPanel, session, view, statusBar);
  createHistoryPanel(historyPanel, session);
  attachUndoKeys(session);
  attachDeleteBone(session);
  const assets = createAssets(assetsPanel, viewport, player, session, view, statusBar, (all) => spine.take(all));
  const help = createHelp();
  createViewCorner(viewportBar, camera, help.toggle);
  attachGrid(viewportBar, viewport.parentElement ?? stage, player, camera);
  viewportBar.querySelector(".view-corner")?.prepend(onionControls(onion));

  let playing = true;
  const setPlaying = (on: boolean) => {
    playing = on;
    if (playing) player.play();
    else player.pause();
    playToggle.textContent = playing ? "Pause" : "Play";
  };
  const toggle = () => {
    if (animate.active) animate.togglePlay();
    else if (!session.setupMode) setPlaying(!playing);
  };
  playToggle.addEventListener("click", toggle);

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
    if (on) animate.leave();
    if (on) playingBefore = playing;
    setPlaying(on ? false : playingBefore);
    playToggle.disabled = on;
    session.setSetupMode(on);
    setup.setAttribute("aria-pressed", String(on));
    showStatus();
  });
  editTools.append(...undoButtons(session), setup, animate.button);
  const files = createProjectFiles(fileMenu, {
    session,
    status: statusBar,
    load: (data) => core.wasm.Editor.load(data),
    create: () => new core.wasm.Editor("untitled"),
    name: () => player.project.name,
    opened: () => camera.fit(),
    saved: (data, name) => void autosave.markSaved(data, name),
  });
  const spine = createSpineImport(() => core.wasm.importSpine, files, statusBar);
  createToolStrip(viewportBar, viewport, {
    bone: boneTool,
    mirror: () => {
      const ids = view.selection.flatMap((i) => session.bones()[i]?.id ?? []);
      if (ids.length === 0) {
        statusBar.error("Mirror: select the bones to mirror first");
        return;
      }
      const done = mirrorBones(session, ids);
      if (!done) return;
      done.created.forEach((id, i) => session.selectBone(id, i > 0));
      const names = done.names.map(([from, to]) => `${from} → ${to}`).join(", ");
      statusBar.info(`Mirrored ${names} (bones only: slots are not copied)`);
    },
    // Bones are drawn on the setup pose, with the skeleton shown.
    onBoneTool: () => {
      if (!session.setupMode) setup.click();
      if (!view.isShown("bones")) {
        view.setShown("bones", true);
        const box = viewToggles.querySelector<HTMLInputElement>('input[data-layer="bones"]');
        if (box) box.checked = true;
      }
    },
  });

  // Files dropped on the viewport: a .gelenk opens, a Spine .json (with its atlas and
  // images) is imported as the project (spine-import.ts), PNGs become assets.
  stage.addEventListener("dragover", (event) => {
    if (!event.dataTransfer?.types.includes("Files")) return;
    event.preventDefault();
    stage.classList.add("drop-target");
  });
  stage.addEventListener("dragleave", () => stage.classList.remove("drop-target"));
  stage.addEventListener("drop", (event) => {
    stage.classList.remove("drop-target");
    const dropped = [...(event.dataTransfer?.files ?? [])];
    if (dropped.length === 0) return;
    event.preventDefault();
    const project = dropped.find(isProjectFile);
    if (project) void files.open(project);
    else void assets.importFiles(dropped);
  });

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
    session.replace(core.wasm.Editor.load(work.bytes));
  });
}

start().catch((error: unknown) => {
  status.textContent = `Could not open the demo project: ${error instanceof Error ? error.message : String(error)}`;
  status.classList.add("error");
});

// The editor shell: for now a viewport that plays the demo project, the "View" overlays
// with bone selection, and the mixer preview panel beside it. Later issues add the editing
// panels, tools and timeline around it.
import type { CanvasRenderer } from "@gelenk/core";
import { Player } from "@gelenk/player";
import { createViewToolbar, OverlayView } from "./overlays.js";
import { createPreviewPanel, modeLabel } from "./preview-panel.js";
import { attachReachTool } from "./reach-tool.js";
import { attachSelectTool } from "./select-tool.js";

const DEMO_URL = "demo/hero.gelenk";

const status = document.getElementById("status") as HTMLElement;
const projectName = document.getElementById("project-name") as HTMLElement;
const playToggle = document.getElementById("play-toggle") as HTMLButtonElement;
const viewport = document.getElementById("viewport") as HTMLCanvasElement;
const previewPanel = document.getElementById("preview-panel") as HTMLElement;
const viewToggles = document.getElementById("view-toggles") as HTMLElement;

/**
 * The player's canvas renderer, which draws the overlays. The player keeps it private (it
 * owns the frame loop); the editor reaches in until the player offers overlays itself.
 */
function rendererOf(player: Player): CanvasRenderer {
  return player["renderer"];
}

async function start(): Promise<void> {
  const player = await Player.create(viewport, { src: DEMO_URL, background: "#2b2f37", padding: 32 });
  const view = new OverlayView(rendererOf(player), player.project.boneNames());
  window.gelenk = { player, view };
  projectName.textContent = player.project.name;
  const summary = `${player.backend} · ${player.project.boneNames().length} bones`;
  createPreviewPanel(previewPanel, player.character, player.project, {
    onChange: (mixer) => {
      status.textContent = `${summary} · preview: ${modeLabel(mixer.mode)}`;
    },
  });
  createViewToolbar(viewToggles, view);
  const reach = attachReachTool(viewport, player);
  attachSelectTool(viewport, player, view, reach);
  let playing = true;
  const toggle = () => {
    playing = !playing;
    if (playing) player.play();
    else player.pause();
    playToggle.textContent = playing ? "Pause" : "Play";
  };
  playToggle.addEventListener("click", toggle);
  window.addEventListener("keydown", (event) => {
    if (event.code === "Space" && event.target === document.body) {
      event.preventDefault();
      toggle();
    }
  });
}

start().catch((error: unknown) => {
  status.textContent = `Could not open the demo project: ${error instanceof Error ? error.message : String(error)}`;
  status.classList.add("error");
});

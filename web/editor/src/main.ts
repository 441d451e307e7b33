// The editor shell: for now a viewport that plays the demo project and the mixer preview
// panel beside it. Later issues add the editing panels, tools and timeline around it.
import { Player } from "@gelenk/player";
import { createPreviewPanel, modeLabel } from "./preview-panel.js";
import { attachReachTool } from "./reach-tool.js";

const DEMO_URL = "demo/hero.gelenk";

const status = document.getElementById("status") as HTMLElement;
const projectName = document.getElementById("project-name") as HTMLElement;
const playToggle = document.getElementById("play-toggle") as HTMLButtonElement;
const viewport = document.getElementById("viewport") as HTMLCanvasElement;
const previewPanel = document.getElementById("preview-panel") as HTMLElement;

async function start(): Promise<void> {
  const player = await Player.create(viewport, { src: DEMO_URL, background: "#2b2f37", padding: 32 });
  window.gelenk = { player };
  projectName.textContent = player.project.name;
  const summary = `${player.backend} · ${player.project.boneNames().length} bones`;
  createPreviewPanel(previewPanel, player.character, player.project, {
    onChange: (mixer) => {
      status.textContent = `${summary} · preview: ${modeLabel(mixer.mode)}`;
    },
  });
  attachReachTool(viewport, player);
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

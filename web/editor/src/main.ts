// The editor shell: for now a viewport that plays the demo project. Later issues add
// the panels, tools and timeline around it.
import { Player } from "@gelenk/player";

const DEMO_URL = "demo/hero.gelenk";

const status = document.getElementById("status") as HTMLElement;
const projectName = document.getElementById("project-name") as HTMLElement;
const playToggle = document.getElementById("play-toggle") as HTMLButtonElement;
const viewport = document.getElementById("viewport") as HTMLCanvasElement;

async function start(): Promise<void> {
  const player = await Player.create(viewport, { src: DEMO_URL, background: "#2b2f37", padding: 32 });
  window.gelenk = { player };
  projectName.textContent = player.project.name;
  status.textContent = `${player.backend} · ${player.project.boneNames().length} bones · playing "${player.project.animationNames()[0] ?? "setup pose"}"`;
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

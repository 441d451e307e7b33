// The example page's script: an external module (a strict CSP allows no inline scripts).
// Every name shown comes from the file, so it goes into the page with textContent only.
import { Player } from "@gelenk/player";

const SRC = "../../demo/hero.runtime.gelenk";
const REACH = "reach_right";
const LOG_LIMIT = 50;

const element = /** @type {import("@gelenk/player").GelenkPlayerElement} */ (document.getElementById("element"));
const select = /** @type {HTMLSelectElement} */ (document.getElementById("animation"));
const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById("api-canvas"));
const speed = /** @type {HTMLInputElement} */ (document.getElementById("speed"));
const reach = /** @type {HTMLInputElement} */ (document.getElementById("reach"));
const drawCalls = /** @type {HTMLOutputElement} */ (document.getElementById("draw-calls"));
const log = /** @type {HTMLOListElement} */ (document.getElementById("log"));

/** Adds a line to the events log (textContent: file content is never parsed as HTML). */
function note(source, text, error = false) {
  const item = document.createElement("li");
  item.textContent = `${source}: ${text}`;
  if (error) item.className = "error";
  log.prepend(item);
  while (log.childElementCount > LOG_LIMIT) log.lastElementChild?.remove();
}

/** "walk: step (right)" */
const describe = (event) => `${event.animation}: ${event.name}${event.string ? ` (${event.string})` : ""}`;

// The element: its DOM events, and a select that sets its `animation` attribute.
element.addEventListener("loaded", () => {
  const names = element.player?.project.animationNames() ?? [];
  select.replaceChildren(...names.map((name) => new Option(name, name)));
  select.value = element.getAttribute("animation") ?? names[0] ?? "";
  note("element", "loaded");
});
element.addEventListener("event", (e) => note("element", describe(e.detail)));
element.addEventListener("error", (e) => note("element", String(e.detail), true));
select.addEventListener("change", () => element.setAttribute("animation", select.value));
document.getElementById("element-play")?.addEventListener("click", () => element.play());
document.getElementById("element-pause")?.addEventListener("click", () => element.pause());

// The JS API: a blend space driven by a parameter, and the right arm reaching for the pointer.
async function startApi() {
  const player = await Player.create(canvas, { src: SRC, animation: "locomotion", background: "#ffffff" });
  // For the console and e2e/player-api.spec.ts.
  window.gelenkExample = { Player, player, element };
  // A blend space fires no keyed events (its animations play in normalised time), but
  // each cycle completes.
  player.on("event", (event) => note("api", describe(event)));
  player.on("complete", (event) => note("api", `${event.animation}: complete`));
  player.on("error", (error) => note("api", error.message, true));
  player.setParameter("speed", Number(speed.value));
  speed.addEventListener("input", () => player.setParameter("speed", Number(speed.value)));
  document.getElementById("api-play")?.addEventListener("click", () => player.play());
  document.getElementById("api-pause")?.addEventListener("click", () => player.pause());
  const aim = (/** @type {PointerEvent} */ event) => {
    if (!reach.checked) return;
    const rect = canvas.getBoundingClientRect();
    player.setIkTarget(REACH, event.clientX - rect.left, event.clientY - rect.top);
  };
  canvas.addEventListener("pointermove", aim);
  canvas.addEventListener("pointerdown", aim);
  canvas.addEventListener("pointerleave", () => player.clearIkTarget(REACH));
  reach.addEventListener("change", () => {
    if (!reach.checked) player.clearIkTarget(REACH);
  });
  setInterval(() => {
    drawCalls.textContent = String(player.drawCalls);
  }, 500);
}

startApi().catch((error) => note("api", error instanceof Error ? error.message : String(error), true));

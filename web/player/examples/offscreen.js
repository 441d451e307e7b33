// Hands the canvas to a worker (offscreen-worker.js), which plays the demo in it.
const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById("stage"));
const status = /** @type {HTMLOutputElement} */ (document.getElementById("status"));
const dpr = window.devicePixelRatio || 1;
// The drawing buffer's size is set before the transfer; the worker keeps it.
canvas.width = Math.round(canvas.clientWidth * dpr);
canvas.height = Math.round(canvas.clientHeight * dpr);
const offscreen = canvas.transferControlToOffscreen();
const worker = new Worker(new URL("./offscreen-worker.js", import.meta.url), { type: "module" });
worker.addEventListener("message", (e) => {
  /** @type {{ frames?: number, backend?: string, error?: string }} */
  const data = e.data;
  // @ts-expect-error: read by e2e/player-offscreen.spec.ts
  window.offscreenStatus = data;
  status.textContent = data.error ?? `${data.backend}: ${data.frames} frames`;
});
// A worker resolves URLs against its own script: hand it an absolute one.
const src = new URL("../../demo/hero.runtime.gelenk", location.href).href;
worker.postMessage({ canvas: offscreen, dpr, src }, [offscreen]);

// Plays the page's canvas (an OffscreenCanvas) in this worker and reports how it goes.
import { Player } from "@gelenk/player/worker";

self.addEventListener("message", async (e) => {
  const { canvas, dpr, src } = e.data;
  try {
    const player = await Player.create(canvas, { src, devicePixelRatio: dpr, background: "#ffffff" });
    player.on("error", (error) => self.postMessage({ error: error.message }));
    const report = () => {
      self.postMessage({ frames: player.frames, backend: player.backend });
      setTimeout(report, 100);
    };
    report();
  } catch (error) {
    self.postMessage({ error: error instanceof Error ? error.message : String(error) });
  }
});

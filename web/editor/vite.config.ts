import { fileURLToPath } from "node:url";
import { defineConfig, type Plugin } from "vite";

const here = (path: string) => fileURLToPath(new URL(path, import.meta.url));

/** In the dev server, web/player/examples/ at /examples/player/ (e2e/player-api.spec.ts opens it). */
function playerExamples(): Plugin {
  const prefix = "/examples/player/";
  const dir = here("../player/examples/");
  return {
    name: "gelenk-player-examples",
    configureServer(server) {
      server.middlewares.use((req, _res, next) => {
        if (req.url?.startsWith(prefix)) {
          const rest = req.url.slice(prefix.length);
          req.url = `/@fs${dir}${rest === "" || rest.startsWith("?") ? `index.html${rest}` : rest}`;
        }
        next();
      });
    },
  };
}

export default defineConfig({
  root: here("."),
  // The repository's public/ (the demo project) is served at the site root.
  publicDir: here("../../public"),
  base: "./",
  plugins: [playerExamples()],
  server: { host: "127.0.0.1", port: 5173, strictPort: true },
  preview: { host: "127.0.0.1", strictPort: true },
  // Pre-bundling would break the relative URL from the wasm glue to its .wasm file.
  optimizeDeps: { exclude: ["@gelenk/core", "@gelenk/player"] },
  build: {
    outDir: here("dist"),
    emptyOutDir: true,
    target: "es2022",
    // The editor, and a plain page with the embeddable player.
    rollupOptions: { input: { editor: here("index.html"), player: here("player.html") } },
  },
});

import { fileURLToPath } from "node:url";
import { defineConfig } from "vite";

const here = (path: string) => fileURLToPath(new URL(path, import.meta.url));

export default defineConfig({
  root: here("."),
  // The repository's public/ (the demo project) is served at the site root.
  publicDir: here("../../public"),
  base: "./",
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

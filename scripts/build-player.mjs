// The player's single-file build: web/player/dist/gelenk-player.iife.js, an IIFE for a
// plain `<script src>` that sets `window.Gelenk = { Player, GelenkPlayerElement }` and
// defines `<gelenk-player>`. The player's WebGPU wasm is inlined (deflated, base64); the
// WebGL2 fallback is not (it is over twice the size): without WebGPU, `Player.create` rejects
// and says to use the ESM build. The editor's builds are left out. Needs web/player/dist and
// web/core/dist (tsc -b, the wasm builds).
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { deflateRawSync } from "node:zlib";
import { root, step } from "./lib.mjs";

const wasmDir = join(root, "web", "core", "dist", "wasm");
const glue = join(wasmDir, "player-webgpu", "gelenk.js");
const INLINED = "\0gelenk-webgpu-inlined";
const NO_WEBGL = "\0gelenk-no-webgl";
const NO_EDITOR = "\0gelenk-no-editor";

/** Swaps the wasm builds' glue: WebGPU initialised from inlined bytes, WebGL2 and the editor's absent. */
function inlineWasm() {
  return {
    name: "gelenk-inline-wasm",
    enforce: "pre",
    resolveId(source, importer) {
      if (source.endsWith("/wasm/player-webgpu/gelenk.js") && importer !== INLINED) return INLINED;
      if (source.endsWith("/wasm/player-webgl/gelenk.js")) return NO_WEBGL;
      if (/\/wasm\/(webgpu|webgl)\/gelenk\.js$/.test(source)) return NO_EDITOR;
      return null;
    },
    load(id) {
      if (id === INLINED) {
        // Deflated before base64: base64 of the raw wasm gzips a third worse than the wasm.
        const wasm = readFileSync(join(wasmDir, "player-webgpu", "gelenk_bg.wasm"));
        const base64 = deflateRawSync(wasm, { level: 9 }).toString("base64");
        return [
          `import init from ${JSON.stringify(glue)};`,
          `export * from ${JSON.stringify(glue)};`,
          `const base64 = ${JSON.stringify(base64)};`,
          "const bytes = () => {",
          "  const deflated = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));",
          '  const stream = new Blob([deflated]).stream().pipeThrough(new DecompressionStream("deflate-raw"));',
          "  return new Response(stream).arrayBuffer();",
          "};",
          "export default async () => init({ module_or_path: await bytes() });",
        ].join("\n");
      }
      if (id === NO_EDITOR) {
        return `export default () => { throw new Error("the single-file build of the player has no editor core: use the ESM build (@gelenk/core)"); };`;
      }
      if (id === NO_WEBGL) {
        return `export default () => { throw new Error("this browser has no WebGPU, and the single-file build of the player plays with WebGPU only: use the ESM build (@gelenk/player), which loads the WebGL2 fallback"); };`;
      }
      return null;
    },
    transform(code, id) {
      // The glue's default wasm URL would make the bundler emit the file beside the script.
      if (id !== glue) return null;
      const url = "new URL('gelenk_bg.wasm', import.meta.url)";
      if (!code.includes(url)) throw new Error(`${glue}: no \`${url}\` to replace`);
      return { code: code.replace(url, "undefined"), map: null };
    },
  };
}

export async function buildSingleFile() {
  step("building the player's single-file script (dist/gelenk-player.iife.js)");
  const { build } = await import("vite");
  await build({
    configFile: false,
    root,
    logLevel: "warn",
    publicDir: false,
    plugins: [inlineWasm()],
    build: {
      lib: {
        entry: join(root, "web", "player", "src", "single.ts"),
        name: "Gelenk",
        formats: ["iife"],
        fileName: () => "gelenk-player.iife.js",
      },
      outDir: join(root, "web", "player", "dist"),
      emptyOutDir: false,
      target: "es2022",
      minify: true,
      sourcemap: false,
    },
  });
}

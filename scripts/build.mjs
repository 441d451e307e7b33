// `npm run build`: everything for production into each package's dist/.
import { buildSingleFile } from "./build-player.mjs";
import { buildEditor, buildTypeScript, buildWasm, ensureNpm, ensureRustTools } from "./lib.mjs";

ensureRustTools();
ensureNpm();
buildWasm();
buildTypeScript();
await buildSingleFile();
buildEditor();
console.log(
  "\nbuilt: web/core/dist (with the wasm builds in dist/wasm), web/player/dist (with gelenk-player.iife.js), web/editor/dist",
);

// `npm run build`: everything for production into each package's dist/.
import { buildEditor, buildTypeScript, buildWasm, ensureNpm, ensureRustTools } from "./lib.mjs";

ensureRustTools();
ensureNpm();
buildWasm();
buildTypeScript();
buildEditor();
console.log("\nbuilt: web/core/dist (with the wasm builds in dist/wasm), web/player/dist, web/editor/dist");

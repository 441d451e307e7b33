// `npm start`: installs what is missing, builds, and serves the editor with the demo.
import { buildTypeScript, buildWasm, ensureNpm, ensureRustTools, run, step } from "./lib.mjs";

ensureRustTools();
ensureNpm();
buildWasm();
buildTypeScript();
step("serving the editor at http://127.0.0.1:5173/");
run("vite", ["--config", "web/editor/vite.config.ts", "--host", "127.0.0.1", "--port", "5173", "--strictPort"]);

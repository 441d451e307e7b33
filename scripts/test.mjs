// `npm test`: installs what is missing, then runs every check in order and stops at the
// first failure. Each step prints its name; the summary lists the time each took.
import { buildSingleFile } from "./build-player.mjs";
import {
  buildEditor,
  buildTypeScript,
  buildWasm,
  coreRs,
  ensureNpm,
  ensureRustTools,
  ensureSystemPackages,
  run,
  step,
  wasmEnv,
  wasmTriple,
} from "./lib.mjs";

const steps = [
  ["install what is missing", () => (ensureRustTools(), ensureNpm(), ensureSystemPackages())],
  ["cargo fmt --check", () => run("cargo", ["fmt", "--all", "--check"], { cwd: coreRs })],
  [
    "cargo clippy (native)",
    () => run("cargo", ["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"], { cwd: coreRs }),
  ],
  [
    "cargo clippy (wasm)",
    () =>
      run("cargo", ["clippy", "-p", "gelenk-wasm", "--target", wasmTriple, "--", "-D", "warnings"], {
        cwd: coreRs,
        env: wasmEnv,
      }),
  ],
  [
    "cargo clippy (wasm, the player's build)",
    () =>
      run(
        "cargo",
        [
          "clippy",
          "-p",
          "gelenk-wasm",
          "--target",
          wasmTriple,
          "--no-default-features",
          "--features",
          "webgpu",
          "--",
          "-D",
          "warnings",
        ],
        { cwd: coreRs, env: wasmEnv },
      ),
  ],
  ["cargo test", () => run("cargo", ["test", "--workspace"], { cwd: coreRs })],
  ["wasm build", buildWasm],
  ["TypeScript type check", buildTypeScript],
  ["lint and format (biome)", () => run("biome", ["check", "--error-on-warnings", "."])],
  ["player single-file build", buildSingleFile],
  ["editor production build", buildEditor],
  ["Node tests (tests/)", () => run("node", ["--test", "tests/"])],
  ["browser tests (e2e/, Playwright)", () => run("playwright", ["test"])],
];

const timings = [];
for (const [name, action] of steps) {
  step(name);
  const start = performance.now();
  try {
    await action();
  } catch (error) {
    console.error(`\n\x1b[31m✗ ${name} failed: ${error instanceof Error ? error.message : error}\x1b[0m`);
    process.exit(1);
  }
  timings.push([name, (performance.now() - start) / 1000]);
}
console.log("\nall checks passed:");
for (const [name, seconds] of timings) console.log(`  ${seconds.toFixed(1).padStart(7)} s  ${name}`);

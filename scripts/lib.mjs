// Shared helpers for the project's scripts: run commands, install what is missing,
// build the pieces. Only Node built-ins, so it works before `npm install`.
import { spawnSync } from "node:child_process";
import { createHash } from "node:crypto";
import { existsSync, mkdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

export const root = join(dirname(fileURLToPath(import.meta.url)), "..");
export const coreRs = join(root, "core-rs");
export const cargoTarget = join(coreRs, "target");
export const wasmTriple = "wasm32-unknown-unknown";
/**
 * The wasm builds: for the editor (with its document API, mesh tools and benchmarks) and
 * for the player (loading and playing only), each as the default WebGPU build and the
 * lazily loaded WebGL2 fallback.
 */
export const flavors = [
  { name: "webgpu", features: ["--features", "webgpu"] },
  { name: "webgl", features: ["--no-default-features", "--features", "webgl,editor"] },
  { name: "player-webgpu", features: ["--no-default-features", "--features", "webgpu"] },
  { name: "player-webgl", features: ["--no-default-features", "--features", "webgl"] },
];

const cargoBin = join(process.env.CARGO_HOME ?? join(process.env.HOME ?? "/root", ".cargo"), "bin");
const env = { ...process.env, PATH: `${cargoBin}:${join(root, "node_modules", ".bin")}:${process.env.PATH}` };
/**
 * The environment of cargo commands for the wasm target: SIMD on (every browser with
 * WebGPU has it; the skinning kernel uses it). Clippy gets it too, so that it checks the
 * code that ships and shares the build's artifacts instead of rebuilding them.
 */
export const wasmEnv = {
  ...env,
  RUSTFLAGS: [process.env.RUSTFLAGS, "-C target-feature=+simd128"].filter(Boolean).join(" "),
};

/** Runs a command with inherited output; throws with the command line when it fails. */
export function run(cmd, args, options = {}) {
  const result = spawnSync(cmd, args, { stdio: "inherit", cwd: root, env, ...options });
  if (result.error) throw new Error(`${cmd}: ${result.error.message}`);
  if (result.status !== 0) throw new Error(`\`${[cmd, ...args].join(" ")}\` exited with ${result.status}`);
}

/** Runs a command and returns its stdout, or undefined when it cannot run or fails. */
export function output(cmd, args, options = {}) {
  const result = spawnSync(cmd, args, { encoding: "utf8", cwd: root, env, ...options });
  return result.status === 0 ? result.stdout : undefined;
}

export function step(title) {
  console.log(`\n\x1b[1m▶ ${title}\x1b[0m`);
}

/** The wasm-bindgen version pinned in Cargo.lock; the CLI must match it exactly. */
function lockedWasmBindgen() {
  const lock = readFileSync(join(coreRs, "Cargo.lock"), "utf8");
  const match = lock.match(/name = "wasm-bindgen"\nversion = "([^"]+)"/);
  if (!match) throw new Error("Cargo.lock has no wasm-bindgen entry");
  return match[1];
}

/** The Rust wasm target and the wasm-bindgen CLI of the locked version. */
export function ensureRustTools() {
  if (!output("cargo", ["--version"])) {
    throw new Error("Rust is missing: install it with rustup (https://rustup.rs), then rerun");
  }
  if (!(output("rustup", ["target", "list", "--installed"]) ?? "").includes(wasmTriple)) {
    step(`installing the Rust target ${wasmTriple}`);
    run("rustup", ["target", "add", wasmTriple]);
  }
  const version = lockedWasmBindgen();
  if (!(output("wasm-bindgen", ["--version"]) ?? "").includes(version)) {
    step(`installing wasm-bindgen-cli ${version} (a few minutes, once)`);
    // Not --locked: the CLI's own lockfile names a crate version the registry lacks.
    run("cargo", ["install", "wasm-bindgen-cli", "--version", version]);
  }
}

/** npm packages, when node_modules is missing or older than the lockfile. */
export function ensureNpm() {
  const marker = join(root, "node_modules", ".package-lock.json");
  const lock = join(root, "package-lock.json");
  const stale = !existsSync(marker) || (existsSync(lock) && statSync(lock).mtimeMs > statSync(marker).mtimeMs);
  if (stale) {
    step("installing npm packages");
    run("npm", existsSync(lock) ? ["ci", "--no-audit", "--no-fund"] : ["install", "--no-audit", "--no-fund"]);
  }
}

/** Debian packages the tests need: Chromium for Playwright, software Vulkan for wgpu. */
export function ensureSystemPackages() {
  const wanted = ["chromium", "mesa-vulkan-drivers", "libvulkan1"];
  const status = "-f=${Status}"; // dpkg-query's format syntax, not a template
  const missing = wanted.filter((p) => !(output("dpkg-query", ["-W", status, p]) ?? "").includes("ok installed"));
  if (missing.length === 0) return;
  if (process.getuid?.() !== 0 || !output("apt-get", ["--version"])) {
    throw new Error(
      `missing system packages: ${missing.join(", ")}; install them (Debian: apt-get install ${missing.join(" ")})`,
    );
  }
  step(`installing ${missing.join(", ")} with apt-get`);
  run("apt-get", ["update", "-q"]);
  run("apt-get", ["install", "-y", "-q", "--no-install-recommends", ...missing], {
    env: { ...env, DEBIAN_FRONTEND: "noninteractive" },
  });
}

/**
 * How wasm-opt optimises the core: for size, but a function with one caller is inlined
 * only when tiny. Inlined, the mixer's crossfade loop sat in a function so large that V8
 * kept its variables on the stack (the frame ran 4 % slower); the download is smaller
 * too. Then the features rustc enables by default for wasm32, and SIMD (wasmEnv), which
 * wasm-opt must accept.
 */
const wasmOptions = [
  "--one-caller-inline-max-function-size=20",
  "-Oz",
  "--enable-bulk-memory",
  "--enable-mutable-globals",
  "--enable-nontrapping-float-to-int",
  "--enable-sign-ext",
  "--enable-reference-types",
  "--enable-multivalue",
  "--enable-simd",
];

/**
 * Builds the wasm flavors into web/core/dist/wasm/<flavor>/ (optimized with wasm-opt).
 * `GELENK_WASM_FLAVORS=webgpu,webgl` builds only those (a quicker loop while developing).
 */
export function buildWasm() {
  const only = process.env.GELENK_WASM_FLAVORS?.split(",");
  for (const flavor of flavors.filter((f) => !only || only.includes(f.name))) {
    step(`building the wasm core (${flavor.name})`);
    run("cargo", ["build", "--release", "--target", wasmTriple, "-p", "gelenk-wasm", ...flavor.features], {
      cwd: coreRs,
      env: wasmEnv,
    });
    const out = join(root, "web", "core", "dist", "wasm", flavor.name);
    mkdirSync(out, { recursive: true });
    const built = join(cargoTarget, wasmTriple, "release", "gelenk_wasm.wasm");
    // wasm-opt takes most of the time: skip both steps when cargo's output is unchanged.
    const stamp = join(out, "source.sha256");
    const hash = createHash("sha256").update(readFileSync(built)).update(wasmOptions.join(" ")).digest("hex");
    if (existsSync(stamp) && readFileSync(stamp, "utf8") === hash) continue;
    run("wasm-bindgen", ["--target", "web", "--out-dir", out, "--out-name", "gelenk", built]);
    const wasm = join(out, "gelenk_bg.wasm");
    run("wasm-opt", [...wasmOptions, wasm, "-o", wasm]);
    writeFileSync(stamp, hash);
  }
}

/** TypeScript: type-checks every project and emits web/core and web/player to dist/. */
export function buildTypeScript() {
  step("TypeScript (tsc -b)");
  run("tsc", ["-b"]);
}

export function buildEditor() {
  step("building the editor (vite build)");
  run("vite", ["build", "--config", "web/editor/vite.config.ts"]);
}

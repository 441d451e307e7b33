// `npm run bench`: prints a table of the figures the issues track. Timings are medians
// of several runs on a shared, noisy machine: compare ratios within one run.
import { readFileSync, statSync } from "node:fs";
import { join } from "node:path";
import { gzipSync } from "node:zlib";
import { buildTypeScript, buildWasm, ensureNpm, ensureRustTools, flavors, root } from "./lib.mjs";

// Always rebuild (incremental, seconds when nothing changed) so figures match the source.
ensureRustTools();
ensureNpm();
buildWasm();
buildTypeScript();
const wasmDir = join(root, "web", "core", "dist", "wasm");

const rows = [];
const kb = (bytes) => `${(bytes / 1024).toFixed(1)} KB`;
for (const flavor of flavors) {
  for (const file of ["gelenk_bg.wasm", "gelenk.js"]) {
    const path = join(wasmDir, flavor.name, file);
    const bytes = readFileSync(path);
    rows.push([
      `size: ${flavor.name}/${file}`,
      kb(statSync(path).size),
      `${kb(gzipSync(bytes, { level: 9 }).length)} gz`,
    ]);
  }
}

const median = (values) => [...values].sort((a, b) => a - b)[Math.floor(values.length / 2)];
const { loadCoreNode } = await import("../web/core/dist/node.js");
const core = loadCoreNode();
const project = core.wasm.Project.load(readFileSync(join(root, "public", "demo", "hero.gelenk")));
const character = new core.wasm.Character(project);
character.setAnimation("walk", true);
const updates = 5000;
const runs = [];
for (let run = 0; run < 7; run++) {
  const start = performance.now();
  for (let i = 0; i < updates; i++) {
    character.advance(1 / 60);
    character.update();
  }
  runs.push(((performance.now() - start) * 1000) / updates);
}
rows.push([
  `pose update, demo (${project.boneNames().length} bones), wasm in Node`,
  `${median(runs).toFixed(2)} µs`,
  "median of 7",
]);

const widths = [0, 1, 2].map((c) =>
  Math.max(...rows.map((r) => r[c].length), ["benchmark", "value", "note"][c].length),
);
const line = (cells) => `| ${cells.map((cell, c) => cell.padEnd(widths[c])).join(" | ")} |`;
console.log(line(["benchmark", "value", "note"]));
console.log(`|${widths.map((w) => "-".repeat(w + 2)).join("|")}|`);
for (const row of rows) console.log(line(row));

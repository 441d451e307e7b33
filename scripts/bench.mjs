// `npm run bench`: prints a table of the figures the issues track. Timings are medians
// of several runs on a shared, noisy machine: compare ratios within one run.
import { spawnSync } from "node:child_process";
import { readFileSync, rmSync, statSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { gzipSync } from "node:zlib";
import {
  buildTypeScript,
  buildWasm,
  cargoTarget,
  coreRs,
  ensureNpm,
  ensureRustTools,
  flavors,
  root,
  run,
  step,
} from "./lib.mjs";

// Always rebuild (incremental, seconds when nothing changed) so figures match the source.
ensureRustTools();
ensureNpm();
buildWasm();
buildTypeScript();
const wasmDir = join(root, "web", "core", "dist", "wasm");

// The native benchmark (core-rs/bench), built for speed: the workspace's `release`
// profile optimises for size (it is the wasm build's), `release-native` for speed.
const profile = /^\[profile\.release-native\]/m.test(readFileSync(join(coreRs, "Cargo.toml"), "utf8"))
  ? "release-native"
  : "release";
step(`building the native benchmark (cargo build --profile ${profile} -p gelenk-bench)`);
run("cargo", ["build", "--profile", profile, "-p", "gelenk-bench"], { cwd: coreRs });
const benchBin = join(cargoTarget, profile, "gelenk-bench");

/** Runs the native benchmark binary; returns its stdout. */
function native(args) {
  const result = spawnSync(benchBin, args, { encoding: "utf8", stdio: ["ignore", "pipe", "inherit"] });
  if (result.error) throw new Error(`${benchBin}: ${result.error.message}`);
  if (result.status !== 0) throw new Error(`\`gelenk-bench ${args.join(" ")}\` exited with ${result.status}`);
  return result.stdout;
}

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

const RUNS = 7;
const median = (values) => [...values].sort((a, b) => a - b)[Math.floor(values.length / 2)];
const { loadCoreNode } = await import("../web/core/dist/node.js");
const core = loadCoreNode();
const project = core.wasm.Project.load(readFileSync(join(root, "public", "demo", "hero.gelenk")));
const character = new core.wasm.Character(project);
character.setAnimation("walk", true);
const updates = 5000;
const runs = [];
for (let run = 0; run < RUNS; run++) {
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
  `median of ${RUNS}`,
]);
character.free();
project.free();

// The production-rig scenario (core-rs/bench/src/lib.rs): N instances of one document,
// layer 0 crossfading walk ↔ run, layer 1 "wave" masked to one arm. Natively first; its
// JSON carries the scenario's constants so the wasm run below replays it exactly.
step("timing the production-rig scenario natively (gelenk-bench)");
const report = JSON.parse(native([]));
const scenario = report.scenario;
const rigPath = join(tmpdir(), `gelenk-bench-rig-${process.pid}.gelenk`);
native(["--write-rig", rigPath]);
const rigBytes = readFileSync(rigPath);
rmSync(rigPath, { force: true });

/** The scenario through the wasm API, as a page would drive it: one `step` call per frame
 * (advance and update), events taken when any. */
function wasmScenario(rig, instances) {
  const actors = [];
  for (let i = 0; i < instances; i++) {
    const c = new core.wasm.Character(rig);
    c.setLayer(0, scenario.layer0[0], true, 0, 1);
    c.setLayer(1, scenario.layer1, true, 0, 1);
    c.setLayerMask(1, [scenario.mask], true);
    if (c.step(((i * 37) % scenario.staggerFrames) * scenario.dt) > 0) c.takeEvents();
    actors.push({ c, frame: (i * 7) % scenario.switchFrames, running: false });
  }
  const [walk, runName] = scenario.layer0;
  return {
    run(frames) {
      for (let f = 0; f < frames; f++) {
        for (const a of actors) {
          a.frame++;
          if (a.frame >= scenario.switchFrames) {
            a.frame = 0;
            a.running = !a.running;
            a.c.setLayer(0, a.running ? runName : walk, true, scenario.mix, 1);
          }
          if (a.c.step(scenario.dt) > 0) a.c.takeEvents();
        }
      }
    },
    free() {
      for (const a of actors) a.c.free();
    },
  };
}

/** How many repetitions of `run(n)` take about 100 ms (as gelenk-bench calibrates). */
function calibrate(run) {
  let n = 1;
  let elapsed = 0;
  for (;;) {
    const start = performance.now();
    run(n);
    elapsed = performance.now() - start;
    if (elapsed >= 12.5 || n >= 1 << 20) break;
    n *= 2;
  }
  return Math.max(1, Math.round((100 / Math.max(elapsed, 1e-6)) * n));
}

/**
 * Median µs per instance-frame of each instance count, each run about 100 ms (as
 * gelenk-bench times it). The counts take turns, run by run: a stretch of load on the
 * shared machine then slows every count alike instead of one of them.
 */
function timeWasm(rig, counts) {
  const scenarios = counts.map((instances) => {
    const s = wasmScenario(rig, instances);
    s.run(10);
    return { s, instances, frames: calibrate((n) => s.run(n)), perRun: [] };
  });
  for (let r = 0; r < RUNS; r++) {
    for (const t of scenarios) {
      const start = performance.now();
      t.s.run(t.frames);
      t.perRun.push(((performance.now() - start) * 1000) / (t.instances * t.frames));
    }
  }
  for (const t of scenarios) t.s.free();
  return scenarios.map((t) => ({ instances: t.instances, us: median(t.perRun) }));
}

step("timing the production-rig scenario in wasm (Node)");
const rig = core.wasm.Project.load(rigBytes);
const wasmResults = timeWasm(
  rig,
  report.results.map((r) => r.instances),
);
rig.free();

const { bones, slots } = report.rig;
const label = (where, n) =>
  `mixer + pose, production rig (${bones} bones, 2 layers, crossfade), ${where}, ${n} instance${n === 1 ? "" : "s"}`;
const note = `per instance-frame, median of ${RUNS}`;
const wasmNote = `${note}, the counts run in turn`;
const us = (v) => `${v.toFixed(2)} µs`;
for (const r of report.results) rows.push([label("native", r.instances), us(r.usPerInstanceFrame), note]);
for (const r of wasmResults) rows.push([label("wasm in Node", r.instances), us(r.us), wasmNote]);
const at100 = (list, key) => list.find((r) => r.instances === 100)?.[key];
const nativeAt100 = at100(report.results, "usPerInstanceFrame");
const wasmAt100 = at100(wasmResults, "us");
if (nativeAt100 && wasmAt100) {
  rows.push(["wasm/native ratio, production rig, 100 instances", `${(wasmAt100 / nativeAt100).toFixed(2)}×`, ""]);
}
const split = report.breakdown.find((b) => b.crossfade && b.waveLayer);
if (split) {
  rows.push([
    `native split at ${split.instances} instances: advance / mixer apply / forward kinematics`,
    `${split.advanceUs.toFixed(2)} / ${split.mixerApplyUs.toFixed(2)} / ${split.forwardKinematicsUs.toFixed(2)} µs`,
    `best of ${RUNS}; ${slots} slots`,
  ]);
}

// Linear blend skinning (core-rs/bench/src/skinning.rs): the workload gelenk-bench timed
// natively, written out and skinned in wasm (with SIMD), checked against a reference here.
step("timing linear blend skinning in wasm (Node)");
const skinPath = join(tmpdir(), `gelenk-bench-skinning-${process.pid}.bin`);
native(["--write-skinning", skinPath]);
const skinBytes = readFileSync(skinPath);
rmSync(skinPath, { force: true });

/** The workload's arrays from `Workload::to_bytes`: u32 counts, then the arrays in order. */
function readSkinning(bytes) {
  const words = new Uint32Array(new Uint8Array(bytes).buffer); // a copy, 4-byte aligned
  const [bones, vertices, influences] = words;
  let at = 3;
  const take = (Type, n) => {
    const array = new Type(words.buffer, at * 4, n);
    at += n;
    return array;
  };
  return {
    world: take(Float32Array, 6 * bones),
    starts: take(Uint32Array, vertices + 1),
    bones: take(Uint32Array, influences),
    bind: take(Float32Array, 2 * influences),
    weights: take(Float32Array, influences),
  };
}

/** Throws unless the skinned `vertices` (x, y pairs) match a plain JS skinning of `w`. */
function checkSkinning(w, vertices) {
  const close = (got, want) => Math.abs(got - want) <= 1e-5 * Math.max(1, Math.abs(want));
  for (let v = 0; v + 1 < w.starts.length; v++) {
    let [x, y] = [0, 0];
    for (let k = w.starts[v]; k < w.starts[v + 1]; k++) {
      const [m, px, py, weight] = [6 * w.bones[k], w.bind[2 * k], w.bind[2 * k + 1], w.weights[k]];
      x += weight * (w.world[m] * px + w.world[m + 1] * py + w.world[m + 4]);
      y += weight * (w.world[m + 2] * px + w.world[m + 3] * py + w.world[m + 5]);
    }
    const [gx, gy] = [vertices[2 * v], vertices[2 * v + 1]];
    if (!(close(gx, x) && close(gy, y))) {
      throw new Error(`wasm skinning: vertex ${v} is at (${gx}, ${gy}), not (${x}, ${y})`);
    }
  }
}

const workload = readSkinning(skinBytes);
const skinning = new core.wasm.SkinningBench(
  workload.world,
  workload.starts,
  workload.bones,
  workload.bind,
  workload.weights,
);
skinning.run(3);
checkSkinning(workload, skinning.vertices());
const passes = calibrate((n) => skinning.run(n));
const skinRates = [];
for (let r = 0; r < RUNS; r++) {
  const start = performance.now();
  skinning.run(passes);
  skinRates.push((skinning.influences() * passes) / ((performance.now() - start) / 1000));
}
skinning.free();
const skin = report.skinning;
const skinNote = `${skin.vertices} vertices, ${skin.influences} influences, ${skin.bones} bones; median of ${RUNS}`;
const perSecond = (rate) => `${(rate / 1e6).toFixed(0)} M influences/s`;
rows.push(["skinning, native", perSecond(skin.influencesPerSecond), skinNote]);
rows.push(["skinning, wasm in Node", perSecond(median(skinRates)), skinNote]);

// Mesh generation (core-rs/bench/src/meshes.rs): generated images with islands and holes,
// decode excluded (PNG decoding is its own row); the same alpha rasters in wasm.
step("timing mesh generation in wasm (Node)");
for (const m of report.meshGeneration) {
  const note = `${m.vertices} vertices, ${m.triangles} triangles, ${m.contours} contours; median`;
  rows.push([`mesh generation ${m.size}², native`, `${m.medianMs.toFixed(1)} ms`, note]);
  const scenePath = join(tmpdir(), `gelenk-bench-mesh-${process.pid}.bin`);
  native(["--write-mesh-scene", String(m.size), scenePath]);
  const alpha = new Uint8Array(readFileSync(scenePath));
  rmSync(scenePath, { force: true });
  const generate = () => core.wasm.generateMeshFromAlpha(m.size, m.size, alpha, 0, 2, 2, 0);
  const expected = JSON.parse(generate());
  if (expected.vertices.length !== m.vertices) {
    throw new Error(`wasm mesh ${m.size}²: ${expected.vertices.length} vertices, native ${m.vertices}`);
  }
  const times = [];
  for (let r = 0; r < (m.size > 2048 ? 3 : 9); r++) {
    const start = performance.now();
    generate();
    times.push(performance.now() - start);
  }
  rows.push([`mesh generation ${m.size}², wasm in Node`, `${median(times).toFixed(1)} ms`, note]);
  rows.push([`PNG decode ${m.size}² (RGBA), native`, `${m.decodeMs.toFixed(1)} ms`, "reported apart from generation"]);
}

// IK solves and cloth steps: natively (the timing programs live with their crates) and in
// wasm on the same workloads (gelenk_ik::workload, gelenk_cloth::workload).
const ikBench = new core.wasm.IkBench();
/** Median milliseconds per call of `run(1)`, over RUNS runs of a calibrated count. */
const wasmMs = (run) => {
  const passes = calibrate(run);
  const times = [];
  for (let r = 0; r < RUNS; r++) {
    const start = performance.now();
    run(passes);
    times.push((performance.now() - start) / passes);
  }
  return median(times);
};
const wasmNsPerSolve = (run) => (wasmMs(run) * 1e6) / ikBench.targets;
const wasmClothMs = (particles) => {
  const cloth = new core.wasm.ClothBench(Math.round(Math.sqrt(particles)));
  try {
    return wasmMs((n) => cloth.run(n));
  } finally {
    cloth.free();
  }
};
for (const [crate, example] of [
  ["gelenk-ik", "ik_timing"],
  ["gelenk-cloth", "cloth_timing"],
]) {
  step(`timing ${example} (cargo run --profile ${profile} -p ${crate} --example ${example})`);
  const result = spawnSync("cargo", ["run", "-q", "--profile", profile, "-p", crate, "--example", example], {
    cwd: coreRs,
    encoding: "utf8",
    stdio: ["ignore", "pipe", "inherit"],
  });
  if (result.status !== 0) throw new Error(`${example} exited with ${result.status}`);
  for (const line of result.stdout.trim().split("\n")) {
    const r = JSON.parse(line);
    if (r.solver === "twoBone") {
      rows.push(["IK two-bone solve, native", `${r.nsPerSolve.toFixed(0)} ns`, "median"]);
      const ns = wasmNsPerSolve((n) => ikBench.twoBone(n));
      rows.push(["IK two-bone solve, wasm in Node", `${ns.toFixed(0)} ns`, "median"]);
    } else if (r.solver === "ccd" || r.solver === "fabrik") {
      const name = r.solver === "ccd" ? "CCD" : "FABRIK";
      const what = `IK ${name} solve (${r.bones} bones, ${r.iterations} iterations${r.limits ? ", limits" : ""})`;
      rows.push([`${what}, native`, `${(r.nsPerSolve / 1000).toFixed(2)} µs`, "median"]);
      const solve = r.solver === "ccd" ? ikBench.ccd.bind(ikBench) : ikBench.fabrik.bind(ikBench);
      const ns = wasmNsPerSolve((n) => solve(r.limits, n));
      rows.push([`${what}, wasm in Node`, `${(ns / 1000).toFixed(2)} µs`, "median"]);
    } else if (r.particles) {
      const what = `cloth step (${r.particles} particles, ${r.links} links, ${r.iterations} iterations)`;
      rows.push([`${what}, native`, `${r.msPerStep.toFixed(3)} ms`, `median; best ${r.minMsPerStep.toFixed(3)} ms`]);
      rows.push([`${what}, wasm in Node`, `${wasmClothMs(r.particles).toFixed(3)} ms`, "median"]);
    }
  }
}

ikBench.free();

// Draw lists (core-rs/export/examples/draw_list_timing.rs): the demo character, one
// instance, and 100 from the runtime export (one atlas page) in one list.
step(`timing draw lists (cargo run --profile ${profile} -p gelenk-export --example draw_list_timing)`);
{
  const result = spawnSync(
    "cargo",
    ["run", "-q", "--profile", profile, "-p", "gelenk-export", "--example", "draw_list_timing"],
    { cwd: coreRs, encoding: "utf8", stdio: ["ignore", "pipe", "inherit"] },
  );
  if (result.status !== 0) throw new Error(`draw_list_timing exited with ${result.status}`);
  const r = JSON.parse(result.stdout.trim());
  rows.push(["draw list build, demo, 1 instance, native", `${r.buildUsOne.toFixed(2)} µs`, "median"]);
  rows.push([
    "draw list build, demo, 100 instances in one list, native",
    `${r.buildUsPerInstance100.toFixed(2)} µs per instance`,
    "median; runtime export (one atlas page)",
  ]);
  if (r.submitUsPerInstance100 !== null) {
    rows.push([
      "draw list build + upload + submit, demo, 1 instance, native",
      `${r.submitUsOne.toFixed(2)} µs`,
      "median CPU time; software Vulkan here, GPU wait not counted",
    ]);
    rows.push([
      "draw list build + upload + submit, 100 instances, native",
      `${r.submitUsPerInstance100.toFixed(2)} µs per instance`,
      "median CPU time; software Vulkan here, GPU wait not counted",
    ]);
  }
  rows.push([
    "draw calls per frame, 100 demo instances",
    `${r.drawCalls100}`,
    `one atlas page; ${r.drawCalls100Editable} with one image per slot`,
  ]);
}

// The embeddable player (issue 9): JS + wasm download of each build, and in headless
// Chromium the time from `Player.create` to the first frame and the CPU time per frame
// of 1, 10 and 100 players on one page (scripts/bench-player.mjs).
step("timing the player in headless Chromium (scripts/bench-player.mjs)");
{
  const { playerRows } = await import("./bench-player.mjs");
  rows.push(...(await playerRows(root)));
}

const widths = [0, 1, 2].map((c) =>
  Math.max(...rows.map((r) => r[c].length), ["benchmark", "value", "note"][c].length),
);
const line = (cells) => `| ${cells.map((cell, c) => cell.padEnd(widths[c])).join(" | ")} |`;
console.log();
console.log(line(["benchmark", "value", "note"]));
console.log(`|${widths.map((w) => "-".repeat(w + 2)).join("|")}|`);
for (const row of rows) console.log(line(row));

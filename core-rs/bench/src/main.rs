//! `gelenk-bench`: times the production-rig scenario natively and prints one JSON object:
//! µs per instance-frame (median of several runs) for 1, 10, 100 and 1000 instances, and
//! a breakdown of one frame at 100 instances, linear blend skinning throughput, and mesh
//! generation on generated images. `gelenk-bench --write-rig PATH` writes the packed rig
//! instead, `--write-skinning PATH` the skinning workload and `--write-mesh-scene SIZE PATH`
//! a test image's alpha, so `scripts/bench.mjs` can time the identical data in wasm.

use gelenk_bench::meshes;
use gelenk_bench::skinning::{self, Workload};
use gelenk_bench::{
    production_document, production_rig_file, Layers, Scenario, DT, MIX, STAGGER_FRAMES, SWITCH_FRAMES,
};
use serde_json::{json, Value};
use std::process::ExitCode;
use std::time::{Duration, Instant};

const RUNS: usize = 7;
/// Mesh generation: image sizes and runs per size.
const MESH_SIZES: [(usize, usize); 2] = [(1024, 15), (4096, 5)];
const INSTANCES: [usize; 4] = [1, 10, 100, 1000];
/// Each timed run lasts about this long.
const TARGET: Duration = Duration::from_millis(100);

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(|a, b| a.total_cmp(b));
    values[values.len() / 2]
}

/// How many frames of `scenario` take about [`TARGET`] (after warming it up).
fn calibrate(scenario: &mut Scenario<'_>) -> usize {
    scenario.run(10);
    let mut frames = 1;
    loop {
        let start = Instant::now();
        scenario.run(frames);
        let elapsed = start.elapsed();
        if elapsed >= TARGET / 8 || frames >= 1 << 20 {
            let scaled = TARGET.as_secs_f64() / elapsed.as_secs_f64().max(1e-9) * frames as f64;
            return (scaled.round() as usize).max(1);
        }
        frames *= 2;
    }
}

fn measure(doc: &gelenk_model::Document, instances: usize) -> Result<Value, String> {
    let mut scenario = Scenario::new(doc, instances)?;
    let frames = calibrate(&mut scenario);
    let mut runs: Vec<f64> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            scenario.run(frames);
            start.elapsed().as_secs_f64() * 1e6 / (instances * frames) as f64
        })
        .collect();
    let (min, max) = runs.iter().fold((f64::MAX, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    std::hint::black_box(scenario.checksum());
    Ok(json!({
        "instances": instances,
        "frames": frames,
        "usPerInstanceFrame": median(&mut runs),
        "minUs": min,
        "maxUs": max,
    }))
}

/// µs per instance-frame of each phase of a frame, timed separately, best of the runs
/// (load on a shared machine only ever adds time, so the minimum is the steadiest figure).
fn breakdown(doc: &gelenk_model::Document, instances: usize, layers: Layers) -> Result<Value, String> {
    let mut scenario = Scenario::with_layers(doc, instances, layers)?;
    let frames = (calibrate(&mut scenario) / 2).max(1);
    let per = |d: Duration| d.as_secs_f64() * 1e6 / (instances * frames) as f64;
    let mut best = [f64::MAX; 4];
    for _ in 0..RUNS {
        let (mut a, mut m, mut u) = (Duration::ZERO, Duration::ZERO, Duration::ZERO);
        for _ in 0..frames {
            let t0 = Instant::now();
            scenario.advance_only();
            let t1 = Instant::now();
            scenario.apply_only();
            let t2 = Instant::now();
            scenario.update_only();
            let t3 = Instant::now();
            (a, m, u) = (a + (t1 - t0), m + (t2 - t1), u + (t3 - t2));
        }
        let run = [per(a), per(m), per(u), (per(u) - per(m)).max(0.0)];
        for (b, r) in best.iter_mut().zip(run) {
            *b = b.min(r);
        }
    }
    let [advance, apply, update, fk] = best;
    Ok(json!({
        "instances": instances,
        "statistic": "best of runs",
        "crossfade": layers.crossfade,
        "waveLayer": layers.wave,
        "advanceUs": advance,
        "updateUs": update,
        "mixerApplyUs": apply,
        "forwardKinematicsUs": fk,
        "frameUs": advance + update,
    }))
}

fn bench() -> Result<Value, String> {
    let doc = production_document();
    let results = INSTANCES.iter().map(|&n| measure(&doc, n)).collect::<Result<Vec<_>, _>>()?;
    let variants = [
        Layers { crossfade: true, wave: true },
        Layers { crossfade: false, wave: true },
        Layers { crossfade: true, wave: false },
        Layers { crossfade: false, wave: false },
    ];
    let breakdowns = variants.iter().map(|&l| breakdown(&doc, 100, l)).collect::<Result<Vec<_>, _>>()?;
    let workload = Workload::new(skinning::BONES, skinning::VERTICES);
    let skinning_rate = skinning::influences_per_second(&workload, RUNS, TARGET);
    let meshes = MESH_SIZES
        .iter()
        .map(|&(size, runs)| {
            let (ms, mesh) = meshes::time_generation(size, runs).map_err(|e| e.to_string())?;
            Ok(json!({
                "size": size,
                "medianMs": ms,
                "decodeMs": meshes::time_decode(size, runs)?,
                "vertices": mesh.vertices.len(),
                "triangles": mesh.triangles.len(),
                "contours": mesh.contours.len(),
            }))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let channels: usize = doc.animations.iter().map(|a| a.bones.channels.len() + a.slots.len()).sum();
    Ok(json!({
        "profile": if cfg!(debug_assertions) { "debug" } else { "optimized" },
        "rig": {
            "bones": doc.bones.len(),
            "slots": doc.slots.len(),
            "animations": doc.animations.len(),
            "channels": channels,
        },
        "scenario": {
            "dt": DT,
            "switchFrames": SWITCH_FRAMES,
            "mix": MIX,
            "staggerFrames": STAGGER_FRAMES,
            "layer0": ["walk", "run"],
            "layer1": "wave",
            "mask": gelenk_bench::WAVE_ARM,
        },
        "runs": RUNS,
        "results": results,
        "breakdown": breakdowns,
        "skinning": {
            "bones": workload.world.len(),
            "influences": workload.influences(),
            "vertices": workload.vertices(),
            "influencesPerSecond": skinning_rate,
        },
        "meshGeneration": meshes,
    }))
}

fn write(path: &str, bytes: &[u8]) -> ExitCode {
    match std::fs::write(path, bytes) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gelenk-bench: cannot write {path}: {e}");
            ExitCode::FAILURE
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [] => match bench() {
            Ok(report) => {
                println!("{report}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("gelenk-bench: {e}");
                ExitCode::FAILURE
            }
        },
        [flag, path] if flag == "--write-rig" => write(path, &production_rig_file()),
        [flag, path] if flag == "--write-skinning" => {
            write(path, &Workload::new(skinning::BONES, skinning::VERTICES).to_bytes())
        }
        [flag, size, path] if flag == "--write-mesh-scene" => match size.parse() {
            Ok(size) => write(path, &meshes::scene(size)),
            Err(_) => {
                eprintln!("gelenk-bench: --write-mesh-scene expects a size in pixels, got '{size}'");
                ExitCode::from(2)
            }
        },
        _ => {
            eprintln!("usage: gelenk-bench [--write-rig PATH | --write-skinning PATH | --write-mesh-scene SIZE PATH]");
            ExitCode::from(2)
        }
    }
}

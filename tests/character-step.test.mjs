// @ts-check
// `Character.step(seconds)` is a frame in one call: the same pose and events as
// `advance(seconds)` then `update()`, through switches during crossfades and loop ends.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import { loadCoreNode, worldTransforms } from "@gelenk/core/node";

const demoFile = new URL("../public/demo/hero.gelenk", import.meta.url);

test("step gives what advance and update give, and returns the event count", () => {
  const core = loadCoreNode();
  const project = core.wasm.Project.load(readFileSync(demoFile));
  const [stepped, advanced] = [new core.wasm.Character(project), new core.wasm.Character(project)];
  let events = 0;
  for (let frame = 0; frame < 240; frame++) {
    if (frame % 20 === 0) {
      // Every 20 frames, before the 0.5 s crossfades end: three animations at once.
      const name = ["walk", "run", "wave"][(frame / 20) % 3];
      for (const c of [stepped, advanced]) c.setLayer(0, name, true, 0.5, 1);
    }
    const count = stepped.step(1 / 60);
    advanced.advance(1 / 60);
    advanced.update();
    assert.equal(count, advanced.eventCount(), `frame ${frame}`);
    assert.deepEqual(stepped.takeEvents(), advanced.takeEvents(), `frame ${frame}`);
    assert.deepEqual(worldTransforms(core, stepped), worldTransforms(core, advanced), `frame ${frame}`);
    events += count;
  }
  assert.ok(events > 0, "walk and run key footstep events: some frames cross them");
  stepped.free();
  advanced.free();
  project.free();
});

// Entry of the single-file build (dist/gelenk-player.iife.js, made by
// scripts/build-player.mjs): a plain `<script src>` gets `window.Gelenk = { Player,
// GelenkPlayerElement }` and the `<gelenk-player>` element, with the WebGPU wasm inlined.
export { GelenkPlayerElement, Player } from "./index.js";

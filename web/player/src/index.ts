export { parseBackground } from "./background.js";
export { GelenkPlayerElement, type GelenkPlayerElementEvents } from "./element.js";
// The Player and its types, as the worker entry offers them; this entry adds the element.
export * from "./worker.js";

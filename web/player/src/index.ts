export { parseBackground } from "./background.js";
export { GelenkPlayerElement } from "./element.js";
export { Player, type PlayerEvents, type PlayerOptions, type ScreenRect } from "./player.js";

import type { Player } from "@gelenk/player";

declare global {
  interface Window {
    /** The running editor, for debugging from the console and for end-to-end tests. */
    gelenk?: { player: Player };
  }
}

import type { Player } from "@gelenk/player";

/** What tests read of the overlays (`OverlayView` in overlays.ts; kept structural here so
 * the e2e project need not compile the editor's modules). */
interface OverlayState {
  readonly boneNames: readonly string[];
  readonly selection: readonly number[];
  readonly hover: number | undefined;
  isShown(layer: "bones" | "meshes" | "weights" | "ik" | "cloth"): boolean;
}

declare global {
  interface Window {
    /** The running editor, for debugging from the console and for end-to-end tests. */
    gelenk?: { player: Player; view: OverlayState };
  }
}

import type { Player } from "@gelenk/player";

/** What tests read of the overlays (`OverlayView` in overlays.ts; kept structural here so
 * the e2e project need not compile the editor's modules). */
interface OverlayState {
  readonly boneNames: readonly string[];
  readonly selection: readonly number[];
  readonly hover: number | undefined;
  isShown(layer: "bones" | "meshes" | "weights" | "ik" | "cloth"): boolean;
}

/** What tests read of the edited document (`EditSession` in session.ts). */
interface EditState {
  readonly setupMode: boolean;
  readonly editor: {
    readonly version: number;
    toJson(): string;
    toGelenk(): Uint8Array;
    history(): { labels: string[]; position: number; open?: string };
    bones(): { id: number; index: number; name: string; rotation: number; length: number; parent?: number }[];
    images(): { id: number; name: string }[];
    slots(): { id: number; name: string; bone?: number; attachment?: string }[];
  };
}

/** What tests read of the viewport's camera (`Camera` in camera.ts). */
interface CameraState {
  readonly zoom: number;
  readonly center: [number, number];
  readonly isFitted: boolean;
}

declare global {
  interface Window {
    /** The running editor, for debugging from the console and for end-to-end tests. */
    gelenk?: {
      player: Player;
      view: OverlayState;
      session: EditState;
      autosave: { readonly savedVersion: number };
      camera: CameraState;
      /** The curve editor's keys and handles on the page. */
      curves?: { points(): { keys: [number, number][]; handles: [number, number][] } };
    };
  }
}

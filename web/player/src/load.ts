// Loading files: one Project per file shared by the players of a page (per wasm build).
import { type Core, decodeImages, type Project } from "@gelenk/core";
import { toError } from "./events.js";

/** A loaded project shared by the players of one file, freed with its last player. */
interface SharedProject {
  readonly project: Promise<Project>;
  users: number;
}

/** Per loaded wasm build: the projects in use, by URL or by the `data` array itself. */
const projects = new Map<Core, Map<string | Uint8Array, SharedProject>>();

/**
 * The project of `src` or `data`, loaded once while players use it. The promise rejects
 * with a message naming the file: an HTTP error, a network error or a file the core refuses.
 */
export function acquireProject(
  core: Core,
  source: { src?: string; data?: Uint8Array },
): { project: Promise<Project>; release: () => void } {
  let byKey = projects.get(core);
  if (!byKey) {
    byKey = new Map();
    projects.set(core, byKey);
  }
  const { src, data } = source;
  // A worker has no document: its URLs are relative to the worker script.
  const key = data ?? new URL(src ?? "", globalThis.document?.baseURI ?? location.href).href;
  let shared = byKey.get(key);
  if (!shared) {
    const load = async () => {
      const bytes = data ?? (await fetchBytes(src));
      let project: Project;
      try {
        project = core.wasm.Project.load(bytes);
      } catch (error) {
        throw new Error(`${src ?? "the data"} is not a playable .gelenk file: ${toError(error).message}`);
      }
      // The browser decodes the images, once for every player of the file.
      try {
        await decodeImages(project);
      } catch (error) {
        project.free();
        throw new Error(`${src ?? "the data"} is not a playable .gelenk file: ${toError(error).message}`);
      }
      return project;
    };
    const entry: SharedProject = { project: load(), users: 0 };
    // A failed load is forgotten at once, so that the next player tries again.
    entry.project.catch(() => {
      if (byKey.get(key) === entry) byKey.delete(key);
    });
    byKey.set(key, entry);
    shared = entry;
  }
  const entry = shared;
  entry.users++;
  let released = false;
  const release = () => {
    if (released) return;
    released = true;
    entry.users--;
    if (entry.users > 0) return;
    if (byKey.get(key) === entry) byKey.delete(key);
    entry.project.then(
      (project) => project.free(),
      () => {},
    );
  };
  return { project: entry.project, release };
}

async function fetchBytes(src: string | undefined): Promise<Uint8Array> {
  if (!src) throw new Error("the player needs `src` (a URL) or `data` (the file's bytes)");
  let response: Response;
  try {
    response = await fetch(src);
  } catch (error) {
    throw new Error(`could not load ${src}: ${toError(error).message}`);
  }
  if (!response.ok) throw new Error(`could not load ${src}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/** Gives the canvas a drawing buffer of its CSS size in device pixels (crisp on HiDPI). */
export function sizeToElement(canvas: HTMLCanvasElement): void {
  const dpr = window.devicePixelRatio || 1;
  const width = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const height = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== width) canvas.width = width;
  if (canvas.height !== height) canvas.height = height;
}

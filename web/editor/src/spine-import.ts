// Spine import (gelenk-spine, through the wasm `importSpine`): a Spine 4.2 JSON skeleton
// dropped on the viewport or the Assets panel, or chosen with Import…, together with its
// `.atlas` and page PNGs (or, without an atlas, one PNG per attachment image, named like the
// image: `arm.png` for `arm` or `images/arm`) becomes the open project.
//
// - A `.json` is taken when it parses and has `skeleton.spine`; other files dropped with it
//   are the atlas and images, not assets.
// - The import runs first; an error (another Spine version, bad JSON, a missing image or
//   page) goes to the status bar and changes nothing. Only then does replacing a project with
//   unsaved changes ask, as opening a .gelenk does. The result opens as a new, unsaved
//   project named after the JSON file.
// - The import report opens in a dialog: each feature not imported exactly, with its count
//   and where it first occurs, or "Everything was imported".
import type { EditorApi } from "@gelenk/core";
import type { StatusBar } from "./assets.js";
import { el } from "./dom.js";
import type { ProjectFiles } from "./project-file.js";
import "./spine-import.css";

type ImportSpine = EditorApi["importSpine"];
type ReportItem = ReturnType<ImportSpine>["report"][number];

export interface SpineImport {
  /**
   * Imports the Spine skeleton among `files`, if there is one, with the rest as its atlas and
   * images; resolves with whether there was one (the files were taken).
   */
  take(files: readonly File[]): Promise<boolean>;
}

const lower = (file: File) => file.name.toLowerCase();
const stem = (name: string) => name.replace(/\.[^.]*$/, "");

/** The JSON text when `file` is a Spine skeleton (has `skeleton.spine`), else undefined. */
async function spineJson(file: File): Promise<string | undefined> {
  if (!lower(file).endsWith(".json")) return undefined;
  const text = await file.text();
  try {
    const root: unknown = JSON.parse(text);
    if (typeof root !== "object" || root === null) return undefined;
    const skeleton: unknown = (root as Record<string, unknown>).skeleton;
    if (typeof skeleton !== "object" || skeleton === null) return undefined;
    return "spine" in skeleton ? text : undefined;
  } catch {
    return undefined;
  }
}

/** The atlas to use: the one named like the skeleton when several were dropped. */
function pickAtlas(files: readonly File[], skeleton: File): File | undefined {
  const atlases = files.filter((f) => /\.atlas(\.txt)?$/.test(lower(f)));
  const name = stem(lower(skeleton));
  return atlases.find((f) => lower(f).replace(/\.atlas(\.txt)?$/, "") === name) ?? atlases[0];
}

/** The report dialog: one row per feature (names set as text), or that nothing was lost. */
function showReport(title: string, items: readonly ReportItem[]): Promise<void> {
  const heading = el("h2", { class: "dialog-title" }, title);
  const body =
    items.length === 0
      ? el("p", { class: "dialog-message" }, "Everything was imported.")
      : el(
          "div",
          {},
          el(
            "p",
            { class: "dialog-message" },
            "Not imported, or approximated (the rest of the skeleton was imported):",
          ),
          el(
            "ul",
            { class: "spine-report", id: "spine-report" },
            ...items.map((item) =>
              el(
                "li",
                { title: `First at ${item.first}` },
                el("span", { class: "spine-report-count" }, `${item.count} ×`),
                el("span", { class: "spine-report-feature" }, item.feature),
                el("span", { class: "spine-report-first" }, item.first),
              ),
            ),
          ),
        );
  const ok = el("button", { type: "button", class: "primary" }, "OK");
  const dialog = el(
    "dialog",
    { class: "dialog spine-report-dialog", id: "spine-import-report", "aria-label": title },
    heading,
    body,
    el("div", { class: "button-row" }, ok),
  );
  document.body.append(dialog);
  return new Promise((resolve) => {
    const finish = () => {
      if (!dialog.isConnected) return;
      dialog.close();
      dialog.remove();
      resolve();
    };
    ok.addEventListener("click", finish);
    dialog.addEventListener("close", finish);
    dialog.showModal();
    ok.focus();
  });
}

export function createSpineImport(importSpine: () => ImportSpine, files: ProjectFiles, status: StatusBar): SpineImport {
  const take = async (all: readonly File[]): Promise<boolean> => {
    let skeleton: File | undefined;
    let json: string | undefined;
    for (const file of all) {
      json = await spineJson(file);
      if (json !== undefined) {
        skeleton = file;
        break;
      }
    }
    if (!skeleton || json === undefined) return false;
    const atlas = pickAtlas(all, skeleton);
    const images = all.filter((f) => lower(f).endsWith(".png"));
    const name = stem(skeleton.name) || "spine";
    status.info(`Importing ${skeleton.name}…`);
    let result: ReturnType<ImportSpine>;
    try {
      const bytes = await Promise.all(
        images.map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })),
      );
      result = importSpine()(name, json, atlas ? await atlas.text() : undefined, bytes);
    } catch (error) {
      status.error(`Could not import “${skeleton.name}”: ${error instanceof Error ? error.message : String(error)}`);
      return true;
    }
    if (!(await files.openBytes(result.bytes, skeleton.name))) {
      status.info(`Import of ${skeleton.name} cancelled`);
      return true;
    }
    const lost = result.report.length;
    status.info(
      `Imported ${skeleton.name}${atlas ? ` with ${atlas.name}` : ""}` +
        (lost === 0 ? "" : ` (${lost} ${lost === 1 ? "feature" : "features"} not imported exactly)`),
    );
    await showReport(`Imported ${skeleton.name}`, result.report);
    return true;
  };
  return { take };
}

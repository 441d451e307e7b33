// The offer to restore unsaved work, shown over the viewport when the editor opens and
// the autosave holds work that was never saved to a file. Until the user answers, autosave
// stays off, so the old work cannot be overwritten by new edits.
import type { Autosave, SavedWork } from "./autosave.js";
import { el } from "./dom.js";

export async function offerRestore(
  host: HTMLElement,
  autosave: Autosave,
  restore: (work: SavedWork) => void,
): Promise<void> {
  let work: SavedWork | undefined;
  try {
    work = await autosave.pending();
  } catch {
    work = undefined;
  }
  if (!work) {
    autosave.arm();
    return;
  }
  const found = work;
  const when = new Date(found.savedAt).toLocaleString();
  const message = el("p", { class: "restore-message" });
  message.textContent = `Unsaved changes to “${found.name || "untitled"}” from ${when} were found.`;
  const restoreButton = el("button", { type: "button", class: "primary", id: "restore-yes" }, "Restore");
  const discardButton = el("button", { type: "button", id: "restore-no" }, "Discard");
  const banner = el(
    "div",
    { class: "restore", role: "alertdialog", "aria-label": "Restore unsaved work", id: "restore" },
    el("strong", {}, "Restore your work?"),
    message,
    el("div", { class: "button-row" }, discardButton, restoreButton),
  );
  host.append(banner);
  restoreButton.focus();
  const close = () => {
    banner.remove();
    autosave.arm();
  };
  restoreButton.addEventListener("click", () => {
    try {
      restore(found);
    } finally {
      close();
    }
  });
  discardButton.addEventListener("click", () => {
    void autosave.discard();
    close();
  });
}

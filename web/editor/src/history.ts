// Undo and redo: Ctrl/Cmd+Z and Shift+Ctrl/Cmd+Z (or Ctrl+Y), the toolbar's buttons, and
// the history list (click a step to go back or forward to it).
import { el } from "./dom.js";
import type { EditSession } from "./session.js";

const mac = /Mac|iPhone|iPad/.test(navigator.platform);
export const UNDO_KEYS = mac ? "⌘Z" : "Ctrl+Z";
export const REDO_KEYS = mac ? "⇧⌘Z" : "Ctrl+Shift+Z";

/** Typing in a text field keeps the field's own undo. */
function typing(target: EventTarget | null): boolean {
  return (
    target instanceof HTMLInputElement || target instanceof HTMLTextAreaElement || target instanceof HTMLSelectElement
  );
}

export function attachUndoKeys(session: EditSession): void {
  window.addEventListener("keydown", (event) => {
    if (!(event.ctrlKey || event.metaKey) || event.altKey || typing(event.target)) return;
    const key = event.key.toLowerCase();
    if (key === "z" && !event.shiftKey) {
      event.preventDefault();
      if (session.editor.canUndo()) session.run((e) => e.undo());
    } else if ((key === "z" && event.shiftKey) || key === "y") {
      event.preventDefault();
      if (session.editor.canRedo()) session.run((e) => e.redo());
    }
  });
}

/** The toolbar's Undo and Redo buttons, enabled when there is something to undo or redo. */
export function undoButtons(session: EditSession): HTMLElement[] {
  const undo = el("button", { type: "button", id: "undo", title: `Undo (${UNDO_KEYS})` }, "Undo");
  const redo = el("button", { type: "button", id: "redo", title: `Redo (${REDO_KEYS})` }, "Redo");
  undo.addEventListener("click", () => session.run((e) => e.undo()));
  redo.addEventListener("click", () => session.run((e) => e.redo()));
  const update = () => {
    undo.disabled = !session.editor.canUndo();
    redo.disabled = !session.editor.canRedo();
  };
  session.onChange(update);
  update();
  return [undo, redo];
}

/** Fills `root` with the history list: every step, the undone ones dimmed. */
export function createHistoryPanel(root: HTMLElement, session: EditSession): void {
  const list = el("ol", { class: "history", id: "history-list", "aria-label": "History" });
  root.append(list);
  const goTo = (position: number) => {
    let guard = 1000;
    while (guard-- > 0) {
      const now = session.editor.history().position;
      if (now > position && session.editor.canUndo()) session.run((e) => e.undo());
      else if (now < position && session.editor.canRedo()) session.run((e) => e.redo());
      else break;
    }
  };
  const update = () => {
    const { labels, position, open } = session.editor.history();
    const opened = el("li", { class: "history-step" }, el("button", { type: "button" }, "Opened"));
    opened.classList.toggle("current", position === 0);
    opened.querySelector("button")?.addEventListener("click", () => goTo(0));
    const steps = labels.map((label, i) => {
      const button = el("button", { type: "button" });
      button.textContent = label;
      button.addEventListener("click", () => goTo(i + 1));
      const item = el("li", { class: "history-step" }, button);
      item.classList.toggle("undone", i >= position);
      item.classList.toggle("current", i === position - 1);
      return item;
    });
    if (open) {
      const live = el("li", { class: "history-step live" });
      live.textContent = `${open}…`;
      steps.push(live);
    }
    list.replaceChildren(opened, ...steps);
    list.lastElementChild?.scrollIntoView({ block: "nearest" });
  };
  session.onChange(update);
  update();
}

// Keyboard helpers shared by the shortcuts.

/** Typing in a text field keeps its own keys (Space, letters, Delete, undo). */
export function typing(target: EventTarget | null): boolean {
  return (
    target instanceof HTMLInputElement ||
    target instanceof HTMLTextAreaElement ||
    target instanceof HTMLSelectElement ||
    (target instanceof HTMLElement && target.isContentEditable)
  );
}

/** A plain key press (no Ctrl, Cmd or Alt) outside text fields: a tool shortcut. */
export function shortcut(event: KeyboardEvent): boolean {
  return !typing(event.target) && !event.ctrlKey && !event.metaKey && !event.altKey;
}

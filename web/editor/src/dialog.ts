// A modal question (a `<dialog>`): a title, a message and buttons; resolves with the
// chosen button's value, or undefined when dismissed (Escape). Text is set as text.
import { el } from "./dom.js";

export interface Choice<T extends string> {
  value: T;
  label: string;
  primary?: boolean;
}

export function ask<T extends string>(title: string, message: string, choices: Choice<T>[]): Promise<T | undefined> {
  const heading = el("h2", { class: "dialog-title" });
  heading.textContent = title;
  const text = el("p", { class: "dialog-message" });
  text.textContent = message;
  const buttons = choices.map((c) => {
    const button = el("button", { type: "button", value: c.value, class: c.primary ? "primary" : "" });
    button.textContent = c.label;
    return button;
  });
  const dialog = el(
    "dialog",
    { class: "dialog", id: "ask", "aria-label": title },
    heading,
    text,
    el("div", { class: "button-row" }, ...buttons),
  );
  document.body.append(dialog);
  return new Promise((resolve) => {
    // Removed at once (the close event comes a task later), so no stale copy lingers.
    const finish = (answer: T | undefined) => {
      if (!dialog.isConnected) return;
      dialog.close();
      dialog.remove();
      resolve(answer);
    };
    buttons.forEach((button, i) => {
      button.addEventListener("click", () => finish(choices[i]?.value));
    });
    dialog.addEventListener("close", () => finish(undefined));
    dialog.showModal();
    (buttons.find((_, i) => choices[i]?.primary) ?? buttons[0])?.focus();
  });
}

// Small helpers for building DOM trees in code.

export type Child = Node | string;

/** Creates `<tag>` with the given attributes (false: left out, true: present) and children. */
export function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attributes: Record<string, string | boolean> = {},
  ...children: Child[]
): HTMLElementTagNameMap[K] {
  const element = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (value === false) continue;
    element.setAttribute(name, value === true ? "" : value);
  }
  element.append(...children);
  return element;
}

/**
 * Makes `input` rename what `selected` gives: Enter or blur commits the new name (through
 * `rename`, only when it differs) and calls `update`; Escape puts the name back and blurs.
 */
export function renameField<T extends { name: string }>(
  input: HTMLInputElement,
  selected: () => T | undefined,
  rename: (item: T, name: string) => void,
  update: () => void,
): void {
  const commit = () => {
    const item = selected();
    const name = input.value;
    if (item && name !== item.name) rename(item, name);
    update();
  };
  input.addEventListener("keydown", (event) => {
    if (event.key === "Enter") commit();
    if (event.key === "Escape") {
      input.value = selected()?.name ?? "";
      input.blur();
    }
  });
  input.addEventListener("blur", commit);
}

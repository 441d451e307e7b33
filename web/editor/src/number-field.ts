// A numeric field with a scrubbable label: drag the label left or right to change the
// value (Shift ×10, Alt ×0.1), one undo step per drag; or type a value and press Enter
// (or leave the field). Escape during a drag puts the value back.
import { el } from "./dom.js";

export interface NumberFieldOptions {
  id: string;
  label: string;
  /** Change per CSS pixel dragged. */
  step: number;
  /** Decimals shown. */
  digits: number;
  title?: string;
  /** A drag starts: open a transaction. */
  begin(): void;
  /** A value while dragging, or a typed one. */
  apply(value: number): void;
  /** The drag ends: `cancelled` when Escape put the value back. */
  end(cancelled: boolean): void;
  /** A typed value: one undo step of its own. */
  commit(value: number): void;
}

export interface NumberField {
  readonly element: HTMLElement;
  /** Shows `value` (not while the user is typing in the field). */
  show(value: number | undefined): void;
}

export function numberField(options: NumberFieldOptions): NumberField {
  const input = el("input", {
    type: "text",
    inputmode: "decimal",
    id: options.id,
    autocomplete: "off",
    spellcheck: "false",
  });
  const label = el(
    "label",
    {
      for: options.id,
      class: "scrub",
      title: options.title ?? `Drag to change ${options.label} (Shift ×10, Alt ×0.1)`,
    },
    options.label,
  );
  let shown: number | undefined;
  const format = (v: number) => (Number.isInteger(v) ? String(v) : v.toFixed(options.digits).replace(/\.?0+$/, ""));
  const show = (value: number | undefined) => {
    shown = value;
    input.disabled = value === undefined;
    if (document.activeElement !== input) input.value = value === undefined ? "" : format(value);
  };

  let drag: { pointer: number; x: number; start: number; moved: boolean } | undefined;
  label.addEventListener("pointerdown", (event) => {
    if (event.button !== 0 || shown === undefined) return;
    event.preventDefault();
    label.setPointerCapture(event.pointerId);
    drag = { pointer: event.pointerId, x: event.clientX, start: shown, moved: false };
  });
  label.addEventListener("pointermove", (event) => {
    if (!drag || event.pointerId !== drag.pointer) return;
    const factor = event.shiftKey ? 10 : event.altKey ? 0.1 : 1;
    const dx = event.clientX - drag.x;
    if (!drag.moved) {
      if (Math.abs(dx) < 2) return;
      drag.moved = true;
      options.begin();
    }
    const value = drag.start + dx * options.step * factor;
    options.apply(Number(value.toFixed(options.digits)));
  });
  let dragged = false;
  const finish = (cancelled: boolean) => {
    const was = drag;
    if (!was) return;
    drag = undefined;
    dragged = was.moved;
    if (was.moved) options.end(cancelled);
  };
  // After a drag the label's click must not move focus into the field (Ctrl+Z would
  // then undo the field's text instead of the document).
  label.addEventListener("click", (event) => {
    if (dragged) event.preventDefault();
    dragged = false;
  });
  label.addEventListener("pointerup", () => finish(false));
  label.addEventListener("pointercancel", () => finish(true));
  label.addEventListener("lostpointercapture", () => finish(false));
  window.addEventListener("keydown", (event) => {
    if (drag && event.key === "Escape") finish(true);
  });

  const typed = () => {
    const value = Number(input.value.trim().replace(",", "."));
    if (input.value.trim() === "" || !Number.isFinite(value)) {
      show(shown);
      return;
    }
    if (value !== shown) options.commit(value);
  };
  input.addEventListener("keydown", (event) => {
    if (event.key === "Enter") {
      typed();
      input.select();
    } else if (event.key === "Escape") {
      input.value = shown === undefined ? "" : format(shown);
      input.blur();
    }
  });
  input.addEventListener("blur", () => {
    typed();
    show(shown);
  });
  return { element: el("div", { class: "number-field" }, label, input), show };
}

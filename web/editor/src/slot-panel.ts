// The inspector's Slot section for the slot selected in the hierarchy (above its Mesh
// section): name, the attachment it shows in the setup pose (or none), tint colour and
// alpha, the optional dark colour (two-colour tint), blend mode and blur, and its place in
// the draw order ("Bring forward" / "Send backward", and the whole draw order listed front
// first). Every change is one undo step: a colour picker drag or a scrub too. Above it,
// always shown, the skin the viewport shows (view state, as the player's `setSkin`), with
// "New skin" (named in the field beside it) and "Delete skin"; in the section, which of the
// slot's attachments the shown skin holds (a checkbox each: a copy from the skin that has
// it, or out of the skin). Each of these is one undo step too.
import type { EditorSlot } from "@gelenk/core";
import { el, renameField } from "./dom.js";
import { numberField } from "./number-field.js";
import type { EditSession } from "./session.js";

type Blend = EditorSlot["blend"];

const BLENDS: readonly { value: Blend; label: string }[] = [
  { value: "normal", label: "Normal" },
  { value: "additive", label: "Additive" },
  { value: "multiply", label: "Multiply" },
  { value: "screen", label: "Screen" },
];

/** "rrggbbaa" (or "rrggbb") → "#rrggbb" for an `<input type=color>`. */
const rgbOf = (hex: string) => `#${hex.slice(0, 6).toLowerCase()}`;
/** The alpha of "rrggbbaa", 0–1. */
const alphaOf = (hex: string) => (hex.length >= 8 ? Number.parseInt(hex.slice(6, 8), 16) / 255 : 1);
const alphaHex = (alpha: number) =>
  Math.round(Math.min(1, Math.max(0, alpha)) * 255)
    .toString(16)
    .padStart(2, "0");

/**
 * An `<input type=color>` as one gesture: the picker's live `input` events run in one
 * transaction, closed by its `change` (a drag in the picker is one undo step).
 */
function colorGesture(
  input: HTMLInputElement,
  session: EditSession,
  label: () => string | undefined,
  apply: (rgb: string) => void,
): void {
  let open = false;
  input.addEventListener("input", () => {
    const text = label();
    if (text === undefined) return;
    if (!open) {
      open = true;
      session.begin(text);
    }
    apply(input.value.slice(1));
  });
  input.addEventListener("change", () => {
    if (!open) {
      const text = label();
      if (text === undefined) return;
      session.begin(text);
      apply(input.value.slice(1));
    }
    open = false;
    session.commit();
  });
}

export function createSlotPanel(root: HTMLElement, session: EditSession): void {
  const slots = () => session.editor.slots();
  const selected = (): EditorSlot | undefined => {
    const id = session.selectedSlot;
    return id === undefined ? undefined : slots().find((s) => s.id === id);
  };
  const run = (call: (slot: EditorSlot) => void) => {
    const slot = selected();
    if (slot) call(slot);
  };
  /** One command as an undo step with a label of its own. */
  const step = (label: string, call: (e: EditSession["editor"]) => ReturnType<EditSession["editor"]["moveSlot"]>) => {
    session.begin(label);
    session.run(call);
    session.commit();
  };

  // The skin the viewport shows.
  const skin = el("select", { id: "skin-select", class: "select", title: "The skin the viewport shows (not saved)" });
  skin.addEventListener("change", () => {
    session.setSkin(skin.value === "" ? undefined : skin.value);
    update();
  });
  const skinName = el("input", {
    type: "text",
    id: "skin-new-name",
    class: "text-input",
    autocomplete: "off",
    spellcheck: "false",
    placeholder: "New skin name",
    "aria-label": "New skin name",
  });
  const addSkin = el(
    "button",
    { type: "button", id: "skin-add", title: "A new, empty skin with this name" },
    "New skin",
  );
  const createSkin = () => {
    const n = skinName.value;
    session.begin(`Add skin ${n}`);
    const done = session.run((e) => e.addSkin(n));
    session.commit();
    if (!done) return;
    skinName.value = "";
    session.setSkin(n);
    update();
  };
  addSkin.addEventListener("click", createSkin);
  skinName.addEventListener("keydown", (event) => {
    if (event.key === "Enter") createSkin();
  });
  const deleteSkin = el(
    "button",
    { type: "button", id: "skin-delete", title: "Delete the shown skin (never the default skin)" },
    "Delete skin",
  );
  deleteSkin.addEventListener("click", () => {
    const n = session.skin;
    if (n === undefined) return;
    step(`Delete skin ${n}`, (e) => e.deleteSkin(n));
    update();
  });
  const skinField = el(
    "div",
    { class: "field skin-field" },
    el("label", { class: "field-label", for: skin.id }, "Skin"),
    skin,
    skinName,
    el("div", { class: "button-row" }, addSkin, deleteSkin),
  );
  /** The shown skin's name (the default skin's when none is chosen). */
  const shownSkin = () => session.skin ?? session.skinNames()[0];
  const inSkin = el("div", { class: "skin-attachments", id: "skin-attachments" });

  const heading = el("p", { class: "inspector-target", id: "slot-target" });
  const name = el("input", {
    type: "text",
    id: "slot-name",
    class: "text-input",
    autocomplete: "off",
    spellcheck: "false",
    "aria-label": "Slot name",
  });
  renameField(
    name,
    selected,
    (slot, value) => session.run((e) => e.renameSlot(slot.id, value)),
    () => update(),
  );

  const attachment = el("select", { id: "slot-attachment", class: "select" });
  attachment.addEventListener("change", () =>
    run((s) =>
      step(`Show ${attachment.value || "nothing"} in ${s.name}`, (e) =>
        e.setSlotAttachment(s.id, attachment.value === "" ? undefined : attachment.value),
      ),
    ),
  );

  const color = el("input", { type: "color", id: "slot-color", class: "color-input", title: "Tint colour" });
  colorGesture(
    color,
    session,
    () => selected() && `Tint ${selected()?.name}`,
    (rgb) => run((s) => session.run((e) => e.setSlotColor(s.id, `${rgb}${alphaHex(alphaOf(s.color))}`))),
  );
  const alpha = numberField({
    id: "slot-alpha",
    label: "Alpha",
    step: 0.01,
    digits: 2,
    title: "Drag to change the tint's alpha, 0–1 (Shift ×10, Alt ×0.1)",
    begin: () => run((s) => session.begin(`Tint ${s.name}`)),
    apply: (value) => run((s) => session.run((e) => e.setSlotColor(s.id, `${s.color.slice(0, 6)}${alphaHex(value)}`))),
    end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
    commit: (value) =>
      run((s) => {
        session.begin(`Tint ${s.name}`);
        session.run((e) => e.setSlotColor(s.id, `${s.color.slice(0, 6)}${alphaHex(value)}`));
        session.commit();
      }),
  });

  const darkOn = el("input", {
    type: "checkbox",
    id: "slot-dark-on",
    title: "Two-colour tint: the dark colour replaces the image's black",
  });
  darkOn.addEventListener("change", () =>
    run((s) =>
      step(`${darkOn.checked ? "Add" : "Remove"} dark tint of ${s.name}`, (e) =>
        e.setSlotDark(s.id, darkOn.checked ? "000000" : undefined),
      ),
    ),
  );
  const dark = el("input", { type: "color", id: "slot-dark", class: "color-input", title: "Dark colour" });
  colorGesture(
    dark,
    session,
    () => selected() && `Dark tint ${selected()?.name}`,
    (rgb) => run((s) => session.run((e) => e.setSlotDark(s.id, rgb))),
  );

  const blend = el(
    "select",
    { id: "slot-blend", class: "select" },
    ...BLENDS.map((b) => el("option", { value: b.value }, b.label)),
  );
  blend.addEventListener("change", () => {
    const value = BLENDS.find((b) => b.value === blend.value)?.value;
    if (value) run((s) => step(`Blend ${s.name} ${value}`, (e) => e.setSlotBlend(s.id, value)));
  });

  const setBlur = (s: EditorSlot, value: number) => session.run((e) => e.setSlotBlur(s.id, Math.max(0, value)));
  const blur = numberField({
    id: "slot-blur",
    label: "Blur",
    step: 0.1,
    digits: 2,
    title: "Drag to change the blur radius (Shift ×10, Alt ×0.1)",
    begin: () => run((s) => session.begin(`Blur ${s.name}`)),
    apply: (value) => run((s) => setBlur(s, value)),
    end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
    commit: (value) =>
      run((s) => {
        session.begin(`Blur ${s.name}`);
        setBlur(s, value);
        session.commit();
      }),
  });

  // The draw order: one place towards the front or the back.
  const move = (by: number) =>
    run((s) => {
      const index = slots().findIndex((x) => x.id === s.id);
      const to = index + by;
      if (index < 0 || to < 0 || to >= slots().length) return;
      step(`${by > 0 ? "Bring" : "Send"} ${s.name} ${by > 0 ? "forward" : "backward"}`, (e) => e.moveSlot(s.id, to));
    });
  const forward = el(
    "button",
    { type: "button", id: "slot-forward", title: "Bring forward: draw this slot one place later (in front)" },
    "Bring forward",
  );
  forward.addEventListener("click", () => move(1));
  const backward = el(
    "button",
    { type: "button", id: "slot-backward", title: "Send backward: draw this slot one place earlier (behind)" },
    "Send backward",
  );
  backward.addEventListener("click", () => move(-1));
  const order = el("ol", { class: "draw-order", id: "draw-order", "aria-label": "Draw order, front first" });

  const field = (label: string, id: string, ...controls: HTMLElement[]) =>
    el("div", { class: "field" }, el("label", { class: "field-label", for: id }, label), ...controls);
  const section = el(
    "section",
    { class: "slot-panel", id: "slot-panel", "aria-label": "Slot" },
    heading,
    field("Name", name.id, name),
    field("Attachment", attachment.id, attachment),
    el("div", { class: "field" }, el("p", { class: "field-label" }, "In skin"), inSkin),
    field("Tint", color.id, color),
    el("div", { class: "number-grid" }, alpha.element, blur.element),
    field("Dark", darkOn.id, el("div", { class: "button-row" }, darkOn, dark)),
    field("Blend", blend.id, blend),
    el("div", { class: "button-row" }, forward, backward),
    el("p", { class: "field-label draw-order-title" }, "Draw order (front first)"),
    order,
  );
  root.append(skinField, section);

  let orderSignature = "";
  let skinSignature = "";
  let shownSignature = "";
  const update = () => {
    const skins = session.skinNames();
    const nextSkins = JSON.stringify(skins);
    if (nextSkins !== skinSignature) {
      skinSignature = nextSkins;
      skin.replaceChildren(
        ...skins.map((n, i) => {
          const option = el("option", { value: i === 0 ? "" : n });
          option.textContent = i === 0 && n !== "default" ? `${n} (default)` : n;
          return option;
        }),
      );
    }
    // The viewport's skin by name: gone (deleted, undone) is the default again.
    if (session.skin !== undefined && !skins.includes(session.skin)) session.setSkin(undefined);
    else if (session.skin !== undefined && nextSkins !== shownSignature) session.setSkin(session.skin);
    shownSignature = nextSkins;
    skin.value = session.skin ?? "";
    deleteSkin.disabled = session.skin === undefined;
    skin.disabled = skins.length < 2;

    const all = slots();
    const s = selected();
    section.hidden = !s;
    if (!s) return;
    heading.textContent = `Slot · ${s.name}`;
    if (document.activeElement !== name) name.value = s.name;
    attachment.replaceChildren(
      el("option", { value: "" }, "(none)"),
      ...[...new Set(s.attachments)].map((a) => {
        const option = el("option", { value: a });
        option.textContent = a;
        return option;
      }),
    );
    attachment.value = s.attachment ?? "";
    const held = (k: { slots: { slot: number; attachments: string[] }[] } | undefined, a: string) =>
      k?.slots.some((x) => x.slot === s.id && x.attachments.includes(a)) ?? false;
    const allSkins = session.editor.skins();
    const here = shownSkin();
    const current = allSkins.find((k) => k.name === here);
    inSkin.replaceChildren(
      ...[...new Set(s.attachments)].map((a) => {
        const box = el("input", { type: "checkbox", class: "skin-attachment", "data-attachment": a });
        box.checked = held(current, a);
        box.disabled = here === undefined;
        box.addEventListener("change", () => {
          if (here === undefined) return;
          const from = allSkins.find((k) => held(k, a))?.name;
          if (box.checked && from !== undefined) {
            step(`Add ${a} to skin ${here}`, (e) => e.setSkinAttachment(here, s.id, a, from));
          } else if (!box.checked) {
            step(`Remove ${a} from skin ${here}`, (e) => e.setSkinAttachment(here, s.id, a));
          }
          update();
        });
        const text = el("span", {});
        text.textContent = a;
        return el("label", { class: "skin-attachment-row" }, box, text);
      }),
    );
    color.value = rgbOf(s.color);
    alpha.show(Number(alphaOf(s.color).toFixed(2)));
    darkOn.checked = s.dark !== undefined;
    dark.disabled = s.dark === undefined;
    dark.value = rgbOf(s.dark ?? "000000");
    blend.value = s.blend;
    blur.show(s.blur);
    const index = all.findIndex((x) => x.id === s.id);
    forward.disabled = index >= all.length - 1;
    backward.disabled = index <= 0;
    const next = JSON.stringify([all.map((x) => [x.id, x.name]), s.id]);
    if (next !== orderSignature) {
      orderSignature = next;
      order.replaceChildren(
        ...[...all].reverse().map((x) => {
          const item = el("button", {
            type: "button",
            class: "draw-order-slot",
            "data-slot-id": String(x.id),
            "aria-pressed": String(x.id === s.id),
          });
          item.textContent = x.name;
          item.addEventListener("click", () => {
            session.selectSlot(x.id);
            session.selectBone(x.bone);
          });
          return el("li", {}, item);
        }),
      );
    }
  };
  session.onChange(update);
  session.onSlotSelect(update);
  update();
}

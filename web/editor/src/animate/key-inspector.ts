// The key inspector (a row under the timeline's bar while keys are selected): the curve
// of the span after the selected keys (linear, stepped, ease in-out = smoothstep, ease
// in, ease out as Bézier presets; a Bézier set elsewhere shows as "Custom") and, for one
// selected key, its value (an offset from the setup pose: degrees for rotate and shear,
// units for translate, a factor for scale). Each change is one undo step.
import { el } from "../dom.js";
import { numberField } from "../number-field.js";
import type { EditSession } from "../session.js";
import { writeAnimation, writeStep } from "./doc.js";
import type { AnimateMode } from "./mode.js";
import { CURVE_PRESETS, keyAt, presetOf, scaleKeys, setCurve, setKeyComponent } from "./model.js";
import { animateState } from "./state.js";

export function createKeyInspector(root: HTMLElement, session: EditSession, mode: AnimateMode): void {
  const curve = el(
    "select",
    { id: "key-curve", class: "select", "aria-label": "Curve after the selected keys" },
    ...CURVE_PRESETS.map((p) => el("option", { value: p.id }, p.label)),
    el("option", { value: "custom", disabled: true }, "Custom"),
  );
  curve.addEventListener("change", () => {
    const a = mode.animation();
    const preset = CURVE_PRESETS.find((p) => p.id === curve.value);
    if (!a || !preset || animateState.selection.length === 0) return;
    writeStep(session, `Curve ${preset.label.toLowerCase()}`, setCurve(a, animateState.selection, preset.curve));
  });
  const component = (c: "x" | "y", label: string) => {
    const set = (v: number) => {
      const a = mode.animation();
      if (a) writeAnimation(session, setKeyComponent(a, animateState.selection, c, v));
    };
    return numberField({
      id: c === "x" ? "key-value" : "key-value-y",
      label,
      step: 0.1,
      digits: 3,
      title: `The key's ${label} (an offset from the setup pose; drag to change)`,
      begin: () => session.begin("Key value"),
      apply: set,
      end: (cancelled) => (cancelled ? session.cancel() : session.commit()),
      commit: (v) => {
        session.begin("Key value");
        set(v);
        session.commit();
      },
    });
  };
  const x = component("x", "Value");
  const y = component("y", "Y");
  // Scale the selection in time around its first key (one undo step per value).
  const scale = el("input", {
    type: "text",
    id: "key-scale",
    class: "text-input frame-input",
    inputmode: "decimal",
    autocomplete: "off",
    "aria-label": "Scale the selected keys in time",
    title: "Scale the selected keys in time around the first one (2: twice as long); Enter applies",
  });
  scale.addEventListener("keydown", (event) => {
    if (event.key !== "Enter") return;
    const factor = Number(scale.value);
    const a = mode.animation();
    if (!a || !Number.isFinite(factor) || factor <= 0 || animateState.selection.length < 2) return;
    const pivot = Math.min(...animateState.selection.map((k) => k.time));
    const { animation, moved } = scaleKeys(a, animateState.selection, pivot, factor, animateState.fps);
    writeStep(session, `Scale ${animateState.selection.length} keys`, animation);
    animateState.selection = moved;
    scale.value = "";
    animateState.changed();
  });
  const scaleLabel = el("label", { class: "field-label", for: scale.id }, "Scale");
  const count = el("span", { class: "key-count", id: "key-count" });
  const box = el(
    "div",
    { class: "key-inspector", id: "key-inspector", role: "group", "aria-label": "Selected keys" },
    count,
    el("label", { class: "field-label", for: curve.id }, "Curve"),
    curve,
    x.element,
    y.element,
    scaleLabel,
    scale,
  );
  root.append(box);

  const update = () => {
    const a = mode.animation();
    const keys = a ? animateState.selection.flatMap((r) => keyAt(a, r) ?? []) : [];
    box.hidden = keys.length === 0;
    if (keys.length === 0) return;
    count.textContent = keys.length === 1 ? `Key · ${animateState.selection[0]?.property}` : `${keys.length} keys`;
    const presets = new Set(keys.map((k) => presetOf(k.curve)));
    if (document.activeElement !== curve) curve.value = presets.size === 1 ? ([...presets][0] ?? "linear") : "custom";
    const one = keys.length === 1 ? keys[0] : undefined;
    x.show(one ? ("value" in one ? one.value : one.x) : undefined);
    const xy = one && !("value" in one);
    y.element.hidden = !xy;
    y.show(xy ? one.y : undefined);
    x.element.querySelector("label")?.replaceChildren(xy ? "X" : "Value");
    scale.hidden = scaleLabel.hidden = keys.length < 2;
  };
  animateState.onChange(update);
  session.onChange(update);
  update();
}

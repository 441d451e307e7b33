/** A premultiplied RGBA clear colour (0–1) from "transparent", "#rgb" or "#rrggbb". */
export function parseBackground(text: string): [number, number, number, number] {
  if (text === "transparent") return [0, 0, 0, 0];
  const hex = text.replace(/^#/, "");
  const full = hex.length === 3 ? [...hex].map((c) => c + c).join("") : hex;
  if (!/^[0-9a-fA-F]{6}$/.test(full)) {
    throw new Error(`background "${text}" is not "transparent", "#rgb" or "#rrggbb"`);
  }
  const value = Number.parseInt(full, 16);
  return [((value >> 16) & 255) / 255, ((value >> 8) & 255) / 255, (value & 255) / 255, 1];
}

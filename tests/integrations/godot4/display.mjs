// What the export's screen shows for an unshaded ALBEDO c, measured here (see the ramp check of
// test_pixels.mjs and docs/integrations/godot.md, "Colour"): Godot 4.6's Compatibility renderer
// treats the value as sRGB-encoded, linearises it with the cubic fit
// c (c (0.305306011 c + 0.682171111) + 0.012522878), multiplies by the environment's
// tonemap_exposure E (linear tonemapper), and re-encodes with 1.055 x^(1/2.4) - 0.055
// (no linear segment), clamped to [0, 1], to 8 bits.
export function display(c, exposure) {
  const lin = c * (c * (c * 0.305306011 + 0.682171111) + 0.012522878);
  const x = Math.min(Math.max(lin * exposure, 0), 1);
  return 255 * Math.min(Math.max(1.055 * Math.pow(x, 1 / 2.4) - 0.055, 0), 1);
}

// Inputs whose byte is not clamped at 0 or 255 for this exposure (where a comparison means
// something): [lo, hi].
export function informativeRange(exposure) {
  let lo = 0, hi = 1;
  while (display(lo, exposure) < 1 && lo < 1) lo += 1 / 1024;
  while (display(hi, exposure) > 254 && hi > 0) hi -= 1 / 1024;
  return [lo, hi];
}

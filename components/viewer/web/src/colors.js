// Table 1's affordances by colour, as the viewer's derived /scene channel draws them
// (components/viewer/src/scenes.cpp): support green, lean blue, grasp orange; hold purple; a surface
// with no hypothesis grey. Figures and tests look for these colours.
export const kAffordanceColors = {
  support: [0.2, 0.75, 0.3],
  lean: [0.2, 0.45, 0.95],
  grasp: [1.0, 0.55, 0.1],
  hold: [0.7, 0.3, 0.9],
};
export const kNoAffordanceColor = [0.6, 0.6, 0.6];
export const kHighlightColor = [1.0, 0.92, 0.2];   // the hypothesis clicked in the list
export const kRejectedColor = [0.9, 0.15, 0.15];   // touch said no (afford-memory)
// The order in which a primitive with several hypotheses takes its colour.
const kPriority = ["support", "lean", "grasp", "hold"];

export function affordanceColor(name) {
  return kAffordanceColors[name] ?? kNoAffordanceColor;
}

// The colour of a primitive given its hypotheses' affordances.
export function primitiveColor(affordances) {
  for (const a of kPriority) if (affordances.includes(a)) return kAffordanceColors[a];
  return affordances.length ? affordanceColor(affordances[0]) : kNoAffordanceColor;
}

export const css = (c) =>
  `rgb(${Math.round(c[0] * 255)}, ${Math.round(c[1] * 255)}, ${Math.round(c[2] * 255)})`;

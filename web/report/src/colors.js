// The colour contract (DATA_FORMAT.md): the browser test looks for exactly these sRGB
// colours in the 3D canvas, so they are used unlit and unblended there.
export const MODE_COLORS = {
  ground: '#1f77b4',
  air: '#d62728',
  transition: '#2ca02c',
};
export const TRAJECTORY_COLOR = '#ff7f0e';
export const ESTIMATE_COLOR = '#9467bd';

// Everything else avoids the contract colours so the test cannot be fooled by them.
export const GOAL_COLOR = '#e6ab02';
export const REF_COLOR = '#555555';
export const BAND_FILL = 'rgba(44, 160, 44, 0.12)';
export const UNKNOWN_MODE_COLOR = '#bbbbbb';

export const modeColor = (m) => MODE_COLORS[m] ?? UNKNOWN_MODE_COLOR;

// Executive states get colours by first appearance from a palette that is distinct from the
// mode colours (pastel, so the labels on top stay readable).
const STATE_PALETTE = [
  '#8dd3c7', '#ffffb3', '#bebada', '#fb8072', '#80b1d3', '#fdb462',
  '#b3de69', '#fccde5', '#d9d9d9', '#bc80bd', '#ccebc5', '#ffed6f',
];

export function stateColorMap(names) {
  const map = new Map();
  for (const n of names) {
    if (n !== null && !map.has(n)) map.set(n, STATE_PALETTE[map.size % STATE_PALETTE.length]);
  }
  return map;
}

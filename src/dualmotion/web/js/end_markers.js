// Where the shadows' numbered end markers go: at each shadow's end, unless a
// marker of a better shadow is there already; then on the nearest free spot
// of a ring around that end (and a wider ring after), so every number can
// be read however the five shadows end, even all on one point.
//
//   const spots = spreadMarkers([[400, 300], [402, 301], null], 9);   // [[400, 300], [x, y], null]

const DIRECTIONS = 8;
const RINGS = 3;

/** A spot per end (null for none), markers of `radius` apart by at least a pixel, better ranks first. */
export function spreadMarkers(ends, radius) {
  const placed = [];
  const free = ([x, y]) => placed.every(([px, py]) => Math.hypot(px - x, py - y) >= 2 * radius + 1);
  return ends.map((end) => {
    if (!end) return null;
    let spot = end;
    for (let ring = 1; ring <= RINGS && !free(spot); ring++) {
      const around = Array.from({ length: DIRECTIONS * ring }, (_, k) => {
        // Up first (over the line's end), then round both ways.
        const angle = -Math.PI / 2 + (k % 2 ? -1 : 1) * Math.ceil(k / 2) * (2 * Math.PI / (DIRECTIONS * ring));
        const reach = ring * (2 * radius + 2);
        return [end[0] + reach * Math.cos(angle), end[1] + reach * Math.sin(angle)];
      });
      spot = around.find(free) ?? spot;
    }
    placed.push(spot);
    return spot;
  });
}

// The cloud's colouring by segment off the page's main thread, so that drawing the next cloud
// never waits for it (segments.js). Message in: {id, points, colors, primitives, rgbs}; out: {id,
// colors, labelled, ms}, the arrays transferred.
import { colorBySegment } from "./segments.js";

self.onmessage = ({ data }) => {
  const t0 = performance.now();
  const labelled = colorBySegment(data.points, data.colors, data.primitives, data.rgbs);
  self.postMessage({ id: data.id, colors: data.colors, labelled, ms: performance.now() - t0 },
    [data.colors.buffer]);
};

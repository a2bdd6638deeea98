// The value histogram behind the isovalue markers, log-scaled as the native viewer draws it
// (apps/isocast/view/histogram_slider.cpp); a click or drag on it moves the selected surface.
export function drawHistogram(canvas, histogram, surfaces, selected) {
  const g = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height;
  g.fillStyle = "#1e222c";
  g.fillRect(0, 0, w, h);
  if (!histogram) return;
  const counts = histogram.counts;
  const peak = Math.max(1, ...counts);
  const scale = 1 / Math.log1p(peak);
  const bar = w / counts.length;
  g.fillStyle = "#5a6e96";
  counts.forEach((c, i) => {
    if (!c) return;
    const frac = Math.log1p(c) * scale;
    g.fillRect(bar * i, h * (1 - frac), Math.max(bar, 1), h * frac);
  });
  surfaces.forEach((s, i) => {
    const x = xOf(histogram, s.value, w);
    const [r, gr, b] = s.color.map((c) => Math.round(c * 255));
    g.fillStyle = `rgb(${r},${gr},${b})`;
    g.fillRect(x - (i === selected ? 2 : 1), 0, i === selected ? 4 : 2, h);
  });
}

function xOf(histogram, value, width) {
  const span = histogram.max > histogram.min ? histogram.max - histogram.min : 1;
  return ((value - histogram.min) / span) * width;
}

// The data value under x (canvas pixels).
export function valueAt(histogram, x, width) {
  const span = histogram.max > histogram.min ? histogram.max - histogram.min : 1;
  return histogram.min + Math.min(1, Math.max(0, x / width)) * span;
}

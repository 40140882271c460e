// A small canvas line chart: axes with ticks, labels with units, a legend, dashed
// lines. No dependencies. drawChart(canvas, spec) draws one chart into the canvas's
// CSS size at the device's pixel ratio.
//
// spec = {
//   title: 'Speeds',
//   x: { label: 'time (s)', min?, max? },
//   y: { label: 'speed (rpm)', min?, max? },
//   series: [{ x: Float64Array, y: Float64Array, label, color, width?, dash? }],
//   hlines: [{ y, label, color, dash? }],   // horizontal reference lines
// }

const FONT = '12px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
const TITLE_FONT = 'bold 13px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';

/** Round step for about `n` ticks over `span`. */
function niceStep(span, n) {
  const raw = span / Math.max(n, 1);
  const mag = 10 ** Math.floor(Math.log10(raw));
  const f = raw / mag;
  const nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  return nice * mag;
}

function ticks(min, max, n) {
  const step = niceStep(max - min, n);
  const out = [];
  for (let v = Math.ceil(min / step - 1e-9) * step; v <= max + step * 1e-9; v += step) {
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return { values: out, step };
}

function format(v, step) {
  const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(Math.min(digits, 6));
}

/** Extremes of all series and lines, padded; the spec's own limits win. */
function extent(spec, axis) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of spec.series) {
    const v = s[axis];
    for (let i = 0; i < v.length; i++) {
      if (Number.isFinite(v[i])) {
        if (v[i] < lo) lo = v[i];
        if (v[i] > hi) hi = v[i];
      }
    }
  }
  if (axis === 'y') {
    for (const h of spec.hlines || []) {
      lo = Math.min(lo, h.y);
      hi = Math.max(hi, h.y);
    }
  }
  if (!Number.isFinite(lo)) {
    lo = 0;
    hi = 1;
  }
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
    lo -= 1;
    hi += 1;
  }
  const a = spec[axis] || {};
  if (axis === 'y' && a.min === undefined && a.max === undefined) {
    const pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  return [a.min ?? lo, a.max ?? hi];
}

export function drawChart(canvas, spec) {
  const dpr = window.devicePixelRatio || 1;
  const cssW = canvas.clientWidth || 600;
  const cssH = canvas.clientHeight || 260;
  if (canvas.width !== Math.round(cssW * dpr) || canvas.height !== Math.round(cssH * dpr)) {
    canvas.width = Math.round(cssW * dpr);
    canvas.height = Math.round(cssH * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, cssW, cssH);
  ctx.font = FONT;

  const [x0, x1] = extent(spec, 'x');
  const [y0, y1] = extent(spec, 'y');
  const yt = ticks(y0, y1, Math.max(3, Math.floor(cssH / 50)));
  const xt = ticks(x0, x1, Math.max(3, Math.floor(cssW / 90)));
  const yLabelWidth = Math.max(...yt.values.map((v) => ctx.measureText(format(v, yt.step)).width));
  const left = 24 + yLabelWidth + 8;
  const lastX = format(xt.values[xt.values.length - 1], xt.step);
  const right = Math.max(12, ctx.measureText(lastX).width / 2 + 4);
  // The legend: a row (wrapping) of entries between the title and the frame, so that
  // it never hides the data.
  const entries = [...spec.series, ...(spec.hlines || [])].filter((e) => e.label);
  const lineW = 22;
  const gap = 14;
  const legend = [];
  let lx = left;
  let row = 0;
  for (const e of entries) {
    const width = lineW + 6 + ctx.measureText(e.label).width;
    if (lx > left && lx + width > cssW - right) {
      row++;
      lx = left;
    }
    legend.push({ e, x: lx, row });
    lx += width + gap;
  }
  const rows = entries.length ? row + 1 : 0;
  const top = 26 + rows * 16;
  const bottom = 40;
  const w = cssW - left - right;
  const h = cssH - top - bottom;
  const px = (x) => left + ((x - x0) / (x1 - x0)) * w;
  const py = (y) => top + (1 - (y - y0) / (y1 - y0)) * h;

  // Title.
  ctx.fillStyle = '#222';
  ctx.font = TITLE_FONT;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'alphabetic';
  ctx.fillText(spec.title || '', left, 16);
  ctx.font = FONT;

  // Grid and ticks.
  ctx.strokeStyle = '#e4e4e4';
  ctx.lineWidth = 1;
  ctx.fillStyle = '#444';
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const v of yt.values) {
    const y = Math.round(py(v)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(left, y);
    ctx.lineTo(left + w, y);
    ctx.stroke();
    ctx.fillText(format(v, yt.step), left - 6, y);
  }
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const v of xt.values) {
    const x = Math.round(px(v)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(x, top);
    ctx.lineTo(x, top + h);
    ctx.stroke();
    ctx.fillText(format(v, xt.step), x, top + h + 5);
  }
  // Zero line, if inside.
  if (y0 < 0 && y1 > 0) {
    ctx.strokeStyle = '#bbb';
    ctx.beginPath();
    ctx.moveTo(left, Math.round(py(0)) + 0.5);
    ctx.lineTo(left + w, Math.round(py(0)) + 0.5);
    ctx.stroke();
  }
  // Frame.
  ctx.strokeStyle = '#888';
  ctx.strokeRect(left + 0.5, top + 0.5, w - 1, h - 1);

  // Axis labels.
  ctx.fillStyle = '#222';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.fillText(spec.x?.label || '', left + w / 2, cssH - 4);
  ctx.save();
  ctx.translate(12, top + h / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = 'middle';
  ctx.fillText(spec.y?.label || '', 0, 0);
  ctx.restore();

  // Data, clipped to the frame.
  ctx.save();
  ctx.beginPath();
  ctx.rect(left, top, w, h);
  ctx.clip();
  for (const s of spec.series) {
    ctx.strokeStyle = s.color;
    ctx.lineWidth = s.width || 1.5;
    ctx.setLineDash(s.dash || []);
    ctx.beginPath();
    let started = false;
    for (let i = 0; i < s.x.length; i++) {
      const xv = s.x[i];
      const yv = s.y[i];
      if (!Number.isFinite(xv) || !Number.isFinite(yv)) {
        started = false;
        continue;
      }
      if (started) ctx.lineTo(px(xv), py(yv));
      else {
        ctx.moveTo(px(xv), py(yv));
        started = true;
      }
    }
    ctx.stroke();
  }
  for (const l of spec.hlines || []) {
    ctx.strokeStyle = l.color;
    ctx.lineWidth = l.width || 1.5;
    ctx.setLineDash(l.dash || [6, 4]);
    ctx.beginPath();
    ctx.moveTo(left, py(l.y));
    ctx.lineTo(left + w, py(l.y));
    ctx.stroke();
  }
  ctx.restore();
  ctx.setLineDash([]);

  // Legend.
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  for (const { e, x, row: r } of legend) {
    const y = 26 + r * 16 + 4;
    ctx.strokeStyle = e.color;
    ctx.lineWidth = e.width || 1.5;
    ctx.setLineDash(e.dash || (e.x === undefined ? [6, 4] : []));
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + lineW, y);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = '#222';
    ctx.fillText(e.label, x + lineW + 6, y);
  }
}

// Export of a plot (shared/plot.js TimePlot and LogPlot) as the lecturer shows it: PNG (uPlot's canvas
// with a white background and the legend under it), SVG (the lines as polylines in the same pixel
// positions, the frame, the axis ranges and the legend) and CSV (the data: x column, one per series).
// CSV is machine-readable in any language: a point as the decimal mark, a comma between columns.

import { el } from "./dom.js";

/** Start a download of `data` (a string or a Blob) as `filename`. */
export function download(filename, data, type = "text/plain") {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = el("a", { href: url, download: filename });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** Columns [x, series…] (arrays of equal length, null = no value) as CSV with a header row. */
export function toCsv(headers, cols) {
  const cell = (v) => (v == null || !Number.isFinite(v) ? "" : String(v));
  const quote = (h) => (/[",\n]/.test(h) ? `"${h.replace(/"/g, '""')}"` : h);
  const rows = [headers.map(quote).join(",")];
  const n = cols[0]?.length || 0;
  for (let i = 0; i < n; i++) rows.push(cols.map((c) => cell(c[i])).join(","));
  return rows.join("\n") + "\n";
}

const esc = (s) => String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;").replace(/"/g, "&quot;");

/** The legend as [{label, color, dash, value}] from a plot's legend items. */
function legendRows(series, legend) {
  return series.map((s) => ({ label: s.label, color: s.color, dash: s.dash, value: legend.item(s.key)?.value.textContent || "" }));
}

/** PNG (a Blob): uPlot's canvas on white with the legend below it. */
export async function toPng(u, series, legend, title = "") {
  const src = u.ctx.canvas;
  const ratio = src.width / u.width || 1;
  const rows = legendRows(series, legend);
  const lineH = 18 * ratio;
  const head = title ? 24 * ratio : 0;
  const out = document.createElement("canvas");
  out.width = src.width;
  out.height = head + src.height + Math.ceil(rows.length / 2) * lineH + 8 * ratio;
  const g = out.getContext("2d");
  g.fillStyle = "#fff";
  g.fillRect(0, 0, out.width, out.height);
  g.fillStyle = "#1b1f24";
  g.font = `600 ${14 * ratio}px system-ui, sans-serif`;
  if (title) g.fillText(title, 8 * ratio, 17 * ratio);
  g.drawImage(src, 0, head);
  g.font = `${12 * ratio}px system-ui, sans-serif`;
  rows.forEach((r, i) => {
    const x = (8 + (i % 2) * (u.width / 2)) * ratio;
    const y = head + src.height + (Math.floor(i / 2) + 0.8) * lineH;
    g.fillStyle = r.color;
    g.fillRect(x, y - 8 * ratio, 18 * ratio, 3 * ratio);
    g.fillStyle = "#1b1f24";
    g.fillText(`${r.label} ${r.value}`.trim(), x + 24 * ratio, y);
  });
  return await new Promise((resolve) => out.toBlob(resolve, "image/png"));
}

/** SVG text: frame, the series as polylines where uPlot draws them, axis ranges and the legend. */
export function toSvg(u, cols, series, legend, { title = "", xLabel = "", yLabel = "" } = {}) {
  const ratio = u.ctx.canvas.width / u.width || 1;
  const L = u.bbox.left / ratio, T = u.bbox.top / ratio, W = u.bbox.width / ratio, H = u.bbox.height / ratio;
  const head = title ? 24 : 0;
  const rows = legendRows(series, legend);
  const height = head + u.height + Math.ceil(rows.length / 2) * 18 + 8;
  const parts = [`<svg xmlns="http://www.w3.org/2000/svg" width="${u.width}" height="${height}" viewBox="0 0 ${u.width} ${height}" font-family="system-ui, sans-serif">`,
    `<rect width="100%" height="100%" fill="#fff"/>`];
  if (title) parts.push(`<text x="8" y="17" font-size="14" font-weight="600">${esc(title)}</text>`);
  parts.push(`<g transform="translate(0 ${head})">`, `<rect x="${L}" y="${T}" width="${W}" height="${H}" fill="none" stroke="#c9d0d8"/>`);
  const [x0, x1] = [u.scales.x.min, u.scales.x.max];
  const [y0, y1] = [u.scales.y.min, u.scales.y.max];
  const fmtAxis = (v) => String(Number(Number(v).toPrecision(4)));
  parts.push(`<text x="${L}" y="${T + H + 14}" font-size="11" fill="#4f5866">${esc(fmtAxis(x0))}</text>`,
    `<text x="${L + W}" y="${T + H + 14}" font-size="11" fill="#4f5866" text-anchor="end">${esc(fmtAxis(x1))} ${esc(xLabel)}</text>`,
    `<text x="${L - 4}" y="${T + H}" font-size="11" fill="#4f5866" text-anchor="end">${esc(fmtAxis(y0))}</text>`,
    `<text x="${L - 4}" y="${T + 10}" font-size="11" fill="#4f5866" text-anchor="end">${esc(fmtAxis(y1))}</text>`);
  if (yLabel) parts.push(`<text x="12" y="${T + H / 2}" font-size="11" fill="#4f5866" transform="rotate(-90 12 ${T + H / 2})" text-anchor="middle">${esc(yLabel)}</text>`);
  series.forEach((s, k) => {
    const ys = cols[k + 1] || [];
    const segs = [];
    let cur = [];
    cols[0].forEach((x, i) => {
      const y = ys[i];
      if (y == null || !Number.isFinite(y)) {
        if (cur.length) segs.push(cur);
        cur = [];
        return;
      }
      cur.push(`${(L + u.valToPos(x, "x")).toFixed(2)},${(T + u.valToPos(y, "y")).toFixed(2)}`);
    });
    if (cur.length) segs.push(cur);
    const dash = s.dash ? ` stroke-dasharray="${Array.isArray(s.dash) ? s.dash.join(" ") : s.dash}"` : "";
    for (const seg of segs) {
      parts.push(`<polyline data-series="${esc(s.key)}" points="${seg.join(" ")}" fill="none" stroke="${esc(s.color)}" stroke-width="${s.width || 1.8}"${dash}/>`);
    }
  });
  parts.push("</g>");
  rows.forEach((r, i) => {
    const x = 8 + (i % 2) * (u.width / 2);
    const y = head + u.height + (Math.floor(i / 2) + 0.8) * 18;
    parts.push(`<rect x="${x}" y="${y - 8}" width="18" height="3" fill="${esc(r.color)}"/>`,
      `<text x="${x + 24}" y="${y}" font-size="12">${esc(`${r.label} ${r.value}`.trim())}</text>`);
  });
  parts.push("</svg>");
  return parts.join("\n");
}

/**
 * The export buttons of one plot: PNG, SVG, CSV (test hooks [data-plot-export="png|svg|csv"]).
 * `get()` → {u, cols, headers, series, legend, title, xLabel, yLabel, name}.
 */
export function exportBar(get) {
  const go = async (kind) => {
    const p = get();
    if (!p?.u) return;
    const name = p.name || "plot";
    if (kind === "csv") download(`${name}.csv`, toCsv(p.headers, p.csvCols || p.cols), "text/csv");
    else if (kind === "svg") download(`${name}.svg`, toSvg(p.u, p.cols, p.series, p.legend, p), "image/svg+xml");
    else download(`${name}.png`, await toPng(p.u, p.series, p.legend, p.title));
  };
  return el("div", { class: "tplot-export" },
    ...["png", "svg", "csv"].map((k) => el("button", { type: "button", class: "btn small-btn", dataset: { plotExport: k }, text: k.toUpperCase(), onclick: () => go(k) })));
}

// Data out of a lab: every history as CSV (the task's `historyCsv` command, see tasks/csv.js) and
// a PNG of each chart and robot canvas, for lab reports. The element offers them as buttons.
import { download, el } from './tasks/ui.js';

// The canvases a user sees in `root` (the view), each with the name its PNG button and file get:
// a chart's title (uPlot's title is page text, not on its canvas) or the canvas's own label.
export function namedCanvases(root) {
  const out = [];
  for (const canvas of root.querySelectorAll('canvas')) {
    if (canvas.width === 0 || canvas.height === 0 || !canvas.getClientRects().length) continue;
    const chart = canvas.closest('.uplot');
    const name = chart?.querySelector('.u-title')?.textContent
      || canvas.dataset.label || canvas.getAttribute('aria-label') || canvas.className || 'canvas';
    out.push({ canvas, name, chart });
  }
  return out;
}

// A file name from a free-text name: lower case, words joined by dashes.
export function fileName(name, extension) {
  const stem = name.toLowerCase().normalize('NFKD').replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '').slice(0, 60);
  return `${stem || 'snakelab'}.${extension}`;
}

// The canvas as a PNG on an opaque background (a chart's canvas is transparent), with the
// chart's title above it.
export function canvasPng(canvas, { title, background = '#ffffff', color = '#1d2127' } = {}) {
  const titleHeight = title ? 24 : 0;
  const out = document.createElement('canvas');
  out.width = canvas.width;
  out.height = canvas.height + titleHeight;
  const ctx = out.getContext('2d');
  ctx.fillStyle = background;
  ctx.fillRect(0, 0, out.width, out.height);
  if (title) {
    ctx.fillStyle = color;
    ctx.font = `600 ${Math.round(13 * (window.devicePixelRatio || 1))}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(title, out.width / 2, titleHeight / 2);
  }
  ctx.drawImage(canvas, 0, titleHeight);
  return new Promise((resolve, reject) => out.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the canvas could not be encoded as PNG'))), 'image/png'));
}

export async function downloadPng(entry, colors) {
  download(fileName(entry.name, 'png'), await canvasPng(entry.canvas, { title: entry.chart ? entry.name : '', ...colors }), 'image/png');
}

// Downloads every CSV file the task's `historyCsv` command returns; resolves to them.
export async function downloadCsv(command) {
  const files = await command('historyCsv');
  for (const { file, csv } of files) download(file, csv, 'text/csv');
  return files;
}

// The "Download CSV" button and the "PNG images" list (one button per canvas, listed when opened,
// so it names the canvases the view shows now) in `row`, for `lab` (the element).
export function mountExportControls(row, lab) {
  const csv = el('button', { type: 'button', 'data-act': 'csv', part: 'control', onclick: () => downloadCsv((name) => lab.command(name)).catch(() => {}) }, 'Download CSV');
  const list = el('div', { class: 'png-list', hidden: '' });
  // A disclosure button, not <details>: the views' own <summary> stays the lab's only one.
  const images = el('button', { type: 'button', 'data-act': 'png', part: 'control', 'aria-expanded': 'false' }, 'PNG images…');
  images.onclick = () => {
    const open = list.hidden;
    list.hidden = !open;
    images.setAttribute('aria-expanded', String(open));
    if (!open) return;
    const style = getComputedStyle(lab.viewRoot);
    const colors = { background: style.getPropertyValue('--snakelab-bg').trim() || '#ffffff', color: style.color };
    list.replaceChildren(...namedCanvases(lab.viewRoot).map((entry) => el('button', {
      type: 'button', part: 'control', onclick: () => downloadPng(entry, colors).catch((err) => lab.showError(err.message)),
    }, entry.name)));
  };
  row.append(csv, images, list);
}

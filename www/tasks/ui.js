// Small helpers the task views share: building DOM, saving a file, the Q-table's colour scale.

export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') node.className = v;
    else if (k.startsWith('on')) node.addEventListener(k.slice(2), v);
    else node.setAttribute(k, v);
  }
  node.append(...children);
  return node;
}

export function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = el('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

// Diverging colour for a value relative to the table's largest magnitude: red high, blue low,
// mixed with white (opaque, so a dark theme does not change it) and never so deep that the
// cell's dark text falls below WCAG AA contrast.
export function heat(v, scale) {
  const t = scale > 0 ? Math.max(-1, Math.min(1, v / scale)) : 0;
  const a = 0.08 + 0.52 * Math.abs(t);
  const [r, g, b] = t >= 0 ? [217, 83, 79] : [47, 111, 223];
  const mix = (c) => Math.round(255 + (c - 255) * a);
  return `rgb(${mix(r)}, ${mix(g)}, ${mix(b)})`;
}

// Calls `onFile` with the first file dropped anywhere on `root` (policy imports by drag and drop).
export function onFileDrop(root, onFile) {
  root.addEventListener('dragover', (e) => e.preventDefault());
  root.addEventListener('drop', (e) => {
    e.preventDefault();
    const file = e.dataTransfer?.files?.[0];
    if (file) onFile(file);
  });
}

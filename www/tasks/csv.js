// Histories as CSV for the "Download CSV" control: every task's `historyCsv` command answers with
// `[{file, csv}]`, one file per history it keeps (a learning curve's episodes or trials), built
// here from the records the lab hands out, so the columns are the layout's field names.

// One CSV cell: numbers as JavaScript prints them (shortest round-trip form, so a value reads
// back bit for bit), booleans as 1/0, text quoted when it holds a comma, quote or line break.
export function cell(value) {
  if (value === null || value === undefined) return '';
  if (typeof value === 'boolean') return value ? '1' : '0';
  const text = String(value);
  return /[",\n\r]/.test(text) ? `"${text.replaceAll('"', '""')}"` : text;
}

// `records` (objects with the same fields) as CSV with a header row; `columns` defaults to the
// first record's fields, in order.
export function recordsToCsv(records, columns = Object.keys(records[0] ?? {})) {
  const lines = [columns.map(cell).join(',')];
  for (const record of records) lines.push(columns.map((c) => cell(record[c])).join(','));
  return `${lines.join('\n')}\n`;
}

// Reading the flat arrays the labs hand out (poses, histories, boards) by the layouts their Rust
// facades describe (`<Lab>.layout()`: `{fields: {name: offset}, length}` per record), so no page
// module keeps its own copy of a field offset or count.

// The record at `offset` of `values`, as an object by field name.
export function readRecord(values, offset, { fields }) {
  const out = {};
  for (const [name, at] of Object.entries(fields)) out[name] = values[offset + at];
  return out;
}

// Every whole record of a flat array of back-to-back records, in order.
export function readRecords(values, layout) {
  const out = [];
  for (let at = 0; at + layout.length <= values.length; at += layout.length) out.push(readRecord(values, at, layout));
  return out;
}

// The newest record of a flat array, or null when it has none.
export function lastRecord(values, layout) {
  return values.length >= layout.length ? readRecord(values, values.length - layout.length, layout) : null;
}

// A flat record laid out by `layout` from an object by field name (fields it lacks are 0): the
// inverse of readRecord, for a task that builds a lab's records itself.
export function toRecord(values, { fields, length }) {
  const out = new Array(length).fill(0);
  for (const [name, at] of Object.entries(fields)) if (values[name] !== undefined) out[at] = Number(values[name]);
  return out;
}

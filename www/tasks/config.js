// A page's config over a lab's defaults (`<Lab>.defaultConfig()`, from Rust): a view sends only
// the fields its form or the element's attributes set, and every other field, at any depth,
// keeps the lab's default. So no page module keeps its own copy of a default.

const isPlainObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v) && !ArrayBuffer.isView(v);

// `given` with its missing (or undefined) fields taken from `defaults`; a value that is not a
// plain object on either side (a number, a name, a list) replaces the default whole, and so does
// an object that shares no field with the default: another variant of a Rust enum (the Snake
// game's `map: {endless: {}}` over the default `{board: {...}}`), which must not get both keys.
export function withDefaults(defaults, given) {
  if (given === undefined) return defaults;
  if (!isPlainObject(defaults) || !isPlainObject(given)) return given;
  const keys = Object.keys(given);
  if (keys.length && !keys.some((k) => Object.hasOwn(defaults, k))) return given;
  const out = { ...defaults };
  for (const [key, value] of Object.entries(given)) out[key] = withDefaults(defaults[key], value);
  return out;
}

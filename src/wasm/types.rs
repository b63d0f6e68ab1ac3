//! The TypeScript the package's `snakelab.d.ts` needs beyond what wasm-bindgen writes for the
//! classes: the declarations generated from the crate's serde types (`generated.d.ts`, written
//! by `tests/typescript`: every config with each field's doc and default, every result object)
//! and the shape of a flat record's layout, which every facade's static `layout()` hands out.

use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const RECORD_LAYOUT: &str = r#"
/**
 * Where each named number sits in one record of a flat array (a pose, one episode of a
 * history): `array[start + fields.name]`, records `length` numbers apart.
 */
export interface RecordLayout<F extends string> {
  fields: Record<F, number>;
  length: number;
}
"#;

#[wasm_bindgen(typescript_custom_section)]
const GENERATED: &str = include_str!("generated.d.ts");

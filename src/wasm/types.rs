//! The shape of a flat record's layout, which every facade's static `layout()` hands out: the
//! TypeScript the package's `snakelab.d.ts` needs beside what wasm-bindgen writes for the
//! classes and what `examples/typescript.rs` generates from the crate's types (every config with
//! each field's doc and default, every result object, the records' field names), which
//! `scripts/build-pkg.sh` appends.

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

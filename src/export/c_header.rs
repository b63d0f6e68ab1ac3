//! A learned table as the paper deploys it: a C array and an `act(state)` function that
//! compile in an Arduino sketch (plain C99, no Arduino headers needed). On AVR the table sits in
//! flash (`PROGMEM`): in RAM, the snake game's 2048 × 3 floats would not even link for a Mega.

use crate::agent::q_table::QTable;
use crate::export::footprint::Footprint;

/// Renders `table` as a C header. `state_doc` explains the state numbering to the reader of the
/// sketch; `action_labels` name the columns; `state_code` is C placed after `act`, the functions
/// that compute the state from the robot's raw readings (empty when the sketch computes it), and
/// `state_constants` the bytes of constant tables it keeps in flash beside the Q-table.
pub fn arduino_header(
    table: &QTable,
    task: &str,
    state_doc: &str,
    action_labels: &[&str],
    state_code: &str,
    state_constants: usize,
) -> String {
    // states × actions is the length of a table in memory; four bytes each can still overflow
    // a 32-bit usize in principle, so saturate (the verdict is then "does not fit").
    let flash = (table.states * table.actions).saturating_mul(4).saturating_add(state_constants);
    let footprint = Footprint { flash, ram: 0 };
    let mut out = String::new();
    out.push_str(&format!(
        "/* Q-table learned by snakelab for task {task}: {} states x {} actions.\n",
        table.states, table.actions
    ));
    for line in state_doc.lines() {
        out.push_str(&format!(" * {line}\n"));
    }
    for (a, label) in action_labels.iter().enumerate() {
        out.push_str(&format!(" * action {a}: {label}\n"));
    }
    out.push_str(&format!(
        " * Memory: {} B of constants in flash, {} B of scratch RAM.\n\
         \x20* Arduino Mega 2560: {}.\n",
        footprint.flash,
        footprint.ram,
        footprint.mega_verdict()
    ));
    out.push_str(" */\n#ifndef SNAKELAB_QTABLE_H\n#define SNAKELAB_QTABLE_H\n\n");
    out.push_str(ROM_MACROS);
    out.push_str(&format!(
        "#define SNAKELAB_STATES {}\n#define SNAKELAB_ACTIONS {}\n\n",
        table.states, table.actions
    ));
    out.push_str(&format!(
        "static const float Q_TABLE[{}][{}] SNAKELAB_ROM = {{\n",
        table.states, table.actions
    ));
    for s in 0..table.states {
        let row: Vec<String> = table.row(s).iter().map(|v| c_float(*v)).collect();
        out.push_str(&format!("  {{{}}}, /* state {s} */\n", row.join(", ")));
    }
    out.push_str("};\n\n");
    out.push_str(
        "/* The greedy action for a state (first best on ties), or -1 for a state out of range. */\n\
         static inline int act(int state) {\n\
         \x20 if (state < 0 || state >= SNAKELAB_STATES) return -1;\n\
         \x20 int best = 0;\n\
         \x20 for (int a = 1; a < SNAKELAB_ACTIONS; ++a) {\n\
         \x20   if (SNAKELAB_FLOAT(&Q_TABLE[state][a]) > SNAKELAB_FLOAT(&Q_TABLE[state][best])) best = a;\n\
         \x20 }\n\
         \x20 return best;\n\
         }\n\n",
    );
    out.push_str(state_code);
    out.push_str("#endif\n");
    out
}

/// A float literal that round-trips through `float` (9 significant digits).
pub(crate) fn c_float(v: impl Into<f64>) -> String {
    let v = v.into() as f32;
    let s = format!("{:.9e}", v);
    // `1.000000000e2` is valid C; the `f` suffix keeps it a float constant.
    format!("{s}f")
}

/// `PROGMEM` and its reads on AVR, plain reads elsewhere; shared by every snakelab header.
pub(crate) const ROM_MACROS: &str = "\
#ifndef SNAKELAB_ROM
#if defined(__AVR__)
#include <avr/pgmspace.h>
#define SNAKELAB_ROM PROGMEM
#define SNAKELAB_FLOAT(p) pgm_read_float(p)
#define SNAKELAB_INT8(p) ((signed char)pgm_read_byte(p))
#else
#define SNAKELAB_ROM
#define SNAKELAB_FLOAT(p) (*(p))
#define SNAKELAB_INT8(p) (*(p))
#endif
#endif

";

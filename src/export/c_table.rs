//! The tabular policies as the robot runs them: the Q-table header of [`super::c_header`] plus the
//! state function from raw readings, so a sketch goes from its sensors to an action with no
//! knowledge of how states are numbered. The constants are written from the crate's own
//! (Tables I–III of the light snake, the 11-bit snake state), never retyped.

use crate::agent::q_table::QTable;
use crate::env::light_snake::{self, BODY_STATES, LIGHT_BINS, TAIL_ANGLES_DEG};
use crate::env::snake::ACTION_LABELS as SNAKE_ACTIONS;
use crate::export::c_header::{arduino_header, c_float};

fn floats(values: &[f32]) -> String {
    values.iter().map(|v| c_float(*v)).collect::<Vec<_>>().join(", ")
}

/// The light snake's 35×3 table with Table I's light binning of the CdS direction reading,
/// Table II's tail binning and Table III's tail command in degrees.
pub fn light_snake_header(table: &QTable) -> String {
    let doc = "state = light_state * 5 + tail_state: light_snake_state(x, tail_deg) computes it\n\
               from the CdS direction reading x in [0, 5] (negative when the light is out of view)\n\
               and the tail angle in degrees; tail_command_deg(tail_deg, action) is the next command";
    let code = format!(
        "/* Table I: upper bounds of light states 0..5 (state 6 is above the last). */\n\
         static const float LIGHT_BINS[{lights}] SNAKELAB_ROM = {{{bins}}};\n\
         /* Table II: the tail angle of each body state, degrees. */\n\
         static const float TAIL_ANGLES_DEG[{tails}] SNAKELAB_ROM = {{{angles}}};\n\n\
         /* Table I's light state of a direction reading x, or -1 when x < 0 (out of view). */\n\
         static inline int light_state(float x) {{\n\
         \x20 int s = 0, i;\n\
         \x20 if (x < 0.0f) return -1;\n\
         \x20 for (i = 0; i < {lights}; ++i) if (x > SNAKELAB_FLOAT(&LIGHT_BINS[i])) ++s;\n\
         \x20 return s;\n\
         }}\n\n\
         /* Table II's body state: the tail angle nearest tail_deg. */\n\
         static inline int tail_state(float tail_deg) {{\n\
         \x20 int best = 0, i;\n\
         \x20 for (i = 1; i < {tails}; ++i) {{\n\
         \x20   float d = tail_deg - SNAKELAB_FLOAT(&TAIL_ANGLES_DEG[i]);\n\
         \x20   float e = tail_deg - SNAKELAB_FLOAT(&TAIL_ANGLES_DEG[best]);\n\
         \x20   if (d * d < e * e) best = i;\n\
         \x20 }}\n\
         \x20 return best;\n\
         }}\n\n\
         /* The state of a reading and a tail angle, or -1 when the light is out of view. */\n\
         static inline int light_snake_state(float x, float tail_deg) {{\n\
         \x20 int light = light_state(x);\n\
         \x20 return light < 0 ? -1 : light * {tails} + tail_state(tail_deg);\n\
         }}\n\n\
         /* Table III: the tail command (degrees) after `action` (0: -25, 1: hold, 2: +25),\n\
         \x20* held within the outermost body states. */\n\
         static inline float tail_command_deg(float tail_deg, int action) {{\n\
         \x20 int s = tail_state(tail_deg) + action - 1;\n\
         \x20 if (s < 0) s = 0;\n\
         \x20 if (s > {last}) s = {last};\n\
         \x20 return SNAKELAB_FLOAT(&TAIL_ANGLES_DEG[s]);\n\
         }}\n\n",
        lights = LIGHT_BINS.len(),
        bins = floats(&LIGHT_BINS),
        tails = BODY_STATES,
        angles = floats(&TAIL_ANGLES_DEG),
        last = BODY_STATES - 1,
    );
    let constants = 4 * (LIGHT_BINS.len() + TAIL_ANGLES_DEG.len());
    arduino_header(table, light_snake::TASK, doc, &light_snake::ACTION_LABELS, &code, constants)
}

/// The snake game's 2048×3 table with the 11-bit state computed from the board.
pub fn snake_game_header(table: &QTable, task: &str) -> String {
    let doc = "state = snake_state(board, rows, cols, head_row, head_col, heading, food_row, food_col):\n\
               bits 0-2 danger straight/left/right, 3-6 heading up/right/down/left,\n\
               7-10 food left/right/up/down of the head (all 0 when food_row < 0)";
    let code = "\
/* Whether the head would die in cell (r, c): off the board, or a nonzero board cell (body or
 * obstacle; board is row-major, rows x cols). */
static inline int snake_blocked(const unsigned char *board, int rows, int cols, int r, int c) {
  return r < 0 || r >= rows || c < 0 || c >= cols || board[r * cols + c] != 0;
}

/* The 11-bit state. heading: 0 up (towards row 0), 1 right, 2 down, 3 left. */
static inline int snake_state(const unsigned char *board, int rows, int cols, int head_row,
                              int head_col, int heading, int food_row, int food_col) {
  static const signed char DR[4] SNAKELAB_ROM = {-1, 0, 1, 0}, DC[4] SNAKELAB_ROM = {0, 1, 0, -1};
  const int turn[3] = {0, 3, 1}; /* straight, left (anticlockwise), right */
  int s = 0, bit;
  for (bit = 0; bit < 3; ++bit) {
    int h = (heading + turn[bit]) % 4;
    int r = head_row + SNAKELAB_INT8(&DR[h]), c = head_col + SNAKELAB_INT8(&DC[h]);
    if (snake_blocked(board, rows, cols, r, c)) s |= 1 << bit;
  }
  s |= 1 << (3 + heading);
  if (food_row >= 0) {
    s |= (food_col < head_col) << 7 | (food_col > head_col) << 8;
    s |= (food_row < head_row) << 9 | (food_row > head_row) << 10;
  }
  return s;
}

";
    // DR and DC: 8 bytes of flash.
    arduino_header(table, task, doc, &SNAKE_ACTIONS, code, 8)
}

// The live link between a robot and its lab's page (examples/arduino/link/README.md has the
// protocol): the robot sends a line per sensor reading over USB serial (115200 8N1); either the
// page answers each with the lab's greedy action ("page decides"), or the page uploads its
// Q-table into the robot's RAM and the robot decides itself ("robot decides", from power-up with
// the table flashed in the header). Every decision is reported back, so the lab shows it live.
//
// One sketch for both robots: copy the lab's "Export C header" download beside it, light_snake.h
// (the light-seeking snake) or maze_q_table.h (the maze robot), and build for a Mega or an Uno.
//
// Wiring (adapt to your robot):
//  - light snake: one CdS cell per link on A0..A5, front link first, each in a divider whose
//    reading rises with light; the tail servo on pin 9, 90 degrees = straight.
//  - maze robot: three analog infrared distance sensors (Sharp GP2Y0A21, whose voltage rises as
//    an obstacle comes nearer) on A0 (left), A1 (right), A2 (ahead); a dual H-bridge with the
//    left motor on pins 8/9 and the right on 10/11 (first pin high = forward). OBSTACLE_COUNTS,
//    TURN_MS and CELL_MS are your robot's: measure them.
#if __has_include("light_snake.h")
#include <Servo.h>
#include "light_snake.h"
#define LINK_TASK "light-snake"
#define LINK_LIGHT_SNAKE 1
#elif __has_include("maze_q_table.h")
#include "maze_q_table.h"
#define LINK_TASK "maze"
#define LINK_MAZE 1
#else
#error "copy the lab's Export C header beside this sketch: light_snake.h or maze_q_table.h"
#endif
#include <string.h>

const int PROTOCOL = 1;
// How long the robot waits for the page's answer before it holds still ("timeout").
const unsigned long ANSWER_MS = 1000;
const unsigned long LONGEST_PERIOD_MS = 60000;

#if LINK_LIGHT_SNAKE
const int CELLS = 6;
const int CELL_PINS[CELLS] = {A0, A1, A2, A3, A4, A5};
const int SERVO_PIN = 9;
// Below this summed reading (0..1023 per cell) the light counts as out of view.
const long DARK = 200;
// One decision every 2.5 s, as in the paper.
unsigned long period_ms = 2500;
Servo tail;
int tail_deg = 0;
#else
const int SENSOR_PINS[3] = {A0, A1, A2};  // left, right, ahead
const int OBSTACLE_COUNTS = 300;          // about 30 cm for a GP2Y0A21 at 5 V
const int LEFT_MOTOR[2] = {8, 9};
const int RIGHT_MOTOR[2] = {10, 11};
const unsigned long TURN_MS = 600;
const unsigned long CELL_MS = 1200;
// A pause after each move before the next reading.
unsigned long period_ms = 200;
#endif

// The table the robot decides with: the flashed one until the page uploads another.
float table[SNAKELAB_STATES][SNAKELAB_ACTIONS];
bool robot_decides = true;

// One reading: the light snake's direction in thousandths (-1 out of view) and its tail angle;
// the maze robot's three obstacle bits.
struct Reading {
#if LINK_LIGHT_SNAKE
  long x_milli;
  int tail_deg;
#else
  int left, right, ahead;
#endif
};

unsigned long seq = 0;
Reading reading;
int reading_state = -1;
bool waiting = false;          // for the page's answer to reading `seq`
unsigned long asked_at = 0, next_at = 0;
char line[72];
uint8_t line_len = 0;
bool line_too_long = false;

#if LINK_LIGHT_SNAKE
// The readings' centre of mass along the six cells, x in [0, 5] (0 = front), in thousandths,
// or -1 when too dark to tell; the robot and the page both bin x_milli / 1000 as a float.
Reading read_sensors() {
  long total = 0, moment = 0;
  for (int i = 0; i < CELLS; ++i) {
    long r = analogRead(CELL_PINS[i]);
    total += r;
    moment += (long)i * r;
  }
  Reading r;
  r.tail_deg = tail_deg;
  r.x_milli = total < DARK ? -1 : (long)(5000.0f * (float)moment / ((float)(CELLS - 1) * (float)total) + 0.5f);
  return r;
}

int state_of(const Reading &r) {
  return r.x_milli < 0 ? -1 : light_snake_state((float)r.x_milli / 1000.0f, (float)r.tail_deg);
}

void print_reading(const Reading &r) {
  Serial.print(r.x_milli);
  Serial.print(' ');
  Serial.print(r.tail_deg);
}

// The action -1 holds the tail (the light out of view).
void carry_out(int action) {
  if (action < 0) return;
  tail_deg = (int)tail_command_deg((float)tail_deg, action);
  tail.write(90 + tail_deg);
}
#else
Reading read_sensors() {
  Reading r;
  r.left = analogRead(SENSOR_PINS[0]) > OBSTACLE_COUNTS;
  r.right = analogRead(SENSOR_PINS[1]) > OBSTACLE_COUNTS;
  r.ahead = analogRead(SENSOR_PINS[2]) > OBSTACLE_COUNTS;
  return r;
}

int state_of(const Reading &r) {
  return r.left << 2 | r.right << 1 | r.ahead;
}

void print_reading(const Reading &r) {
  Serial.print(r.left);
  Serial.print(' ');
  Serial.print(r.right);
  Serial.print(' ');
  Serial.print(r.ahead);
}

// Each motor forward (1), backward (-1) or stopped (0).
void drive(int left, int right) {
  digitalWrite(LEFT_MOTOR[0], left > 0);
  digitalWrite(LEFT_MOTOR[1], left < 0);
  digitalWrite(RIGHT_MOTOR[0], right > 0);
  digitalWrite(RIGHT_MOTOR[1], right < 0);
}

bool moving = false;
unsigned long stop_at = 0;

// Starts the move; loop() stops it, so the link keeps reading while the robot moves.
void carry_out(int action) {
  unsigned long ms = action == 2 ? CELL_MS : TURN_MS;
  if (action == 0) drive(-1, 1);
  else if (action == 1) drive(1, -1);
  else if (action == 2) drive(1, 1);
  else return;
  moving = true;
  stop_at = millis() + ms;
  next_at = stop_at + period_ms;
}
#endif

// The first best action of the robot's table (as the header's act()), -1 for no state.
int decide(int state) {
  if (state < 0 || state >= SNAKELAB_STATES) return -1;
  int best = 0;
  for (int a = 1; a < SNAKELAB_ACTIONS; ++a) {
    if (table[state][a] > table[state][best]) best = a;
  }
  return best;
}

void send_hello() {
  Serial.print(F("hello snakelab-link "));
  Serial.print(PROTOCOL);
  Serial.print(F(" " LINK_TASK " "));
  Serial.print(SNAKELAB_STATES);
  Serial.print(' ');
  Serial.println(SNAKELAB_ACTIONS);
}

// `d <seq> <by> <state> <action>`: the decision carried out for reading `seq`.
void decided(const char *by, int action) {
  carry_out(action);
  Serial.print(F("d "));
  Serial.print(seq);
  Serial.print(' ');
  Serial.print(by);
  Serial.print(' ');
  Serial.print(reading_state);
  Serial.print(' ');
  Serial.println(action);
  waiting = false;
#if LINK_MAZE
  if (moving) return;  // the next reading waits for the move's end (carry_out set it)
#endif
  next_at = millis() + period_ms;
}

void take_reading() {
  reading = read_sensors();
  reading_state = state_of(reading);
  ++seq;
  Serial.print(F("r "));
  Serial.print(seq);
  Serial.print(' ');
  print_reading(reading);
  Serial.println();
  if (robot_decides) {
    decided("robot", decide(reading_state));
  } else {
    waiting = true;
    asked_at = millis();
  }
}

// A decimal integer field (with an optional minus sign, at most 9 digits); false when `text`
// is not one. Written out rather than strtol, which with strtoul would take the sketch past
// the 8 KB of code the exported header allows a sketch (scripts/avr.sh checks).
bool parse_long(const char *text, long *value) {
  bool minus = text && *text == '-';
  long v = 0;
  uint8_t digits = 0;
  if (!text) return false;
  for (text += minus; *text; ++text, ++digits) {
    if (*text < '0' || *text > '9' || digits == 9) return false;
    v = 10 * v + (*text - '0');
  }
  *value = minus ? -v : v;
  return digits > 0;
}

// Exactly 8 hex digits, as 32 bits.
bool parse_bits(const char *text, uint32_t *bits) {
  uint32_t v = 0;
  uint8_t i;
  if (!text) return false;
  for (i = 0; text[i]; ++i) {
    char c = text[i];
    uint8_t d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : 16;
    if (d == 16 || i == 8) return false;
    v = v << 4 | d;
  }
  *bits = v;
  return i == 8;
}

void err(const char *what) {
  Serial.print(F("err "));
  Serial.println(what);
}

// `q <state> <hex> ...`: one row of the uploaded table, each value the 8 hex digits of its IEEE
// single bits (exact, where decimal text would round).
void table_row(char *rest) {
  long state;
  if (!parse_long(strtok(rest, " "), &state) || state < 0 || state >= SNAKELAB_STATES) {
    err("q state");
    return;
  }
  float row[SNAKELAB_ACTIONS];
  for (int a = 0; a < SNAKELAB_ACTIONS; ++a) {
    uint32_t bits;
    if (!parse_bits(strtok(NULL, " "), &bits)) {
      err("q value");
      return;
    }
    memcpy(&row[a], &bits, sizeof bits);
  }
  if (strtok(NULL, " ")) {
    err("q values");
    return;
  }
  memcpy(table[state], row, sizeof row);
  Serial.print(F("ok q "));
  Serial.println(state);
}

void handle(char *text) {
  char *word = strtok(text, " ");
  char *rest = strtok(NULL, "");
  long n, action;
  if (!word) return;
  if (!strcmp(word, "hello")) {
    send_hello();
  } else if (!strcmp(word, "mode")) {
    if (rest && !strcmp(rest, "page")) robot_decides = false;
    else if (rest && !strcmp(rest, "robot")) robot_decides = true;
    else return err("mode");
    waiting = false;  // a reading the page was asked about is dropped
    Serial.print(F("ok mode "));
    Serial.println(robot_decides ? "robot" : "page");
  } else if (!strcmp(word, "period")) {
    if (!parse_long(rest, &n) || n < 0 || n > (long)LONGEST_PERIOD_MS) return err("period");
    period_ms = (unsigned long)n;
    next_at = millis();
    Serial.print(F("ok period "));
    Serial.println(period_ms);
  } else if (!strcmp(word, "q")) {
    table_row(rest);
  } else if (!strcmp(word, "a")) {
    char *seq_text = strtok(rest, " ");
    if (!parse_long(seq_text, &n) || !parse_long(strtok(NULL, ""), &action) || action < -1 ||
        action >= SNAKELAB_ACTIONS) {
      return err("a");
    }
    // An answer to an older reading (after a timeout) is stale: dropped.
    if (waiting && (unsigned long)n == seq) decided("page", (int)action);
  } else {
    err("unknown");
  }
}

// Reads what has arrived, a line at a time, without blocking.
void read_serial() {
  while (Serial.available() > 0) {
    char c = (char)Serial.read();
    if (c == '\r') continue;
    if (c != '\n') {
      if (line_len < sizeof line - 1) line[line_len++] = c;
      else line_too_long = true;
      continue;
    }
    line[line_len] = '\0';
    if (line_too_long) err("too long");
    else handle(line);
    line_len = 0;
    line_too_long = false;
  }
}

void setup() {
  Serial.begin(115200);
  for (int s = 0; s < SNAKELAB_STATES; ++s) {
    for (int a = 0; a < SNAKELAB_ACTIONS; ++a) table[s][a] = SNAKELAB_FLOAT(&Q_TABLE[s][a]);
  }
#if LINK_LIGHT_SNAKE
  tail.attach(SERVO_PIN);
  tail.write(90);
#else
  for (int i = 0; i < 2; ++i) {
    pinMode(LEFT_MOTOR[i], OUTPUT);
    pinMode(RIGHT_MOTOR[i], OUTPUT);
  }
  drive(0, 0);
#endif
  send_hello();
  next_at = millis();
}

void loop() {
  read_serial();
  unsigned long now = millis();
#if LINK_MAZE
  if (moving && (long)(now - stop_at) >= 0) {
    drive(0, 0);
    moving = false;
  }
  if (moving) return;
#endif
  if (waiting) {
    if (now - asked_at > ANSWER_MS) decided("timeout", -1);
    return;
  }
  if ((long)(now - next_at) >= 0) take_reading();
}

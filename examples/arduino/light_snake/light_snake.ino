// The light-seeking snake of [1] on an Arduino (Mega or Uno): the learned 35x3 Q-table and the
// paper's binning come from light_snake.h, written by
//   cargo run --release --example export -- light-snake 2000 examples/arduino/light_snake
// (or the page's "Export C" button), copied beside this sketch.
//
// Wiring (adapt to your robot): one CdS cell per link on A0..A5, front link first, each in a
// divider whose reading rises with light; the tail servo on pin 9, 90 degrees = straight.
#include <Servo.h>
#include "light_snake.h"

const int CELLS = 6;
const int CELL_PINS[CELLS] = {A0, A1, A2, A3, A4, A5};
const int SERVO_PIN = 9;
// Below this summed reading (0..1023 per cell) the light counts as out of view.
const long DARK = 200;
// One decision every 2.5 s, as in the paper.
const unsigned long DECISION_MS = 2500;

Servo tail;
float tail_deg = 0.0f;

// The direction x in [0, 5]: the readings' centre of mass along the six cells (0 = front cell,
// 5 = back), as the seed's analog circuit combines them; negative when too dark to tell.
float direction_reading() {
  long total = 0, moment = 0;
  for (int i = 0; i < CELLS; ++i) {
    long r = analogRead(CELL_PINS[i]);
    total += r;
    moment += (long)i * r;
  }
  if (total < DARK) return -1.0f;
  return 5.0f * (float)moment / ((float)(CELLS - 1) * (float)total);
}

void setup() {
  Serial.begin(115200);
  tail.attach(SERVO_PIN);
  tail.write(90);
}

void loop() {
  float x = direction_reading();
  int state = light_snake_state(x, tail_deg);
  int action = act(state);
  if (action >= 0) {
    tail_deg = tail_command_deg(tail_deg, action);
    tail.write(90 + (int)tail_deg);
  }
  Serial.print("x "); Serial.print(x);
  Serial.print(" state "); Serial.print(state);
  Serial.print(" action "); Serial.print(action);
  Serial.print(" tail "); Serial.println(tail_deg);
  delay(DECISION_MS);
}

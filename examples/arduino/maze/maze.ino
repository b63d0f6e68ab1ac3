// The maze robot of [4] on an Arduino (Mega or Uno): the learned 8x3 Q-table comes from
// maze_q_table.h, the maze lab's "Export C" download, copied beside this sketch. Each decision
// reads three distance sensors, forms the paper's state (bit 2 = obstacle left, bit 1 = right,
// bit 0 = ahead, an obstacle being nearer than 30 cm) and carries out the table's action:
// turn left, turn right (90 degrees on the spot) or move one cell forward.
//
// Wiring (adapt to your robot): three HC-SR04 ultrasonic sensors, trigger/echo on pins 2/3
// (left), 4/5 (right), 6/7 (ahead); a dual H-bridge with the left motor on pins 8/9 and the
// right on 10/11 (first pin high = forward). TURN_MS and CELL_MS are what your robot takes to
// turn 90 degrees and to cross one cell; measure them.
#include "maze_q_table.h"

const int TRIGGER_PINS[3] = {2, 4, 6};  // left, right, ahead
const int ECHO_PINS[3] = {3, 5, 7};
const int LEFT_MOTOR[2] = {8, 9};
const int RIGHT_MOTOR[2] = {10, 11};
const long OBSTACLE_CM = 30;
const unsigned long TURN_MS = 600;
const unsigned long CELL_MS = 1200;

// One sensor's distance in cm, or a large value when no echo came back within 25 ms.
long distance_cm(int sensor) {
  digitalWrite(TRIGGER_PINS[sensor], LOW);
  delayMicroseconds(2);
  digitalWrite(TRIGGER_PINS[sensor], HIGH);
  delayMicroseconds(10);
  digitalWrite(TRIGGER_PINS[sensor], LOW);
  unsigned long echo_us = pulseIn(ECHO_PINS[sensor], HIGH, 25000UL);
  return echo_us == 0 ? 1000 : (long)(echo_us / 58);
}

// Each motor forward (1), backward (-1) or stopped (0).
void drive(int left, int right) {
  digitalWrite(LEFT_MOTOR[0], left > 0);
  digitalWrite(LEFT_MOTOR[1], left < 0);
  digitalWrite(RIGHT_MOTOR[0], right > 0);
  digitalWrite(RIGHT_MOTOR[1], right < 0);
}

void setup() {
  Serial.begin(115200);
  for (int i = 0; i < 3; ++i) {
    pinMode(TRIGGER_PINS[i], OUTPUT);
    pinMode(ECHO_PINS[i], INPUT);
  }
  for (int i = 0; i < 2; ++i) {
    pinMode(LEFT_MOTOR[i], OUTPUT);
    pinMode(RIGHT_MOTOR[i], OUTPUT);
  }
  drive(0, 0);
}

void loop() {
  int left = distance_cm(0) < OBSTACLE_CM;
  int right = distance_cm(1) < OBSTACLE_CM;
  int ahead = distance_cm(2) < OBSTACLE_CM;
  int state = left << 2 | right << 1 | ahead;
  int action = act(state);
  switch (action) {
    case 0: drive(-1, 1); delay(TURN_MS); break;   // turn left
    case 1: drive(1, -1); delay(TURN_MS); break;   // turn right
    default: drive(1, 1); delay(CELL_MS); break;   // one cell forward
  }
  drive(0, 0);
  Serial.print("state "); Serial.print(state);
  Serial.print(" action "); Serial.println(action);
  delay(200);
}

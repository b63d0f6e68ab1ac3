// The crawler's learned SAC actor driving five joints: crawler.h holds the (64, 64) network
// with the action scaled to the joint-rate bounds (rad/s), written by
//   cargo run --release --example export -- crawler 20000 examples/arduino/crawler
// (or the page's "Export C" button); rename crawler_int8.h to crawler.h for the 8-bit weights.
// The header states its flash and RAM need and whether it fits this board.
//
// Wiring (adapt to your robot): joint i's angle sensor (a potentiometer, 0..1023 over
// -90..90 degrees) on A0..A4, front joint first; joint i's motor as a continuous-rotation servo on
// pins 2..6, 1500 us = stop, +-500 us = +-1 rad/s.
#include <Servo.h>
#include "crawler.h"

const int JOINTS = 5;
const int ANGLE_PINS[JOINTS] = {A0, A1, A2, A3, A4};
const int MOTOR_PINS[JOINTS] = {2, 3, 4, 5, 6};
// One action every 0.5 s, as in the environment.
const unsigned long ACTION_MS = 500;

Servo motors[JOINTS];
float observation[CRAWLER_OBSERVATIONS];
float action[CRAWLER_ACTIONS];
float last_angle[JOINTS];

float joint_angle(int i) {
  return ((float)analogRead(ANGLE_PINS[i]) / 1023.0f - 0.5f) * 3.14159265f;
}

void setup() {
  Serial.begin(115200);
  for (int i = 0; i < JOINTS; ++i) {
    motors[i].attach(MOTOR_PINS[i]);
    motors[i].writeMicroseconds(1500);
    last_angle[i] = joint_angle(i);
  }
}

void loop() {
  // Angles first; with the environment's joint-rate option the rates follow.
  for (int i = 0; i < JOINTS; ++i) {
    float angle = joint_angle(i);
    observation[i] = angle;
#if CRAWLER_OBSERVATIONS > 5
    observation[JOINTS + i] = (angle - last_angle[i]) * 1000.0f / (float)ACTION_MS;
#endif
    last_angle[i] = angle;
  }
  unsigned long start = micros();
  crawler_act(observation, action);
  unsigned long took = micros() - start;
  for (int i = 0; i < JOINTS; ++i) {
    motors[i].writeMicroseconds(1500 + (int)(500.0f * action[i]));
  }
  Serial.print("inference us ");
  Serial.println(took);
  delay(ACTION_MS);
}

// The part of the Arduino Servo library's interface the sketches in examples/arduino/ use, so
// scripts/avr.sh can build them: Debian packages the Arduino AVR core (arduino-core-avr) but
// not its Servo library. Written for this build, not the Arduino library's code: pulses of
// 544..2400 us, one servo after another, every 20 ms, timed by Timer1 (which the sketches leave
// alone). An IDE build of a sketch uses the real library instead; its flash and RAM differ a
// little (BENCHMARKS.md, "Deployment").
#ifndef SNAKELAB_SERVO_H
#define SNAKELAB_SERVO_H

#include <stdint.h>

class Servo {
 public:
  // Starts pulses on `pin` (at 1500 us until written); returns the servo's slot, or 255 when
  // all SERVO_SLOTS are taken.
  uint8_t attach(int pin);
  // The angle 0..180 degrees as a pulse width.
  void write(int degrees);
  // The pulse width in microseconds, held within 544..2400.
  void writeMicroseconds(int us);

 private:
  uint8_t slot_ = 255;
};

#endif

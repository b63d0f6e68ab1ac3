// See Servo.h. Timer1 runs at F_CPU / 8 (two ticks per microsecond at 16 MHz); its compare-A
// interrupt ends one servo's pulse and starts the next, and after the last waits out the 20 ms
// frame.
#include "Servo.h"

#include <Arduino.h>
#include <avr/interrupt.h>

namespace {

const uint8_t SERVO_SLOTS = 12;
const int SHORTEST_US = 544, LONGEST_US = 2400, CENTRE_US = 1500;
const uint16_t TICKS_PER_US = F_CPU / 8000000UL;
const uint16_t FRAME_TICKS = 20000U * TICKS_PER_US;

uint8_t pins[SERVO_SLOTS];
volatile uint16_t pulse_ticks[SERVO_SLOTS];
volatile uint8_t attached = 0;
// The slot whose pulse is high, or `attached` while the frame's tail is waited out.
volatile uint8_t current = 0;

}  // namespace

ISR(TIMER1_COMPA_vect) {
  if (current < attached) digitalWrite(pins[current], LOW);
  if (current < attached && ++current < attached) {
    digitalWrite(pins[current], HIGH);
    OCR1A = TCNT1 + pulse_ticks[current];
  } else if (current == attached && TCNT1 < FRAME_TICKS) {
    current = attached + 1;
    OCR1A = FRAME_TICKS;
  } else {
    // A new frame: the first servo's pulse starts now.
    TCNT1 = 0;
    current = 0;
    digitalWrite(pins[0], HIGH);
    OCR1A = pulse_ticks[0];
  }
}

uint8_t Servo::attach(int pin) {
  if (attached >= SERVO_SLOTS) return 255;
  uint8_t sreg = SREG;
  cli();
  slot_ = attached;
  pins[slot_] = (uint8_t)pin;
  pulse_ticks[slot_] = CENTRE_US * TICKS_PER_US;
  pinMode(pin, OUTPUT);
  if (attached++ == 0) {
    TCCR1A = 0;
    TCCR1B = 1 << CS11;
    TCNT1 = 0;
    current = 1;  // past the only slot: the next interrupt starts a frame
    OCR1A = 100;
    TIFR1 = 1 << OCF1A;
    TIMSK1 |= 1 << OCIE1A;
  }
  SREG = sreg;
  return slot_;
}

void Servo::write(int degrees) {
  degrees = constrain(degrees, 0, 180);
  writeMicroseconds(SHORTEST_US + (long)degrees * (LONGEST_US - SHORTEST_US) / 180);
}

void Servo::writeMicroseconds(int us) {
  if (slot_ >= SERVO_SLOTS) return;
  uint16_t ticks = (uint16_t)constrain(us, SHORTEST_US, LONGEST_US) * TICKS_PER_US;
  uint8_t sreg = SREG;
  cli();
  pulse_ticks[slot_] = ticks;
  SREG = sreg;
}

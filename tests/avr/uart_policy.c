/* The AVR side of the simavr check (scripts/avr.sh): an exported policy header (policy.h) in a
 * bare avr-libc program that, per decision, sends 'R' (ready), reads one observation's bytes from
 * UART0, decides, and sends the answer's bytes back. Pin B0 is high exactly while it decides, so
 * the simavr host (simavr_host.c) counts the cycles of the decision alone, not the UART's.
 * Floats cross the UART as their 4 little-endian bytes: the AVR's float is IEEE single, so
 * nothing is lost either way.
 *
 * Built with one of HARNESS_MAZE (1 byte in: the sensor state; 1 byte out: act(state)),
 * HARNESS_LIGHT_SNAKE (x and the tail angle in; state, action and the tail command out) or
 * HARNESS_SQUASHED with POLICY=<prefix> and POLICY_UP=<PREFIX> (a SAC actor: the observation
 * in, the scaled action out). */
#include <avr/io.h>
#include <stdint.h>
#include <string.h>

#include "policy.h"

#define BAUD 115200UL

static void uart_init(void) {
  /* Double speed: 16 MHz / (8 * (16 + 1)) = 117,647 baud, 2.1 % from 115,200. */
  UCSR0A = 1 << U2X0;
  UBRR0 = (uint16_t)(F_CPU / (8UL * BAUD) - 1UL);
  UCSR0B = (1 << RXEN0) | (1 << TXEN0);
  UCSR0C = 3 << UCSZ00;
}

static void send(const void *bytes, uint8_t n) {
  const uint8_t *p = (const uint8_t *)bytes;
  while (n--) {
    while (!(UCSR0A & (1 << UDRE0))) {
    }
    UDR0 = *p++;
  }
}

static void receive(void *bytes, uint8_t n) {
  uint8_t *p = (uint8_t *)bytes;
  while (n--) {
    while (!(UCSR0A & (1 << RXC0))) {
    }
    *p++ = UDR0;
  }
}

#define DECIDING_START() (PORTB |= 1 << PORTB0)
#define DECIDING_END() (PORTB &= (uint8_t)~(1 << PORTB0))

#if defined(HARNESS_MAZE)
static void decide(void) {
  uint8_t state;
  int8_t action;
  receive(&state, 1);
  DECIDING_START();
  action = (int8_t)act(state);
  DECIDING_END();
  send(&action, 1);
}
#elif defined(HARNESS_LIGHT_SNAKE)
static void decide(void) {
  float reading[2], tail;
  int8_t answer[2];
  int state, action;
  receive(reading, sizeof reading);
  tail = reading[1];
  DECIDING_START();
  state = light_snake_state(reading[0], reading[1]);
  action = act(state);
  if (action >= 0) tail = tail_command_deg(reading[1], action);
  DECIDING_END();
  answer[0] = (int8_t)state;
  answer[1] = (int8_t)action;
  send(answer, 2);
  send(&tail, sizeof tail);
}
#elif defined(HARNESS_SQUASHED)
#define JOIN(a, b) a##b
#define NAMED(a, b) JOIN(a, b)
static void decide(void) {
  static float observation[NAMED(POLICY_UP, _OBSERVATIONS)];
  static float action[NAMED(POLICY_UP, _ACTIONS)];
  receive(observation, sizeof observation);
  DECIDING_START();
  NAMED(POLICY, _act)(observation, action);
  DECIDING_END();
  send(action, sizeof action);
}
#else
#error "define HARNESS_MAZE, HARNESS_LIGHT_SNAKE or HARNESS_SQUASHED"
#endif

int main(void) {
  uart_init();
  DDRB |= 1 << DDB0;
  for (;;) {
    send("R", 1);
    decide();
  }
}

/* The host side of the simavr check (scripts/avr.sh): runs an AVR program built from
 * uart_policy.c in simavr's ATmega model (libsimavr), feeds it the recorded observations over
 * UART0 one decision at a time (after each 'R' it sends), writes the answers it sends back to a
 * file, and reports the cycles each decision took (pin B0 high to low) and the deepest the stack
 * went (the lowest stack pointer after any instruction).
 *
 *   simavr_host FIRMWARE.elf MCU IN_BYTES OUT_BYTES OBSERVATIONS.in ANSWERS.out
 *
 * Prints (after simavr's own "Loaded ..." lines) `decisions N cycles_min A cycles_median B cycles_max C stack_bytes S`. Exits non-zero
 * when the firmware stops, crashes or runs past a cycle budget before answering every one. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "avr_ioport.h"
#include "avr_uart.h"
#include "sim_avr.h"
#include "sim_core.h"
#include "sim_elf.h"
#include "sim_irq.h"
#include "simavr_load.h"

/* simavr's UART input FIFO holds 64 bytes; an observation must fit at once. */
#define MOST_IN_BYTES 60
/* Far beyond any policy here: 200 decisions of a (64, 64) network take ~0.3 G cycles. */
#define CYCLE_BUDGET 4000000000ULL

struct run {
  avr_t *avr;
  size_t in_bytes, out_bytes, decisions;
  const uint8_t *input;
  uint8_t *answers;
  size_t sent, answered, answer_bytes;
  int awaiting_ready, send_pending, deciding;
  avr_cycle_count_t started;
  avr_cycle_count_t *cycles;
  size_t timed;
};

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param) {
  struct run *r = param;
  (void)irq;
  if (r->awaiting_ready) {
    if (value != 'R') {
      fprintf(stderr, "simavr_host: expected 'R' from the firmware, got 0x%02x\n", value);
      exit(1);
    }
    r->awaiting_ready = 0;
    r->send_pending = r->sent < r->decisions;
    return;
  }
  if (r->answered < r->decisions) r->answers[r->answered * r->out_bytes + r->answer_bytes] = (uint8_t)value;
  if (++r->answer_bytes == r->out_bytes) {
    r->answer_bytes = 0;
    r->answered++;
    r->awaiting_ready = 1;
  }
}

static void on_deciding_pin(struct avr_irq_t *irq, uint32_t value, void *param) {
  struct run *r = param;
  (void)irq;
  /* simavr also reports the pin low at start-up: only a fall after a rise ends a decision. */
  if (value) {
    r->started = r->avr->cycle;
    r->deciding = 1;
  } else if (r->deciding && r->timed < r->decisions) {
    r->cycles[r->timed++] = r->avr->cycle - r->started;
    r->deciding = 0;
  }
}

static int by_value(const void *a, const void *b) {
  avr_cycle_count_t x = *(const avr_cycle_count_t *)a, y = *(const avr_cycle_count_t *)b;
  return (x > y) - (x < y);
}

static uint8_t *read_all(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  uint8_t *bytes;
  long size;
  if (!f || fseek(f, 0, SEEK_END) || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET)) {
    perror(path);
    exit(2);
  }
  bytes = malloc((size_t)size + 1);
  if (!bytes || fread(bytes, 1, (size_t)size, f) != (size_t)size) {
    perror(path);
    exit(2);
  }
  fclose(f);
  *len = (size_t)size;
  return bytes;
}

int main(int argc, char **argv) {
  struct run r;
  size_t input_len;
  uint16_t lowest_sp;
  avr_irq_t *uart_in;
  FILE *out;
  if (argc != 7) {
    fprintf(stderr, "usage: simavr_host FIRMWARE.elf MCU IN_BYTES OUT_BYTES OBSERVATIONS.in ANSWERS.out\n");
    return 2;
  }
  memset(&r, 0, sizeof r);
  r.in_bytes = strtoul(argv[3], NULL, 10);
  r.out_bytes = strtoul(argv[4], NULL, 10);
  r.input = read_all(argv[5], &input_len);
  if (r.in_bytes == 0 || r.in_bytes > MOST_IN_BYTES || r.out_bytes == 0 || input_len % r.in_bytes) {
    fprintf(stderr, "simavr_host: %zu input bytes are not whole records of %s (1..%d) bytes\n",
            input_len, argv[3], MOST_IN_BYTES);
    return 2;
  }
  r.decisions = input_len / r.in_bytes;
  r.answers = calloc(r.decisions, r.out_bytes);
  r.cycles = calloc(r.decisions, sizeof *r.cycles);
  r.awaiting_ready = 1;

  r.avr = load_firmware(argv[1], argv[2]);
  avr_irq_register_notify(avr_io_getirq(r.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          on_uart_byte, &r);
  avr_irq_register_notify(avr_io_getirq(r.avr, AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN0),
                          on_deciding_pin, &r);
  uart_in = avr_io_getirq(r.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);

  lowest_sp = _avr_sp_get(r.avr);
  while (r.answered < r.decisions) {
    int state = avr_run(r.avr);
    uint16_t sp = _avr_sp_get(r.avr);
    if (sp < lowest_sp) lowest_sp = sp;
    if (state == cpu_Done || state == cpu_Crashed) {
      fprintf(stderr, "simavr_host: the firmware stopped after %zu answers\n", r.answered);
      return 1;
    }
    if (r.avr->cycle > CYCLE_BUDGET) {
      fprintf(stderr, "simavr_host: past %llu cycles with %zu answers\n", CYCLE_BUDGET, r.answered);
      return 1;
    }
    if (r.send_pending) {
      size_t i;
      r.send_pending = 0;
      for (i = 0; i < r.in_bytes; ++i) avr_raise_irq(uart_in, r.input[r.sent * r.in_bytes + i]);
      r.sent++;
    }
  }
  if (r.timed != r.decisions) {
    fprintf(stderr, "simavr_host: %zu decisions timed of %zu\n", r.timed, r.decisions);
    return 1;
  }
  out = fopen(argv[6], "wb");
  if (!out || fwrite(r.answers, r.out_bytes, r.decisions, out) != r.decisions || fclose(out)) {
    perror(argv[6]);
    return 2;
  }
  qsort(r.cycles, r.decisions, sizeof *r.cycles, by_value);
  printf("decisions %zu cycles_min %llu cycles_median %llu cycles_max %llu stack_bytes %u\n",
         r.decisions, (unsigned long long)r.cycles[0],
         (unsigned long long)r.cycles[r.decisions / 2],
         (unsigned long long)r.cycles[r.decisions - 1], (unsigned)(r.avr->ramend - lowest_sp));
  return 0;
}

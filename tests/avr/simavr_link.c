/* The simulated robot of the link tests (tests/avr/link*.test.mjs): runs the link firmware
 * (examples/arduino/link/link.ino, built by scripts/avr.sh) in simavr's ATmega model in real
 * time, its UART0 on a pseudo-terminal (simavr's own uart_pty part, which paces the bytes into
 * the UART as its FIFO allows), so a serial client (the `serialport` npm package, a WebSocket
 * bridge to the page) talks to it as to a robot on USB. The robot's world is six analog inputs
 * A0..A5: after each reading line the firmware sends (`r ...`), the host puts new seeded random
 * voltages on them, a reading in seven too dark for the light snake to see the light.
 *
 *   simavr_link FIRMWARE.elf MCU SEED
 *
 * Prints `pty /dev/pts/N` once the terminal is there, then runs until SIGTERM or SIGINT, when
 * it says on stderr how much simulated time it ran in how much wall time; exits non-zero if the
 * firmware stops or crashes. */
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <time.h>

#include "avr_adc.h"
#include "sim_avr.h"
#include "sim_irq.h"
#include "simavr_load.h"
#include "uart_pty.h"

#define INPUTS 6
#define HZ 16000000ULL
/* How often (in cycles: 1 ms simulated) the host holds the simulation back to real time. */
#define PACE_CYCLES 16000ULL

struct world {
  avr_t *avr;
  uint32_t rng;
  int line_start, reading_line;
};

/* xorshift32: the same voltages for the same seed, run after run. */
static uint32_t next_random(struct world *w) {
  w->rng ^= w->rng << 13;
  w->rng ^= w->rng >> 17;
  w->rng ^= w->rng << 5;
  return w->rng;
}

/* A light somewhere along the six cells (its centre anywhere in [0, 5], its spread 0.6 to 3
 * cells) over a little noise, so the light snake's x visits every light state; one reading in
 * seven is dark. The maze robot's sensors (A0..A2) read obstacles as the voltages fall. */
static void new_voltages(struct world *w) {
  int dark = next_random(w) % 7 == 0, i;
  double centre = (double)(next_random(w) % 5001) / 1000.0;
  double spread = 0.6 + (double)(next_random(w) % 2401) / 1000.0;
  for (i = 0; i < INPUTS; ++i) {
    double near = 1.0 - (i > centre ? i - centre : centre - i) / spread;
    uint32_t mv = (dark ? 0 : near > 0.0 ? (uint32_t)(4800.0 * near) : 0) + next_random(w) % 100;
    avr_raise_irq(avr_io_getirq(w->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + i), mv);
  }
}

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param) {
  struct world *w = param;
  (void)irq;
  if (w->line_start) w->reading_line = value == 'r';
  w->line_start = value == '\n';
  if (w->line_start && w->reading_line) new_voltages(w);
}

static volatile sig_atomic_t stopping;

static void on_signal(int signal) {
  (void)signal;
  stopping = 1;
}

static double wall_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
  static uart_pty_t pty;
  struct world w;
  avr_cycle_count_t paced = 0;
  double started;
  if (argc != 4) {
    fprintf(stderr, "usage: simavr_link FIRMWARE.elf MCU SEED\n");
    return 2;
  }
  w.avr = load_firmware(argv[1], argv[2]);
  w.rng = (uint32_t)strtoul(argv[3], NULL, 10) | 1u;
  w.line_start = 1;
  w.reading_line = 0;
  new_voltages(&w);
  uart_pty_init(w.avr, &pty);
  uart_pty_connect(&pty, '0');
  avr_irq_register_notify(avr_io_getirq(w.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          on_uart_byte, &w);
  printf("pty %s\n", pty.pty.slavename);
  fflush(stdout);
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  started = wall_seconds();
  while (!stopping) {
    int state = avr_run(w.avr);
    if (state == cpu_Done || state == cpu_Crashed) {
      fprintf(stderr, "simavr_link: the firmware stopped at cycle %llu\n",
              (unsigned long long)w.avr->cycle);
      return 1;
    }
    if (w.avr->cycle - paced >= PACE_CYCLES) {
      /* Real time: the firmware's millis() and the UART's baud rate are the robot's own. */
      double ahead = (double)w.avr->cycle / (double)HZ - (wall_seconds() - started);
      paced = w.avr->cycle;
      if (ahead > 0.001) {
        struct timespec pause = {0, (long)(ahead * 1e9)};
        nanosleep(&pause, NULL);
      }
    }
  }
  /* How closely the simulation kept to real time (behind it, the robot's figures are slow). */
  fprintf(stderr, "simavr_link: simulated %.3f s in %.3f s\n", (double)w.avr->cycle / (double)HZ,
          wall_seconds() - started);
  return 0;
}

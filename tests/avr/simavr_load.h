/* Shared by the simavr hosts (simavr_host.c, simavr_link.c): an AVR program loaded into
 * simavr's model of an ATmega at 16 MHz, with AVcc and AREF at 5 V (so analogRead reads the
 * millivolts a host puts on an ADC input) and UART0's echo to stdout off (the hosts read UART0
 * themselves). Exits with status 2 when the program or the model cannot be had. */
#ifndef SIMAVR_LOAD_H
#define SIMAVR_LOAD_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "avr_uart.h"
#include "sim_avr.h"
#include "sim_elf.h"

static avr_t *load_firmware(const char *path, const char *mcu) {
  elf_firmware_t firmware;
  uint32_t flags = 0;
  avr_t *avr;
  memset(&firmware, 0, sizeof firmware);
  if (elf_read_firmware(path, &firmware)) {
    fprintf(stderr, "simavr: cannot read %s\n", path);
    exit(2);
  }
  snprintf(firmware.mmcu, sizeof firmware.mmcu, "%s", mcu);
  firmware.frequency = 16000000;
  firmware.avcc = firmware.aref = 5000;
  avr = avr_make_mcu_by_name(firmware.mmcu);
  if (!avr) {
    fprintf(stderr, "simavr: simavr has no model of %s\n", mcu);
    exit(2);
  }
  avr_init(avr);
  avr->log = LOG_ERROR;
  avr_load_firmware(avr, &firmware);
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~AVR_UART_FLAG_STDIO;
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  return avr;
}

#endif

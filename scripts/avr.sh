#!/usr/bin/env bash
# The exported policies on the real AVR toolchain (issue 28, items 1-2), run by scripts/test.sh:
#  1. Installs Debian's gcc-avr, avr-libc, arduino-core-avr, simavr and libsimavr-dev (skipped
#     when installed). Builds the Arduino AVR core from the package's sources (no IDE), then the
#     light-snake (Mega and Uno), maze and crawler (float and int8) sketches of examples/arduino/
#     with headers exported by Rust (examples/avr_policies.rs), and a UART harness
#     (tests/avr/uart_policy.c) per policy. Prints avr-size's text/data/bss beside each header's
#     own flash/RAM statement, and fails when a build does not fit its board (boards.txt's
#     upload.maximum_size and maximum_data_size), or when a header says "fits" and
#       - the policy's own arrays (avr-nm) take more flash or RAM than the header states, or
#       - the rest of the program (core, sketch, forward pass) takes more flash than the header's
#         allowance for code (its reserve less the 8 KB bootloader boards.txt leaves out), or more
#         static RAM (plus the stack measured in simavr, for the harnesses) than its allowance
#         for stack and sketch.
#  2. Runs each harness in simavr (tests/avr/simavr_host.c on libsimavr) on 200 recorded
#     observations and checks the answers against Rust's (avr_policies check: tables exactly,
#     floats within 1e-5, int8 within its stated error); prints cycles per decision, decisions
#     per second at 16 MHz and the stack's peak.
#
#   scripts/avr.sh                 everything above
#   SNAKELAB_AVR_PERTURB=weight scripts/avr.sh
#                                  the crawler harness gets a header whose first weight is
#                                  changed: the simavr check must fail
#   SNAKELAB_AVR_PERTURB=estimate scripts/avr.sh
#                                  the crawler sketch gets a header stating 1 KB less flash
#                                  than its arrays take: the size check must fail
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(gcc-avr avr-libc arduino-core-avr simavr libsimavr-dev)
missing=()
for package in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed' ||
    missing+=("$package")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "avr: installing Debian ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

ARDUINO=/usr/share/arduino/hardware/arduino/avr
OUT=target/avr
POLICIES=$OUT/policies
mkdir -p "$OUT"

nice cargo run --quiet --example avr_policies -- write "$POLICIES"

# A board's value from boards.txt (the Mega's cpu menu holds the 2560's own values).
board_value() { # board key
  sed -n "s/^$1\.\(menu\.cpu\.atmega2560\.\)\?$2=//p" "$ARDUINO/boards.txt" | head -1
}
ARDUINO_VERSION=10807
# MCU, variant and board macro per board, from boards.txt.
declare -A MCU VARIANT BOARD
for board in mega uno; do
  MCU[$board]=$(board_value "$board" build.mcu)
  VARIANT[$board]=$(board_value "$board" build.variant)
  BOARD[$board]=$(board_value "$board" build.board)
done

# platform.txt's flags, as the IDE passes them; board_flags BOARD sets BOARD_FLAGS.
board_flags() { # board
  BOARD_FLAGS=("-mmcu=${MCU[$1]}" -DF_CPU=16000000L "-DARDUINO=$ARDUINO_VERSION"
    "-DARDUINO_${BOARD[$1]}" -DARDUINO_ARCH_AVR "-I$ARDUINO/cores/arduino"
    "-I$ARDUINO/variants/${VARIANT[$1]}")
}
C_FLAGS=(-c -g -Os -std=gnu11 -ffunction-sections -fdata-sections -flto -fno-fat-lto-objects)
# The core's WString.cpp wants <float.h>'s DECIMAL_DIG, which gcc-avr 5.4 defines for C++17
# only: give it the compiler's own value (the core expects the IDE's newer avr-gcc).
CPP_FLAGS=(-c -g -Os -std=gnu++11 -fpermissive -fno-exceptions -ffunction-sections
  -fdata-sections -fno-threadsafe-statics -Wno-error=narrowing -flto -DDECIMAL_DIG=__DECIMAL_DIG__)
S_FLAGS=(-c -g -x assembler-with-cpp -flto)
# shellcheck disable=SC2054 # the comma belongs to -Wl
LINK_FLAGS=(-w -Os -g -flto -fuse-linker-plugin -Wl,--gc-sections)

# Warnings off (the IDE's default, -w) unless WARNINGS names others.
compile() { # board source object [extra flags...]
  local board=$1 source=$2 object=$3
  shift 3
  board_flags "$board"
  local warnings
  read -ra warnings <<<"${WARNINGS:--w}"
  case $source in
    *.c) nice avr-gcc "${C_FLAGS[@]}" "${warnings[@]}" "${BOARD_FLAGS[@]}" "$@" "$source" -o "$object" ;;
    *.cpp) nice avr-g++ "${CPP_FLAGS[@]}" "${warnings[@]}" "${BOARD_FLAGS[@]}" "$@" "$source" -o "$object" ;;
    *.S) nice avr-gcc "${S_FLAGS[@]}" "${warnings[@]}" "${BOARD_FLAGS[@]}" "$@" "$source" -o "$object" ;;
  esac
}

# The Arduino core as the IDE archives it, once per board and set of flags.
core() { # board -> path of core.a
  board_flags "$1"
  local dir
  dir=$OUT/core-$1-$(echo "${C_FLAGS[*]} ${CPP_FLAGS[*]} ${S_FLAGS[*]} ${BOARD_FLAGS[*]}" |
    md5sum | cut -c1-8)
  if [ ! -f "$dir/core.a" ]; then
    mkdir -p "$dir"
    for source in "$ARDUINO"/cores/arduino/*.{c,cpp,S}; do
      compile "$1" "$source" "$dir/$(basename "$source").o"
    done
    avr-gcc-ar rcs "$dir/core.a" "$dir"/*.o
  fi
  echo "$dir/core.a"
}

# A header's own statement: "flash ram verdict" ("- - none" for a header that states none).
stated() { # header
  local memory verdict
  memory=$(sed -n 's/.*Memory: \([0-9]*\) B of constants in flash, \([0-9]*\) B of scratch RAM.*/\1 \2/p' "$1")
  verdict=$(sed -n 's/.*Arduino Mega 2560: \([a-z]*\).*/\1/p' "$1")
  echo "${memory:-- -} ${verdict:-none}"
}

# The header's allowances: flash for code (its reserve less the bootloader), RAM for stack and
# sketch, from its own words.
allowances() { # header -> "code_flash stack_ram"
  local reserve ram
  reserve=$(sed -n 's/.*left after \([0-9]*\) B for bootloader and code.*/\1/p' "$1")
  ram=$(sed -n 's/.*left after \([0-9]*\) B for stack and sketch.*/\1/p' "$1")
  local bootloader=$((256 * 1024 - $(board_value mega upload.maximum_size)))
  echo "$((reserve - bootloader)) $ram"
}

# Bytes the symbols matching `pattern` take in flash and in RAM ("flash ram"): avr-nm's sizes,
# flash for .text (PROGMEM), RAM for .data/.bss/.rodata (which AVR keeps in RAM).
symbol_bytes() { # elf pattern
  avr-nm -S -t d "$1" | awk -v pattern="$2" '
    NF == 4 && $4 ~ pattern {
      size = $2 + 0
      if ($3 ~ /[tT]/) flash += size; else ram += size
    }
    END { printf "%d %d\n", flash, ram }'
}

FAILED=0
fail() {
  echo "avr: FAIL: $*"
  FAILED=1
}
printf '| build | board | text B | data B | bss B | flash used / limit | static RAM / limit | header states flash, RAM, verdict | policy arrays flash, RAM (avr-nm) | stack (simavr) |\n'
printf '|---|---|---|---|---|---|---|---|---|---|\n'

# Checks a linked ELF against its board and its header, and prints its table row.
report() { # name board elf header symbol-pattern stack-or-dash
  local name=$1 board=$2 elf=$3 header=$4 pattern=$5 stack=$6
  local text data bss
  read -r text data bss < <(avr-size -A "$elf" | awk '
    $1 == ".text" { t = $2 } $1 == ".data" { d = $2 } $1 == ".bss" { b = $2 }
    END { print t + 0, d + 0, b + 0 }')
  local flash_limit ram_limit
  flash_limit=$(board_value "$board" upload.maximum_size)
  ram_limit=$(board_value "$board" upload.maximum_data_size)
  local flash=$((text + data)) ram=$((data + bss))
  local est_flash est_ram verdict
  read -r est_flash est_ram verdict < <(stated "$header")
  local real_flash real_ram
  read -r real_flash real_ram < <(symbol_bytes "$elf" "$pattern")
  printf '| %s | %s | %d | %d | %d | %d / %d | %d / %d | %s, %s, %s | %d, %d | %s |\n' \
    "$name" "${MCU[$board]}" "$text" "$data" "$bss" "$flash" "$flash_limit" "$ram" "$ram_limit" \
    "$est_flash" "$est_ram" "$verdict" "$real_flash" "$real_ram" "$stack"
  [ "$flash" -le "$flash_limit" ] || fail "$name: $flash B of flash, the ${MCU[$board]} has $flash_limit"
  [ "$ram" -le "$ram_limit" ] || fail "$name: $ram B of static RAM, the ${MCU[$board]} has $ram_limit"
  if [ "$verdict" = fits ] && [ "$board" = mega ]; then
    local code_allowance ram_allowance
    read -r code_allowance ram_allowance < <(allowances "$header")
    [ "$real_flash" -le "$est_flash" ] ||
      fail "$name: the policy's arrays take $real_flash B of flash, its header states $est_flash"
    [ "$real_ram" -le "$est_ram" ] ||
      fail "$name: the policy's arrays take $real_ram B of RAM, its header states $est_ram"
    local code=$((flash - real_flash)) rest_ram=$((ram - real_ram + ${stack/-/0}))
    [ "$code" -le "$code_allowance" ] ||
      fail "$name: $code B of code, past the header's $code_allowance B allowance"
    [ "$rest_ram" -le "$ram_allowance" ] ||
      fail "$name: $rest_ram B of RAM for stack and sketch, past the header's $ram_allowance B"
  fi
}

# The policy's own arrays in avr-nm: a network's `prefix_*`, a table's Q_TABLE and state tables
# (in a sketch, C++ names them `_ZL<length><name>`, being `static`).
pattern_for() { # prefix-or-dash
  if [ "$1" = - ]; then
    echo '^(_ZL[0-9]+)?(Q_TABLE|LIGHT_BINS|TAIL_ANGLES_DEG)$'
  else
    echo "^(_ZL[0-9]+)?$1_"
  fi
}

# A sketch of examples/arduino/ with `header` copied in as `as`, linked with the core and the
# build's Servo (tests/avr/servo).
sketch() { # name board sketch-dir header as prefix-or-dash
  local name=$1 board=$2 src=$3 header=$4 as=$5 prefix=$6
  local dir=$OUT/sketch-$name
  rm -rf "$dir"
  mkdir -p "$dir"
  cp "$header" "$dir/$as"
  if [ "${SNAKELAB_AVR_PERTURB:-}" = estimate ] && [ "$name" = crawler ]; then
    # The header understating its flash by 1 KB: the size check must then fail.
    local stated_flash
    stated_flash=$(stated "$header" | cut -d' ' -f1)
    sed -i "s/Memory: $stated_flash B/Memory: $((stated_flash - 1024)) B/" "$dir/$as"
    header=$dir/$as
  fi
  local ino
  ino=$(basename "$src").ino
  # What the IDE does to an .ino: Arduino.h first (these sketches declare before use).
  { echo '#include <Arduino.h>'; echo "#line 1 \"$ino\""; cat "$src/$ino"; } >"$dir/sketch.cpp"
  compile "$board" "$dir/sketch.cpp" "$dir/sketch.o" "-I$dir" -Itests/avr/servo
  compile "$board" tests/avr/servo/Servo.cpp "$dir/servo.o" -Itests/avr/servo
  nice avr-gcc "${LINK_FLAGS[@]}" "-mmcu=${MCU[$board]}" -o "$dir/sketch.elf" "$dir/sketch.o" \
    "$dir/servo.o" "$(core "$board")" -lm
  report "sketch $name" "$board" "$dir/sketch.elf" "$header" "$(pattern_for "$prefix")" -
}

sketch light_snake mega examples/arduino/light_snake "$POLICIES/light_snake.h" light_snake.h -
sketch light_snake_uno uno examples/arduino/light_snake "$POLICIES/light_snake.h" light_snake.h -
sketch maze mega examples/arduino/maze "$POLICIES/maze.h" maze_q_table.h -
sketch crawler mega examples/arduino/crawler "$POLICIES/crawler.h" crawler.h crawler
sketch crawler_int8 mega examples/arduino/crawler "$POLICIES/crawler_int8.h" crawler.h crawler
# The live link's firmware, for each lab (tests/avr/link*.test.mjs run it in simavr_link).
sketch link_light_snake mega examples/arduino/link "$POLICIES/light_snake.h" light_snake.h -
sketch link_maze mega examples/arduino/link "$POLICIES/maze.h" maze_q_table.h -

# The simavr host, against the package's libsimavr.
HOST=$OUT/simavr_host
if [ ! -x "$HOST" ] || [ tests/avr/simavr_host.c -nt "$HOST" ] || [ tests/avr/simavr_load.h -nt "$HOST" ]; then
  cc -std=c99 -O2 -Wall -Wextra -Werror -I/usr/include/simavr -o "$HOST" tests/avr/simavr_host.c -lsimavr
fi
# The link tests' simulated robot, on its UART's pseudo-terminal (libsimavrparts' uart_pty).
LINK_HOST=$OUT/simavr_link
if [ ! -x "$LINK_HOST" ] || [ tests/avr/simavr_link.c -nt "$LINK_HOST" ] || [ tests/avr/simavr_load.h -nt "$LINK_HOST" ]; then
  cc -std=gnu99 -O2 -Wall -Wextra -Werror -I/usr/include/simavr -I/usr/include/simavr/parts \
    -o "$LINK_HOST" tests/avr/simavr_link.c -lsimavrparts -lsimavr -lutil -lpthread
fi

# Builds the UART harness for one policy, runs it in simavr, checks the answers.
harness() { # name board kind prefix-or-dash in-bytes out-bytes
  local name=$1 board=$2 kind=$3 prefix=$4 in_bytes=$5 out_bytes=$6
  local case=${name%_uno}
  local dir=$OUT/harness-$name
  rm -rf "$dir"
  mkdir -p "$dir"
  cp "$POLICIES/$case.h" "$dir/policy.h"
  if [ "${SNAKELAB_AVR_PERTURB:-}" = weight ] && [ "$case" = crawler ]; then
    # The first weight of the first layer made 1: the answers must then differ from Rust's.
    local line
    line=$(grep -n '^static const float crawler_w0\[' "$dir/policy.h" | cut -d: -f1)
    sed -i "$((line + 1))s/^  [^,]*,/  1.0e+00f,/" "$dir/policy.h"
  fi
  local defines=("-DHARNESS_${kind^^}")
  [ "$prefix" = - ] || defines+=("-DPOLICY=$prefix" "-DPOLICY_UP=${prefix^^}")
  # The harness is plain avr-libc C (no core): the core's C flags, with warnings as errors.
  WARNINGS="-Wall -Wextra -Werror" compile "$board" tests/avr/uart_policy.c "$dir/harness.o" \
    "${defines[@]}" "-I$dir"
  nice avr-gcc "${LINK_FLAGS[@]}" "-mmcu=${MCU[$board]}" -o "$dir/harness.elf" "$dir/harness.o" -lm
  local figures
  figures=$(nice "$HOST" "$dir/harness.elf" "${MCU[$board]}" "$in_bytes" "$out_bytes" \
    "$POLICIES/$case.in" "$dir/$case.out" | grep '^decisions ')
  local stack
  stack=$(echo "$figures" | awk '{print $10}')
  report "harness $name" "$board" "$dir/harness.elf" "$dir/policy.h" "$(pattern_for "$prefix")" "$stack"
  SIMAVR_ROWS+=("$(echo "$figures" | awk -v n="$name" -v m="${MCU[$board]}" '{
    printf "| %s | %s | %d | %d | %d | %d | %.0f |", n, m, $2, $4, $6, $8, 16e6 / $6 }')")
  cp "$dir/$case.out" "$POLICIES/$case.out"
  nice cargo run --quiet --example avr_policies -- check "$POLICIES" "$case" ||
    fail "$name: the simulated ATmega's answers differ from Rust's"
}

SIMAVR_ROWS=()
mapfile -t CASES <"$POLICIES/cases.tsv"
for row in "${CASES[@]}"; do
  IFS=$'\t' read -r name kind prefix in_bytes out_bytes <<<"$row"
  harness "$name" mega "$kind" "$prefix" "$in_bytes" "$out_bytes"
  if [ "$name" = light_snake ]; then
    harness light_snake_uno uno "$kind" "$prefix" "$in_bytes" "$out_bytes"
  fi
done

echo
echo '| policy | MCU | decisions | cycles min | cycles median | cycles max | decisions/s at 16 MHz (median) |'
echo '|---|---|---|---|---|---|---|'
printf '%s\n' "${SIMAVR_ROWS[@]}"

if [ "$FAILED" -ne 0 ]; then
  echo "avr: some builds or checks failed (above)"
  exit 1
fi
echo "avr: every build fits and every simulated answer equals Rust's"

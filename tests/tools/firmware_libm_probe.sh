#!/usr/bin/env bash
# Which libm functions give different bits on the Cortex-M7 firmware (newlib)
# and on the host (glibc)? Builds one small probe for both (same linker script
# and startup as the firmware), runs it under QEMU mps2-an500 and natively, and
# prints a Markdown table: for each function, how many of 200 arguments differ.
#   tests/tools/firmware_libm_probe.sh
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cat >"$TMP/probe.cpp" <<'CPP'
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
// Bits as two 32-bit halves: newlib-nano's printf has no %llx.
static void p(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, 8);
  std::printf(" %08lx%08lx", static_cast<unsigned long>(u >> 32), static_cast<unsigned long>(u & 0xffffffffu));
}
int main() {
  double x = 0.1234567;
  for (int i = 0; i < 200; ++i) {
    x = std::fmod(x * 7.77 + 0.3333, 6.28);  // arguments spread over [0, 2 pi)
    std::printf("%d", i);
    p(std::sin(x)); p(std::cos(x)); p(std::tan(x * 0.2)); p(std::atan2(x, 1.7)); p(std::asin(x / 6.3));
    p(std::exp(-x)); p(std::pow(x, 0.3)); p(std::log(x)); p(std::sqrt(x));
    std::printf("\n");
  }
  return 0;
}
CPP
CPU="-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb"
arm-none-eabi-gcc $CPU -c "$ROOT/ports/baremetal/startup.c" -o "$TMP/startup.o"
arm-none-eabi-g++ $CPU -O2 -ffp-contract=off -fno-exceptions -fno-rtti "$TMP/probe.cpp" "$TMP/startup.o" \
  -T"$ROOT/ports/baremetal/mps2_an500.ld" --specs=rdimon.specs --specs=nano.specs -o "$TMP/probe.elf" -lm
timeout 60 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -kernel "$TMP/probe.elf" </dev/null >"$TMP/m7.txt"
g++ -O2 -ffp-contract=off "$TMP/probe.cpp" -o "$TMP/probe_host"
"$TMP/probe_host" >"$TMP/host.txt"
python3 - "$TMP/m7.txt" "$TMP/host.txt" <<'PY'
import sys
a = [l.split() for l in open(sys.argv[1])]
b = [l.split() for l in open(sys.argv[2])]
assert len(a) == len(b) == 200, (len(a), len(b))
names = ["sin", "cos", "tan", "atan2", "asin", "exp", "pow", "log", "sqrt"]
print("| function | arguments with different bits (of 200) |\n|---|---:|")
for k, n in enumerate(names):
    print(f"| `{n}` | {sum(x[k + 1] != y[k + 1] for x, y in zip(a, b))} |")
PY

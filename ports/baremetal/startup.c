/* Cortex-M7 reset path for the skyray firmware: vector table, FPU enable
 * (before any floating-point instruction, or the core locks up), .data copy
 * when it has a separate load address, .bss zeroing, then newlib's _start
 * (rdimon semihosting crt0), which runs constructors and main(). */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void _start(void);

void skyray_reset_handler(void);
static void default_handler(void) {
  for (;;) {
  }
}

__attribute__((section(".vectors"), used)) static void (*const vector_table[16])(void) = {
    (void (*)(void))(&_estack), skyray_reset_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, 0, 0, 0, 0, default_handler, default_handler, 0, default_handler,
    default_handler};

void skyray_reset_handler(void) {
  /* SCB->CPACR: full access to CP10 and CP11 (the FPU). */
  volatile uint32_t* cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");
  if (&_sidata != &_sdata) {
    const uint32_t* src = &_sidata;
    for (uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  }
  for (uint32_t* p = &_sbss; p < &_ebss;) *p++ = 0;
  _start();
  for (;;) {
  }
}

/* ARM semihosting (QEMU -semihosting): end the run with an exit status. */
#ifndef PITATTO_M0_SEMIHOST_H
#define PITATTO_M0_SEMIHOST_H

__attribute__((noreturn)) void semihost_exit(int status);

#endif

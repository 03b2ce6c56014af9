/* AVR versions of the core's fixed-point hooks (fixed.h, quat.h, tracker.h):
 * the same exact integer results as the portable C, without avr-gcc's 64-bit
 * library calls. The port builds the core with -DFIXED_PORT_MUL_Q30
 * -DQUAT_PORT_MAC_Q29 -DQUAT_PORT_UNIT_FIX_Q30 -DQUAT_PORT_TO_E123_Q14
 * -DTRACKER_PORT_STEP; test_fixed.c checks every entry against the C
 * (tracker_step on random tracker states).
 *
 * One internal routine does the work: mac64, acc += A * B exact for signed
 * 32-bit A and B into a 64-bit accumulator in registers. It multiplies one
 * byte of A by all of B per row (4 MULs; a 40-bit partial product added into
 * acc at that byte), as many rows as A has significant bytes (the tracker's
 * small operands have 1 to 3), treating both operands as unsigned and
 * correcting for the signs afterwards (w = bytes of A, UA = A mod 2^(8w)):
 *   A B = UA UB - 2^32 [B < 0] A - 2^(8w) [A < 0] UB   (mod 2^64).
 *
 * Registers of mac64 (not the C ABI; entries save what the ABI needs):
 *   acc r18..r25 (byte 0 .. 7)   A r10..r13   B r14..r17
 *   t r26 r27 r30 r31 (row temporaries, so X and Z do not survive a mac64)
 *   ZERO r9 (0)   r8 scratch   r0:r1 MUL results (r1 cleared on return)
 * Free for the entries: r2..r7 and Y. */

#include "tracker_layout.h"

#define ZERO r9

/* One row: acc[c0..c4] += x * B (unsigned 8 x 32), carry rippled through tail. */
.macro ROW x, c0, c1, c2, c3, c4, tail:vararg
    mul  r14, \x
    movw r26, r0
    mul  r16, \x
    movw r30, r0
    mul  r15, \x
    add  r27, r0
    adc  r30, r1
    adc  r31, ZERO
    mul  r17, \x
    add  r31, r0
    adc  r1, ZERO
    add  \c0, r26
    adc  \c1, r27
    adc  \c2, r30
    adc  \c3, r31
    adc  \c4, r1
  .ifnb \tail
  .irp r, \tail
    adc  \r, ZERO
  .endr
  .endif
.endm

/* acc[c0..c3] -= B, borrow rippled through tail */
.macro SUB_B c0, c1, c2, c3, tail:vararg
    sub  \c0, r14
    sbc  \c1, r15
    sbc  \c2, r16
    sbc  \c3, r17
  .ifnb \tail
  .irp r, \tail
    sbc  \r, ZERO
  .endr
  .endif
.endm

/* r8 = 0xFF if bit 7 of reg is set, else 0 */
.macro SIGN_OF reg
    mov  r8, \reg
    lsl  r8
    sbc  r8, r8
.endm

/* c1:c0 += r1:r0 (the last MUL), carry rippled through tail */
.macro ADD_MUL c0, c1, tail:vararg
    add  \c0, r0
    adc  \c1, r1
  .ifnb \tail
  .irp b, \tail
    adc  \b, ZERO
  .endr
  .endif
.endm

/* a signed shift right by one of the bytes hi, lo... (most significant first) */
.macro ASR1 hi, lo:vararg
    asr  \hi
  .irp b, \lo
    ror  \b
  .endr
.endm

    .section .text.fixed_avr, "ax", @progbits

/* acc += A * B. Clobbers r0, r1, r8, r26, r27, r30, r31. (Global only so
 * that profiles name it.) */
    .global avr_mac64
    .type avr_mac64, @function
avr_mac64:
mac64:
    SIGN_OF r12
    cp   r13, r8
    brne mac_w4
    SIGN_OF r11
    cp   r12, r8
    brne mac_w3
    SIGN_OF r10
    cp   r11, r8
    brne mac_w2
    sbrs r10, 7                 /* w = 1 */
    rjmp row0
    SUB_B r19, r20, r21, r22, r23, r24, r25
    rjmp row0
mac_w2:
    sbrs r11, 7
    rjmp row1
    SUB_B r20, r21, r22, r23, r24, r25
    rjmp row1
mac_w3:
    sbrs r12, 7
    rjmp row2
    SUB_B r21, r22, r23, r24, r25
    rjmp row2
mac_w4:
    sbrs r13, 7
    rjmp row3
    SUB_B r22, r23, r24, r25
row3:
    ROW  r13, r21, r22, r23, r24, r25
row2:
    ROW  r12, r20, r21, r22, r23, r24, r25
row1:
    ROW  r11, r19, r20, r21, r22, r23, r24, r25
row0:
    ROW  r10, r18, r19, r20, r21, r22, r23, r24, r25
    sbrs r17, 7                 /* B < 0: acc -= A << 32 */
    ret
    sub  r22, r10
    sbc  r23, r11
    sbc  r24, r12
    sbc  r25, r13
    ret

.macro SAVE_MAC
    push r8
    push r9
    push r10
    push r11
    push r12
    push r13
    push r14
    push r15
    push r16
    push r17
    clr  ZERO
.endm
.macro RESTORE_MAC
    pop  r17
    pop  r16
    pop  r15
    pop  r14
    pop  r13
    pop  r12
    pop  r11
    pop  r10
    pop  r9
    pop  r8
    clr  r1
.endm

/* acc = 0 */
.macro ACC_ZERO
    clr  r18
    clr  r19
    movw r20, r18
    movw r22, r18
    movw r24, r18
.endm

/* acc = 2^(s - 1), the rounding half of a shift by s (25 <= s <= 32) */
.macro ACC_HALF s
    ACC_ZERO
    ldi  r21, 1 << (\s - 25)
.endm

/* r25:r22 = bits s .. s+31 of acc (acc destroyed), 25 <= s <= 32 */
.macro ACC_SHR s
  .rept 32 - \s
    lsl  r21
    rol  r22
    rol  r23
    rol  r24
    rol  r25
  .endr
.endm

/* reg4 <- 4 bytes at ptr+ */
.macro LD4 b0, b1, b2, b3, ptr
    ld   \b0, \ptr+
    ld   \b1, \ptr+
    ld   \b2, \ptr+
    ld   \b3, \ptr+
.endm
.macro LDD4 b0, b1, b2, b3, ptr, off
    ldd  \b0, \ptr+\off
    ldd  \b1, \ptr+\off+1
    ldd  \b2, \ptr+\off+2
    ldd  \b3, \ptr+\off+3
.endm
.macro STD4 ptr, off, b0, b1, b2, b3
    std  \ptr+\off, \b0
    std  \ptr+\off+1, \b1
    std  \ptr+\off+2, \b2
    std  \ptr+\off+3, \b3
.endm

/* q30_t q30_mul(q30_t a, q30_t b): round(a b / 2^30); a: r25:r22 (usually
 * the smaller operand), b: r21:r18. (The firmware's tracker_step has its own;
 * in a section of its own so that the linker drops it when unused.) */
    .section .text.q30_mul, "ax", @progbits
    .global q30_mul
    .type q30_mul, @function
q30_mul:
    SAVE_MAC
    movw r10, r22
    movw r12, r24
    movw r14, r18
    movw r16, r20
    ACC_HALF 30
    call mac64
    ACC_SHR 30
    RESTORE_MAC
    ret
    .size q30_mul, .-q30_mul
    .section .text.fixed_avr, "ax", @progbits

/* ---- quat.h ---- */

.macro SAVE_KERNEL
    push r2
    push r3
    push r4
    push r5
    push r6
    push r7
    push r28
    push r29
    SAVE_MAC
.endm
.macro RESTORE_KERNEL
    RESTORE_MAC
    pop  r29
    pop  r28
    pop  r7
    pop  r6
    pop  r5
    pop  r4
    pop  r3
    pop  r2
.endm

/* quat_mac_q29 with 8 multiplications instead of 16 (Howell and Lafon,
 * 1975): with q = (w x y z), d = (D0 D1 D2 D3),
 *   S1 = (z + x)(D1 + D2)   S3 = (w - y)(D0 + D3)   S4 = (w + y)(D0 - D3)
 *   S5 = (S1 + S3 + S4 + (z - x)(D1 - D2)) / 2      (always even)
 *   (q (x) d) = (S5 - S1 + (z - y)(D2 - D3),  S5 - S1 - S3 - S4 + (x + w)(D1 + D0),
 *                S5 - S3 + (w - x)(D2 + D3),  S5 - S4 + (z + y)(D0 - D1))
 * in exact 64-bit sums, so each component rounds to the same bits as the
 * 16-product sum of quat.c. The sums are kept as they run (A = S1, B = S1 +
 * S3, C = S1 + S3 + S4) so that each output needs one or two of them. The q
 * sums stay below 2^31 for |q| <= 1.0001 (|a| + |b| <= sqrt 2), the d sums
 * below 1 for |d_i| < 0.5. */

    .section .bss.quat_mac, "aw", @nobits
qm_slot:
    .skip 32                    /* A B C and S5 + 2^28 (the rounding), 8 bytes each */
qm_out:
    .skip 4                     /* one rounded component (y), until its turn */
    .section .text.fixed_avr, "ax", @progbits

/* A = d[i] (op) d[j]: Z = d from r3:r2, second operand via r26 r27 r4 r5 */
.macro DSUM i, j, op1, op2
    movw r30, r2
    LDD4 r10, r11, r12, r13, Z, 4*\i
    LDD4 r26, r27, r4, r5, Z, 4*\j
    \op1 r10, r26
    \op2 r11, r27
    \op2 r12, r4
    \op2 r13, r5
.endm

/* B = q[i] (op) q[j], from Y */
.macro QSUM i, j, op1, op2
    LDD4 r14, r15, r16, r17, Y, 4*\i
    LDD4 r26, r27, r30, r31, Y, 4*\j
    \op1 r14, r26
    \op2 r15, r27
    \op2 r16, r30
    \op2 r17, r31
.endm

/* qm_slot[k] <- acc; acc <- qm_slot[k]; acc (+|-)= qm_slot[k] */
.macro SLOT_STORE k
  .irp b, 0, 1, 2, 3, 4, 5, 6, 7
    sts  qm_slot + 8*\k + \b, 18 + \b
  .endr
.endm
.macro SLOT_LOAD k
  .irp b, 0, 1, 2, 3, 4, 5, 6, 7
    lds  18 + \b, qm_slot + 8*\k + \b
  .endr
.endm
.macro SLOT_OP k, op1, op2
    lds  r0, qm_slot + 8*\k
    \op1 r18, r0
  .irp b, 1, 2, 3, 4, 5, 6, 7
    lds  r0, qm_slot + 8*\k + \b
    \op2 18 + \b, r0
  .endr
.endm

/* qm_out <- the rounded Q29 of acc (S5's rounding included: component k,
 * kept for later) */
.macro OUT k
    ACC_SHR 29
    sts  qm_out, r22
    sts  qm_out + 1, r23
    sts  qm_out + 2, r24
    sts  qm_out + 3, r25
.endm

/* q[k] += the rounded Q29 of acc */
.macro OUT_Q k
    ACC_SHR 29
    LDD4 r18, r19, r20, r21, Y, 4*\k
    add  r18, r22
    adc  r19, r23
    adc  r20, r24
    adc  r21, r25
    STD4 Y, 4*\k, r18, r19, r20, r21
.endm

/* q[k] += qm_out */
.macro ADD_OUT k
    LDD4 r18, r19, r20, r21, Y, 4*\k
    lds  r0, qm_out
    add  r18, r0
    lds  r0, qm_out + 1
    adc  r19, r0
    lds  r0, qm_out + 2
    adc  r20, r0
    lds  r0, qm_out + 3
    adc  r21, r0
    STD4 Y, 4*\k, r18, r19, r20, r21
.endm

/* void quat_mac_q29(q30_t q[4], const int32_t d[4]); q: r25:r24, d: r23:r22 */
    .global quat_mac_q29
    .type quat_mac_q29, @function
quat_mac_q29:
    SAVE_KERNEL
    movw r28, r24               /* Y = q (w x y z = 0 1 2 3) */
    movw r2, r22                /* r3:r2 = d */
    rcall qm_body
    RESTORE_KERNEL
    ret
    .size quat_mac_q29, .-quat_mac_q29

/* the work of quat_mac_q29: Y = q, r3:r2 = d, ZERO = 0; clobbers r0 r1 r4 r5
 * r8 r10..r27 r30 r31 */
qm_body:
    ACC_ZERO                    /* A = S1 = (z + x)(D1 + D2) */
    DSUM 1, 2, add, adc
    QSUM 3, 1, add, adc
    rcall mac64
    SLOT_STORE 0
    DSUM 0, 3, add, adc         /* B = A + S3, S3 = (w - y)(D0 + D3) */
    QSUM 0, 2, sub, sbc
    rcall mac64
    SLOT_STORE 1
    DSUM 0, 3, sub, sbc         /* C = B + S4, S4 = (w + y)(D0 - D3) */
    QSUM 0, 2, add, adc
    rcall mac64
    SLOT_STORE 2
    DSUM 1, 2, sub, sbc         /* S5 = (C + (z - x)(D1 - D2)) / 2 */
    QSUM 3, 1, sub, sbc
    rcall mac64
    ASR1 r25, r24, r23, r22, r21, r20, r19, r18
    subi r21, 0xF0              /* + 2^28: every output's rounding */
    sbci r22, 0xFF
    sbci r23, 0xFF
    sbci r24, 0xFF
    sbci r25, 0xFF
    SLOT_STORE 3
    /* y first, then x and w (whose old values no product needs any more)
     * straight into q, then z, then y */
    SLOT_OP 1, sub, sbc         /* y = S5 - (B - A) + (w - x)(D2 + D3) */
    SLOT_OP 0, add, adc
    DSUM 2, 3, add, adc
    QSUM 0, 1, sub, sbc
    rcall mac64
    OUT  2
    SLOT_LOAD 3                 /* x = S5 - C + (x + w)(D1 + D0) */
    SLOT_OP 2, sub, sbc
    DSUM 1, 0, add, adc
    QSUM 1, 0, add, adc
    rcall mac64
    OUT_Q 1
    SLOT_LOAD 3                 /* w = S5 - A + (z - y)(D2 - D3) */
    SLOT_OP 0, sub, sbc
    DSUM 2, 3, sub, sbc
    QSUM 3, 2, sub, sbc
    rcall mac64
    OUT_Q 0
    SLOT_LOAD 3                 /* z = S5 - (C - B) + (z + y)(D0 - D1) */
    SLOT_OP 2, sub, sbc
    SLOT_OP 1, add, adc
    DSUM 0, 1, sub, sbc
    QSUM 3, 2, add, adc
    rcall mac64
    OUT_Q 3
    ADD_OUT 2
    ret

/* q30_t quat_unit_fix_q30(const q30_t q[4]); q: r25:r24. (2^60 - sum q_i^2
 * + 2^30) >> 31 from the exact sum. */
    .global quat_unit_fix_q30
    .type quat_unit_fix_q30, @function
quat_unit_fix_q30:
    push r2
    push r3
    SAVE_MAC
    movw r2, r24
    rcall uf_body
    RESTORE_MAC
    pop  r3
    pop  r2
    ret
    .size quat_unit_fix_q30, .-quat_unit_fix_q30

/* its work: r3:r2 = q, ZERO = 0, result in r25:r22; clobbers r0 r1 r8 r10..r27
 * r30 r31 */
uf_body:
    ACC_ZERO
    .irp k, 0, 4, 8, 12
    movw r30, r2
    LDD4 r10, r11, r12, r13, Z, \k
    movw r14, r10
    movw r16, r12
    rcall mac64
    .endr
    /* acc = 2^60 + 2^30 - acc */
    com  r18
    com  r19
    com  r20
    com  r21
    com  r22
    com  r23
    com  r24
    com  r25
    subi r18, 0xFF              /* +1: two's complement */
    sbci r19, 0xFF
    sbci r20, 0xFF
    sbci r21, 0xFF - 0x40       /* and + 2^30 (0x40 in byte 3) */
    sbci r22, 0xFF
    sbci r23, 0xFF
    sbci r24, 0xFF
    sbci r25, 0xFF - 0x10       /* and + 2^60 (0x10 in byte 7) */
    ACC_SHR 31
    ret

/* ---- quat_to_e123_q14: the wire's E123 from q rounded to Q14 ----
 * In its own section: it calls no mac64, and the code after it must stay
 * within rcall's 4 KB of mac64.
 *
 * q14 of w x y z in r3:r2 r5:r4 r7:r6 r9:r8; MULSU operands a r17:r16,
 * b r19:r18; a product in r23:r20; sums in r27:r24 and r13:r10; zero r15. */
    .section .text.quat_e14, "ax", @progbits

/* r23:r21 += s u (signed x unsigned 8 x 8) at byte 1, sign-extended: C
 * (bit 15 of the product) is subtracted from byte 3 */
.macro CROSS s, u
    mulsu \s, \u
    sbc  r23, r15
    add  r21, r0
    adc  r22, r1
    adc  r23, r15
.endm

/* a x b (16 x 16 signed) -> r23:r20: high x high, low x low, the two crosses */
.macro MUL16
    muls r17, r19
    movw r22, r0
    mul  r16, r18
    movw r20, r0
    CROSS r17, r18
    CROSS r19, r16
.endm

/* dst (4 regs) (op)= r23:r20 */
.macro ACC32 op1, op2, d0, d1, d2, d3
    \op1 \d0, r20
    \op2 \d1, r21
    \op2 \d2, r22
    \op2 \d3, r23
.endm

/* the q14 of q[k] (bytes at Z) into hi:lo: (x >> 16) + bit 15, clamped */
.macro Q14 k, lo, hi
    ldd  \lo, Z+4*\k+2
    ldd  \hi, Z+4*\k+3
    ldd  r0, Z+4*\k+1
    lsl  r0
    adc  \lo, r15
    adc  \hi, r15
    brvc 1f
    ldi  r24, 0xFF              /* 0x7FFF + 1 overflowed: 32767 */
    mov  \lo, r24
    ldi  r24, 0x7F
    mov  \hi, r24
1:
.endm

/* a = p + s, b = p - s  (or a = p - s, b = p + s) for 16-bit p and s */
.macro SUMDIFF p0, p1, s0, s1
    movw r16, \p0
    sub  r16, \s0
    sbc  r17, \s1
    movw r18, \p0
    add  r18, \s0
    adc  r19, \s1
.endm

/* Store round(v / 2^14) of the 32-bit v in r27:r24 (times 2^k first, k =
 * 0 or 1) at Y+off, as q30_to_q14(4 v). */
.macro STORE14 off, k
  .rept \k + 2                 /* (byte 0 cannot reach bits 15 and up) */
    lsl  r25
    rol  r26
    rol  r27
  .endr
    lsl  r25                    /* bit 15 of 4v: rounds */
    adc  r26, r15
    adc  r27, r15
    brvc 1f
    ldi  r26, 0xFF
    ldi  r27, 0x7F
1:  std  Y+\off, r26
    std  Y+\off+1, r27
.endm

/* v = (p - s)(p + s) + (t - u)(t + u): a diagonal entry */
.macro DIAG off, p0, p1, s0, s1, t0, t1, u0, u1
    SUMDIFF \p0, \p1, \s0, \s1
    MUL16
    movw r24, r20
    movw r26, r22
    SUMDIFF \t0, \t1, \u0, \u1
    MUL16
    ACC32 add, adc, r24, r25, r26, r27
    STORE14 \off, 0
.endm

/* r13:r10 = m * n, r27:r24 likewise for j * k; e at plus = 2 (mn + jk),
 * at minus = 2 (mn - jk) */
.macro PAIR plus, minus, m, n, j, k
    movw r16, \m
    movw r18, \n
    MUL16
    movw r10, r20
    movw r12, r22
    movw r16, \j
    movw r18, \k
    MUL16
    movw r24, r10
    movw r26, r12
    ACC32 add, adc, r24, r25, r26, r27
    STORE14 \plus, 1
    movw r24, r10
    movw r26, r12
    ACC32 sub, sbc, r24, r25, r26, r27
    STORE14 \minus, 1
.endm

/* void quat_to_e123_q14(const q30_t q[4], q14_t e[9]); q: r25:r24, e: r23:r22 */
    .global quat_to_e123_q14
    .type quat_to_e123_q14, @function
quat_to_e123_q14:
    .irp r, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 28, 29
    push r\r
    .endr
    movw r28, r22               /* Y = e */
    movw r30, r24               /* Z = q */
    clr  r15
    Q14  0, r2, r3
    Q14  1, r4, r5
    Q14  2, r6, r7
    Q14  3, r8, r9
    /* diagonal: (w-z)(w+z) + (x-y)(x+y), (w-x)(w+x) + (y-z)(y+z),
     * (w-y)(w+y) + (z-x)(z+x): the same integers as ww + xx - yy - zz ...,
     * with |w| + |z| < 2^15 for |q| <= 1.0001 */
    DIAG 0, r2, r3, r8, r9, r4, r5, r6, r7
    DIAG 8, r2, r3, r4, r5, r6, r7, r8, r9
    DIAG 16, r2, r3, r6, r7, r8, r9, r4, r5
    /* off-diagonal pairs: e1 e3 = 2(xy +- wz), e6 e2 = 2(xz +- wy), e5 e7 = 2(yz +- wx) */
    PAIR 2, 6, r4, r6, r2, r8
    PAIR 12, 4, r4, r8, r2, r6
    PAIR 10, 14, r6, r8, r2, r4
    .irp r, 29, 28, 17, 16, 15, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2
    pop  r\r
    .endr
    clr  r1
    ret
    .size quat_to_e123_q14, .-quat_to_e123_q14

/* ---- tracker_step (tracker.h, TRACKER_PORT_STEP): one whole step on
 * tracker_t at the offsets of tracker_layout.h, the same algorithm, tables
 * and bits as tracker.c: d = dq - 1 (Q29) from the rates, then qm_body, then
 * the unit fix count. Pointers kept in r2..r5 (r3:r2 rate, then a series'
 * coefficients and r5:r4 its thresholds), Y = t, the rest in td_*. */

    .section .bss.tracker_step, "aw", @nobits
td_r:
    .skip 12                    /* the clamped rates */
td_x2:
    .skip 4
td_d:
    .skip 16                    /* d = dq - 1, Q29 */
    .section .text.fixed_avr, "ax", @progbits

.macro LDS_B sym
    lds  r14, \sym
    lds  r15, \sym + 1
    lds  r16, \sym + 2
    lds  r17, \sym + 3
.endm
.macro LDS_A sym
    lds  r10, \sym
    lds  r11, \sym + 1
    lds  r12, \sym + 2
    lds  r13, \sym + 3
.endm
.macro STS4 sym, b0, b1, b2, b3
    sts  \sym, \b0
    sts  \sym + 1, \b1
    sts  \sym + 2, \b2
    sts  \sym + 3, \b3
.endm
/* r3:r2 <- c, r5:r4 <- upto */
.macro SERIES_TABLES c, upto
    ldi  r16, lo8(\c)
    mov  r2, r16
    ldi  r16, hi8(\c)
    mov  r3, r16
    ldi  r16, lo8(\upto)
    mov  r4, r16
    ldi  r16, hi8(\upto)
    mov  r5, r16
.endm

/* r25:r22 = q30_mul(x2, B): acc = half, A = x2 (td_series loads it; mac64
 * leaves A as it is) */
q30mul_x2:
    ACC_HALF 30
    rcall mac64
    ACC_SHR 30
    ret

/* r25:r22 = series(x2, c at r3:r2, upto at r5:r4), as tracker.c: n = the
 * thresholds x2 passes (at most 3), Horner from c[n] down. Clobbers r2..r5
 * (r2 counts, r5:r4 walks c). */
td_series:
    LDS_A td_x2
    movw r30, r4
    clr  r24                    /* n */
1:  LD4  r14, r15, r16, r17, Z  /* upto[n] */
    cp   r14, r10               /* x2 > upto[n] <=> upto[n] < x2 */
    cpc  r15, r11
    cpc  r16, r12
    cpc  r17, r13
    brge 2f
    inc  r24
    cpi  r24, 3
    brne 1b
2:  mov  r5, r24                /* B = c[n] */
    lsl  r24
    lsl  r24
    movw r30, r2
    add  r30, r24
    adc  r31, ZERO
    mov  r2, r5
    LDD4 r14, r15, r16, r17, Z, 0
3:  tst  r2                     /* while (n-- > 0) B = c[n] - q30_mul(x2, B) */
    breq 4f
    dec  r2
    sbiw r30, 4
    movw r4, r30
    rcall q30mul_x2
    movw r30, r4
    LDD4 r14, r15, r16, r17, Z, 0
    sub  r14, r22
    sbc  r15, r23
    sbc  r16, r24
    sbc  r17, r25
    rjmp 3b
4:  rjmp q30mul_x2              /* x2 * B */

/* void tracker_step(tracker_t *t, const int32_t rate_q8[3]); t r25:r24, rate r23:r22 */
    .global tracker_step
    .type tracker_step, @function
tracker_step:
    .irp r, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 28, 29
    push r\r
    .endr
    movw r28, r24
    movw r2, r22
    clr  ZERO

    /* r = clamp(rate) to [-2^23, 2^23] into td_r; r7:r4 = c2 = the sum of
     * |c|^2, c = (r + 128) >> 8 the whole counts (|c| <= 32768) */
    clr  r4
    clr  r5
    movw r6, r4
    .irp i, 0, 4, 8
    movw r30, r2
    LDD4 r10, r11, r12, r13, Z, \i
    mov  r16, r12               /* |r| < 2^23 (r13 the sign of r12): as it is */
    lsl  r16
    sbc  r16, r16
    cp   r13, r16
    breq 2f
    clr  r14                    /* B = 2^23 */
    clr  r15
    ldi  r16, 0x80
    clr  r17
    cp   r14, r10               /* 2^23 < r: r = 2^23 */
    cpc  r15, r11
    cpc  r16, r12
    cpc  r17, r13
    brge 1f
    movw r10, r14
    movw r12, r16
1:  ldi  r17, 0xFF              /* B = -2^23 */
    cp   r10, r14
    cpc  r11, r15
    cpc  r12, r16
    cpc  r13, r17
    brge 2f
    movw r10, r14
    movw r12, r16
2:  STS4 td_r + \i, r10, r11, r12, r13
    ldi  r16, 0x80              /* + 128; c = r13:r11 */
    add  r10, r16
    adc  r11, ZERO
    adc  r12, ZERO
    adc  r13, ZERO
    sbrs r13, 7
    rjmp 3f
    neg  r12                    /* r12:r11 = -c */
    neg  r11
    sbc  r12, ZERO
3:  mul  r11, r11               /* c2 += r12:r11 squared */
    ADD_MUL r4, r5, r6, r7
    mul  r12, r12
    ADD_MUL r6, r7
    mul  r11, r12               /* the cross term, twice */
    ADD_MUL r5, r6, r7
    ADD_MUL r5, r6, r7
    .endr

    /* x2 = round((c2 >> 1) k2 / 2^33) */
    movw r10, r4
    movw r12, r6
    lsr  r13
    ror  r12
    ror  r11
    ror  r10
    LDD4 r14, r15, r16, r17, Y, TRK_K2
    ACC_ZERO
    ldi  r22, 1                 /* 2^32 */
    rcall mac64
    ASR1 r25, r24, r23, r22
    STS4 td_x2, r22, r23, r24, r25

    /* versine: x2 / 2 rounded while x2 <= versine_upto[0], else the series */
    LDS_B tracker_versine_upto_q30
    cp   r14, r22               /* upto[0] < x2: the series */
    cpc  r15, r23
    cpc  r16, r24
    cpc  r17, r25
    brlt 9f
    subi r22, 0xFF              /* (x2 + 1) >> 1 */
    sbci r23, 0xFF
    sbci r24, 0xFF
    sbci r25, 0xFF
    ASR1 r25, r24, r23, r22
    rjmp 10f
9:  SERIES_TABLES tracker_versine_q30, tracker_versine_upto_q30
    rcall td_series
10: /* w = unit_fix - versine + rem[0]; rem[0] = w & 1, d[0] = w >> 1 */
    LDD4 r18, r19, r20, r21, Y, TRK_FIX
    sub  r18, r22
    sbc  r19, r23
    sbc  r20, r24
    sbc  r21, r25
    LDD4 r10, r11, r12, r13, Y, TRK_REM
    add  r18, r10
    adc  r19, r11
    adc  r20, r12
    adc  r21, r13
    mov  r26, r18
    andi r26, 1
    STD4 Y, TRK_REM, r26, ZERO, ZERO, ZERO
    ASR1 r21, r20, r19, r18
    STS4 td_d, r18, r19, r20, r21

    /* the sinc deficit sd; B = ks = k - round(sd k / 2^30) */
    SERIES_TABLES tracker_sinc_deficit_q30, tracker_sinc_upto_q30
    rcall td_series
    movw r10, r22
    movw r12, r24
    LDD4 r14, r15, r16, r17, Y, TRK_K
    ACC_HALF 30
    rcall mac64
    ACC_SHR 30
    sub  r14, r22
    sbc  r15, r23
    sbc  r16, r24
    sbc  r17, r25

    /* s = r_i ks + rem[1+i]: rem[1+i] = s mod 2^27, d[1+i] = s >> 27 */
    .irp i, 4, 8, 12
    LDS_A td_r + \i - 4
    LDD4 r18, r19, r20, r21, Y, TRK_REM + \i
    clr  r22
    clr  r23
    movw r24, r22
    rcall mac64
    mov  r26, r21
    andi r26, 7
    STD4 Y, TRK_REM + \i, r18, r19, r20, r26
    .rept 3
    ASR1 r25, r24, r23, r22, r21
    .endr
    STS4 td_d + \i, r21, r22, r23, r24
    .endr

    /* q <- q + q (x) d */
    ldi  r16, lo8(td_d)
    mov  r2, r16
    ldi  r16, hi8(td_d)
    mov  r3, r16
  .if TRK_QUAT
    .error "qm_body takes q at Y: TRK_QUAT must be 0"
  .endif
    rcall qm_body

    /* unit_fix = 0, or every TRACKER_UNIT_EVERY (8) steps (1 - |q|^2) / 2 */
    ldd  r24, Y + TRK_STEPS
    inc  r24
    cpi  r24, 8
    brsh 11f
    std  Y + TRK_STEPS, r24
    STD4 Y, TRK_FIX, ZERO, ZERO, ZERO, ZERO
    rjmp 12f
11: std  Y + TRK_STEPS, ZERO
    movw r2, r28
    rcall uf_body
    STD4 Y, TRK_FIX, r22, r23, r24, r25
12: .irp r, 29, 28, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2
    pop  r\r
    .endr
    clr  r1
    ret
    .size tracker_step, .-tracker_step

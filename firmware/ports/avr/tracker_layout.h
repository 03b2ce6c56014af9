/* Byte offsets of the tracker_t fields that fixed.S's tracker_step reads
 * (core/tracker.h, avr-gcc packs them: no padding on an 8-bit core);
 * layout.c stops the build if they ever differ. */
#ifndef PITATTO_AVR_TRACKER_LAYOUT_H
#define PITATTO_AVR_TRACKER_LAYOUT_H

#define TRK_QUAT 0
#define TRK_FIX 16
#define TRK_K 20
#define TRK_K2 24
#define TRK_REM 28
#define TRK_STEPS 44

#endif

/* Build-time check of tracker_layout.h against core/tracker.h (no code). */
#include <stddef.h>

#include "../../core/tracker.h"
#include "tracker_layout.h"

#define SAME(field, off) typedef char layout_##off[offsetof(tracker_t, field) == off ? 1 : -1]
SAME(quat_q30, TRK_QUAT);
SAME(unit_fix_q30, TRK_FIX);
SAME(step_k, TRK_K);
SAME(step_k2, TRK_K2);
SAME(rem, TRK_REM);
SAME(steps, TRK_STEPS);
typedef char layout_unit_every[TRACKER_UNIT_EVERY == 8u ? 1 : -1]; /* fixed.S's cpi */

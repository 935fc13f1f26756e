// SKYRAY_ALWAYS_INLINE: for the few per-point helpers of hot loops that gcc at
// -O2 would call out of line when they have more than one caller (its inliner
// weighs Eigen's expression code as large). The benchmarks are built at -O2
// (issue 3's targets); a call per point there showed in the insert's time
// (docs/map.md, session 13). Other compilers get a plain inline.
#pragma once

#if defined(__GNUC__)
#define SKYRAY_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SKYRAY_ALWAYS_INLINE inline
#endif

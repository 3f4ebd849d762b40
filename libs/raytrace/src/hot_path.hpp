#pragma once
// The fast engine's inner loops are compiled twice on x86-64 (GCC or Clang function
// multiversioning): for the baseline instruction set and for x86-64-v3 (AVX2, BMI2, FMA, ...),
// the one the CPU supports being picked when the program loads. So a binary runs on any
// x86-64 and uses wider vectors where there are some (measured 5 % on the whole-model
// benchmark, docs/benchmarks.md). Results are the same bit for bit in both: the library is
// compiled with -ffp-contract=off, so no multiply-add is fused unless written so. Define
// CANYON_NO_CLONES to compile once (the sanitizer preset does: its tests run the baseline
// code, the release tests the code for the machine's CPU).
#if defined(__x86_64__) && defined(__has_attribute) && !defined(CANYON_NO_CLONES)
#if __has_attribute(target_clones)
#define CANYON_HOT __attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
#endif
#ifndef CANYON_HOT
#define CANYON_HOT
#endif

#pragma once
/// @file
/// CINEMESH_VECTOR_CLONES marks the planner's vectorized hot loops for function
/// multi-versioning: on x86-64 the compiler also emits an AVX2 copy, picked at
/// load time when the processor has it, so one portable binary runs 8-wide where
/// it can. AVX2 without FMA keeps the arithmetic identical to the default copy.
/// ThreadSanitizer cannot run the load-time resolver, so TSan builds get one copy.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define CINEMESH_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CINEMESH_VECTOR_CLONES
#endif

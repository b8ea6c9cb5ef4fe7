/* Reproducible uniform deviates in [0, 1) for the tests and benchmarks: splitmix64 (Steele, Lea &
 * Flood 2014, OOPSLA "Fast splittable pseudorandom number generators"), 53-bit mantissa. */
#ifndef H2GAL_TEST_RAND_H
#define H2GAL_TEST_RAND_H

#include <stdint.h>

static inline double test_rand(uint64_t *s)
{
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

#endif

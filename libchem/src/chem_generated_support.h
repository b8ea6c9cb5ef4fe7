/* Small inline helpers used by chemgen-generated code (no state). */
#ifndef CHEM_GENERATED_SUPPORT_H
#define CHEM_GENERATED_SUPPORT_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* exp with underflow guard: an exponent below -700 gives exactly 0, never a
   denormal (exp(-708) is the smallest normal double).  Inline (an ism16 RHS
   evaluates ~150 of them): x = (32 m + j) ln2/32 + r, |r| <= ln2/64,
   exp(x) = 2^m 2^(j/32) exp(r), exp(r) to degree 6 (truncation < 4e-18
   relative), the 32 values of 2^(j/32) rounded to double; measured error
   < 2 ulp on [-700, 709].  Needs round-to-nearest (the default). */
static const double chem_exp_tab32[32] = {
    0x1.0000000000000p+0, 0x1.059b0d3158574p+0, 0x1.0b5586cf9890fp+0, 0x1.11301d0125b51p+0,
    0x1.172b83c7d517bp+0, 0x1.1d4873168b9aap+0, 0x1.2387a6e756238p+0, 0x1.29e9df51fdee1p+0,
    0x1.306fe0a31b715p+0, 0x1.371a7373aa9cbp+0, 0x1.3dea64c123422p+0, 0x1.44e086061892dp+0,
    0x1.4bfdad5362a27p+0, 0x1.5342b569d4f82p+0, 0x1.5ab07dd485429p+0, 0x1.6247eb03a5585p+0,
    0x1.6a09e667f3bcdp+0, 0x1.71f75e8ec5f74p+0, 0x1.7a11473eb0187p+0, 0x1.82589994cce13p+0,
    0x1.8ace5422aa0dbp+0, 0x1.93737b0cdc5e5p+0, 0x1.9c49182a3f090p+0, 0x1.a5503b23e255dp+0,
    0x1.ae89f995ad3adp+0, 0x1.b7f76f2fb5e47p+0, 0x1.c199bdd85529cp+0, 0x1.cb720dcef9069p+0,
    0x1.d5818dcfba487p+0, 0x1.dfc97337b9b5fp+0, 0x1.ea4afa2a490dap+0, 0x1.f50765b6e4540p+0,
};

static inline double chem_exp(double x)
{
  if (!(x >= -700.0)) return x != x ? x : 0.0; /* NaN stays NaN */
  if (x > 709.0) return exp(x);                /* overflow range: libm */
  const double shift = 0x1.8p52;               /* rounds x 32/ln2 to an integer */
  const double k = (x * 0x1.71547652b82fep+5 + shift) - shift;
  /* ln2/32 in two parts (fdlibm's ln2_hi has 21 trailing zero bits: k ln2_hi is exact) */
  const double r = (x - k * 0x1.62e42feep-6) - k * 0x1.a39ef35793c76p-38;
  const double p =
      1.0 +
      r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
  const int64_t kk = (int64_t)k;
  const int64_t j = kk & 31, m = (kk - j) / 32; /* k = 32 m + j, 0 <= j < 32 */
  const uint64_t sbits = (uint64_t)(m + 1023) << 52;
  double scale;
  memcpy(&scale, &sbits, sizeof scale);
  return chem_exp_tab32[j] * scale * p;
}

/* 10^x with the same guard (10^-304 is above DBL_MIN), through chem_exp (the
   product x ln 10 rounds as it did with libm exp). */
static inline double chem_exp10(double x)
{
  return x < -304.0 ? 0.0 : chem_exp(2.302585092994045684 * x);
}

/* x^n for a small positive integer n by repeated squaring. */
static inline double chem_powi(double x, int n)
{
  double r = 1.0;
  while (n > 0) {
    if (n & 1) r *= x;
    x *= x;
    n >>= 1;
  }
  return r;
}

static inline double chem_sign(double x)
{
  return (x > 0.0) - (x < 0.0);
}

#endif

/* Small helpers shared by the libchem tests (no state). */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libchem.h"

static int test_failures = 0;

#define CHECK(cond, ...)                                                                                     \
  do {                                                                                                       \
    if (!(cond)) {                                                                                           \
      ++test_failures;                                                                                       \
      fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                                                   \
      fprintf(stderr, __VA_ARGS__);                                                                          \
      fputc('\n', stderr);                                                                                   \
    }                                                                                                        \
  } while (0)

#include "../test_rand.h" /* test_rand: splitmix64 */

static inline double test_log_uniform(uint64_t *s, double lo, double hi)
{
  return lo * pow(hi / lo, test_rand(s));
}

static inline chem_config *test_config(const char *net, const chem_options *opt)
{
  chem_status st;
  char msg[512];
  chem_options o = opt ? *opt : chem_options_default();
  chem_config *cfg = chem_config_create_ex(net, &o, &st, msg, sizeof msg);
  if (!cfg) {
    fprintf(stderr, "cannot create config for %s: %s\n", net, msg);
    exit(2);
  }
  return cfg;
}

/* Random primordial state: n_H log-uniform, He/H = 0.0851, random
   ionisation and H2 fractions, charge neutral. */
static inline void test_random_primordial(const chem_config *cfg, uint64_t *rng, double nH_lo, double nH_hi,
                                          double *n)
{
  const int ns = chem_config_n_species(cfg);
  for (int i = 0; i < ns; ++i)
    n[i] = 0.0;
  const double nH = test_log_uniform(rng, nH_lo, nH_hi);
  const double xHp = test_log_uniform(rng, 1e-8, 0.99);
  const double fH2 = test_log_uniform(rng, 1e-10, 0.45);
  /* H- below a tenth of the positive charge keeps the cell neutral with n_e >= 0 */
  const double xHm = fmin(test_log_uniform(rng, 1e-14, 1e-6), 0.1 * xHp);
  const double xH2p = test_log_uniform(rng, 1e-14, 1e-6);
  const double yHe = 0.0851;
  const double fHep = test_log_uniform(rng, 1e-8, 0.9);
  const double fHepp = test_log_uniform(rng, 1e-10, 1.0 - fHep);
#define SET(name, v)                                                                                         \
  do {                                                                                                       \
    int idx_ = chem_config_species_index(cfg, name);                                                         \
    if (idx_ >= 0) n[idx_] = (v);                                                                            \
  } while (0)
  const double nHp = xHp * nH, nH2 = fH2 * nH, nHm = xHm * nH, nH2p = xH2p * nH;
  SET("H+", nHp);
  SET("H2", nH2);
  SET("H-", nHm);
  SET("H2+", nH2p);
  SET("H", nH - nHp - 2 * nH2 - nHm - 2 * nH2p);
  SET("He+", yHe * nH * fHep);
  SET("He++", yHe * nH * fHepp);
  SET("He", yHe * nH * (1.0 - fHep - fHepp));
#undef SET
  int ie = chem_config_electron_index(cfg);
  if (ie >= 0) {
    n[ie] = 0.0;
    n[ie] = chem_charge_total(cfg, n);
  }
}

/* Solve a x = b by Gaussian elimination with partial pivoting: a[m*m]
   row-major (overwritten), b[m] -> x.  Returns -1 on a zero pivot. */
static inline int test_solve_dense(int m, double *a, double *b)
{
  for (int c = 0; c < m; ++c) {
    int p = c;
    for (int r = c + 1; r < m; ++r)
      if (fabs(a[r * m + c]) > fabs(a[p * m + c])) p = r;
    if (a[p * m + c] == 0.0) return -1;
    if (p != c) {
      for (int k = 0; k < m; ++k) {
        double t = a[c * m + k];
        a[c * m + k] = a[p * m + k];
        a[p * m + k] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int r = c + 1; r < m; ++r) {
      const double f = a[r * m + c] / a[c * m + c];
      if (f == 0.0) continue;
      for (int k = c; k < m; ++k)
        a[r * m + k] -= f * a[c * m + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = m - 1; c >= 0; --c) {
    double s = b[c];
    for (int k = c + 1; k < m; ++k)
      s -= a[c * m + k] * b[k];
    b[c] = s / a[c * m + c];
  }
  return 0;
}

/* Column j of the Jacobian of chem_rhs at y[ns+1] (species, then T) by
   Richardson-extrapolated central differences (4 D(h/2) - D(h)) / 3:
   truncation O(h^4).  Networks of up to 63 species. */
static inline void test_fd_column(const chem_config *cfg, const chem_state *st, const double *y, int j,
                                  double h, double *out)
{
  const int ns = chem_config_n_species(cfg), ny = ns + 1;
  double np[64], nm[64], fp[64], fm[64], d[2][64];
  if (ny > 64) abort();
  for (int pass = 0; pass < 2; ++pass) {
    const double hh = pass ? 0.5 * h : h;
    chem_state sp = *st, sm = *st;
    memcpy(np, y, sizeof(double) * ns);
    memcpy(nm, y, sizeof(double) * ns);
    if (j < ns) {
      np[j] = y[j] + hh;
      nm[j] = y[j] - hh;
    } else {
      sp.T_K = y[j] + hh;
      sm.T_K = y[j] - hh;
    }
    sp.n = np;
    sm.n = nm;
    chem_rhs(cfg, &sp, fp);
    chem_rhs(cfg, &sm, fm);
    for (int i = 0; i < ny; ++i)
      d[pass][i] = (fp[i] - fm[i]) / (2.0 * hh);
  }
  for (int i = 0; i < ny; ++i)
    out[i] = (4.0 * d[1][i] - d[0][i]) / 3.0;
}

#endif

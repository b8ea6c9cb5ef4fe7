/* First smoothing lengths from the octree (hydro/src/sph.c sph_guess_h) on a uniform random cube of
 * density rho = 1 (n = 20000 equal masses m = 1/n in the unit cube), N_ngb = 200:
 *   1. in the interior (> 0.15 from every face) the guess lies within 15 % of the analytic
 *      H = (3 N_ngb m / (4 pi rho))^(1/3) (the cell density M / l^3 of a cell holding >= N_ngb particles
 *      fluctuates by ~1/sqrt(N_ngb) around rho), median within 10 %;
 *   2. the density iteration started from the guess converges to the same H as when started from 3x the
 *      guess, to 1e-8 relative (the rank-to-rank density agreement rests on this), and its interior median
 *      density is the expectation for a Poisson field to 2 %: the neighbour sum averages to rho, plus the
 *      self-contribution m W(0, H) = 495/(32 pi) m / H^3 = 0.103 that the Dehnen & Aly 2012 (eq. 18)
 *      correction reduces by only eps = 0.0045 at 200 neighbours (it is tuned for glass-like, not random,
 *      positions), i.e. 1 + (1 - eps) 0.103 = 1.103;
 *   3. particles that already have an H keep it.
 * The old rule (every particle at 0.1 h_max) fails 1 by a factor h_max / (10 H). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "../test_rand.h"
#include "kernel.h"
#include "sph.h"
#include "tree.h"

#define N 20000
#define N_NGB 200.0

static int cmp_d(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double median(double *v, size_t n)
{
  qsort(v, n, sizeof *v, cmp_d);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int interior(const struct part *p)
{
  for (int d = 0; d < 3; d++)
    if (p->x[d] < 0.15 || p->x[d] > 0.85) return 0;
  return 1;
}

/* converged H of all particles from their current g[].h */
static void converge(struct part *p, struct gas *g, const struct sph_opts *o, int *act)
{
  struct tree t = {0};
  if (tree_rebuild(&t, p, g, N, NULL, 8)) {
    fprintf(stderr, "tree: out of memory\n");
    exit(2);
  }
  sph_density(&t, p, g, act, N, NULL, o, NULL);
  tree_free(&t);
}

int main(void)
{
  struct part *p = calloc(N, sizeof *p);
  struct gas *g = calloc(N, sizeof *g), *g2 = calloc(N, sizeof *g2);
  int *act = malloc(N * sizeof *act);
  double *ratio = malloc(N * sizeof *ratio);
  if (!p || !g || !g2 || !act || !ratio) return 2;
  uint64_t seed = 12345;
  for (int i = 0; i < N; i++) {
    for (int d = 0; d < 3; d++)
      p[i].x[d] = test_rand(&seed);
    p[i].mass = 1.0 / N;
    g[i].u = 1.0;
    act[i] = i;
  }
  const struct sph_opts o = {.gamma = 5.0 / 3.0,
                             .n_ngb = N_NGB,
                             .h_min = 1e-6,
                             .h_max = 1.0,
                             .alpha_min = 0.1,
                             .alpha_max = 2.0,
                             .alpha_fixed = -1.0,
                             .beta = 3.0,
                             .decay_length = 0.05,
                             .u_min = 0.0};
  const double H_true = cbrt(3.0 * N_NGB / N / (4.0 * 3.14159265358979323846));
  g[7].h = 0.123; /* already set: kept */
  if (sph_guess_h(p, g, N, &o)) return 2;
  int fails = 0;
  if (g[7].h != 0.123) {
    printf("FAIL  a particle with an H got a new one (%g)\n", g[7].h);
    fails++;
  }
  g[7].h = H_true;
  size_t n_in = 0;
  double lo = HUGE_VAL, hi = 0.0;
  for (int i = 0; i < N; i++)
    if (interior(&p[i])) {
      const double r = g[i].h / H_true;
      lo = fmin(lo, r);
      hi = fmax(hi, r);
      ratio[n_in++] = r;
    }
  const double med = median(ratio, n_in);
  printf("guess / analytic H (%g) over %zu interior particles: median %.4f, range %.4f - %.4f\n", H_true,
         n_in, med, lo, hi);
  if (!(lo >= 0.85 && hi <= 1.15)) {
    printf("FAIL  guess outside 15 %% of the analytic H\n");
    fails++;
  }
  if (!(fabs(med - 1.0) < 0.10)) {
    printf("FAIL  median guess off by more than 10 %%\n");
    fails++;
  }
  for (int i = 0; i < N; i++) {
    g2[i] = g[i];
    g2[i].h = 3.0 * g[i].h;
  }
  converge(p, g, &o, act);
  converge(p, g2, &o, act);
  double dh = 0.0;
  n_in = 0;
  for (int i = 0; i < N; i++) {
    dh = fmax(dh, fabs(g2[i].h / g[i].h - 1.0));
    if (interior(&p[i])) ratio[n_in++] = g[i].rho;
  }
  const double rho_med = median(ratio, n_in);
  const double self = KERNEL_NORM / N / (H_true * H_true * H_true); /* m W(0, H) at rho = 1 */
  const double rho_expect = 1.0 + (1.0 - kernel_self_correction(N_NGB)) * self;
  printf("converged H from the guess vs from 3x the guess: max |dH/H| = %.3g (bound 1e-8); interior median "
         "rho = %.4f (Poisson expectation %.4f)\n",
         dh, rho_med, rho_expect);
  if (!(dh < 1e-8)) {
    printf("FAIL  the converged H depends on the first guess\n");
    fails++;
  }
  if (!(fabs(rho_med / rho_expect - 1.0) < 0.02)) {
    printf("FAIL  interior density not the Poisson expectation to 2 %%\n");
    fails++;
  }
  printf("%s\n", fails ? "FAIL" : "PASS");
  free(p);
  free(g);
  free(g2);
  free(act);
  free(ratio);
  return fails ? 1 : 0;
}

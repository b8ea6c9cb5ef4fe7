/* Tree gravity and neighbour search against references:
 *   kernel     GADGET-2 spline (Springel 2005 eq. 4) vs its closed form, Poisson's equation with the
 *              cubic spline density, exactly Newtonian beyond h = 2.8 eps;
 *   multipole  the root node's monopole + quadrupole vs moments summed here, and the force from it on a far
 *              target record (gravity_partial_forces, the other-rank walk) vs the expansion evaluated here
 *              (and closer to direct summation than the monopole alone);
 *   ngb        tree_ngb_ball / tree_ngb_sym equal brute force (open and periodic, random H);
 *   hernquist  N = 2e4 Hernquist sphere: relative criterion alpha = 0.005 after a theta pass, median and
 *              99th-percentile relative force error vs direct summation, momentum, thread invariance;
 *   split      particles cut in two halves A, B at the median Morton key (trees in one key cube, as the
 *              ranks' trees): own walk + the other half's walk of the targets (gravity_targets,
 *              gravity_partial_forces: the multi-rank path) vs direct summation and vs the single tree.
 * Usage: test_gravity <section>. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "../test_rand.h"
#include "gravity.h"
#include "tree.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int failures = 0;
#define CHECK(cond, ...)                                                                                     \
  do {                                                                                                       \
    if (!(cond)) {                                                                                           \
      ++failures;                                                                                            \
      fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                                                   \
      fprintf(stderr, __VA_ARGS__);                                                                          \
      fputc('\n', stderr);                                                                                   \
    }                                                                                                        \
  } while (0)

static void random_direction(uint64_t *s, double r, double x[3])
{
  const double mu = 2 * test_rand(s) - 1, ph = 2 * M_PI * test_rand(s), st = sqrt(1 - mu * mu);
  x[0] = r * st * cos(ph);
  x[1] = r * st * sin(ph);
  x[2] = r * mu;
}

/* Hernquist (1990) sphere, M = 1, a = 1, truncated at r_max: M(<r) = r^2/(r+a)^2 inverted. */
static struct part *hernquist(size_t n, double r_max, double eps, uint64_t seed)
{
  struct part *p = calloc(n, sizeof *p);
  const double m_trunc = r_max * r_max / ((r_max + 1) * (r_max + 1));
  for (size_t i = 0; i < n; ++i) {
    const double s = sqrt(m_trunc * test_rand(&seed));
    random_direction(&seed, s / (1 - s), p[i].x);
    p[i].mass = m_trunc / (double)n;
    p[i].eps = eps;
    p[i].id = (int64_t)i;
    p[i].type = 1;
  }
  return p;
}

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double percentile(double *v, size_t n, double q)
{
  qsort(v, n, sizeof *v, cmp_double);
  size_t k = (size_t)(q * (double)(n - 1) + 0.5);
  return v[k];
}

static double norm3(const double a[3])
{
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* relative force errors |a - a_ref| / |a_ref| -> median, p99 */
static void force_errors(const struct part *p, const double (*a_ref)[3], size_t n, double *med, double *p99)
{
  double *e = malloc(n * sizeof *e);
  for (size_t i = 0; i < n; ++i) {
    double d[3] = {p[i].a_grav[0] - a_ref[i][0], p[i].a_grav[1] - a_ref[i][1], p[i].a_grav[2] - a_ref[i][2]};
    e[i] = norm3(d) / norm3(a_ref[i]);
  }
  *p99 = percentile(e, n, 0.99);
  *med = percentile(e, n, 0.5);
  free(e);
}

/* ---------------------------------------------------------------- kernel */

/* Springel 2005 eq. 4: W2(u), phi = -W2(r/h)/h (closed form, written out independently) */
static double w2_closed(double u)
{
  if (u < 0.5) return 16.0 / 3 * pow(u, 2) - 48.0 / 5 * pow(u, 4) + 32.0 / 5 * pow(u, 5) - 14.0 / 5;
  if (u < 1)
    return 1.0 / (15 * u) + 32.0 / 3 * pow(u, 2) - 16 * pow(u, 3) + 48.0 / 5 * pow(u, 4) -
           32.0 / 15 * pow(u, 5) - 16.0 / 5;
  return -1 / u;
}

/* cubic spline density kernel, Springel, Yoshida & White 2001 eq. (A1) form with support h */
static double w_spline(double r, double h)
{
  const double u = r / h, c = 8 / (M_PI * h * h * h);
  if (u < 0.5) return c * (1 - 6 * u * u + 6 * u * u * u);
  if (u < 1) return c * 2 * pow(1 - u, 3);
  return 0;
}

static void test_kernel(void)
{
  const double eps = 0.37, h = 2.8 * eps;
  double max_dphi = 0, max_dg = 0, max_poisson = 0;
  for (int k = 1; k < 400; ++k) {
    const double r = 1.2 * h * k / 400.0;
    double phi;
    const double g = gravity_softened_kernel(r, eps, &phi);
    const double phi_ref = -w2_closed(r / h) / h;
    max_dphi = fmax(max_dphi, fabs(phi - phi_ref) * h);
    /* g = -(1/r) dphi/dr, by a central difference of the closed form */
    const double dr = 1e-5 * h;
    const double dphidr = (-w2_closed((r + dr) / h) + w2_closed((r - dr) / h)) / h / (2 * dr);
    max_dg = fmax(max_dg, fabs(g + dphidr / r) * h * h * h);
    /* Poisson: (1/r^2) d/dr (r^2 dphi/dr) = -4 pi W(r, h)  (phi is the potential of unit mass, sign +) */
    if (fabs(r / h - 0.5) > 2e-3 && fabs(r / h - 1) > 2e-3) {
      const double dq = 1e-4 * r; /* truncation error ~ (dq/r)^2 */
      double gp, gm, pp, pm;
      gp = gravity_softened_kernel(r + dq, eps, &pp);
      gm = gravity_softened_kernel(r - dq, eps, &pm);
      /* r^2 dphi/dr = -g r^3 */
      const double flux_p = -gp * pow(r + dq, 3), flux_m = -gm * pow(r - dq, 3);
      const double lap = (flux_p - flux_m) / (2 * dq) / (r * r);
      max_poisson = fmax(max_poisson, fabs(lap + 4 * M_PI * w_spline(r, h)) * h * h * h);
    }
    if (r >= h) {
      CHECK(g == 1.0 / (r * r * r) && phi == 1.0 / r, "not exactly Newtonian at r = %g h: g r^3 = %.17g",
            r / h, g * r * r * r);
    }
  }
  double phi0;
  const double g0 = gravity_softened_kernel(0, eps, &phi0);
  printf("kernel: max |phi - closed form| h = %.2e, max |g + phi'/r| h^3 = %.2e, Poisson residual = %.2e\n",
         max_dphi, max_dg, max_poisson);
  printf("kernel: phi(0) eps = %.15f (Plummer-equivalent: 1), g(0) h^3 = %.12f (32/3)\n", phi0 * eps,
         g0 * h * h * h);
  CHECK(max_dphi < 1e-13, "potential differs from Springel 2005 eq. 4 by %g", max_dphi);
  CHECK(max_dg < 1e-6, "force kernel is not -phi'/r: %g", max_dg);
  CHECK(max_poisson < 1e-6, "softened potential does not solve Poisson with the spline density: %g",
        max_poisson);
  CHECK(fabs(phi0 * eps - 1) < 1e-14, "phi(0) = %.17g / eps", phi0 * eps);
  CHECK(fabs(g0 * h * h * h - 32.0 / 3) < 1e-12, "g(0) h^3 = %.17g", g0 * h * h * h);
}

/* ---------------------------------------------------------------- multipole */

static void test_multipole(void)
{
  uint64_t s = 99;
  enum { NC = 40 };
  struct part c[NC];
  memset(c, 0, sizeof c);
  double M = 0, com[3] = {0, 0, 0};
  for (int i = 0; i < NC; ++i) {
    /* lumpy cluster inside [0,1]x[0,0.5]x[0,0.3] */
    c[i].x[0] = test_rand(&s) * test_rand(&s);
    c[i].x[1] = 0.5 * test_rand(&s);
    c[i].x[2] = 0.3 * test_rand(&s) * test_rand(&s);
    c[i].mass = 0.5 + test_rand(&s);
    c[i].eps = 0.01;
    M += c[i].mass;
    for (int d = 0; d < 3; ++d)
      com[d] += c[i].mass * c[i].x[d];
  }
  for (int d = 0; d < 3; ++d)
    com[d] /= M;
  double Q[3][3] = {{0}};
  for (int i = 0; i < NC; ++i) {
    double d[3] = {c[i].x[0] - com[0], c[i].x[1] - com[1], c[i].x[2] - com[2]};
    double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        Q[a][b] += c[i].mass * (3 * d[a] * d[b] - (a == b) * r2);
  }
  struct tree t;
  CHECK(tree_build(&t, c, NULL, NC, 0, 8) == 0, "tree_build failed");
  const struct tree_grav_node *root = &t.grav[0];
  CHECK(fabs(t.nodes[0].mass - M) < 1e-13 * M && fabs(root->mass - M) < 1e-13 * M, "root mass %g vs %g",
        root->mass, M);
  const int map[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  double qerr = 0, qnorm = 0;
  for (int k = 0; k < 6; ++k) {
    qerr = fmax(qerr, fabs(root->quad[k] - Q[map[k][0]][map[k][1]]));
    qerr = fmax(qerr, fabs(t.nodes[0].quad[k] - Q[map[k][0]][map[k][1]]));
    qnorm = fmax(qnorm, fabs(Q[map[k][0]][map[k][1]]));
  }
  CHECK(qerr < 1e-12 * qnorm, "quadrupole differs by %g (norm %g)", qerr, qnorm);
  CHECK(fabs(root->com[0] - com[0]) < 1e-13 && fabs(root->com[1] - com[1]) < 1e-13 &&
            fabs(root->com[2] - com[2]) < 1e-13,
        "centre of mass differs");
  printf("multipole: root node M = %.6f, max |Q - Q_ref| = %.1e (|Q| = %.3f)\n", root->mass, qerr, qnorm);

  /* a far target record, as another rank sends it, with a loose Barnes-Hut criterion: the root alone */
  const double target[3] = {6.0, -4.0, 5.0};
  const struct gravity_opts o = {.G = 2.5, .alpha = 0, .theta_first = 0.9};
  const struct gravity_target tg = {{target[0], target[1], target[2]}, 0.0, 0.01, 0, 0};
  struct gravity_partial res;
  gravity_partial_forces(&t, &tg, 1, &o, &res);
  /* expansion evaluated here: phi = -G (M/r + r.Q.r / (2 r^5)), a = -grad phi, r = x - com */
  double r[3] = {target[0] - com[0], target[1] - com[1], target[2] - com[2]}, rn = norm3(r);
  double Qr[3] = {0, 0, 0}, rQr = 0;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b)
      Qr[a] += Q[a][b] * r[b];
    rQr += r[a] * Qr[a];
  }
  double a_exp[3], a_mono[3], a_dir[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    a_mono[a] = -o.G * M * r[a] / pow(rn, 3);
    a_exp[a] = a_mono[a] + o.G * (Qr[a] / pow(rn, 5) - 2.5 * rQr * r[a] / pow(rn, 7));
  }
  const double pot_exp = -o.G * (M / rn + 0.5 * rQr / pow(rn, 5));
  for (int i = 0; i < NC; ++i) {
    double d[3] = {c[i].x[0] - target[0], c[i].x[1] - target[1], c[i].x[2] - target[2]};
    double dn = norm3(d);
    for (int a = 0; a < 3; ++a)
      a_dir[a] += o.G * c[i].mass * d[a] / pow(dn, 3);
  }
  double e_exp[3], e_mono[3], e_quad[3];
  for (int a = 0; a < 3; ++a) {
    e_exp[a] = res.a[a] - a_exp[a];
    e_mono[a] = a_mono[a] - a_dir[a];
    e_quad[a] = res.a[a] - a_dir[a];
  }
  const double rel = norm3(e_exp) / norm3(a_exp);
  printf(
      "multipole: |a - expansion|/|a| = %.2e, pot error %.2e; vs direct: monopole %.2e, +quadrupole %.2e\n",
      rel, fabs(res.pot / pot_exp - 1), norm3(e_mono) / norm3(a_dir), norm3(e_quad) / norm3(a_dir));
  CHECK(rel < 1e-13, "force from a node differs from its expansion: %g", rel);
  CHECK(fabs(res.pot / pot_exp - 1) < 1e-13, "potential from a node differs from its expansion");
  CHECK(norm3(e_quad) < 0.2 * norm3(e_mono), "quadrupole does not improve on the monopole");
  CHECK(res.n_int == 1, "n_int = %g, expected 1 interaction (the root)", res.n_int);
  tree_free(&t);
}

/* ---------------------------------------------------------------- neighbour search */

static int cmp_int(const void *a, const void *b)
{
  return *(const int *)a - *(const int *)b;
}

static double wrap(double d, double L)
{
  if (L <= 0) return d;
  if (d > 0.5 * L) d -= L;
  if (d < -0.5 * L) d += L;
  return d;
}

static void test_ngb(void)
{
  enum { N = 6000, NQ = 400, CAP = 4000 };
  uint64_t s = 7;
  struct part *p = calloc(N, sizeof *p);
  struct gas *g = calloc(N, sizeof *g);
  for (int i = 0; i < N; ++i) {
    if (i < N / 2) {
      for (int d = 0; d < 3; ++d)
        p[i].x[d] = test_rand(&s);
    } else { /* clump straddling the periodic corner */
      for (int d = 0; d < 3; ++d)
        p[i].x[d] = fmod(1.0 + 0.08 * (test_rand(&s) - 0.5) * 2, 1.0);
    }
    p[i].mass = 1;
    p[i].eps = 0.01;
    g[i].h = 0.01 + 0.09 * pow(test_rand(&s), 3);
  }
  int *idx = malloc(CAP * sizeof *idx), *ref = malloc(CAP * sizeof *ref);
  double(*dx)[3] = malloc(CAP * sizeof *dx);
  for (int periodic = 0; periodic < 2; ++periodic) {
    const double L = periodic ? 1.0 : 0.0, box[3] = {L, L, L};
    struct tree t;
    CHECK(tree_build(&t, p, g, N, box, 8) == 0, "tree_build failed");
    long mismatches = 0, total = 0, dx_bad = 0;
    for (int q = 0; q < NQ; ++q) {
      const int i = (int)(test_rand(&s) * N);
      double x[3] = {p[i].x[0], p[i].x[1], p[i].x[2]};
      if (q % 3 == 0) /* also points that are not particles */
        for (int d = 0; d < 3; ++d)
          x[d] = test_rand(&s);
      const double r = 0.02 + 0.1 * test_rand(&s);
      for (int sym = 0; sym < 2; ++sym) {
        size_t nf = sym ? tree_ngb_sym(&t, x, r, idx, dx, CAP) : tree_ngb_ball(&t, x, r, idx, dx, CAP);
        size_t nr = 0;
        for (int j = 0; j < N; ++j) {
          double e[3], r2 = 0;
          for (int d = 0; d < 3; ++d) {
            e[d] = wrap(p[j].x[d] - x[d], L);
            r2 += e[d] * e[d];
          }
          const double lim = sym && g[j].h > r ? g[j].h : r;
          if (r2 < lim * lim) ref[nr++] = j;
        }
        for (size_t k = 0; k < nf && k < CAP; ++k) {
          const int j = idx[k];
          for (int d = 0; d < 3; ++d)
            if (fabs(dx[k][d] - wrap(p[j].x[d] - x[d], L)) > 1e-14) ++dx_bad;
        }
        total += (long)nr;
        if (nf != nr) {
          ++mismatches;
          continue;
        }
        qsort(idx, nf, sizeof *idx, cmp_int);
        if (memcmp(idx, ref, nf * sizeof *idx)) ++mismatches;
      }
    }
    printf("ngb (%s): %d queries x {ball, sym}, %ld neighbours in total, %ld mismatches, %ld bad dx\n",
           periodic ? "periodic" : "open", NQ, total, mismatches, dx_bad);
    CHECK(mismatches == 0 && dx_bad == 0, "neighbour search differs from brute force (%s)",
          periodic ? "periodic" : "open");
    /* capacity overflow reports the full count */
    double x[3] = {0.01, 0.01, 0.01};
    size_t full = tree_ngb_ball(&t, x, 0.1, idx, NULL, CAP);
    size_t part = tree_ngb_ball(&t, x, 0.1, idx, NULL, 5);
    CHECK(full == part && full > 5, "count with a small buffer %zu != %zu", part, full);
    /* tree_update_h: new H seen by the symmetric search */
    tree_free(&t);
  }
  {
    struct tree t;
    tree_build(&t, p, g, N, 0, 8);
    for (int j = 0; j < N; ++j)
      g[j].h *= 1.5;
    tree_update_h(&t, g);
    double x[3] = {0.5, 0.5, 0.5};
    size_t nf = tree_ngb_sym(&t, x, 0.001, idx, NULL, CAP), nr = 0;
    for (int j = 0; j < N; ++j) {
      double r2 = 0;
      for (int d = 0; d < 3; ++d)
        r2 += (p[j].x[d] - x[d]) * (p[j].x[d] - x[d]);
      nr += r2 < g[j].h * g[j].h;
    }
    CHECK(nf == nr, "after tree_update_h: %zu vs brute force %zu", nf, nr);
    tree_free(&t);
  }
  free(idx);
  free(ref);
  free(dx);
  free(p);
  free(g);
}

/* ---------------------------------------------------------------- Hernquist sphere */

#define N_HQ 20000
#define EPS_HQ 0.01
#define ALPHA 0.005
#define THETA_FIRST 0.5

static const double MED_MAX = 1e-3, P99_MAX = 1e-2;
/* Split walks vs the single tree: they differ only where a cell cut by the split (the root's path to the
   median key: 6 cells here) is accepted whole by the single tree but as its two parts by the split ones, or
   opened by one and not the other: a change of one term's multipole error, far below the tree's error vs
   direct summation (median 2.6e-4).  Measured (N = 2e4 Hernquist): median 1.7e-6, max 2.3e-4; bounds ~5x
   that. */
static const double SPLIT_VS_ONE_MED = 1e-5, SPLIT_VS_ONE_MAX = 1e-3;

static void set_a_old(struct part *p, size_t n)
{
  for (size_t i = 0; i < n; ++i)
    p[i].a_old = norm3(p[i].a_grav);
}

static void test_hernquist(void)
{
  const size_t n = N_HQ;
  struct part *p = hernquist(n, 100.0, EPS_HQ, 12345);
  int *act = malloc(n * sizeof *act);
  for (size_t i = 0; i < n; ++i)
    act[i] = (int)i;
  const struct gravity_opts o = {.G = 1.0, .alpha = ALPHA, .theta_first = THETA_FIRST};

  gravity_direct_forces(p, n, act, n, o.G);
  double(*a_dir)[3] = malloc(n * sizeof *a_dir), *pot_dir = malloc(n * sizeof *pot_dir);
  double mom_dir[3] = {0, 0, 0}, sum_ma_dir = 0;
  for (size_t i = 0; i < n; ++i) {
    memcpy(a_dir[i], p[i].a_grav, sizeof a_dir[i]);
    pot_dir[i] = p[i].pot;
    for (int d = 0; d < 3; ++d)
      mom_dir[d] += p[i].mass * p[i].a_grav[d];
    sum_ma_dir += p[i].mass * norm3(p[i].a_grav);
  }

  struct tree t;
  CHECK(tree_build(&t, p, NULL, n, 0, 8) == 0, "tree_build failed");
  double med, p99;
  gravity_tree_forces(&t, p, act, n, &o); /* a_old = 0: Barnes-Hut */
  force_errors(p, (const double(*)[3])a_dir, n, &med, &p99);
  double work = 0;
  for (size_t i = 0; i < n; ++i)
    work += p[i].work;
  printf("hernquist N=%zu: theta=%.2f pass: median %.2e, 99%% %.2e, %.0f interactions/particle\n", n,
         THETA_FIRST, med, p99, work / n);

  set_a_old(p, n);
  gravity_tree_forces(&t, p, act, n, &o);
  force_errors(p, (const double(*)[3])a_dir, n, &med, &p99);
  work = 0;
  double mom[3] = {0, 0, 0}, sum_ma = 0, *pe = malloc(n * sizeof *pe);
  for (size_t i = 0; i < n; ++i) {
    work += p[i].work;
    for (int d = 0; d < 3; ++d)
      mom[d] += p[i].mass * p[i].a_grav[d];
    sum_ma += p[i].mass * norm3(p[i].a_grav);
    pe[i] = fabs(p[i].pot / pot_dir[i] - 1);
  }
  const double pot_med = percentile(pe, n, 0.5);
  printf(
      "hernquist: alpha=%.3f pass: median relative force error %.2e (< %.0e), 99th percentile %.2e (< %.0e), "
      "%.0f interactions/particle\n",
      ALPHA, med, MED_MAX, p99, P99_MAX, work / n);
  printf("hernquist: median potential error %.2e; |sum m a| / sum m|a| = %.2e (direct summation %.2e)\n",
         pot_med, norm3(mom) / sum_ma, norm3(mom_dir) / sum_ma_dir);
  CHECK(med < MED_MAX, "median force error %g", med);
  CHECK(p99 < P99_MAX, "99th percentile force error %g", p99);
  CHECK(pot_med < 1e-3, "median potential error %g", pot_med);
  CHECK(norm3(mom) / sum_ma < 1e-3, "tree forces carry net momentum %g", norm3(mom) / sum_ma);
  CHECK(norm3(mom_dir) / sum_ma_dir < 1e-12, "direct forces carry net momentum %g",
        norm3(mom_dir) / sum_ma_dir);

#ifdef _OPENMP
  /* bit-identical for 1 and 2 threads */
  double(*a1)[3] = malloc(n * sizeof *a1);
  const int nt = omp_get_max_threads();
  omp_set_num_threads(1);
  gravity_tree_forces(&t, p, act, n, &o);
  for (size_t i = 0; i < n; ++i)
    memcpy(a1[i], p[i].a_grav, sizeof a1[i]);
  omp_set_num_threads(2);
  gravity_tree_forces(&t, p, act, n, &o);
  size_t differ = 0;
  for (size_t i = 0; i < n; ++i)
    differ += memcmp(a1[i], p[i].a_grav, sizeof a1[i]) != 0;
  omp_set_num_threads(nt);
  printf("hernquist: %zu particles differ between 1 and 2 threads\n", differ);
  CHECK(differ == 0, "%zu accelerations depend on the thread count", differ);
  free(a1);
#endif
  free(pe);
  tree_free(&t);
  free(a_dir);
  free(pot_dir);
  free(act);
  free(p);
}

/* ---------------------------------------------------------------- split */

/* Build t over p[0..n) in the key cube [lo, lo + side)^3 (the ranks' common cube). */
static int build_in_cube(struct tree *t, const struct part *p, size_t n, const double lo[3], double side)
{
  if (tree_build(t, p, NULL, n, 0, 8)) return -1;
  memcpy(t->key_lo, lo, sizeof t->key_lo);
  t->key_side = side;
  return tree_rebuild(t, p, NULL, n, 0, 8);
}

struct keyed_index {
  uint64_t key;
  size_t i;
};

static int cmp_keyed_index(const void *a, const void *b)
{
  const uint64_t x = ((const struct keyed_index *)a)->key, y = ((const struct keyed_index *)b)->key;
  return (x > y) - (x < y);
}

/* Forces on the n_own particles q (indices orig into the full set) from their own tree plus the other
   half's tree walked for their target records; added to a_sum/pot_sum/work_sum[orig[i]]. */
static void half_forces(struct part *q, size_t n_own, const size_t *orig, const struct tree *t_own,
                        const struct tree *t_other, const struct gravity_opts *o, double (*a_sum)[3],
                        double *pot_sum, double *work_sum)
{
  int *act = malloc(n_own * sizeof *act), *order = malloc(n_own * sizeof *order);
  struct gravity_target *tg = malloc(n_own * sizeof *tg);
  struct gravity_partial *res = malloc(n_own * sizeof *res);
  for (size_t i = 0; i < n_own; ++i)
    act[i] = (int)i;
  gravity_tree_forces(t_own, q, act, n_own, o);
  for (size_t i = 0; i < n_own; ++i) {
    memcpy(a_sum[orig[i]], q[i].a_grav, sizeof a_sum[0]);
    pot_sum[orig[i]] = q[i].pot;
    work_sum[orig[i]] = q[i].work;
  }
  const long n_grp = gravity_targets(t_own, q, act, n_own, tg, order);
  CHECK(n_grp > 0, "gravity_targets failed");
  gravity_partial_forces(t_other, tg, n_own, o, res);
  for (size_t m = 0; m < n_own; ++m) {
    const size_t i = orig[order[m]];
    for (int d = 0; d < 3; ++d)
      a_sum[i][d] += res[m].a[d];
    pot_sum[i] += res[m].pot;
    work_sum[i] += res[m].n_int;
  }
  free(act);
  free(order);
  free(tg);
  free(res);
}

static void test_split(void)
{
  const size_t n = N_HQ;
  struct part *p = hernquist(n, 100.0, EPS_HQ, 777);
  int *act = malloc(n * sizeof *act);
  for (size_t i = 0; i < n; ++i)
    act[i] = (int)i;
  const struct gravity_opts o = {.G = 1.0, .alpha = ALPHA, .theta_first = THETA_FIRST};
  gravity_direct_forces(p, n, act, n, o.G);
  set_a_old(p, n); /* exact |a| as a_old */
  double(*a_dir)[3] = malloc(n * sizeof *a_dir);
  for (size_t i = 0; i < n; ++i)
    memcpy(a_dir[i], p[i].a_grav, sizeof a_dir[i]);

  /* common key cube: the bounding cube of all particles */
  double mn[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, mx[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, side = 0, lo[3];
  for (size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      mn[d] = fmin(mn[d], p[i].x[d]);
      mx[d] = fmax(mx[d], p[i].x[d]);
    }
  for (int d = 0; d < 3; ++d)
    side = fmax(side, mx[d] - mn[d]);
  side *= 1.0 + 1e-6;
  for (int d = 0; d < 3; ++d)
    lo[d] = 0.5 * (mn[d] + mx[d]) - 0.5 * side;

  /* A: the n/2 smallest Morton keys (2^21 cells per axis, the interleaving of tree.c), B: the rest */
  struct keyed_index *ki = malloc(n * sizeof *ki);
  for (size_t i = 0; i < n; ++i) {
    uint64_t ic[3];
    for (int d = 0; d < 3; ++d) {
      const double f = fmin(fmax((p[i].x[d] - lo[d]) / side * 2097152.0, 0.0), 2097151.0);
      ic[d] = (uint64_t)f;
    }
    ki[i].key =
        tree_morton_spread3(ic[0]) << 2 | tree_morton_spread3(ic[1]) << 1 | tree_morton_spread3(ic[2]);
    ki[i].i = i;
  }
  qsort(ki, n, sizeof *ki, cmp_keyed_index);
  const size_t na = n / 2, nb = n - na;
  struct part *pa = malloc(na * sizeof *pa), *pb = malloc(nb * sizeof *pb);
  size_t *orig_a = malloc(na * sizeof *orig_a), *orig_b = malloc(nb * sizeof *orig_b);
  for (size_t k = 0; k < n; ++k) {
    if (k < na) {
      orig_a[k] = ki[k].i;
      pa[k] = p[ki[k].i];
    } else {
      orig_b[k - na] = ki[k].i;
      pb[k - na] = p[ki[k].i];
    }
  }
  CHECK(ki[na - 1].key < ki[na].key, "the median key is shared by both halves");
  free(ki);

  struct tree ta, tb, tall;
  CHECK(build_in_cube(&ta, pa, na, lo, side) == 0 && build_in_cube(&tb, pb, nb, lo, side) == 0 &&
            build_in_cube(&tall, p, n, lo, side) == 0,
        "tree_build failed");
  double(*a_split)[3] = malloc(n * sizeof *a_split), *pot_split = malloc(n * sizeof *pot_split),
  *work_split = malloc(n * sizeof *work_split);
  half_forces(pa, na, orig_a, &ta, &tb, &o, a_split, pot_split, work_split);
  half_forces(pb, nb, orig_b, &tb, &ta, &o, a_split, pot_split, work_split);

  /* vs direct summation */
  struct part *ps = malloc(n * sizeof *ps);
  memcpy(ps, p, n * sizeof *ps);
  for (size_t i = 0; i < n; ++i)
    memcpy(ps[i].a_grav, a_split[i], sizeof ps[i].a_grav);
  double med, p99;
  force_errors(ps, (const double(*)[3])a_dir, n, &med, &p99);
  double work = 0;
  for (size_t i = 0; i < n; ++i)
    work += work_split[i];
  printf("split: %zu + %zu particles at the median Morton key; own walk + other half's walk vs direct: "
         "median %.2e (< %.0e), 99%% %.2e (< %.0e), %.1f interactions/particle\n",
         na, nb, med, MED_MAX, p99, P99_MAX, work / (double)n);
  CHECK(med < MED_MAX && p99 < P99_MAX, "split forces: median %g, 99%% %g", med, p99);

  /* vs the single tree over all particles (same cube, same a_old) */
  gravity_tree_forces(&tall, p, act, n, &o);
  double work_one = 0, max_da = 0, max_dpot = 0, *da = malloc(n * sizeof *da);
  size_t n_differ = 0;
  for (size_t i = 0; i < n; ++i) {
    work_one += p[i].work;
    const double d[3] = {a_split[i][0] - p[i].a_grav[0], a_split[i][1] - p[i].a_grav[1],
                         a_split[i][2] - p[i].a_grav[2]};
    da[i] = norm3(d) / norm3(p[i].a_grav);
    n_differ += da[i] > 1e-12;
    max_da = fmax(max_da, da[i]);
    max_dpot = fmax(max_dpot, fabs(pot_split[i] / p[i].pot - 1));
  }
  const double med_da = percentile(da, n, 0.5), p99_da = percentile(da, n, 0.99);
  int n_cut = 0; /* cells of the single tree holding both halves (its Morton order is A then B) */
  for (int no = 0; no < tall.n_nodes; ++no)
    n_cut += (size_t)tall.nodes[no].first < na && (size_t)(tall.nodes[no].first + tall.nodes[no].count) > na;
  const double dwork = work / work_one - 1;
  printf(
      "split vs single tree (%d cells cut): |da|/|a| median %.2e (< %.0e), 99%% %.2e, max %.2e (< %.0e), "
      "%zu particles above 1e-12, max |dpot/pot| %.2e; interactions %+.3f %% (%.1f vs %.1f per particle)\n",
      n_cut, med_da, SPLIT_VS_ONE_MED, p99_da, max_da, SPLIT_VS_ONE_MAX, n_differ, max_dpot, 100 * dwork,
      work / (double)n, work_one / (double)n);
  CHECK(med_da < SPLIT_VS_ONE_MED && max_da < SPLIT_VS_ONE_MAX,
        "split forces differ from the single tree's: median %g, max %g", med_da, max_da);
  CHECK(fabs(dwork) < 0.01, "split walks do %+.2f %% of the single tree's interactions", 100 * dwork);

  tree_free(&ta);
  tree_free(&tb);
  tree_free(&tall);
  free(da);
  free(ps);
  free(a_split);
  free(pot_split);
  free(work_split);
  free(orig_a);
  free(orig_b);
  free(a_dir);
  free(pa);
  free(pb);
  free(act);
  free(p);
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr, "usage: %s kernel|multipole|ngb|hernquist|split\n", argv[0]);
    return 2;
  }
  if (!strcmp(argv[1], "kernel"))
    test_kernel();
  else if (!strcmp(argv[1], "multipole"))
    test_multipole();
  else if (!strcmp(argv[1], "ngb"))
    test_ngb();
  else if (!strcmp(argv[1], "hernquist"))
    test_hernquist();
  else if (!strcmp(argv[1], "split"))
    test_split();
  else {
    fprintf(stderr, "unknown section '%s'\n", argv[1]);
    return 2;
  }
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}

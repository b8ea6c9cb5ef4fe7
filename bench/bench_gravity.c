/* Tree gravity / neighbour search benchmark (prints figures; not a test).
 *
 * Usage: bench_gravity [ic.hdf5]
 * Reads the particles of a GADGET-layout HDF5 file (PartTypeN/Coordinates, Masses or Header/MassTable,
 * code units) if it exists, else samples a 4e4-particle Hernquist sphere (M = 1e11 M_sun, a = 3 kpc).
 * Softenings per type from Sillero et al. 2020 sect. 3 (standard IC): DM 0.32, stars 0.20, gas 0.16 kpc.
 * Prints: tree build time, gravity forces/s per core with alpha = 0.005 for 1 and 2 OpenMP threads,
 * interactions per particle, force errors vs direct summation on a 2000-particle subset, and the cost
 * of SPH-like neighbour searches (about 200 neighbours). */
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "../tests/test_rand.h"
#include "gravity.h"
#include "tree.h"
#include "units.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double eps_by_type[PART_NTYPES] = {0.16, 0.32, 0.20, 0.20, 0.20, 0.20}; /* kpc */

static double now_s(void)
{
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static struct part *hernquist(size_t n, double m_tot, double a, double r_max, uint64_t seed)
{
  struct part *p = calloc(n, sizeof *p);
  const double m_trunc = r_max * r_max / ((r_max + a) * (r_max + a)); /* M(<r) = M r^2/(r+a)^2 */
  for (size_t i = 0; i < n; ++i) {
    const double s = sqrt(m_trunc * test_rand(&seed)), r = a * s / (1 - s);
    const double mu = 2 * test_rand(&seed) - 1, ph = 2 * M_PI * test_rand(&seed), st = sqrt(1 - mu * mu);
    p[i].x[0] = r * st * cos(ph);
    p[i].x[1] = r * st * sin(ph);
    p[i].x[2] = r * mu;
    p[i].mass = m_tot * m_trunc / (double)n;
    p[i].type = PT_BULGE;
    p[i].eps = eps_by_type[PT_BULGE];
    p[i].id = (int64_t)i;
  }
  return p;
}

/* GADGET-layout HDF5 reader for the benchmark only (the host has snapshot.c). */
static struct part *read_ic(const char *path, size_t *n_out)
{
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return NULL;
  double mass_table[PART_NTYPES] = {0};
  hid_t hdr = H5Gopen2(f, "Header", H5P_DEFAULT);
  if (hdr >= 0) {
    hid_t at = H5Aopen(hdr, "MassTable", H5P_DEFAULT);
    if (at >= 0) {
      H5Aread(at, H5T_NATIVE_DOUBLE, mass_table);
      H5Aclose(at);
    }
    H5Gclose(hdr);
  }
  struct part *p = NULL;
  size_t n = 0;
  for (int type = 0; type < PART_NTYPES; ++type) {
    char name[64];
    snprintf(name, sizeof name, "PartType%d", type);
    if (H5Lexists(f, name, H5P_DEFAULT) <= 0) continue;
    snprintf(name, sizeof name, "PartType%d/Coordinates", type);
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0) continue;
    hid_t sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(sp, dims, NULL);
    H5Sclose(sp);
    const size_t m = (size_t)dims[0];
    double *x = malloc(3 * m * sizeof *x), *mass = malloc(m * sizeof *mass);
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x) < 0) {
      fprintf(stderr, "%s: cannot read %s\n", path, name);
      exit(1);
    }
    H5Dclose(d);
    snprintf(name, sizeof name, "PartType%d/Masses", type);
    hid_t dm = H5Lexists(f, name, H5P_DEFAULT) > 0 ? H5Dopen2(f, name, H5P_DEFAULT) : -1;
    if (dm >= 0) {
      H5Dread(dm, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, mass);
      H5Dclose(dm);
    } else {
      for (size_t k = 0; k < m; ++k)
        mass[k] = mass_table[type];
    }
    p = realloc(p, (n + m) * sizeof *p);
    for (size_t k = 0; k < m; ++k) {
      struct part *q = &p[n + k];
      memset(q, 0, sizeof *q);
      memcpy(q->x, x + 3 * k, sizeof q->x);
      q->mass = mass[k];
      q->type = type;
      q->eps = eps_by_type[type];
      q->id = (int64_t)(n + k);
    }
    n += m;
    free(x);
    free(mass);
  }
  H5Fclose(f);
  *n_out = n;
  return n ? p : NULL;
}

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double norm3(const double a[3])
{
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static void set_threads(int nt)
{
#ifdef _OPENMP
  omp_set_num_threads(nt);
#else
  (void)nt;
#endif
}

int main(int argc, char **argv)
{
  const char *path = argc > 1 ? argv[1] : "host_bench_ic.hdf5";
  size_t n = 0;
  struct part *p = read_ic(path, &n);
  if (p) {
    printf("bench_gravity: %zu particles from %s\n", n, path);
  } else {
    n = 40000;
    p = hernquist(n, 10.0, 3.0, 300.0, 2024);
    printf("bench_gravity: %s not found: Hernquist sphere, %zu particles, M = 1e11 M_sun, a = 3 kpc, eps = "
           "%.2f kpc\n",
           path, n, eps_by_type[PT_BULGE]);
  }
  int *act = malloc(n * sizeof *act);
  for (size_t i = 0; i < n; ++i)
    act[i] = (int)i;
  const struct gravity_opts o = {.G = G_CODE, .alpha = 0.005, .theta_first = 0.5};

  /* tree build */
  struct tree t;
  const int n_build = 20;
  double t0 = now_s();
  if (tree_build(&t, p, NULL, n, 0, 8)) {
    fprintf(stderr, "tree_build failed\n");
    return 1;
  }
  const double t_first = now_s() - t0;
  t0 = now_s();
  clock_t cb = clock();
  for (int k = 0; k < n_build; ++k)
    if (tree_rebuild(&t, p, NULL, n, 0, 8)) {
      fprintf(stderr, "tree_rebuild failed\n");
      return 1;
    }
  const double t_build = (now_s() - t0) / n_build,
               c_build = (double)(clock() - cb) / CLOCKS_PER_SEC / n_build;
  printf("tree build: first %.2f ms (fresh memory), tree_rebuild %.2f ms wall, %.2f ms CPU (%d nodes, leaf "
         "size 8)\n",
         1e3 * t_first, 1e3 * t_build, 1e3 * c_build, t.n_nodes);

  /* first step (Barnes-Hut), then the relative criterion with a_old = |a| */
  set_threads(1);
  t0 = now_s();
  gravity_tree_forces(&t, p, act, n, &o);
  const double t_bh = now_s() - t0;
  double work = 0;
  for (size_t i = 0; i < n; ++i) {
    p[i].a_old = norm3(p[i].a_grav);
    work += p[i].work;
  }
  printf("first step theta = %.2f, 1 thread: %.3f s, %.2f us/particle, %.0f interactions/particle\n",
         o.theta_first, t_bh, 1e6 * t_bh / n, work / n);
  for (int nt = 1; nt <= 2; ++nt) {
    set_threads(nt);
    const int reps = 3;
    t0 = now_s();
    const clock_t c0 = clock();
    for (int r = 0; r < reps; ++r)
      gravity_tree_forces(&t, p, act, n, &o);
    const double dt = (now_s() - t0) / reps, dt_cpu = (double)(clock() - c0) / CLOCKS_PER_SEC / reps;
    work = 0;
    for (size_t i = 0; i < n; ++i)
      work += p[i].work;
    printf("alpha = %.3f, %d thread(s): wall %.3f s = %.3g forces/s per core = %.2f us/particle per core; "
           "CPU time %.2f us/particle; %.0f interactions/particle\n",
           o.alpha, nt, dt, n / dt / nt, 1e6 * dt * nt / n, 1e6 * dt_cpu / n, work / n);
  }

  /* errors vs direct summation on a 2000-particle subset */
  const size_t n_sub = n < 2000 ? n : 2000;
  int *sub = malloc(n_sub * sizeof *sub);
  uint64_t seed = 17;
  for (size_t k = 0; k < n_sub; ++k)
    sub[k] = (int)(test_rand(&seed) * (double)n);
  double(*a_tree)[3] = malloc(n_sub * sizeof *a_tree);
  for (size_t k = 0; k < n_sub; ++k)
    memcpy(a_tree[k], p[sub[k]].a_grav, sizeof a_tree[k]);
  set_threads(1);
  const clock_t cd = clock();
  gravity_direct_forces(p, n, sub, n_sub, o.G);
  printf("direct summation (calibration): %.2f ns per pair (CPU time)\n",
         1e9 * (double)(clock() - cd) / CLOCKS_PER_SEC / ((double)n_sub * (double)n));
  double *err = malloc(n_sub * sizeof *err);
  for (size_t k = 0; k < n_sub; ++k) {
    const double *ad = p[sub[k]].a_grav;
    double d[3] = {a_tree[k][0] - ad[0], a_tree[k][1] - ad[1], a_tree[k][2] - ad[2]};
    err[k] = norm3(d) / norm3(ad);
  }
  qsort(err, n_sub, sizeof *err, cmp_double);
  printf("force error vs direct summation (%zu particles): median %.2e, 90%% %.2e, 99%% %.2e, max %.2e\n",
         n_sub, err[n_sub / 2], err[(size_t)(0.9 * (n_sub - 1))], err[(size_t)(0.99 * (n_sub - 1))],
         err[n_sub - 1]);

  /* neighbour search: H per particle enclosing about 200 neighbours (tuned on a subset) */
  const size_t n_ngb = n < 4000 ? n : 4000;
  double *h = malloc(n_ngb * sizeof *h);
  int *idx = malloc(100000 * sizeof *idx);
  double(*dx)[3] = malloc(100000 * sizeof *dx);
  for (size_t k = 0; k < n_ngb; ++k) {
    const double *x = p[(k * 9973) % n].x;
    double r = 1.0;
    for (int it = 0; it < 30; ++it) {
      size_t c = tree_ngb_ball(&t, x, r, idx, NULL, 100000);
      if (c >= 190 && c <= 210) break;
      r *= c > 0 ? pow(200.0 / (double)c, 1.0 / 3.0) : 2.0;
    }
    h[k] = r;
  }
  set_threads(1);
  size_t total = 0;
  t0 = now_s();
  cb = clock();
  for (int rep = 0; rep < 5; ++rep)
    for (size_t k = 0; k < n_ngb; ++k)
      total += tree_ngb_ball(&t, p[(k * 9973) % n].x, h[k], idx, dx, 100000);
  const double t_ball = (now_s() - t0) / (5.0 * n_ngb),
               c_ball = (double)(clock() - cb) / CLOCKS_PER_SEC / (5.0 * n_ngb);
  printf("tree_ngb_ball with separations: %.2f us/call wall, %.2f us/call CPU, %.0f neighbours/call\n",
         1e6 * t_ball, 1e6 * c_ball, (double)total / (5.0 * n_ngb));

  free(h);
  free(idx);
  free(dx);
  free(err);
  free(a_tree);
  free(sub);
  tree_free(&t);
  free(act);
  free(p);
  return 0;
}

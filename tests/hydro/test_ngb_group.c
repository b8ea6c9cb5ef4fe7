/* Group neighbour search (hydro/src/tree.c: tree_ngb_group_leaves + tree_ngb_filter) against brute force
 * and against the single-target searches tree_ngb_ball / tree_ngb_sym: for every particle of every target
 * group (tree nodes of <= 32 particles) the filtered list must hold exactly the particles within the radius
 * (ball: |dx| < r; symmetric: |dx| < max(H_i, H_j), nearest periodic image), in the same order as the
 * single-target search.  Open boundaries, a periodic cube and a periodic non-cubic box, with H varying by
 * a factor 10 over the particles.  Also checks sph_limiter_requests against a brute-force limiter. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test_rand.h"
#include "sph.h"
#include "tree.h"

static double sep(double d, double L)
{
  if (L > 0) d -= L * floor(d / L + 0.5);
  return d;
}

/* brute-force membership of j in the list of i */
static int inside(const struct part *p, const struct gas *g, int i, int j, double r, int sym, const double *L)
{
  double r2 = 0;
  for (int d = 0; d < 3; d++) {
    const double e = sep(p[j].x[d] - p[i].x[d], L[d]);
    r2 += e * e;
  }
  const double lim = sym ? fmax(g[i].h, g[j].h) : r;
  return r2 < lim * lim;
}

static int check_case(const char *name, const double L[3], size_t n, uint64_t seed)
{
  struct part *p = calloc(n, sizeof *p);
  struct gas *g = calloc(n, sizeof *g);
  const double ext[3] = {L[0] > 0 ? L[0] : 1.0, L[1] > 0 ? L[1] : 1.0, L[2] > 0 ? L[2] : 1.0};
  for (size_t i = 0; i < n; i++) {
    for (int d = 0; d < 3; d++) /* clustered towards the origin corner for a range of densities */
      p[i].x[d] = ext[d] * pow(test_rand(&seed), 1.5);
    p[i].mass = 1.0;
    g[i].h = 0.03 + 0.27 * test_rand(&seed) * test_rand(&seed);
    p[i].time_bin = (int)(10 * test_rand(&seed));
  }
  struct tree t = {0};
  if (tree_rebuild(&t, p, g, n, L[0] > 0 ? L : NULL, 8)) return 1;
  int *idx = malloc(n * sizeof *idx), *pos = malloc(n * sizeof *pos);
  double *dx = malloc(n * sizeof *dx), *dy = malloc(n * sizeof *dy), *dz = malloc(n * sizeof *dz),
         *r2 = malloc(n * sizeof *r2);
  struct tree_leaf_set ls = {0};
  long n_checked = 0, n_pairs = 0;
  int bad = 0;
  /* target groups: nodes of <= 32 particles */
  for (int no = 0; no >= 0 && !bad;) {
    const struct tree_ngb_node *nd = &t.ngb[no];
    if (nd->count > 32 && nd->child >= 0) {
      no = nd->child;
      continue;
    }
    for (int sym = 0; sym <= 1 && !bad; sym++) {
      double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, r_group = 0;
      for (int k = nd->first; k < nd->first + nd->count; k++) {
        const int i = t.index[k];
        for (int d = 0; d < 3; d++) {
          lo[d] = fmin(lo[d], t.x[k][d]);
          hi[d] = fmax(hi[d], t.x[k][d]);
        }
        r_group = fmax(r_group, sym ? g[i].h : 1.2 * g[i].h);
      }
      if (tree_ngb_group_leaves(&t, lo, hi, r_group, sym, NULL, 0, &ls)) return 1;
      for (int k = nd->first; k < nd->first + nd->count && !bad; k++) {
        const int i = t.index[k];
        const double r = sym ? g[i].h : 1.2 * g[i].h * (0.5 + 0.5 * test_rand(&seed)); /* any r <= r_group */
        const size_t m = tree_ngb_filter(&t, &ls, p[i].x, sym ? g[i].h : r, sym, pos, dx, dy, dz, r2);
        const size_t m1 =
            sym ? tree_ngb_sym(&t, p[i].x, g[i].h, idx, NULL, n) : tree_ngb_ball(&t, p[i].x, r, idx, NULL, n);
        size_t m_bf = 0;
        for (size_t j = 0; j < n; j++)
          m_bf += (size_t)inside(p, g, i, (int)j, r, sym, L);
        if (m != m1 || m != m_bf) {
          fprintf(stderr, "%s: particle %d (%s): group search %zu, single search %zu, brute force %zu\n",
                  name, i, sym ? "symmetric" : "ball", m, m1, m_bf);
          bad = 1;
          break;
        }
        for (size_t q = 0; q < m; q++) {
          const int j = t.index[pos[q]];
          const double d[3] = {sep(p[j].x[0] - p[i].x[0], L[0]), sep(p[j].x[1] - p[i].x[1], L[1]),
                               sep(p[j].x[2] - p[i].x[2], L[2])};
          if (j != idx[q] || !inside(p, g, i, j, r, sym, L) || fabs(dx[q] - d[0]) > 1e-12 ||
              fabs(dy[q] - d[1]) > 1e-12 || fabs(dz[q] - d[2]) > 1e-12 ||
              fabs(r2[q] - (dx[q] * dx[q] + dy[q] * dy[q] + dz[q] * dz[q])) > 1e-15) {
            fprintf(stderr, "%s: particle %d entry %zu: j %d vs %d or wrong separation\n", name, i, q, j,
                    idx[q]);
            bad = 1;
            break;
          }
        }
        n_checked++;
        n_pairs += (long)m;
      }
    }
    no = nd->next;
  }
  /* limiter requests: every third particle active, brute force over all pairs */
  int *act = malloc(n * sizeof *act), *req = malloc(n * sizeof *req), *req_bf = malloc(n * sizeof *req_bf);
  size_t n_act = 0;
  for (size_t i = 0; i < n; i += 3)
    act[n_act++] = (int)i;
  for (size_t j = 0; j < n; j++)
    req[j] = req_bf[j] = 99;
  tree_update_h(&t, g);
  sph_limiter_requests(&t, p, g, act, n_act, 2, req);
  int n_req = 0;
  for (size_t k = 0; k < n_act; k++) {
    const int i = act[k], allowed = p[i].time_bin + 2;
    for (size_t j = 0; j < n; j++)
      if (inside(p, g, i, (int)j, 0, 1, L) && p[j].time_bin > allowed && allowed < req_bf[j])
        req_bf[j] = allowed;
  }
  for (size_t j = 0; j < n; j++) {
    n_req += req_bf[j] < 99;
    if (req[j] != req_bf[j]) {
      fprintf(stderr, "%s: limiter request of particle %zu: %d, brute force %d\n", name, j, req[j],
              req_bf[j]);
      bad = 1;
      break;
    }
  }
  printf("%s: %zu particles, %ld searches, %ld neighbours (mean %.1f), %d limiter requests: %s\n", name, n,
         n_checked, n_pairs, n_checked ? (double)n_pairs / (double)n_checked : 0.0, n_req,
         bad ? "MISMATCH" : "all identical to brute force and to the single-target searches");
  tree_leaf_set_free(&ls);
  tree_free(&t);
  free(p);
  free(g);
  free(idx);
  free(pos);
  free(dx);
  free(dy);
  free(dz);
  free(r2);
  free(act);
  free(req);
  free(req_bf);
  return bad;
}

int main(void)
{
  const double open[3] = {0, 0, 0}, cube[3] = {1, 1, 1}, slab[3] = {1.0, 0.8, 0.7};
  int bad = check_case("open", open, 3000, 11);
  bad |= check_case("periodic cube", cube, 3000, 12);
  bad |= check_case("periodic 1 x 0.8 x 0.7", slab, 3000, 13);
  return bad;
}

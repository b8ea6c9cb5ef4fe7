/* Density-entropy SPH: density and smoothing length, then forces, and the neighbour time-step limiter's
 * requests.  See sph.h for the references.
 *
 * Neighbours are found for groups of active particles (tree nodes of <= SPH_GROUP_MAX particles): one tree
 * walk per group collects the leaves near the group's bounding box (grown by the members' search radii),
 * then each member filters those leaves by its own radius.  The filtered list holds the same particles in
 * the same (tree) order as a search of its own, so each particle's sums, and the results, do not depend on
 * the grouping or on the number of threads.  The pair loops read structure-of-arrays copies of the
 * particle fields in tree order. */
#include "sph.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "kernel.h"

#define SPH_NEWTON_MAX 60
#define SPH_H_RTOL 1e-10 /* converge H far below the 1e-6 rank-to-rank density agreement */
/** Search radius of the density iteration in units of the current H guess (a new search is needed only
 *  when H grows beyond it). */
#define SPH_SEARCH_SLACK 1.25
/** Largest group of active particles sharing one tree walk. */
#ifndef SPH_GROUP_MAX
#define SPH_GROUP_MAX 32
#endif

double sph_u_from_entropy(double A, double rho, double gamma)
{
  return A * pow(rho, gamma - 1.0) / (gamma - 1.0);
}

double sph_entropy_from_u(double u, double rho, double gamma)
{
  return u * (gamma - 1.0) / pow(rho, gamma - 1.0);
}

void sph_eos(struct gas *g, double gamma)
{
  g->pressure = g->entropy_pred * pow(g->rho, gamma);
  g->c_sound = sqrt(gamma * g->pressure / g->rho);
}

/* ------------------------------------------------------------------ buffers */

/* Grows the array at *pp (element size sz) to hold at least n elements; aborts when out of memory (the
   SPH passes have no error path, as before). */
static void grow(void *pp, size_t *cap, size_t n, size_t sz)
{
  if (n <= *cap) return;
  size_t c = *cap ? *cap : 256;
  while (c < n)
    c *= 2;
  void *old;
  memcpy(&old, pp, sizeof old);
  void *q = realloc(old, c * sz);
  if (!q) {
    fprintf(stderr, "SPH: out of memory (%zu elements)\n", n);
    abort();
  }
  memcpy(pp, &q, sizeof q);
  *cap = c;
}

/* Reallocates the array at *pp to exactly n elements of size sz (n > 0); aborts when out of memory. */
static void resize(void *pp, size_t n, size_t sz)
{
  void *old;
  memcpy(&old, pp, sizeof old);
  void *q = realloc(old, n * sz);
  if (!q) {
    fprintf(stderr, "SPH: out of memory (%zu elements)\n", n);
    abort();
  }
  memcpy(pp, &q, sizeof q);
}

/* One target's neighbour list (structure of arrays, per thread, kept across calls). */
struct ngb_list {
  size_t cap;
  int *pos;                           /* tree positions */
  double *dx, *dy, *dz, *r2;          /* x_j - x_i and |x_j - x_i|^2 */
  double *r, *m, *tw, *td;            /* density pass: distance, mass, per-neighbour terms */
  double *dvx, *dvy, *dvz;            /* density pass: v_j - v_i */
  struct tree_leaf_set group, single; /* leaves of the group walk / of a single-target walk */
};

static void list_reserve(struct ngb_list *L, size_t n)
{
  if (n <= L->cap) return;
  const size_t c = 2 * n + 256;
  resize(&L->pos, c, sizeof *L->pos);
  double **arr[11] = {&L->dx, &L->dy, &L->dz,  &L->r2,  &L->r,  &L->m,
                      &L->tw, &L->td, &L->dvx, &L->dvy, &L->dvz};
  for (int a = 0; a < 11; ++a)
    resize(arr[a], c, sizeof **arr[a]);
  L->cap = c;
}

static _Thread_local struct ngb_list tl_list;

/* Leaves of the tree near the box [lo, hi] (tree_ngb_group_leaves) into ls. */
static void find_leaves(const struct tree *t, const double lo[3], const double hi[3], double r, int sym,
                        const int *skip_key, int key_min, struct tree_leaf_set *ls)
{
  if (tree_ngb_group_leaves(t, lo, hi, r, sym, skip_key, key_min, ls)) {
    fprintf(stderr, "SPH: out of memory in the neighbour search\n");
    abort();
  }
}

/* Position x brought into the tree's box (as the tree stores positions). */
static void tree_position(const struct tree *t, const double x[3], double out[3])
{
  for (int d = 0; d < 3; ++d) {
    out[d] = x[d];
    if (t->box_size[d] > 0) {
      out[d] -= t->box_size[d] * floor(out[d] / t->box_size[d]);
      if (out[d] >= t->box_size[d]) out[d] = 0;
    }
  }
}

/* Active particles grouped by tree nodes of <= SPH_GROUP_MAX particles: members[start[g] .. start[g+1])
   are indices k into active[] of group g, in tree order.  Per calling thread, kept across calls. */
struct groups {
  int *k_of_pos, *members, *start;
  size_t cap_pos, cap_members, cap_start;
  size_t n_groups;
};

static _Thread_local struct groups tl_groups;

static void make_groups(struct groups *G, const struct tree *t, const int *active, size_t n_active)
{
  grow(&G->k_of_pos, &G->cap_pos, t->n + 1, sizeof *G->k_of_pos);
  grow(&G->members, &G->cap_members, n_active + 1, sizeof *G->members);
  for (size_t k = 0; k < t->n; ++k)
    G->k_of_pos[k] = -1;
  for (size_t k = 0; k < n_active; ++k)
    G->k_of_pos[t->rank[active[k]]] = (int)k;
  G->n_groups = 0;
  size_t n_mem = 0;
  for (int no = (t->n_nodes > 0 && t->n > 0) ? 0 : -1; no >= 0;) {
    const struct tree_ngb_node *nd = &t->ngb[no];
    if (nd->count > SPH_GROUP_MAX && nd->child >= 0) {
      no = nd->child;
      continue;
    }
    const size_t first = n_mem;
    for (int q = nd->first; q < nd->first + nd->count; ++q)
      if (G->k_of_pos[q] >= 0) G->members[n_mem++] = G->k_of_pos[q];
    if (n_mem > first) {
      grow(&G->start, &G->cap_start, G->n_groups + 2, sizeof *G->start);
      G->start[G->n_groups++] = (int)first;
    }
    no = nd->next;
  }
  grow(&G->start, &G->cap_start, G->n_groups + 1, sizeof *G->start);
  G->start[G->n_groups] = (int)n_mem;
}

/* Bounding box (tree coordinates) of the members of group g. */
static void group_box(const struct groups *G, size_t g, const struct tree *t, const struct part *p,
                      const int *active, double lo[3], double hi[3])
{
  for (int d = 0; d < 3; ++d) {
    lo[d] = HUGE_VAL;
    hi[d] = -HUGE_VAL;
  }
  for (int m = G->start[g]; m < G->start[g + 1]; ++m) {
    double x[3];
    tree_position(t, p[active[G->members[m]]].x, x);
    for (int d = 0; d < 3; ++d) {
      if (x[d] < lo[d]) lo[d] = x[d];
      if (x[d] > hi[d]) hi[d] = x[d];
    }
  }
}

/* ------------------------------------------------------------------ density */

/* Fields of the density pass in tree order (per calling thread, kept across calls). */
struct density_soa {
  size_t cap;
  double *m, *m_signed, *vx, *vy, *vz; /* m_signed: m with the sign of the previous div v */
};

static _Thread_local struct density_soa tl_dsoa;

static void density_soa_fill(struct density_soa *a, const struct tree *t, const struct part *p,
                             const struct gas *g)
{
  if (t->n > a->cap) {
    double **arr[5] = {&a->m, &a->m_signed, &a->vx, &a->vy, &a->vz};
    for (int k = 0; k < 5; ++k)
      resize(arr[k], t->n, sizeof **arr[k]);
    a->cap = t->n;
  }
  const long n = (long)t->n;
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k) {
    const int j = t->index[k];
    a->m[k] = p[j].mass;
    a->m_signed[k] = g[j].div_v < 0.0 ? -p[j].mass : p[j].mass;
    a->vx[k] = g[j].v_pred[0];
    a->vy[k] = g[j].v_pred[1];
    a->vz[k] = g[j].v_pred[2];
  }
}

/* Results of the density pass, committed after the parallel loop so that every particle reads its
 * neighbours' previous div v (Cullen & Dehnen's R_i) whatever the thread schedule. */
struct density_result {
  double h, rho, f_gradh, n_ngb, div_v, curl_v, shear2, R_cd;
  int iterations, limited;
};

/* Where a member's neighbours come from: the leaves of its group's walk (radius r_group) or, for a larger
   radius, a walk of its own. */
struct density_src {
  const struct tree *t;
  const struct density_soa *a;
  double r_group;
};

/* The neighbours within R of x (tree coordinates): list, distances r and masses.  Returns the count. */
static size_t density_gather(const struct density_src *S, struct ngb_list *L, const double x[3], double R)
{
  struct tree_leaf_set *ls = &L->group;
  if (R > S->r_group) {
    find_leaves(S->t, x, x, R, 0, NULL, 0, &L->single);
    ls = &L->single;
  }
  list_reserve(L, ls->n_part + 1);
  const size_t n = tree_ngb_filter(S->t, ls, x, R, 0, L->pos, L->dx, L->dy, L->dz, L->r2);
  for (size_t k = 0; k < n; k++) {
    L->r[k] = sqrt(L->r2[k]);
    L->m[k] = S->a->m[L->pos[k]];
  }
  return n;
}

/* Sums over the neighbours at fixed H: mass density (uncorrected) and its H-derivative.  Each term is
   computed without branches (q clamped to 1, where w = dw = 0) and added to one of four partial sums
   (term k to sum k mod 4, combined at the end): a fixed order, the same with and without SSE2 and whatever
   the alignment of the buffers, so results do not depend on the thread. */
static void density_sums(const struct ngb_list *L, size_t n, double H, double *rho, double *drho_dH)
{
  const double *r = L->r, *m = L->m, Hinv = 1.0 / H;
  double s[4] = {0.0, 0.0, 0.0, 0.0}, ds[4] = {0.0, 0.0, 0.0, 0.0};
  size_t k = 0;
#ifdef __SSE2__
  {
    const __m128d one = _mm_set1_pd(1.0), vHinv = _mm_set1_pd(Hinv), c6 = _mm_set1_pd(6.0),
                  c35_3 = _mm_set1_pd(35.0 / 3.0), c56_3 = _mm_set1_pd(-(56.0 / 3.0)), c5 = _mm_set1_pd(5.0),
                  c3 = _mm_set1_pd(3.0);
    __m128d s01 = _mm_setzero_pd(), s23 = s01, d01 = s01, d23 = s01;
#define DENSITY_TERMS(off, S, D)                                                                             \
  do {                                                                                                       \
    const __m128d q = _mm_min_pd(_mm_mul_pd(_mm_loadu_pd(r + k + (off)), vHinv), one);                       \
    const __m128d t = _mm_sub_pd(one, q), t2 = _mm_mul_pd(t, t), t3 = _mm_mul_pd(t2, t);                     \
    const __m128d poly =                                                                                     \
        _mm_add_pd(_mm_add_pd(one, _mm_mul_pd(c6, q)), _mm_mul_pd(_mm_mul_pd(c35_3, q), q));                 \
    const __m128d w = _mm_mul_pd(_mm_mul_pd(t3, t3), poly);                                                  \
    const __m128d dw =                                                                                       \
        _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(_mm_mul_pd(c56_3, q), _mm_add_pd(one, _mm_mul_pd(c5, q))), t2),     \
                   _mm_mul_pd(t2, t));                                                                       \
    const __m128d mk = _mm_loadu_pd(m + k + (off));                                                          \
    S = _mm_add_pd(S, _mm_mul_pd(mk, w));                                                                    \
    D = _mm_add_pd(D, _mm_mul_pd(mk, _mm_add_pd(_mm_mul_pd(c3, w), _mm_mul_pd(q, dw))));                     \
  } while (0)
    for (; k + 4 <= n; k += 4) {
      DENSITY_TERMS(0, s01, d01);
      DENSITY_TERMS(2, s23, d23);
    }
#undef DENSITY_TERMS
    _mm_storeu_pd(s, s01);
    _mm_storeu_pd(s + 2, s23);
    _mm_storeu_pd(ds, d01);
    _mm_storeu_pd(ds + 2, d23);
  }
#endif
  for (int c = 0; k < n; k++, c = (c + 1) & 3) {
    double q = r[k] * Hinv;
    q = q < 1.0 ? q : 1.0;
    const double t = 1.0 - q, t2 = t * t, t3 = t2 * t;
    const double w = t3 * t3 * (1.0 + 6.0 * q + (35.0 / 3.0) * q * q);
    const double dw = -(56.0 / 3.0) * q * (1.0 + 5.0 * q) * t2 * (t2 * t);
    s[c] += m[k] * w;
    ds[c] += m[k] * (3.0 * w + q * dw);
  }
  const double Hi3 = KERNEL_NORM * Hinv * Hinv * Hinv;
  *rho = ((s[0] + s[1]) + (s[2] + s[3])) * Hi3;
  *drho_dH = -((ds[0] + ds[1]) + (ds[2] + ds[3])) * Hi3 * Hinv;
}

/* 3x3 inverse; returns 0 if singular (relative to the matrix norm). */
static int invert3(const double a[9], double inv[9])
{
  const double c0 = a[4] * a[8] - a[5] * a[7], c1 = a[5] * a[6] - a[3] * a[8], c2 = a[3] * a[7] - a[4] * a[6];
  const double det = a[0] * c0 + a[1] * c1 + a[2] * c2;
  double norm = 0.0;
  for (int k = 0; k < 9; k++)
    norm = fmax(norm, fabs(a[k]));
  if (!(fabs(det) > 1e-6 * norm * norm * norm)) return 0;
  const double id = 1.0 / det;
  inv[0] = c0 * id;
  inv[1] = (a[2] * a[7] - a[1] * a[8]) * id;
  inv[2] = (a[1] * a[5] - a[2] * a[4]) * id;
  inv[3] = c1 * id;
  inv[4] = (a[0] * a[8] - a[2] * a[6]) * id;
  inv[5] = (a[2] * a[3] - a[0] * a[5]) * id;
  inv[6] = c2 * id;
  inv[7] = (a[1] * a[6] - a[0] * a[7]) * id;
  inv[8] = (a[0] * a[4] - a[1] * a[3]) * id;
  return 1;
}

/* Velocity gradient V = D T^-1 (Cullen & Dehnen 2010 eq. 18), R_i (their eq. 17) and the shear.
   D = sum_j (v_j - v_i) grad_i W_ij m_j (x_j - x_i) and T = sum_j (x_j - x_i) grad_i W_ij m_j (x_j - x_i)
   (symmetric) over the neighbours with r < H: per-neighbour factors first (branch-free: 0 beyond H and at
   r = 0), then the sums in two interleaved partial sums (even and odd entries, a fixed order). */
static void velocity_gradient(const struct density_soa *a, const double vi[3], const struct ngb_list *L,
                              size_t n, double H, double rho, struct density_result *res)
{
  const double Hinv = 1.0 / H, W_norm = KERNEL_NORM * Hinv * Hinv * Hinv, dW_norm = W_norm * Hinv;
  double *Wm = L->tw, *gw = L->td, *dvx = L->dvx, *dvy = L->dvy, *dvz = L->dvz;
  for (size_t k = 0; k < n; k++) {
    const double r = L->r[k];
    double q = r * Hinv;
    q = q < 1.0 ? q : 1.0;
    const int j = L->pos[k];
    Wm[k] = a->m_signed[j] * (W_norm * kernel_w_poly(q));
    const double rinv = r > 0.0 ? 1.0 / r : 0.0;
    gw[k] = -L->m[k] * (dW_norm * kernel_dw_poly(q)) * rinv; /* grad_i W_ij = -dW/dr (x_j - x_i)/r */
    dvx[k] = a->vx[j] - vi[0];
    dvy[k] = a->vy[j] - vi[1];
    dvz[k] = a->vz[j] - vi[2];
  }
  /* sums: R, D (9 entries), T (xx yy zz xy xz yz) */
  double acc[2][16] = {{0.0}};
  size_t k = 0;
#ifdef __SSE2__
  {
    __m128d v[16];
    for (int c = 0; c < 16; c++)
      v[c] = _mm_setzero_pd();
    for (; k + 2 <= n; k += 2) {
      const __m128d g = _mm_loadu_pd(gw + k);
      const __m128d dx = _mm_loadu_pd(L->dx + k), dy = _mm_loadu_pd(L->dy + k), dz = _mm_loadu_pd(L->dz + k);
      const __m128d gx = _mm_mul_pd(g, dx), gy = _mm_mul_pd(g, dy), gz = _mm_mul_pd(g, dz);
      const __m128d ux = _mm_loadu_pd(dvx + k), uy = _mm_loadu_pd(dvy + k), uz = _mm_loadu_pd(dvz + k);
      v[0] = _mm_add_pd(v[0], _mm_loadu_pd(Wm + k));
      v[1] = _mm_add_pd(v[1], _mm_mul_pd(ux, gx));
      v[2] = _mm_add_pd(v[2], _mm_mul_pd(ux, gy));
      v[3] = _mm_add_pd(v[3], _mm_mul_pd(ux, gz));
      v[4] = _mm_add_pd(v[4], _mm_mul_pd(uy, gx));
      v[5] = _mm_add_pd(v[5], _mm_mul_pd(uy, gy));
      v[6] = _mm_add_pd(v[6], _mm_mul_pd(uy, gz));
      v[7] = _mm_add_pd(v[7], _mm_mul_pd(uz, gx));
      v[8] = _mm_add_pd(v[8], _mm_mul_pd(uz, gy));
      v[9] = _mm_add_pd(v[9], _mm_mul_pd(uz, gz));
      v[10] = _mm_add_pd(v[10], _mm_mul_pd(dx, gx));
      v[11] = _mm_add_pd(v[11], _mm_mul_pd(dy, gy));
      v[12] = _mm_add_pd(v[12], _mm_mul_pd(dz, gz));
      v[13] = _mm_add_pd(v[13], _mm_mul_pd(dx, gy));
      v[14] = _mm_add_pd(v[14], _mm_mul_pd(dx, gz));
      v[15] = _mm_add_pd(v[15], _mm_mul_pd(dy, gz));
    }
    for (int c = 0; c < 16; c++) {
      _mm_storel_pd(&acc[0][c], v[c]);
      _mm_storeh_pd(&acc[1][c], v[c]);
    }
  }
#endif
  for (; k < n; k++) {
    double *A = acc[k & 1];
    const double gx = gw[k] * L->dx[k], gy = gw[k] * L->dy[k], gz = gw[k] * L->dz[k];
    A[0] += Wm[k];
    A[1] += dvx[k] * gx;
    A[2] += dvx[k] * gy;
    A[3] += dvx[k] * gz;
    A[4] += dvy[k] * gx;
    A[5] += dvy[k] * gy;
    A[6] += dvy[k] * gz;
    A[7] += dvz[k] * gx;
    A[8] += dvz[k] * gy;
    A[9] += dvz[k] * gz;
    A[10] += L->dx[k] * gx;
    A[11] += L->dy[k] * gy;
    A[12] += L->dz[k] * gz;
    A[13] += L->dx[k] * gy;
    A[14] += L->dx[k] * gz;
    A[15] += L->dy[k] * gz;
  }
  double S[16];
  for (int c = 0; c < 16; c++)
    S[c] = acc[0][c] + acc[1][c];
  const double R = S[0];
  double D[9], T[9] = {S[10], S[13], S[14], S[13], S[11], S[15], S[14], S[15], S[12]};
  for (int c = 0; c < 9; c++)
    D[c] = S[1 + c];
  double Ti[9], V[9];
  if (invert3(T, Ti)) {
    for (int s = 0; s < 3; s++)
      for (int c = 0; c < 3; c++)
        V[3 * s + c] = D[3 * s] * Ti[c] + D[3 * s + 1] * Ti[3 + c] + D[3 * s + 2] * Ti[6 + c];
  } else {
    for (int k = 0; k < 9; k++)
      V[k] = D[k] / rho; /* T -> rho I for a regular particle distribution */
  }
  const double div = V[0] + V[4] + V[8];
  const double cx = V[7] - V[5], cy = V[2] - V[6], cz = V[3] - V[1];
  double s2 = 0.0;
  for (int s = 0; s < 3; s++)
    for (int c = 0; c < 3; c++) {
      const double sh = 0.5 * (V[3 * s + c] + V[3 * c + s]) - (s == c ? div / 3.0 : 0.0);
      s2 += sh * sh;
    }
  res->div_v = div;
  res->curl_v = sqrt(cx * cx + cy * cy + cz * cz);
  res->shear2 = s2;
  res->R_cd = R / rho;
}

/* H of the particles of node nd that have none, from the density of node from (its ancestor or itself). */
static void guess_h_cells(const struct tree *t, int nd, int from, const struct part *p, struct gas *g,
                          const struct sph_opts *o)
{
  const struct tree_node *c = &t->nodes[nd];
  if (c->child >= 0 && c->count >= o->n_ngb) {
    for (int ch = c->child; ch < c->child + c->n_child; ++ch)
      guess_h_cells(t, ch, t->nodes[ch].count >= o->n_ngb ? ch : nd, p, g, o);
    return;
  }
  const struct tree_node *f = &t->nodes[from];
  const double rho = f->mass / (f->side * f->side * f->side);
  for (int k = c->first; k < c->first + c->count; ++k) {
    const int i = t->index[k];
    if (g[i].h > 0.0) continue;
    double H = cbrt(3.0 * o->n_ngb * p[i].mass / (4.0 * KERNEL_PI * rho));
    if (!(H > 0.0) || !isfinite(H)) H = 0.1 * o->h_max; /* coincident particles: a cell of zero size */
    g[i].h = fmin(fmax(H, o->h_min), o->h_max);
  }
}

int sph_guess_h(const struct part *p, struct gas *g, size_t n, const struct sph_opts *o)
{
  size_t missing = 0;
  for (size_t i = 0; i < n; i++)
    missing += !(g[i].h > 0.0);
  if (!missing) return 0;
  struct tree t = {0};
  if (tree_build(&t, p, NULL, n, NULL, 8)) return -1;
  if (t.n_nodes > 0) guess_h_cells(&t, 0, 0, p, g, o);
  tree_free(&t);
  return 0;
}

/* First H guess of a particle: its (drifted) H within [h_min, h_max]. */
static double h_guess(const struct gas *gi, const struct sph_opts *o)
{
  const double H = gi->h > 0.0 ? gi->h : o->h_max;
  return fmin(fmax(H, o->h_min), o->h_max);
}

/* Newton iteration on F(H) = H^3 rho(H) - N_ngb m 3/(4 pi) for one particle, then its velocity gradient. */
static void density_one(const struct density_src *S, struct ngb_list *L, const struct part *p,
                        const struct gas *g, int i, const struct sph_opts *o, struct density_result *res)
{
  const double m_i = p[i].mass;
  const double target = o->n_ngb * m_i * 3.0 / (4.0 * KERNEL_PI); /* H^3 rho = target */
  double x[3];
  tree_position(S->t, p[i].x, x);
  double H = h_guess(&g[i], o);
  double lo = o->h_min, hi = o->h_max; /* bracket of the root of F(H) = H^3 rho(H) - target */
  double search_r = 0.0;
  size_t n = 0;
  double rho = 0.0, drho_dH = 0.0;
  int it, limited = 0;
  for (it = 1; it <= SPH_NEWTON_MAX; it++) {
    if (H > search_r) {
      search_r = fmin(SPH_SEARCH_SLACK * H, o->h_max);
      if (search_r < H) search_r = H;
      n = density_gather(S, L, x, search_r);
    }
    density_sums(L, n, H, &rho, &drho_dH);
    const double F = H * H * H * rho - target;
    const double dF = 3.0 * H * H * rho + H * H * H * drho_dH;
    if (F < 0.0)
      lo = H;
    else
      hi = H;
    if (F == 0.0) break;
    double Hn = (dF > 0.0) ? H - F / dF : -1.0;
    if (!(Hn > lo && Hn < hi)) { /* no usable Newton step: grow/shrink geometrically, then bisect */
      if (F < 0.0 && hi >= o->h_max)
        Hn = fmin(2.0 * H, 0.5 * (H + hi));
      else if (F > 0.0 && lo <= o->h_min)
        Hn = fmax(0.5 * H, 0.5 * (H + lo));
      else
        Hn = 0.5 * (lo + hi);
    }
    if (fabs(Hn - H) <= SPH_H_RTOL * H) {
      H = Hn;
      if (H > search_r) n = density_gather(S, L, x, (search_r = H));
      density_sums(L, n, H, &rho, &drho_dH);
      break;
    }
    if (hi - lo <= SPH_H_RTOL * H) { /* at a limit (h_min/h_max) */
      H = (F < 0.0) ? hi : lo;
      if (H > search_r) n = density_gather(S, L, x, (search_r = H));
      density_sums(L, n, H, &rho, &drho_dH);
      limited = (H >= o->h_max * (1 - 1e-12) || H <= o->h_min * (1 + 1e-12));
      break;
    }
    H = Hn;
  }
  /* Dehnen & Aly 2012 eq. 18: remove part of the self-contribution */
  const double eps = kernel_self_correction(o->n_ngb);
  const double W0 = KERNEL_NORM / (H * H * H);
  const double rho_c = rho - eps * m_i * W0;
  const double drho_c = drho_dH + 3.0 * eps * m_i * W0 / H;
  res->h = H;
  res->rho = rho_c;
  res->f_gradh = 1.0 / (1.0 + H / (3.0 * rho_c) * drho_c); /* Springel & Hernquist 2002 eq. 8 */
  res->n_ngb = (4.0 * KERNEL_PI / 3.0) * H * H * H * rho / m_i;
  res->iterations = it;
  res->limited = limited;
  velocity_gradient(S->a, g[i].v_pred, L, n, H, rho_c, res);
}

/* Cullen & Dehnen 2010 section 3 (eqs. 13-17): local alpha from the shock indicator, decay otherwise. */
static double viscosity_alpha(const struct gas *gi, const struct density_result *r, double ddiv_dt, double dt,
                              const struct sph_opts *o)
{
  if (o->alpha_fixed >= 0.0) return o->alpha_fixed;
  const double lim = 2.0 * pow(1.0 - r->R_cd, 4.0) * r->div_v; /* eq. 17 */
  const double xi = (lim * lim + r->shear2 > 0.0) ? lim * lim / (lim * lim + r->shear2) : 0.0;
  const double A = xi * fmax(-ddiv_dt, 0.0);
  const double vsig = fmax(gi->v_sig, gi->c_sound);
  const double H2A = r->h * r->h * A;
  double alpha_loc = (H2A > 0.0) ? o->alpha_max * H2A / (vsig * vsig + H2A) : 0.0;
  alpha_loc = fmax(alpha_loc, o->alpha_min);
  double alpha = gi->alpha_visc;
  if (alpha < alpha_loc || dt <= 0.0) return alpha_loc;
  const double tau = r->h / (2.0 * o->decay_length * vsig);
  return alpha_loc + (alpha - alpha_loc) * exp(-dt / tau);
}

struct result_buf {
  struct density_result *res;
  size_t cap;
};
static _Thread_local struct result_buf tl_results;

void sph_density(const struct tree *t, struct part *p, struct gas *g, const int *active, size_t n_active,
                 const double *dt_code, const struct sph_opts *o, struct sph_stats *st)
{
  struct result_buf *rb = &tl_results;
  grow(&rb->res, &rb->cap, n_active + 1, sizeof *rb->res);
  struct density_result *res = rb->res;
  struct groups *G = &tl_groups;
  make_groups(G, t, active, n_active);
  struct density_soa *a = &tl_dsoa;
  density_soa_fill(a, t, p, g);
  long long inter = 0;
  const long n_groups = (long)G->n_groups;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : inter)
  for (long gr = 0; gr < n_groups; gr++) {
    struct ngb_list *L = &tl_list;
    double lo[3], hi[3], r_group = 0.0;
    group_box(G, (size_t)gr, t, p, active, lo, hi);
    for (int m = G->start[gr]; m < G->start[gr + 1]; ++m) {
      const double H = h_guess(&g[active[G->members[m]]], o);
      r_group = fmax(r_group, fmax(fmin(SPH_SEARCH_SLACK * H, o->h_max), H));
    }
    struct density_src S = {t, a, r_group};
    find_leaves(t, lo, hi, r_group, 0, NULL, 0, &L->group);
    for (int m = G->start[gr]; m < G->start[gr + 1]; ++m) {
      const int k = G->members[m];
      density_one(&S, L, p, g, active[k], o, &res[k]);
      inter += (long long)(res[k].n_ngb + 0.5) * res[k].iterations;
    }
  }
  int n_lim = 0, it_max = 0;
  for (size_t k = 0; k < n_active; k++) {
    struct gas *gi = &g[active[k]];
    const struct density_result *r = &res[k];
    const double dt = dt_code ? dt_code[k] : 0.0;
    if (!dt_code) /* first call of a run: the ICs give u, the entropy follows from the density */
      gi->entropy = gi->entropy_pred = sph_entropy_from_u(gi->u, r->rho, o->gamma);
    const double ddiv_dt = (dt > 0.0) ? (r->div_v - gi->div_v) / dt : 0.0;
    gi->alpha_visc = viscosity_alpha(gi, r, ddiv_dt, dt, o);
    gi->div_v_old = gi->div_v;
    gi->h = r->h;
    gi->rho = r->rho;
    gi->f_gradh = r->f_gradh;
    gi->n_ngb = r->n_ngb;
    gi->div_v = r->div_v;
    gi->curl_v = r->curl_v;
    gi->shear2 = r->shear2;
    gi->R_cd = r->R_cd;
    sph_eos(gi, o->gamma);
    gi->balsara =
        fabs(r->div_v) / (fabs(r->div_v) + r->curl_v + 1e-4 * gi->c_sound / r->h); /* Balsara 1995 */
    /* conduction off where viscosity is active (Price 2008 switch limited as in Borrow et al. 2022) */
    gi->alpha_cond = o->alpha_cond * fmax(0.0, 1.0 - gi->alpha_visc / o->alpha_max);
    n_lim += r->limited;
    if (r->iterations > it_max) it_max = r->iterations;
  }
  if (st) {
    st->interactions += inter;
    st->n_h_limited += n_lim;
    if (it_max > st->max_iterations) st->max_iterations = it_max;
  }
}

/* ------------------------------------------------------------------ forces */

/* Fields of the force pass in tree order (per calling thread, kept across calls). */
struct force_soa {
  size_t cap;
  double *m, *vx, *vy, *vz, *h, *dW_norm;    /* dW_norm = KERNEL_NORM / H^4 */
  double *rho, *c_sound, *pressure, *P_rho2; /* P_rho2 = f P / rho^2 */
  double *alpha_bal, *u, *alpha_cond;        /* alpha * Balsara factor; u from the predicted entropy */
  int *bin;
  size_t cap_bin;
};

static _Thread_local struct force_soa tl_fsoa;

static void force_soa_fill(struct force_soa *a, const struct tree *t, const struct part *p,
                           const struct gas *g, double gamma)
{
  if (t->n > a->cap) {
    double **arr[13] = {&a->m,       &a->vx,       &a->vy,     &a->vz,        &a->h, &a->dW_norm,   &a->rho,
                        &a->c_sound, &a->pressure, &a->P_rho2, &a->alpha_bal, &a->u, &a->alpha_cond};
    for (int k = 0; k < 13; ++k)
      resize(arr[k], t->n, sizeof **arr[k]);
    a->cap = t->n;
  }
  grow(&a->bin, &a->cap_bin, t->n + 1, sizeof *a->bin);
  const long n = (long)t->n;
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k) {
    const int j = t->index[k];
    const struct gas *gj = &g[j];
    const double Hinv = 1.0 / gj->h, Hinv3 = Hinv * Hinv * Hinv;
    a->m[k] = p[j].mass;
    a->vx[k] = gj->v_pred[0];
    a->vy[k] = gj->v_pred[1];
    a->vz[k] = gj->v_pred[2];
    a->h[k] = gj->h;
    a->dW_norm[k] = KERNEL_NORM * Hinv3 * Hinv;
    a->rho[k] = gj->rho;
    a->c_sound[k] = gj->c_sound;
    a->pressure[k] = gj->pressure;
    a->P_rho2[k] = gj->f_gradh * gj->pressure / (gj->rho * gj->rho);
    a->alpha_bal[k] = gj->alpha_visc * gj->balsara;
    a->u[k] = sph_u_from_entropy(gj->entropy_pred, gj->rho, gamma);
    a->alpha_cond[k] = gj->alpha_cond;
    a->bin[k] = p[j].time_bin;
  }
}

/* Pair sums of one active particle i at tree position q_i over its symmetric neighbour list. */
static void force_one(const struct force_soa *a, const struct ngb_list *L, size_t n, int q_i, struct gas *gi,
                      int bin_i, const struct sph_opts *o)
{
  const double Hi = a->h[q_i], rhoi = a->rho[q_i], Hinv_i = 1.0 / Hi, dW_norm_i = a->dW_norm[q_i];
  const double Pi_rho2 = a->P_rho2[q_i], c_i = a->c_sound[q_i], ab_i = a->alpha_bal[q_i];
  const double P_i = a->pressure[q_i], u_i = a->u[q_i], ac_i = a->alpha_cond[q_i];
  const double vxi = a->vx[q_i], vyi = a->vy[q_i], vzi = a->vz[q_i];
  double ax = 0.0, ay = 0.0, az = 0.0, dA = 0.0, du_cond = 0.0, vsig_max = c_i;
  int min_bin = bin_i;
  for (size_t k = 0; k < n; k++) {
    const int q = L->pos[k];
    if (q == q_i) continue;
    if (a->bin[q] < min_bin) min_bin = a->bin[q];
    const double r2 = L->r2[k];
    if (r2 <= 0.0) continue;
    const double dx = L->dx[k], dy = L->dy[k], dz = L->dz[k]; /* x_j - x_i */
    const double r = sqrt(r2), rinv = 1.0 / r;
    const double Hj = a->h[q];
    const double dWi = r < Hi ? dW_norm_i * kernel_dw(r * Hinv_i) : 0.0;
    const double dWj = r < Hj ? a->dW_norm[q] * kernel_dw(r * (1.0 / Hj)) : 0.0;
    const double dWbar = 0.5 * (dWi + dWj);
    const double vij[3] = {vxi - a->vx[q], vyi - a->vy[q], vzi - a->vz[q]};
    /* w_ij = v_ij . r_ij / |r_ij| with r_ij = x_i - x_j = -d */
    const double w = -(vij[0] * dx + vij[1] * dy + vij[2] * dz) * rinv;
    const double rho_j = a->rho[q];
    const double rho_bar = 0.5 * (rhoi + rho_j);
    double visc = 0.0;
    const double vsig = c_i + a->c_sound[q] - o->beta * (w < 0.0 ? w : 0.0);
    if (vsig > vsig_max) vsig_max = vsig;
    if (w < 0.0) { /* Springel 2005 eq. 14 with the Balsara factor of both particles */
      const double alpha_ij = 0.5 * (ab_i + a->alpha_bal[q]);
      visc = -0.5 * alpha_ij * vsig * w / rho_bar;
    }
    const double m = a->m[q];
    /* dv_i/dt = -sum m_j [P-terms + Pi_ij grad W_bar]; grad_i W = dW/dr (x_i - x_j)/r = -dW/dr d/r */
    const double s = m * (Pi_rho2 * dWi + a->P_rho2[q] * dWj + visc * dWbar) * rinv;
    ax += s * dx;
    ay += s * dy;
    az += s * dz;
    /* dA_i/dt = 1/2 (gamma-1)/rho_i^(gamma-1) sum m_j Pi_ij v_ij . grad W_bar  (Springel 2005 eq. 13) */
    dA += m * visc * w * dWbar; /* v_ij . grad_i W_bar = w dW_bar/dr */
    const double ac_j = a->alpha_cond[q];
    if (ac_i > 0.0 || ac_j > 0.0) { /* Price 2008 eq. 34 */
      const double vsig_u = sqrt(fabs(P_i - a->pressure[q]) / rho_bar);
      const double ac = 0.5 * (ac_i + ac_j);
      du_cond += m * ac * vsig_u * (u_i - a->u[q]) / rho_bar * dWbar;
    }
  }
  gi->a_hydro[0] = ax;
  gi->a_hydro[1] = ay;
  gi->a_hydro[2] = az;
  gi->dA_dt = 0.5 * (o->gamma - 1.0) / pow(rhoi, o->gamma - 1.0) * dA;
  gi->du_dt_cond = du_cond;
  gi->v_sig = vsig_max;
  gi->min_ngb_bin = min_bin;
}

void sph_force(const struct tree *t, struct part *p, struct gas *g, const int *active, size_t n_active,
               const struct sph_opts *o, struct sph_stats *st)
{
  struct groups *G = &tl_groups;
  make_groups(G, t, active, n_active);
  struct force_soa *a = &tl_fsoa;
  force_soa_fill(a, t, p, g, o->gamma);
  long long inter = 0;
  const long n_groups = (long)G->n_groups;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : inter)
  for (long gr = 0; gr < n_groups; gr++) {
    struct ngb_list *L = &tl_list;
    double lo[3], hi[3], r_group = 0.0;
    group_box(G, (size_t)gr, t, p, active, lo, hi);
    for (int m = G->start[gr]; m < G->start[gr + 1]; ++m)
      r_group = fmax(r_group, g[active[G->members[m]]].h);
    find_leaves(t, lo, hi, r_group, 1, NULL, 0, &L->group);
    list_reserve(L, L->group.n_part + 1);
    for (int m = G->start[gr]; m < G->start[gr + 1]; ++m) {
      const int i = active[G->members[m]];
      double x[3];
      tree_position(t, p[i].x, x);
      const size_t n = tree_ngb_filter(t, &L->group, x, g[i].h, 1, L->pos, L->dx, L->dy, L->dz, L->r2);
      force_one(a, L, n, t->rank[i], &g[i], p[i].time_bin, o);
      inter += (long long)n;
    }
  }
  if (st) st->interactions += inter;
}

/* ------------------------------------------------------------------ neighbour time-step limiter */

struct limiter_cache {
  int *bin, *node_bin_max;
  size_t cap_bin, cap_node;
};
static _Thread_local struct limiter_cache tl_limiter;

void sph_limiter_requests(const struct tree *t, const struct part *p, const struct gas *g, const int *active,
                          size_t n_active, int limiter_bins, int *req)
{
  struct limiter_cache *c = &tl_limiter;
  grow(&c->bin, &c->cap_bin, t->n + 1, sizeof *c->bin);
  grow(&c->node_bin_max, &c->cap_node, (size_t)t->n_nodes + 1, sizeof *c->node_bin_max);
  for (size_t k = 0; k < t->n; ++k)
    c->bin[k] = p[t->index[k]].time_bin;
  for (int no = t->n_nodes - 1; no >= 0; --no) { /* children have larger indices than their parent */
    const struct tree_node *nd = &t->nodes[no];
    int b = -1;
    if (nd->child < 0) {
      for (int k = nd->first; k < nd->first + nd->count; ++k)
        if (c->bin[k] > b) b = c->bin[k];
    } else {
      for (int ch = nd->child; ch < nd->child + nd->n_child; ++ch)
        if (c->node_bin_max[ch] > b) b = c->node_bin_max[ch];
    }
    c->node_bin_max[no] = b;
  }
  struct groups *G = &tl_groups;
  make_groups(G, t, active, n_active);
  const long n_groups = (long)G->n_groups;
  const int *bin = c->bin, *node_bin_max = c->node_bin_max;
#pragma omp parallel for schedule(dynamic, 1)
  for (long gr = 0; gr < n_groups; gr++) {
    struct ngb_list *L = &tl_list;
    double lo[3], hi[3], r_group = 0.0;
    int allowed_min = 1 << 30;
    group_box(G, (size_t)gr, t, p, active, lo, hi);
    for (int m = G->start[gr]; m < G->start[gr + 1]; ++m) {
      const int i = active[G->members[m]];
      r_group = fmax(r_group, g[i].h);
      if (p[i].time_bin + limiter_bins < allowed_min) allowed_min = p[i].time_bin + limiter_bins;
    }
    /* only subtrees holding a particle with a longer step than some member allows */
    find_leaves(t, lo, hi, r_group, 1, node_bin_max, allowed_min, &L->group);
    if (L->group.n == 0) continue;
    list_reserve(L, L->group.n_part + 1);
    for (int m = G->start[gr]; m < G->start[gr + 1]; ++m) {
      const int i = active[G->members[m]];
      const int allowed = p[i].time_bin + limiter_bins;
      double x[3];
      tree_position(t, p[i].x, x);
      const size_t n = tree_ngb_filter(t, &L->group, x, g[i].h, 1, L->pos, L->dx, L->dy, L->dz, L->r2);
      for (size_t k = 0; k < n; k++) {
        const int q = L->pos[k];
        if (bin[q] <= allowed) continue;
        const int j = t->index[q];
#pragma omp critical(sph_limiter_req)
        if (allowed < req[j]) req[j] = allowed;
      }
    }
  }
}

/**
 * @file gravity.c
 * @brief Tree gravity (monopole + quadrupole, GADGET-2 relative opening criterion, spline softening),
 *        direct summation, and the walk of this tree for other ranks' targets (MPI).
 *
 * Springel 2005, MNRAS 364, 1105 (GADGET-2): softening kernel eq. 4, relative opening criterion eq. 18
 * with the additional 20 per cent enlarged-cube test of sect. 3.1; Barnes-Hut l/r < theta when no
 * previous acceleration exists (first step).  Pairs use the larger of the two softenings, so the
 * particle-particle forces are antisymmetric.  Nodes closer than the spline radius of the target or of
 * their softest member are always opened, so every tree-node interaction is Newtonian.
 *
 * Targets are walked in groups (tree nodes of <= TREE_GROUP_MAX particles): the opening test is evaluated
 * at the point of the group's bounding box nearest to the node, with the group's smallest |a_old| (a
 * test conservative for every member), and the resulting interaction list is summed for every
 * member with SIMD loops.  Each group is done by one thread in a fixed order, so results do not depend on
 * the number of threads.
 */
#include "gravity.h"

#include <math.h>
#include <stdio.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__)
#define GRAV_INLINE static inline __attribute__((always_inline))
#else
#define GRAV_INLINE static inline
#endif

/* GADGET-2 spline (Springel 2005 eq. 4, kernel of Springel, Yoshida & White 2001 eq. A1-A2) for r < h:
   g = -(1/r) dphi/dr with phi = -W2(u)/h, u = r/h; *phi_fac = phi. */
GRAV_INLINE double spline_g(double r, double h, double *phi_fac)
{
  const double hinv = 1.0 / h, u = r * hinv, u2 = u * u, hinv3 = hinv * hinv * hinv;
  if (u < 0.5) {
    *phi_fac = hinv * (2.8 - u2 * (16.0 / 3.0 + u2 * (-9.6 + 6.4 * u)));
    return hinv3 * (32.0 / 3.0 + u2 * (32.0 * u - 38.4));
  }
  *phi_fac = hinv * (3.2 - 1.0 / (15.0 * u) - u2 * (32.0 / 3.0 + u * (-16.0 + u * (9.6 - 32.0 / 15.0 * u))));
  return hinv3 * (64.0 / 3.0 - 48.0 * u + 38.4 * u2 - 32.0 / 3.0 * u2 * u - 1.0 / (15.0 * u2 * u));
}

double gravity_softened_kernel(double r, double eps, double *phi_fac)
{
  const double h = TREE_SPLINE_PER_EPS * eps;
  if (r >= h) {
    if (phi_fac) *phi_fac = 1.0 / r;
    return 1.0 / (r * r * r);
  }
  double phi;
  const double g = spline_g(r, h, &phi);
  if (phi_fac) *phi_fac = phi;
  return g;
}

/* Accumulator of one target (without G). */
struct acc {
  double a[3], pot;
  long n_int;
};

/* Softened point mass, pair softening radius hs. */
GRAV_INLINE void add_point(struct acc *A, double dx, double dy, double dz, double r2, double m, double hs)
{
  double g, phi;
  if (r2 >= hs * hs) {
    const double rinv = 1.0 / sqrt(r2);
    phi = rinv;
    g = rinv * rinv * rinv;
  } else {
    g = spline_g(sqrt(r2), hs, &phi);
  }
  A->a[0] += m * g * dx;
  A->a[1] += m * g * dy;
  A->a[2] += m * g * dz;
  A->pot -= m * phi;
}

/* Opening parameters of one target group. */
struct opening {
  int bh;        /* 1: Barnes-Hut l^2 > theta^2 r^2; 0: relative M l^2 > crit r^4 */
  double theta2; /* theta_first^2 */
  double crit;   /* alpha |a_old| / G */
};

GRAV_INLINE int must_open(const struct tree_grav_node *nd, const struct opening *op, double r2)
{
  if (op->bh) return nd->l2 > op->theta2 * r2;
  return nd->ml2 > op->crit * r2 * r2; /* Springel 2005 eq. 18 */
}

/* Squared distance from point c to the box [lo, hi] (0 inside). */
GRAV_INLINE double box_point_dist2(const double lo[3], const double hi[3], const double c[3])
{
  double r2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = c[d] < lo[d] ? lo[d] - c[d] : (c[d] > hi[d] ? c[d] - hi[d] : 0.0);
    r2 += e * e;
  }
  return r2;
}

/* Does the opening cube of nd (half-width 0.6 l about its centre, Springel 2005 sect. 3.1) overlap the
   box [lo, hi]?  Then some point of the box is "inside" the node and it must be opened. */
GRAV_INLINE int cube_overlaps(const struct tree_grav_node *nd, const double lo[3], const double hi[3])
{
  for (int d = 0; d < 3; ++d)
    if (nd->center[d] + nd->half_open <= lo[d] || nd->center[d] - nd->half_open >= hi[d]) return 0;
  return 1;
}

/* Node acceptance for every point of the box [lo, hi] whose targets have spline radii <= hs_box: the
   opening test at the nearest point of the box (conservative for all of them). */
GRAV_INLINE int accept_for_box(const struct tree_grav_node *nd, const double lo[3], const double hi[3],
                               double hs_box, const struct opening *op)
{
  if (cube_overlaps(nd, lo, hi)) return 0;
  const double r2 = box_point_dist2(lo, hi, nd->com);
  const double hs = nd->hs_max > hs_box ? nd->hs_max : hs_box;
  if (r2 < hs * hs) return 0;
  return !must_open(nd, op, r2);
}

/* Interaction list of one target group (structure of arrays, per thread, reused across calls). */
struct ilist {
  size_t n_node, n_pt, cap_node, cap_pt;
  double *nx, *ny, *nz, *nm, *nq[6]; /* nodes: com, mass, quadrupole components */
  double *px, *py, *pz, *pm, *phs;   /* points: position, mass, spline radius */
};

static int ilist_grow(double **arr, size_t n)
{
  double *q = realloc(*arr, n * sizeof *q);
  if (!q) return -1;
  *arr = q;
  return 0;
}

static int ilist_reserve(struct ilist *L, size_t add_node, size_t add_pt)
{
  if (L->n_node + add_node > L->cap_node) {
    size_t c = 2 * (L->n_node + add_node) + 256;
    if (ilist_grow(&L->nx, c) || ilist_grow(&L->ny, c) || ilist_grow(&L->nz, c) || ilist_grow(&L->nm, c))
      return -1;
    for (int j = 0; j < 6; ++j)
      if (ilist_grow(&L->nq[j], c)) return -1;
    L->cap_node = c;
  }
  if (L->n_pt + add_pt > L->cap_pt) {
    size_t c = 2 * (L->n_pt + add_pt) + 256;
    if (ilist_grow(&L->px, c) || ilist_grow(&L->py, c) || ilist_grow(&L->pz, c) || ilist_grow(&L->pm, c) ||
        ilist_grow(&L->phs, c))
      return -1;
    L->cap_pt = c;
  }
  return 0;
}

GRAV_INLINE void push_node(struct ilist *L, const double c[3], double m, const double *q)
{
  const size_t k = L->n_node++;
  L->nx[k] = c[0];
  L->ny[k] = c[1];
  L->nz[k] = c[2];
  L->nm[k] = m;
  for (int j = 0; j < 6; ++j)
    L->nq[j][k] = q[j];
}

GRAV_INLINE void push_point(struct ilist *L, const double x[3], double m, double hs)
{
  const size_t k = L->n_pt++;
  L->px[k] = x[0];
  L->py[k] = x[1];
  L->pz[k] = x[2];
  L->pm[k] = m;
  L->phs[k] = hs;
}

/* Walk tree t for the target box [lo, hi]: accepted nodes go to the node list, members of opened leaves
   to the point list. */
static int group_walk(const struct tree *t, const double lo[3], const double hi[3], double hs_box,
                      const struct opening *op, struct ilist *L)
{
  const struct tree_grav_node *nodes = t->grav;
  int no = t->n_nodes > 0 ? 0 : -1;
  while (no >= 0) {
    const struct tree_grav_node *nd = &nodes[no];
    if (accept_for_box(nd, lo, hi, hs_box, op)) {
      if (!nd->added_elsewhere) {
        if (ilist_reserve(L, 1, 0)) return -1;
        push_node(L, nd->com, nd->mass, nd->quad);
      }
      no = nd->next;
      continue;
    }
    if (nd->child >= 0) {
      no = nd->child;
      continue;
    }
    if (ilist_reserve(L, (size_t)nd->count, (size_t)nd->count)) return -1;
    for (int k = nd->first; k < nd->first + nd->count; ++k)
      push_point(L, t->x[k], t->mass[k], TREE_SPLINE_PER_EPS * t->eps[k]);
    no = nd->next;
  }
  return 0;
}

/* Multipole of mass m, traceless quadrupole q about a source at separation d = x_src - x_target:
   phi = -(m/r + d.q.d / (2 r^5)),  a = m d/r^3 - q d/r^5 + 5/2 (d.q.d) d / r^7. */
GRAV_INLINE void node_term(double dx, double dy, double dz, double m, double qxx, double qyy, double qzz,
                           double qxy, double qxz, double qyz, double *ax, double *ay, double *az,
                           double *pot)
{
  const double r2 = dx * dx + dy * dy + dz * dz;
  const double rinv2 = 1.0 / r2, rinv = sqrt(rinv2), rinv3 = rinv * rinv2, rinv5 = rinv3 * rinv2;
  const double qx = qxx * dx + qxy * dy + qxz * dz;
  const double qy = qxy * dx + qyy * dy + qyz * dz;
  const double qz = qxz * dx + qyz * dy + qzz * dz;
  const double dqd = qx * dx + qy * dy + qz * dz;
  const double fr = m * rinv3 + 2.5 * dqd * rinv5 * rinv2;
  *ax += fr * dx - qx * rinv5;
  *ay += fr * dy - qy * rinv5;
  *az += fr * dz - qz * rinv5;
  *pot -= m * rinv + 0.5 * dqd * rinv5;
}

#ifdef __SSE2__
static inline double hsum(__m128d v)
{
  double t[2];
  _mm_storeu_pd(t, v);
  return t[0] + t[1];
}
#endif

/* Sum the interaction list for a target at x with spline radius hs_i (accumulators without G).
   Points at zero separation (the target itself) are skipped.  Two lanes at a time with SSE2 (explicit
   intrinsics: the C sqrt cannot be vectorised by the compiler while errno semantics are on), the same
   arithmetic in scalar form for the remainder. */
static void eval_list(const struct ilist *L, const double x[3], double hs_i, struct acc *A)
{
  const double x0 = x[0], x1 = x[1], x2 = x[2];
  double ax = 0, ay = 0, az = 0, pot = 0;
  const size_t nn = L->n_node, np = L->n_pt;
  const double *nx = L->nx, *ny = L->ny, *nz = L->nz, *nm = L->nm;
  const double *qxx = L->nq[0], *qyy = L->nq[1], *qzz = L->nq[2], *qxy = L->nq[3], *qxz = L->nq[4],
               *qyz = L->nq[5];
  const double *px = L->px, *py = L->py, *pz = L->pz, *pm = L->pm, *phs = L->phs;
  size_t k0 = 0, k1 = 0;
  long n_soft = 0, n_self = 0;
  /* the pairs within the spline radius, in list order, for the scalar pass (a full rescan of the list if
     there are more) */
  enum { SOFT_KEEP = 128 };
  int soft_idx[SOFT_KEEP];
#ifdef __SSE2__
  {
    const __m128d X0 = _mm_set1_pd(x0), X1 = _mm_set1_pd(x1), X2 = _mm_set1_pd(x2);
    const __m128d one = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5), two_half = _mm_set1_pd(2.5);
    __m128d vax = _mm_setzero_pd(), vay = vax, vaz = vax, vpot = vax;
    for (; k0 + 2 <= nn; k0 += 2) {
      const __m128d dx = _mm_sub_pd(_mm_loadu_pd(nx + k0), X0), dy = _mm_sub_pd(_mm_loadu_pd(ny + k0), X1),
                    dz = _mm_sub_pd(_mm_loadu_pd(nz + k0), X2);
      const __m128d r2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
      const __m128d rinv2 = _mm_div_pd(one, r2), rinv = _mm_sqrt_pd(rinv2);
      const __m128d rinv3 = _mm_mul_pd(rinv, rinv2), rinv5 = _mm_mul_pd(rinv3, rinv2);
      const __m128d cxx = _mm_loadu_pd(qxx + k0), cyy = _mm_loadu_pd(qyy + k0), czz = _mm_loadu_pd(qzz + k0),
                    cxy = _mm_loadu_pd(qxy + k0), cxz = _mm_loadu_pd(qxz + k0), cyz = _mm_loadu_pd(qyz + k0);
      const __m128d qx =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(cxx, dx), _mm_mul_pd(cxy, dy)), _mm_mul_pd(cxz, dz));
      const __m128d qy =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(cxy, dx), _mm_mul_pd(cyy, dy)), _mm_mul_pd(cyz, dz));
      const __m128d qz =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(cxz, dx), _mm_mul_pd(cyz, dy)), _mm_mul_pd(czz, dz));
      const __m128d dqd = _mm_add_pd(_mm_add_pd(_mm_mul_pd(qx, dx), _mm_mul_pd(qy, dy)), _mm_mul_pd(qz, dz));
      const __m128d m = _mm_loadu_pd(nm + k0);
      const __m128d fr =
          _mm_add_pd(_mm_mul_pd(m, rinv3), _mm_mul_pd(_mm_mul_pd(two_half, dqd), _mm_mul_pd(rinv5, rinv2)));
      vax = _mm_add_pd(vax, _mm_sub_pd(_mm_mul_pd(fr, dx), _mm_mul_pd(qx, rinv5)));
      vay = _mm_add_pd(vay, _mm_sub_pd(_mm_mul_pd(fr, dy), _mm_mul_pd(qy, rinv5)));
      vaz = _mm_add_pd(vaz, _mm_sub_pd(_mm_mul_pd(fr, dz), _mm_mul_pd(qz, rinv5)));
      vpot = _mm_sub_pd(vpot, _mm_add_pd(_mm_mul_pd(m, rinv), _mm_mul_pd(half, _mm_mul_pd(dqd, rinv5))));
    }
    const __m128d HSI = _mm_set1_pd(hs_i), zero = _mm_setzero_pd();
    for (; k1 + 2 <= np; k1 += 2) {
      const __m128d dx = _mm_sub_pd(_mm_loadu_pd(px + k1), X0), dy = _mm_sub_pd(_mm_loadu_pd(py + k1), X1),
                    dz = _mm_sub_pd(_mm_loadu_pd(pz + k1), X2);
      const __m128d r2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
      const __m128d hs = _mm_max_pd(_mm_loadu_pd(phs + k1), HSI);
      const __m128d newton = _mm_and_pd(_mm_cmpge_pd(r2, _mm_mul_pd(hs, hs)), _mm_cmpgt_pd(r2, zero));
      const __m128d r2s = _mm_or_pd(_mm_and_pd(newton, r2), _mm_andnot_pd(newton, one));
      const __m128d m = _mm_and_pd(newton, _mm_loadu_pd(pm + k1));
      const __m128d rinv = _mm_div_pd(one, _mm_sqrt_pd(r2s));
      const __m128d mg = _mm_mul_pd(m, _mm_mul_pd(rinv, _mm_mul_pd(rinv, rinv)));
      vax = _mm_add_pd(vax, _mm_mul_pd(mg, dx));
      vay = _mm_add_pd(vay, _mm_mul_pd(mg, dy));
      vaz = _mm_add_pd(vaz, _mm_mul_pd(mg, dz));
      vpot = _mm_sub_pd(vpot, _mm_mul_pd(m, rinv));
      const int soft_mask = _mm_movemask_pd(_mm_andnot_pd(newton, _mm_cmpgt_pd(r2, zero)));
      const int self_mask = _mm_movemask_pd(_mm_cmpeq_pd(r2, zero));
      if (soft_mask) {
        if ((soft_mask & 1) && n_soft < SOFT_KEEP) soft_idx[n_soft] = (int)k1;
        n_soft += soft_mask & 1;
        if ((soft_mask & 2) && n_soft < SOFT_KEEP) soft_idx[n_soft] = (int)k1 + 1;
        n_soft += soft_mask >> 1;
      }
      n_self += (self_mask & 1) + (self_mask >> 1);
    }
    ax = hsum(vax);
    ay = hsum(vay);
    az = hsum(vaz);
    pot = hsum(vpot);
  }
#endif
  for (size_t k = k0; k < nn; ++k)
    node_term(nx[k] - x0, ny[k] - x1, nz[k] - x2, nm[k], qxx[k], qyy[k], qzz[k], qxy[k], qxz[k], qyz[k], &ax,
              &ay, &az, &pot);
  for (size_t k = k1; k < np; ++k) {
    const double dx = px[k] - x0, dy = py[k] - x1, dz = pz[k] - x2;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double hs = phs[k] > hs_i ? phs[k] : hs_i;
    if (r2 >= hs * hs && r2 > 0) {
      const double rinv = 1.0 / sqrt(r2), mg = pm[k] * rinv * rinv * rinv;
      ax += mg * dx;
      ay += mg * dy;
      az += mg * dz;
      pot -= pm[k] * rinv;
    } else if (r2 > 0) {
      if (n_soft < SOFT_KEEP) soft_idx[n_soft] = (int)k;
      n_soft++;
    } else {
      n_self++;
    }
  }
  /* pairs within the spline radius: scalar pass, in list order */
  const size_t n_keep = n_soft <= SOFT_KEEP ? (size_t)n_soft : 0;
  const size_t n_scan = n_soft > SOFT_KEEP ? np : n_keep;
  for (size_t q = 0; q < n_scan; ++q) {
    const size_t k = n_keep ? (size_t)soft_idx[q] : q;
    const double dx = px[k] - x0, dy = py[k] - x1, dz = pz[k] - x2;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double hs = phs[k] > hs_i ? phs[k] : hs_i;
    if (r2 >= hs * hs || r2 == 0) continue;
    double phi;
    const double g = spline_g(sqrt(r2), hs, &phi);
    ax += pm[k] * g * dx;
    ay += pm[k] * g * dy;
    az += pm[k] * g * dz;
    pot -= pm[k] * phi;
  }
  A->a[0] += ax;
  A->a[1] += ay;
  A->a[2] += az;
  A->pot += pot;
  A->n_int += (long)(nn + np) - n_self;
}

/* Per-thread buffers kept across calls (avoids page faults on every force evaluation). */
static _Thread_local struct ilist tl_list;

/* Per-calling-thread cache: the active-group bookkeeping. */
struct call_cache {
  unsigned char *mark;
  size_t cap_mark;
  int *members, *grp_start;
  size_t cap_members, cap_grp;
};
static _Thread_local struct call_cache tl_cache;

/* Active targets grouped by the tree's target groups: members[grp_start[g] .. grp_start[g+1]) are the
   particle indices of active group g, in Morton order.  Returns the number of active groups or -1. */
static long group_active(struct call_cache *c, const struct tree *t, const int *active, size_t n_active)
{
  if (t->n > c->cap_mark) {
    unsigned char *m = realloc(c->mark, t->n);
    if (!m) return -1;
    memset(m, 0, t->n);
    c->mark = m;
    c->cap_mark = t->n;
  }
  if (n_active > c->cap_members) {
    int *m = realloc(c->members, n_active * sizeof *m);
    if (!m) return -1;
    c->members = m;
    c->cap_members = n_active;
  }
  if ((size_t)t->n_groups + 1 > c->cap_grp) {
    int *g = realloc(c->grp_start, ((size_t)t->n_groups + 1) * sizeof *g);
    if (!g) return -1;
    c->grp_start = g;
    c->cap_grp = (size_t)t->n_groups + 1;
  }
  for (size_t q = 0; q < n_active; ++q)
    c->mark[t->rank[active[q]]] = 1;
  long n_grp = 0;
  int n_mem = 0;
  for (int g = 0; g < t->n_groups; ++g) {
    const struct tree_node *nd = &t->nodes[t->groups[g]];
    const int start = n_mem;
    for (int k = nd->first; k < nd->first + nd->count; ++k)
      if (c->mark[k]) {
        c->mark[k] = 0;
        c->members[n_mem++] = t->index[k];
      }
    if (n_mem > start) c->grp_start[n_grp++] = start;
  }
  c->grp_start[n_grp] = n_mem;
  return n_grp;
}

/* Opening parameters for targets with smallest |a_old| a_min. */
static struct opening opening_for(double a_min, const struct gravity_opts *o)
{
  struct opening op;
  op.bh = !(o->alpha > 0 && a_min > 0 && o->G > 0);
  op.theta2 = o->theta_first * o->theta_first;
  op.crit = op.bh ? 0.0 : o->alpha * a_min / o->G;
  return op;
}

/* Walk parameters of one target group: bounding box, opening for the smallest |a_old|, largest spline
   radius. */
struct group_box {
  double lo[3], hi[3], hs_box;
  struct opening op;
};

/* The group of n targets p[members[0..n)] (p not NULL) or tg[0..n) (another rank's records): the same
   box for the owner's walk and for the other ranks' walks. */
static struct group_box group_box_of(const struct part *p, const int *members,
                                     const struct gravity_target *tg, size_t n, const struct gravity_opts *o)
{
  struct group_box b = {{HUGE_VAL, HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, 0.0, {0, 0, 0}};
  double a_min = HUGE_VAL;
  for (size_t m = 0; m < n; ++m) {
    const double *x = p ? p[members[m]].x : tg[m].x;
    const double a_old = p ? p[members[m]].a_old : tg[m].a_old;
    const double hs = TREE_SPLINE_PER_EPS * (p ? p[members[m]].eps : tg[m].eps);
    for (int d = 0; d < 3; ++d) {
      if (x[d] < b.lo[d]) b.lo[d] = x[d];
      if (x[d] > b.hi[d]) b.hi[d] = x[d];
    }
    if (a_old < a_min) a_min = a_old;
    if (hs > b.hs_box) b.hs_box = hs;
  }
  b.op = opening_for(a_min, o);
  return b;
}

void gravity_tree_forces(const struct tree *t, struct part *p, const int *active, size_t n_active,
                         const struct gravity_opts *o)
{
  struct call_cache *c = &tl_cache;
  const long n_grp = group_active(c, t, active, n_active);
  if (n_grp < 0) {
    fprintf(stderr, "gravity_tree_forces: out of memory for %zu active particles\n", n_active);
    abort();
  }
  const double G = o->G;
  const int *members = c->members, *grp_start = c->grp_start;
  int failed = 0;
#pragma omp parallel for schedule(static) reduction(| : failed)
  for (long g = 0; g < n_grp; ++g) {
    struct ilist *L = &tl_list;
    L->n_node = L->n_pt = 0;
    const struct group_box b =
        group_box_of(p, members + grp_start[g], NULL, (size_t)(grp_start[g + 1] - grp_start[g]), o);
    if (group_walk(t, b.lo, b.hi, b.hs_box, &b.op, L)) {
      failed = 1;
      continue;
    }
    for (int m = grp_start[g]; m < grp_start[g + 1]; ++m) {
      struct part *pi = &p[members[m]];
      struct acc A = {{0, 0, 0}, 0, 0};
      eval_list(L, pi->x, TREE_SPLINE_PER_EPS * pi->eps, &A);
      for (int d = 0; d < 3; ++d)
        pi->a_grav[d] = G * A.a[d];
      pi->pot = G * A.pot;
      pi->work = (double)A.n_int;
    }
  }
  if (failed) {
    fprintf(stderr, "gravity_tree_forces: out of memory for interaction lists\n");
    abort();
  }
}

void gravity_direct_forces(struct part *p, size_t n, const int *active, size_t n_active, double G)
{
  const long n_act = (long)n_active;
#pragma omp parallel for schedule(static)
  for (long q = 0; q < n_act; ++q) {
    const int i = active[q];
    const double hs_i = TREE_SPLINE_PER_EPS * p[i].eps;
    struct acc A = {{0, 0, 0}, 0, 0};
    for (size_t j = 0; j < n; ++j) {
      if ((int)j == i) continue;
      const double dx = p[j].x[0] - p[i].x[0], dy = p[j].x[1] - p[i].x[1], dz = p[j].x[2] - p[i].x[2];
      const double hs_j = TREE_SPLINE_PER_EPS * p[j].eps;
      add_point(&A, dx, dy, dz, dx * dx + dy * dy + dz * dz, p[j].mass, hs_j > hs_i ? hs_j : hs_i);
    }
    for (int d = 0; d < 3; ++d)
      p[i].a_grav[d] = G * A.a[d];
    p[i].pot = G * A.pot;
    p[i].work = (double)(n > 0 ? n - 1 : 0);
  }
}

long gravity_targets(const struct tree *t, const struct part *p, const int *active, size_t n_active,
                     struct gravity_target *out, int *order)
{
  struct call_cache *c = &tl_cache;
  const long n_grp = group_active(c, t, active, n_active);
  if (n_grp < 0) return -1;
  for (long g = 0; g < n_grp; ++g)
    for (int m = c->grp_start[g]; m < c->grp_start[g + 1]; ++m) {
      const struct part *pi = &p[c->members[m]];
      order[m] = c->members[m];
      out[m] = (struct gravity_target){{pi->x[0], pi->x[1], pi->x[2]}, pi->a_old, pi->eps, (int)g, 0};
    }
  return n_grp;
}

void gravity_partial_forces(const struct tree *t, const struct gravity_target *tg, size_t n,
                            const struct gravity_opts *o, struct gravity_partial *out)
{
  if (n == 0) return;
  /* groups: runs of equal group index */
  long n_grp = 1;
  for (size_t k = 1; k < n; ++k)
    n_grp += tg[k].group != tg[k - 1].group;
  size_t *start = malloc(((size_t)n_grp + 1) * sizeof *start);
  if (!start) {
    fprintf(stderr, "gravity_partial_forces: out of memory for %zu targets\n", n);
    abort();
  }
  long q = 0;
  start[q++] = 0;
  for (size_t k = 1; k < n; ++k)
    if (tg[k].group != tg[k - 1].group) start[q++] = k;
  start[n_grp] = n;
  const double G = o->G;
  int failed = 0;
#pragma omp parallel for schedule(static) reduction(| : failed)
  for (long g = 0; g < n_grp; ++g) {
    struct ilist *L = &tl_list;
    L->n_node = L->n_pt = 0;
    /* the same group box, a_min and spline radius as the owner's walk (gravity_tree_forces) */
    const struct group_box b = group_box_of(NULL, NULL, tg + start[g], start[g + 1] - start[g], o);
    if (group_walk(t, b.lo, b.hi, b.hs_box, &b.op, L)) {
      failed = 1;
      continue;
    }
    for (size_t m = start[g]; m < start[g + 1]; ++m) {
      struct acc A = {{0, 0, 0}, 0, 0};
      eval_list(L, tg[m].x, TREE_SPLINE_PER_EPS * tg[m].eps, &A);
      out[m] = (struct gravity_partial){{G * A.a[0], G * A.a[1], G * A.a[2]}, G * A.pot, (double)A.n_int};
    }
  }
  free(start);
  if (failed) {
    fprintf(stderr, "gravity_partial_forces: out of memory for interaction lists\n");
    abort();
  }
}

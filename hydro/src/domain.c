/* Domain decomposition and exchanges between ranks.  See domain.h.
 *
 * Decomposition: every rank owns one segment of the Morton curve over the global bounding cube; the
 * segment boundaries are found by bisection in key space so that each rank holds the same work
 * (sum of p.work + 1: the cost of the last force times the force evaluations per coarse step).
 * SPH ghosts: rank r receives a copy of every gas particle j of other ranks within margin max(H_b, H_j) of
 * one of the boxes around r's active gas (Morton runs of 16, H_b their largest H); after the density pass
 * the copies of active particles are re-sent, after the kick their new time bins.
 * Gravity: the active particles go to the other ranks as target records (gravity_targets); each rank walks
 * its tree for them (gravity_partial_forces) and sends the partial forces back.  All gravity trees use the
 * decomposition's key cube, and the cells cut by domain boundaries carry the multipoles summed over the
 * ranks (domain_build_gravity_tree).  Every exchange is one point-to-point message per pair of ranks. */
#include "domain.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ helpers */

static void *grow(void *ptr, size_t *cap, size_t need, size_t elem)
{
  if (need <= *cap) return ptr;
  size_t c = *cap ? *cap : 256;
  while (c < need)
    c *= 2;
  void *q = realloc(ptr, c * elem);
  if (q) *cap = c;
  return q;
}

static int sph_set_reserve(struct sim *s, size_t n)
{
  if (n <= s->cap_sph) return 0;
  size_t cap = s->cap_sph ? s->cap_sph : 1024;
  while (cap < n)
    cap *= 2;
  struct part *p = realloc(s->sp, cap * sizeof *p);
  if (!p) return -1;
  s->sp = p;
  struct gas *g = realloc(s->sg, cap * sizeof *g);
  if (!g) return -1;
  s->sg = g;
  s->cap_sph = cap;
  return 0;
}

/* Copies the local gas into the head of the SPH set. */
static int sph_set_local(struct sim *s)
{
  if (sph_set_reserve(s, s->n_gas)) return -1;
  memcpy(s->sp, s->p, s->n_gas * sizeof *s->p);
  memcpy(s->sg, s->g, s->n_gas * sizeof *s->g);
  for (size_t i = 0; i < s->n_gas; i++) {
    s->sp[i].owner_rank = s->rank;
    s->sp[i].owner_index = (int)i;
  }
  s->n_sph = s->n_gas;
  return 0;
}

/* Squared distance from x to the box [lo, hi] (nearest periodic image when the box sides L[k] > 0). */
static double box_distance2(const double x[3], const double lo[3], const double hi[3], const double L[3])
{
  double d2 = 0.0;
  for (int k = 0; k < 3; k++) {
    double best = x[k] < lo[k] ? lo[k] - x[k] : (x[k] > hi[k] ? x[k] - hi[k] : 0.0);
    if (L[k] > 0.0)
      for (int m = -1; m <= 1; m += 2) {
        const double xi = x[k] + m * L[k];
        const double e = xi < lo[k] ? lo[k] - xi : (xi > hi[k] ? xi - hi[k] : 0.0);
        if (e < best) best = e;
      }
    d2 += best * best;
  }
  return d2;
}

/* Is x at least margin max(H_box, h) from the box rec = {lo[3], hi[3], H_box}? */
static int box_far(const double x[3], const double *rec, double margin, double h, const double L[3])
{
  const double reach = margin * fmax(rec[6], h);
  return box_distance2(x, rec, rec + 3, L) >= reach * reach;
}

/* Exchange of fixed-size records given per-destination counts: one message to every other rank (empty ones
 * too), its size found on arrival with MPI_Probe, so an exchange costs one message latency instead of an
 * Alltoall of the counts followed by an Alltoallv.  Returns the received records (malloc), ordered by source
 * rank, and per-source counts in recv_count.  Messages between two ranks keep their order (MPI's
 * non-overtaking rule), so exchanges made in the same order on every rank match. */
#define EXCHANGE_TAG 7301

static void *exchange_records(MPI_Comm comm, int n_ranks, const void *send, const int *send_count,
                              size_t rec_size, int *recv_count, size_t *n_recv)
{
  int me = 0;
  MPI_Comm_rank(comm, &me);
  MPI_Request *req = malloc((size_t)n_ranks * sizeof *req);
  size_t *sd = malloc((size_t)n_ranks * sizeof *sd);
  if (!req || !sd) {
    free(req);
    free(sd);
    return NULL;
  }
  const char *sb = send;
  size_t ts = 0;
  for (int r = 0; r < n_ranks; r++) {
    sd[r] = ts;
    ts += (size_t)send_count[r];
  }
  int n_req = 0;
  for (int r = 0; r < n_ranks; r++)
    if (r != me)
      MPI_Isend((void *)(sb + sd[r] * rec_size), (int)((size_t)send_count[r] * rec_size), MPI_BYTE, r,
                EXCHANGE_TAG, comm, &req[n_req++]);
  size_t tr = 0;
  for (int r = 0; r < n_ranks; r++) {
    if (r == me) {
      recv_count[r] = send_count[r];
    } else {
      MPI_Status st;
      int bytes = 0;
      MPI_Probe(r, EXCHANGE_TAG, comm, &st);
      MPI_Get_count(&st, MPI_BYTE, &bytes);
      recv_count[r] = (int)((size_t)bytes / rec_size);
    }
    tr += (size_t)recv_count[r];
  }
  char *recv = malloc((tr ? tr : 1) * rec_size);
  size_t pos = 0;
  for (int r = 0; r < n_ranks; r++) {
    const size_t bytes = (size_t)recv_count[r] * rec_size;
    if (r == me) {
      if (recv) memcpy(recv + pos, sb + sd[r] * rec_size, bytes);
    } else {
      /* receive even when out of memory, so that the message does not match a later exchange */
      char dummy;
      MPI_Recv(recv ? recv + pos : &dummy, recv ? (int)bytes : 0, MPI_BYTE, r, EXCHANGE_TAG, comm,
               MPI_STATUS_IGNORE);
    }
    if (recv) pos += bytes;
  }
  MPI_Waitall(n_req, req, MPI_STATUSES_IGNORE);
  free(req);
  free(sd);
  *n_recv = tr;
  return recv;
}

/* ------------------------------------------------------------------ decomposition */

static uint64_t morton_key(const double x[3], const double lo[3], double side)
{
  uint64_t c[3];
  for (int k = 0; k < 3; k++) {
    double f = (x[k] - lo[k]) / side * 2097152.0;
    if (f < 0) f = 0;
    if (f > 2097151.0) f = 2097151.0;
    c[k] = (uint64_t)f;
  }
  return tree_morton_spread3(c[0]) << 2 | tree_morton_spread3(c[1]) << 1 | tree_morton_spread3(c[2]);
}

/* Bounding box of all ranks' particles (p[0..n) here): bb = min x, min y, min z, -max x, -max y, -max z.
 * Collective. */
static void global_bbox(const struct sim *s, const struct part *p, size_t n, double bb[6])
{
  for (int k = 0; k < 6; k++)
    bb[k] = HUGE_VAL;
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      if (p[i].x[k] < bb[k]) bb[k] = p[i].x[k];
      if (-p[i].x[k] < bb[3 + k]) bb[3 + k] = -p[i].x[k];
    }
  MPI_Allreduce(MPI_IN_PLACE, bb, 6, MPI_DOUBLE, MPI_MIN, s->comm);
}

struct keyed {
  uint64_t key;
  double work;
};

static int cmp_keyed(const void *a, const void *b)
{
  const struct keyed *x = a, *y = b;
  return x->key < y->key ? -1 : (x->key > y->key);
}

/* Factor on the modelled work p.work + 1 of this rank's particles.  Domain:balance time: the compute time
 * (tree, gravity, density, force) this rank spent since the last check per unit of its modelled work, so that
 * the weights are measured seconds (as SWIFT repartitions by measured costs) and a slower core or a cost the
 * model misses moves work away; 1 for balance work, before the first step (the decompositions after the
 * first forces use the modelled work) and on every rank when some rank has no measurement.  Collective. */
static double work_scale(struct sim *s)
{
  if (strcmp(s->prm.domain_balance, "time") != 0) return 1.0;
  const double compute = sim_compute_time(s);
  double w = 0.0;
  for (size_t i = 0; i < s->n; i++)
    w += s->p[i].work + 1.0;
  /* the first forces (before step 1) are no measure: computed twice, with geometric opening first */
  int measured = s->step > 0 && compute > s->domain_compute_mark && w > 0.0;
  MPI_Allreduce(MPI_IN_PLACE, &measured, 1, MPI_INT, MPI_MIN, s->comm);
  const double scale = measured ? (compute - s->domain_compute_mark) / w : 1.0;
  s->domain_compute_mark = compute;
  return scale;
}

int domain_decompose(struct sim *s, int force, char *err, size_t errlen)
{
  const int R = s->n_ranks;
  const double scale = R > 1 ? work_scale(s) : 1.0;
  if (!force && R > 1) {
    double w[2] = {0.0, 0.0};
    for (size_t i = 0; i < s->n; i++)
      w[0] += (s->p[i].work + 1.0) * scale;
    w[1] = w[0];
    MPI_Allreduce(MPI_IN_PLACE, w, 1, MPI_DOUBLE, MPI_MAX, s->comm);
    MPI_Allreduce(MPI_IN_PLACE, w + 1, 1, MPI_DOUBLE, MPI_SUM, s->comm);
    s->work_imbalance = w[0] / (w[1] / R) - 1.0;
    if (s->work_imbalance < s->prm.domain_rebalance_fraction) return 0;
    if (s->rank == 0 && s->verbose)
      printf("h2gal: domain: rebalanced at step %lld (%s imbalance %.1f %%)\n", s->step,
             s->prm.domain_balance, 100.0 * s->work_imbalance);
  }
  /* global bounding cube */
  double bb[6];
  global_bbox(s, s->p, s->n, bb);
  double side = 0.0;
  for (int k = 0; k < 3; k++)
    side = fmax(side, -bb[3 + k] - bb[k]);
  side = side * (1.0 + 1e-9) + 1e-30;
  memcpy(s->domain_lo, bb, sizeof s->domain_lo);
  s->domain_side = side;
  if (R == 1) return 0; /* the cube alone: the gravity tree uses it on any number of ranks */

  struct keyed *kw = malloc((s->n ? s->n : 1) * sizeof *kw);
  uint64_t *key = malloc((s->n ? s->n : 1) * sizeof *key);
  if (!kw || !key) goto oom;
  double work_local = 0.0;
  for (size_t i = 0; i < s->n; i++) {
    key[i] = morton_key(s->p[i].x, bb, side);
    kw[i].key = key[i];
    kw[i].work = (s->p[i].work + 1.0) * scale;
    work_local += kw[i].work;
  }
  qsort(kw, s->n, sizeof *kw, cmp_keyed);
  for (size_t i = 1; i < s->n; i++)
    kw[i].work += kw[i - 1].work; /* prefix sums */
  double work_total = work_local;
  MPI_Allreduce(MPI_IN_PLACE, &work_total, 1, MPI_DOUBLE, MPI_SUM, s->comm);

  /* split keys: bisection for the R-1 boundaries at once */
  uint64_t *lo = malloc(2 * (size_t)R * sizeof *lo);
  double *below = malloc((size_t)R * sizeof *below);
  if (!lo || !below) {
    free(lo);
    free(below);
    goto oom;
  }
  uint64_t *hi = lo + R;
  for (int r = 0; r < R - 1; r++) {
    lo[r] = 0;
    hi[r] = UINT64_MAX >> 1;
  }
  for (int it = 0; it < 64; it++) {
    for (int r = 0; r < R - 1; r++) {
      const uint64_t mid = lo[r] + (hi[r] - lo[r]) / 2;
      /* local work with key < mid */
      size_t a = 0, b = s->n;
      while (a < b) {
        size_t m = (a + b) / 2;
        if (kw[m].key < mid)
          a = m + 1;
        else
          b = m;
      }
      below[r] = a ? kw[a - 1].work : 0.0;
    }
    MPI_Allreduce(MPI_IN_PLACE, below, R - 1, MPI_DOUBLE, MPI_SUM, s->comm);
    for (int r = 0; r < R - 1; r++) {
      const uint64_t mid = lo[r] + (hi[r] - lo[r]) / 2;
      if (below[r] < work_total * (r + 1) / R)
        lo[r] = mid;
      else
        hi[r] = mid;
    }
  }
  if (!s->domain_split_key) s->domain_split_key = malloc((size_t)(R - 1) * sizeof *s->domain_split_key);
  if (!s->domain_split_key) {
    free(lo);
    free(below);
    goto oom;
  }
  memcpy(s->domain_split_key, hi, (size_t)(R - 1) * sizeof *hi);
  /* destination of each particle: first r with key < hi[r] */
  int *dest = malloc((s->n ? s->n : 1) * sizeof *dest);
  int *cnt_p = calloc(2 * (size_t)R, sizeof *cnt_p);
  if (!dest || !cnt_p) {
    free(dest);
    free(cnt_p);
    free(lo);
    free(below);
    goto oom;
  }
  int *cnt_g = cnt_p + R;
  for (size_t i = 0; i < s->n; i++) {
    int r = 0;
    while (r < R - 1 && key[i] >= hi[r])
      r++;
    dest[i] = r;
    cnt_p[r]++;
    if (i < s->n_gas) cnt_g[r]++;
  }
  free(lo);
  free(below);
  free(kw);
  /* pack: gas records (part+gas) and collisionless part records, each ordered by destination */
  struct part *sp = malloc((s->n ? s->n : 1) * sizeof *sp);
  struct gas *sgas = malloc((s->n_gas ? s->n_gas : 1) * sizeof *sgas);
  int *off = calloc(2 * (size_t)R, sizeof *off);
  int *cnt_c = calloc((size_t)R, sizeof *cnt_c);
  if (!sp || !sgas || !off || !cnt_c) {
    free(sp);
    free(sgas);
    free(off);
    free(cnt_c);
    free(dest);
    free(cnt_p);
    free(key);
    goto oom;
  }
  for (int r = 0; r < R; r++)
    cnt_c[r] = cnt_p[r] - cnt_g[r];
  int *off_c = off + R;
  for (int r = 1; r < R; r++) {
    off[r] = off[r - 1] + cnt_g[r - 1];
    off_c[r] = off_c[r - 1] + cnt_c[r - 1];
  }
  struct part *sp_c = sp + s->n_gas;
  for (size_t i = 0; i < s->n; i++) {
    const int r = dest[i];
    if (i < s->n_gas) {
      sp[off[r]] = s->p[i];
      sgas[off[r]++] = s->g[i];
    } else {
      sp_c[off_c[r]++] = s->p[i];
    }
  }
  free(dest);
  free(key);
  int *rc_g = malloc(3 * (size_t)R * sizeof *rc_g);
  if (!rc_g) {
    free(sp);
    free(sgas);
    free(off);
    free(cnt_c);
    free(cnt_p);
    goto oom;
  }
  int *rc_c = rc_g + R, *rc_tmp = rc_c + R;
  size_t n_gas_new, n_gas_new2, n_coll_new;
  struct part *rp_g = exchange_records(s->comm, R, sp, cnt_g, sizeof *sp, rc_g, &n_gas_new);
  struct gas *rg = exchange_records(s->comm, R, sgas, cnt_g, sizeof *sgas, rc_tmp, &n_gas_new2);
  struct part *rp_c = exchange_records(s->comm, R, sp_c, cnt_c, sizeof *sp, rc_c, &n_coll_new);
  free(sp);
  free(sgas);
  free(off);
  free(cnt_c);
  free(cnt_p);
  free(rc_g);
  if (!rp_g || !rg || !rp_c) {
    free(rp_g);
    free(rg);
    free(rp_c);
    goto oom;
  }
  struct part *np = malloc((n_gas_new + n_coll_new ? n_gas_new + n_coll_new : 1) * sizeof *np);
  if (!np) {
    free(rp_g);
    free(rg);
    free(rp_c);
    goto oom;
  }
  memcpy(np, rp_g, n_gas_new * sizeof *np);
  memcpy(np + n_gas_new, rp_c, n_coll_new * sizeof *np);
  free(rp_g);
  free(rp_c);
  free(s->p);
  free(s->g);
  s->p = np;
  s->g = rg;
  s->n_gas = n_gas_new;
  s->n = s->cap = n_gas_new + n_coll_new;
  s->cap_gas = n_gas_new;
  return 0;
oom:
  free(kw);
  free(key);
  snprintf(err, errlen, "domain decomposition: out of memory (%zu particles)", s->n);
  return -1;
}

/* Owner of Morton key k under the last decomposition: the first r with k < split[r]. */
static int key_owner(const struct sim *s, uint64_t k)
{
  int a = 0, b = s->n_ranks - 1; /* binary search over the R - 1 split keys */
  while (a < b) {
    const int m = (a + b) / 2;
    if (k < s->domain_split_key[m])
      b = m;
    else
      a = m + 1;
  }
  return a;
}

/* A particle moving to another rank, with its gas data (zero for collisionless particles). */
struct migrant {
  struct part p;
  struct gas g;
  int is_gas, pad_;
};

size_t domain_find_migrants(struct sim *s)
{
  s->n_migrants = 0;
  if (s->n_ranks == 1 || !s->domain_split_key || s->domain_side <= 0.0) return 0;
  if (s->n > s->cap_dest) {
    int *d = realloc(s->migrant_dest, s->n * sizeof *d);
    if (!d) {
      fprintf(stderr, "h2gal: error (rank %d): domain migration: out of memory (%zu particles)\n", s->rank,
              s->n);
      MPI_Abort(s->comm, 1);
    }
    s->migrant_dest = d;
    s->cap_dest = s->n;
  }
  const uint64_t lo = s->rank > 0 ? s->domain_split_key[s->rank - 1] : 0;
  const uint64_t hi = s->rank < s->n_ranks - 1 ? s->domain_split_key[s->rank] : UINT64_MAX;
  for (size_t i = 0; i < s->n; i++) {
    const uint64_t k = morton_key(s->p[i].x, s->domain_lo, s->domain_side);
    const int in_mine = k >= lo && k < hi;
    s->migrant_dest[i] = in_mine ? s->rank : key_owner(s, k);
    s->n_migrants += !in_mine;
  }
  return s->n_migrants;
}

int domain_migrate(struct sim *s, char *err, size_t errlen)
{
  const int R = s->n_ranks;
  if (R == 1) return 0;
  int *cnt = calloc(2 * (size_t)R, sizeof *cnt);
  const int *dest = s->migrant_dest;
  if (!cnt || (s->n && !dest)) goto oom;
  const size_t n_leave = s->n_migrants;
  for (size_t i = 0; i < s->n; i++)
    if (dest[i] != s->rank) cnt[dest[i]]++;
  struct migrant *out = malloc((n_leave ? n_leave : 1) * sizeof *out);
  int *off = cnt + R;
  if (!out) goto oom;
  for (int r = 1; r < R; r++)
    off[r] = off[r - 1] + cnt[r - 1];
  for (size_t i = 0; i < s->n; i++) {
    if (dest[i] == s->rank) continue;
    struct migrant *m = &out[off[dest[i]]++];
    memset(m, 0, sizeof *m);
    m->p = s->p[i];
    m->is_gas = i < s->n_gas;
    if (m->is_gas) m->g = s->g[i];
  }
  /* remove the leavers, from the highest index down (unstable: a gap is filled from the end of its
   * section; a gas gap's last slot then takes the last collisionless particle) */
  for (size_t i = s->n; i-- > 0;) {
    if (dest[i] == s->rank) continue;
    if (i >= s->n_gas) {
      s->p[i] = s->p[s->n - 1];
    } else {
      const size_t last_gas = s->n_gas - 1;
      s->p[i] = s->p[last_gas];
      s->g[i] = s->g[last_gas];
      s->p[last_gas] = s->p[s->n - 1];
      s->n_gas--;
    }
    s->n--;
  }
  int *n_from = calloc((size_t)R, sizeof *n_from);
  size_t n_in = 0;
  struct migrant *in = n_from ? exchange_records(s->comm, R, out, cnt, sizeof *out, n_from, &n_in) : NULL;
  free(out);
  free(n_from);
  if (!in) goto oom;
  if (s->n + n_in > s->cap) {
    struct part *np = realloc(s->p, (s->n + n_in) * sizeof *np);
    if (!np) {
      free(in);
      goto oom;
    }
    s->p = np;
    s->cap = s->n + n_in;
  }
  size_t n_gas_in = 0;
  for (size_t k = 0; k < n_in; k++)
    n_gas_in += in[k].is_gas != 0;
  if (s->n_gas + n_gas_in > s->cap_gas) {
    struct gas *ng = realloc(s->g, (s->n_gas + n_gas_in) * sizeof *ng);
    if (!ng) {
      free(in);
      goto oom;
    }
    s->g = ng;
    s->cap_gas = s->n_gas + n_gas_in;
  }
  /* arrivals in source-rank order: gas into the gas section (its first collisionless particle moves to
   * the end), the rest appended */
  for (size_t k = 0; k < n_in; k++) {
    if (in[k].is_gas) {
      s->p[s->n] = s->p[s->n_gas];
      s->p[s->n_gas] = in[k].p;
      s->g[s->n_gas] = in[k].g;
      s->n_gas++;
    } else {
      s->p[s->n] = in[k].p;
    }
    s->n++;
  }
  free(in);
  free(cnt);
  s->n_migrants = 0;
  return 0;
oom:
  free(cnt);
  snprintf(err, errlen, "domain migration: out of memory (%zu particles)", s->n);
  return -1;
}

/* ------------------------------------------------------------------ SPH ghosts */

/* Boxes around active gas particles: act[0..n_act) in Morton order, cut into runs of up to BOX_MEMBERS (more
 * when there would be over BOXES_MAX boxes).  Each box is a record of GHOST_BOX_LEN doubles: lo[3], hi[3]
 * and the largest H of its members.  Returns the number of boxes written to *out (malloc), or -1. */
#define BOX_MEMBERS 16
#define BOXES_MAX 512
#define GHOST_BOX_LEN 7
#define GHOST_SUPER 16 /* boxes per super-box of the ghost search */

static int active_boxes(const struct sim *s, const int *act, size_t n_act, double **out)
{
  *out = NULL;
  if (n_act == 0) return 0;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, side = 0.0, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t k = 0; k < n_act; k++)
    for (int d = 0; d < 3; d++) {
      lo[d] = fmin(lo[d], s->p[act[k]].x[d]);
      hi[d] = fmax(hi[d], s->p[act[k]].x[d]);
    }
  for (int d = 0; d < 3; d++)
    side = fmax(side, hi[d] - lo[d]);
  side = side * (1.0 + 1e-9) + 1e-30;
  uint64_t *key = malloc(2 * n_act * sizeof *key);
  int *idx = malloc(2 * n_act * sizeof *idx);
  size_t per_box = BOX_MEMBERS;
  if (n_act > per_box * BOXES_MAX) per_box = (n_act + BOXES_MAX - 1) / BOXES_MAX;
  const size_t n_box = (n_act + per_box - 1) / per_box;
  double *box = malloc(n_box * GHOST_BOX_LEN * sizeof *box);
  if (!key || !idx || !box) {
    free(key);
    free(idx);
    free(box);
    return -1;
  }
  for (size_t k = 0; k < n_act; k++) {
    key[k] = morton_key(s->p[act[k]].x, lo, side);
    idx[k] = act[k];
  }
  tree_radix_sort(key, idx, key + n_act, idx + n_act, n_act);
  for (size_t b = 0; b < n_box; b++) {
    double *bx = box + GHOST_BOX_LEN * b;
    for (int d = 0; d < 3; d++) {
      bx[d] = HUGE_VAL;
      bx[3 + d] = -HUGE_VAL;
    }
    bx[6] = 0.0;
    for (size_t k = b * per_box; k < n_act && k < (b + 1) * per_box; k++) {
      const int i = idx[k];
      for (int d = 0; d < 3; d++) {
        bx[d] = fmin(bx[d], s->p[i].x[d]);
        bx[3 + d] = fmax(bx[3 + d], s->p[i].x[d]);
      }
      bx[6] = fmax(bx[6], s->g[i].h);
    }
  }
  free(key);
  free(idx);
  *out = box;
  return (int)n_box;
}

/* Every rank's records: mine[0..n_mine) (rec_len doubles each) gathered as all[disp[r] .. disp[r] + len[r])
 * (in doubles) for rank r.  *all and *len (2 R ints: len, disp) are malloc'd.  Returns 0 or -1. */
static int gather_boxes(const struct sim *s, const double *mine, int n_mine, int rec_len, double **all,
                        int **len)
{
  const int R = s->n_ranks;
  int *l = malloc(2 * (size_t)R * sizeof *l);
  if (!l) return -1;
  int *disp = l + R;
  const int len_mine = rec_len * n_mine;
  MPI_Allgather(&len_mine, 1, MPI_INT, l, 1, MPI_INT, s->comm);
  int total = 0;
  for (int r = 0; r < R; r++) {
    disp[r] = total;
    total += l[r];
  }
  double *a = malloc((total ? (size_t)total : 1) * sizeof *a);
  if (!a) {
    free(l);
    return -1;
  }
  MPI_Allgatherv(mine ? mine : a, len_mine, MPI_DOUBLE, a, l, disp, MPI_DOUBLE, s->comm);
  *all = a;
  *len = l;
  return 0;
}

/* One gas particle as a ghost: only what the other rank's tree, density, force and limiter passes read of
 * a neighbour (160 bytes instead of the 376 of struct part + struct gas). */
struct ghost_record {
  double x[3], v_pred[3], mass, eps, h, rho, pressure, c_sound, f_gradh, div_v, alpha_visc, balsara,
      alpha_cond, entropy_pred;
  int owner_rank, owner_index, time_bin;
};

static void ghost_pack(const struct sim *s, int i, struct ghost_record *r)
{
  const struct part *p = &s->p[i];
  const struct gas *g = &s->g[i];
  memset(r, 0, sizeof *r);
  for (int d = 0; d < 3; d++) {
    r->x[d] = p->x[d];
    r->v_pred[d] = g->v_pred[d];
  }
  r->mass = p->mass;
  r->eps = p->eps;
  r->h = g->h;
  r->rho = g->rho;
  r->pressure = g->pressure;
  r->c_sound = g->c_sound;
  r->f_gradh = g->f_gradh;
  r->div_v = g->div_v;
  r->alpha_visc = g->alpha_visc;
  r->balsara = g->balsara;
  r->alpha_cond = g->alpha_cond;
  r->entropy_pred = g->entropy_pred;
  r->owner_rank = s->rank;
  r->owner_index = i;
  r->time_bin = p->time_bin;
}

/* The ghost in slot j of the SPH set (the fields a ghost does not carry are zero). */
static void ghost_unpack(struct sim *s, size_t j, const struct ghost_record *r)
{
  struct part *p = &s->sp[j];
  struct gas *g = &s->sg[j];
  memset(p, 0, sizeof *p);
  memset(g, 0, sizeof *g);
  for (int d = 0; d < 3; d++) {
    p->x[d] = r->x[d];
    g->v_pred[d] = r->v_pred[d];
  }
  p->mass = r->mass;
  p->eps = r->eps;
  p->type = PT_GAS;
  p->time_bin = r->time_bin;
  p->owner_rank = r->owner_rank;
  p->owner_index = r->owner_index;
  g->h = r->h;
  g->rho = r->rho;
  g->pressure = r->pressure;
  g->c_sound = r->c_sound;
  g->f_gradh = r->f_gradh;
  g->div_v = r->div_v;
  g->alpha_visc = r->alpha_visc;
  g->balsara = r->balsara;
  g->alpha_cond = r->alpha_cond;
  g->entropy_pred = r->entropy_pred;
}

/* Sends the gas listed in ghost_send_index to each rank and appends the received copies to the SPH set
 * (after the local gas). */
static int ship_ghosts(struct sim *s, char *err, size_t errlen)
{
  const int R = s->n_ranks;
  const int n_send = s->ghost_send_offset[R];
  struct ghost_record *buf = malloc((n_send ? n_send : 1) * sizeof *buf);
  int *cnt = malloc((size_t)R * sizeof *cnt);
  if (!buf || !cnt) {
    free(buf);
    free(cnt);
    snprintf(err, errlen, "ghost exchange: out of memory");
    return -1;
  }
  for (int k = 0; k < n_send; k++)
    ghost_pack(s, s->ghost_send_index[k], &buf[k]);
  for (int r = 0; r < R; r++)
    cnt[r] = s->ghost_send_offset[r + 1] - s->ghost_send_offset[r];
  size_t n_recv = 0;
  struct ghost_record *rec =
      exchange_records(s->comm, R, buf, cnt, sizeof *buf, s->ghost_recv_count, &n_recv);
  free(buf);
  free(cnt);
  int rc = 0;
  if (!rec || sph_set_reserve(s, s->n_gas + n_recv)) {
    snprintf(err, errlen, "ghost exchange: out of memory (%zu ghosts)", n_recv);
    rc = -1;
  } else {
    for (size_t k = 0; k < n_recv; k++)
      ghost_unpack(s, s->n_gas + k, &rec[k]);
    s->n_sph = s->n_gas + n_recv;
  }
  free(rec);
  return rc;
}

int domain_ghosts_exchange(struct sim *s, double margin, const int *act, size_t n_act, char *err,
                           size_t errlen)
{
  if (sph_set_local(s)) {
    snprintf(err, errlen, "SPH set: out of memory (%zu gas particles)", s->n_gas);
    return -1;
  }
  /* H of the local gas at the exchange: a particle whose H grows beyond margin x this is not covered */
  double *h0 = realloc(s->ghost_h_at_exchange, (s->n_gas ? s->n_gas : 1) * sizeof *h0);
  if (!h0) {
    snprintf(err, errlen, "ghost exchange: out of memory");
    return -1;
  }
  s->ghost_h_at_exchange = h0;
  for (size_t i = 0; i < s->n_gas; i++)
    h0[i] = margin * s->g[i].h;
  if (s->n_ranks == 1) return 0;
  const int R = s->n_ranks;
  int *off = realloc(s->ghost_send_offset, ((size_t)R + 1) * sizeof *off);
  if (off) s->ghost_send_offset = off;
  int *rcv = realloc(s->ghost_recv_count, (size_t)R * sizeof *rcv);
  if (rcv) s->ghost_recv_count = rcv;
  double *mine = NULL, *boxes = NULL;
  int *n_box = NULL;
  const int n_mine = off && rcv ? active_boxes(s, act, n_act, &mine) : -1;
  if (n_mine < 0 || gather_boxes(s, mine, n_mine, GHOST_BOX_LEN, &boxes, &n_box)) {
    free(mine);
    snprintf(err, errlen, "ghost exchange: out of memory");
    return -1;
  }
  free(mine);
  const int *disp = n_box + R;
  s->ghost_reach = 0.0;
  size_t cap = 0, n = 0;
  int *list = NULL;
  off[0] = 0;
  for (int r = 0; r < R; r++) {
    const double *b = boxes + disp[r];
    const int nb = n_box[r] / GHOST_BOX_LEN;
    if (r != s->rank && nb > 0) {
      /* super-boxes: runs of GHOST_SUPER consecutive boxes (Morton order, so compact) with their union and
       * largest H, tested first; sup[n_sup] is the union of all */
      const int n_sup = (nb + GHOST_SUPER - 1) / GHOST_SUPER;
      double *sup = realloc(s->ghost_super, ((size_t)n_sup + 1) * GHOST_BOX_LEN * sizeof *sup);
      if (!sup) {
        free(list);
        free(boxes);
        free(n_box);
        snprintf(err, errlen, "ghost exchange: out of memory");
        return -1;
      }
      s->ghost_super = sup;
      for (int q = 0; q <= n_sup; q++) {
        double *u = sup + GHOST_BOX_LEN * q;
        for (int d = 0; d < 3; d++) {
          u[d] = HUGE_VAL;
          u[3 + d] = -HUGE_VAL;
        }
        u[6] = 0.0;
      }
      for (int q = 0; q < nb; q++) {
        const double *bq = b + GHOST_BOX_LEN * q;
        double *u = sup + GHOST_BOX_LEN * (q / GHOST_SUPER), *all = sup + GHOST_BOX_LEN * n_sup;
        for (int d = 0; d < 3; d++) {
          u[d] = fmin(u[d], bq[d]);
          u[3 + d] = fmax(u[3 + d], bq[3 + d]);
          all[d] = fmin(all[d], bq[d]);
          all[3 + d] = fmax(all[3 + d], bq[3 + d]);
        }
        u[6] = fmax(u[6], bq[6]);
        all[6] = fmax(all[6], bq[6]);
      }
      const double *all = sup + GHOST_BOX_LEN * n_sup;
      for (size_t j = 0; j < s->n_gas; j++) {
        /* j is needed where some active gas i of rank r has |x_i - x_j| < margin max(H_i, H_j) */
        const double h_j = s->g[j].h;
        if (box_far(s->p[j].x, all, margin, h_j, s->prm.box_size)) continue;
        int need = 0;
        for (int u = 0; u < n_sup && !need; u++) {
          const double *su = sup + GHOST_BOX_LEN * u;
          if (box_far(s->p[j].x, su, margin, h_j, s->prm.box_size)) continue;
          const int q_end = (u + 1) * GHOST_SUPER < nb ? (u + 1) * GHOST_SUPER : nb;
          for (int q = u * GHOST_SUPER; q < q_end && !need; q++) {
            const double *bq = b + GHOST_BOX_LEN * q;
            need = !box_far(s->p[j].x, bq, margin, h_j, s->prm.box_size);
          }
        }
        if (!need) continue;
        int *l = grow(list, &cap, n + 1, sizeof *list);
        if (!l) {
          free(list);
          free(boxes);
          free(n_box);
          snprintf(err, errlen, "ghost exchange: out of memory");
          return -1;
        }
        list = l;
        list[n++] = (int)j;
      }
    }
    off[r + 1] = (int)n;
  }
  free(boxes);
  free(n_box);
  free(s->ghost_send_index);
  s->ghost_send_index = list;
  return ship_ghosts(s, err, errlen);
}

/* Record of an update of one ghost: its position in the receiver's ghost range of the sender. */
struct ghost_update {
  int slot, time_bin;
  struct ghost_record r;
};

/* Re-sends the ghosts whose owner particle is active now: with its new density (ti_end == ti_current,
 * before the kick), or with bins_only its new time bin (ti_begin == ti_current, after the kick).  The
 * receivers overwrite their copies. */
static int update_active_ghosts(struct sim *s, int bins_only, char *err, size_t errlen)
{
  const int R = s->n_ranks;
  int *cnt = calloc(3 * (size_t)R, sizeof *cnt);
  const int n_list = s->ghost_send_offset[R];
  if (!cnt) {
    snprintf(err, errlen, "ghost update: out of memory");
    return -1;
  }
  const size_t rec = bins_only ? 2 * sizeof(int) : sizeof(struct ghost_update);
  size_t n_send = 0;
  for (int k = 0; k < n_list; k++) {
    const struct part *p = &s->p[s->ghost_send_index[k]];
    n_send += (bins_only ? p->ti_begin : p->ti_end) == s->ti_current;
  }
  char *buf = calloc(n_send ? n_send : 1, rec);
  if (!buf) goto oom;
  size_t m = 0;
  for (int r = 0; r < R; r++)
    for (int k = s->ghost_send_offset[r]; k < s->ghost_send_offset[r + 1]; k++) {
      const int i = s->ghost_send_index[k];
      if ((bins_only ? s->p[i].ti_begin : s->p[i].ti_end) != s->ti_current) continue;
      struct ghost_update u;
      u.slot = k - s->ghost_send_offset[r];
      u.time_bin = s->p[i].time_bin;
      if (!bins_only) ghost_pack(s, i, &u.r);
      memcpy(buf + m * rec, &u, rec);
      m++;
      cnt[r]++;
    }
  size_t n_recv = 0;
  char *recv = exchange_records(s->comm, R, buf, cnt, rec, cnt + R, &n_recv);
  free(buf);
  if (!recv) goto oom;
  /* the ghosts from rank r occupy [first[r], first[r] + ghost_recv_count[r]) after the local gas */
  int *first = cnt + 2 * R;
  for (int r = 0, f = (int)s->n_gas; r < R; r++) {
    first[r] = f;
    f += s->ghost_recv_count[r];
  }
  size_t q = 0;
  for (int r = 0; r < R; r++)
    for (int k = 0; k < cnt[R + r]; k++, q++) {
      struct ghost_update u;
      memcpy(&u, recv + q * rec, rec);
      const size_t j = (size_t)(first[r] + u.slot);
      if (bins_only) {
        s->sp[j].time_bin = u.time_bin;
      } else {
        ghost_unpack(s, j, &u.r);
      }
    }
  free(recv);
  free(cnt);
  return 0;
oom:
  free(cnt);
  snprintf(err, errlen, "ghost update: out of memory");
  return -1;
}

int domain_ghosts_refresh(struct sim *s, char *err, size_t errlen)
{
  if (s->n_ranks == 1) return 0;
  /* the density pass wrote into the SPH set (the active gas only): bring those back before shipping them */
  for (size_t i = 0; i < s->n_gas; i++)
    if (s->p[i].ti_end == s->ti_current) s->g[i] = s->sg[i];
  return update_active_ghosts(s, 0, err, errlen);
}

int domain_ghosts_update_bins(struct sim *s, char *err, size_t errlen)
{
  if (s->n_ranks == 1) return 0;
  return update_active_ghosts(s, 1, err, errlen);
}

double domain_ghost_coverage(const struct sim *s, const int *active_gas, size_t n_active_gas)
{
  if (s->n_ranks == 1) return 0.0;
  double cover = 0.0;
  for (size_t k = 0; k < n_active_gas; k++) {
    const int i = active_gas[k];
    const double h = s->sg[i].h;
    if (s->ghost_h_at_exchange[i] > 0.0) cover = fmax(cover, h / s->ghost_h_at_exchange[i]);
  }
  MPI_Allreduce(MPI_IN_PLACE, &cover, 1, MPI_DOUBLE, MPI_MAX, s->comm);
  return cover;
}

/* ------------------------------------------------------------------ gravity */

/* ------------------------------------------------------------------ gravity tree */

/* The key cube of tree t (built next over p[0..n)): the cube of the last decomposition, doubled (towards
 * the particles that left it) until it holds all ranks' particles, so that the domain boundaries follow
 * node boundaries of every rank's tree (1 rank too, so that 1 and 2 ranks build the same cells).  Collective.
 */
static void tree_cube(const struct sim *s, const struct part *p, size_t n, struct tree *t)
{
  t->key_side = 0.0;
  if (s->domain_side <= 0.0) return;
  double bb[6];
  global_bbox(s, p, n, bb);
  double lo[3], side = s->domain_side;
  memcpy(lo, s->domain_lo, sizeof lo);
  for (int it = 0; it < 64; it++) {
    int inside = 1;
    for (int k = 0; k < 3; k++)
      inside &= bb[k] >= lo[k] && -bb[3 + k] <= lo[k] + side;
    if (inside) {
      memcpy(t->key_lo, lo, sizeof lo);
      t->key_side = side;
      return;
    }
    for (int k = 0; k < 3; k++)
      if (bb[k] < lo[k]) lo[k] -= side;
    side *= 2.0;
  }
}

/* A cell straddling a domain boundary is a node of several ranks' trees, each holding its part of the
 * mass.  Walked as separate parts, each part is opened or accepted on its own test (its centre of mass is
 * not the cell's), which costs interactions one tree would not do (+9 % on the benchmark galaxy cut in
 * two halves).  So every such cell gets the summed multipoles of all its parts on every rank: the walks
 * then take the one-tree decisions, and an accepted shared cell is added by one rank only, the lowest
 * that holds a part of it.  Shared cells: those whose key range holds a split key of the decomposition
 * (and the doubled cubes around the decomposition's), one path per split. */
struct shared_cell {
  uint64_t key0; /* first key of the cell (0 for cells holding the whole decomposition cube) */
  int32_t level; /* octree level below the decomposition cube (< 0: its doublings) */
  int32_t rank;
  double mass, com[3], quad[6], eps_max;
};

/* Is node nd of a tree over the decomposition's key cube (or its doublings) shared between ranks?  Writes
 * its identity to c. */
static int cell_is_shared(const struct sim *s, const struct tree_node *nd, struct shared_cell *c)
{
  const int level = (int)lround(log2(s->domain_side / nd->side));
  c->level = level;
  c->key0 = 0;
  if (level < 0) { /* holds the decomposition cube? */
    for (int d = 0; d < 3; d++)
      if (fabs(s->domain_lo[d] + 0.5 * s->domain_side - nd->center[d]) > 0.5 * nd->side) return 0;
    return 1;
  }
  if (level > 21) return 0;
  uint64_t ic[3];
  for (int d = 0; d < 3; d++) {
    const double f = floor((nd->center[d] - s->domain_lo[d]) / nd->side);
    if (f < 0 || f >= (double)(1u << level)) return 0; /* outside the decomposition cube */
    ic[d] = (uint64_t)f;
  }
  const int shift = 3 * (21 - level);
  c->key0 = (tree_morton_spread3(ic[0]) << 2 | tree_morton_spread3(ic[1]) << 1 | tree_morton_spread3(ic[2]))
            << shift;
  const uint64_t key_end = c->key0 + ((uint64_t)1 << shift);
  for (int r = 0; r + 1 < s->n_ranks; r++)
    if (s->domain_split_key[r] > c->key0 && s->domain_split_key[r] < key_end) return 1;
  return 0;
}

static int share_boundary_cells(struct sim *s, struct tree *t)
{
  const int R = s->n_ranks;
  if (R == 1 || s->domain_side <= 0.0 || !s->domain_split_key) return 0;
  int n_mine = 0, cap = 64;
  struct shared_cell *mine = malloc((size_t)cap * sizeof *mine);
  int *node_of = malloc((size_t)cap * sizeof *node_of);
  int *counts = malloc(2 * (size_t)R * sizeof *counts);
  if (!mine || !node_of || !counts) goto oom;
  /* the shared cells are ancestors of split keys: walk down from the root through shared cells only */
  int n_stack = t->n_nodes > 0, cap_stack = 64;
  int *stack = malloc((size_t)cap_stack * sizeof *stack);
  if (!stack) goto oom;
  stack[0] = 0;
  while (n_stack > 0) {
    const int no = stack[--n_stack];
    struct shared_cell c;
    if (!cell_is_shared(s, &t->nodes[no], &c)) continue;
    const struct tree_node *nd = &t->nodes[no];
    if (nd->child >= 0) {
      if (n_stack + nd->n_child > cap_stack) {
        cap_stack = 2 * (n_stack + nd->n_child);
        int *s2 = realloc(stack, (size_t)cap_stack * sizeof *s2);
        if (!s2) {
          free(stack);
          goto oom;
        }
        stack = s2;
      }
      for (int ch = nd->child; ch < nd->child + nd->n_child; ch++)
        stack[n_stack++] = ch;
    }
    if (n_mine == cap) {
      cap *= 2;
      struct shared_cell *m2 = realloc(mine, (size_t)cap * sizeof *m2);
      if (!m2) {
        free(stack);
        goto oom;
      }
      mine = m2;
      int *n2 = realloc(node_of, (size_t)cap * sizeof *n2);
      if (!n2) {
        free(stack);
        goto oom;
      }
      node_of = n2;
    }
    c.rank = s->rank;
    c.mass = nd->mass;
    memcpy(c.com, nd->com, sizeof c.com);
    memcpy(c.quad, nd->quad, sizeof c.quad);
    c.eps_max = nd->eps_max;
    mine[n_mine] = c;
    node_of[n_mine++] = no;
  }
  free(stack);
  /* every rank's parts, in rank order */
  int *displ = counts + R, n_bytes = n_mine * (int)sizeof *mine, total = 0;
  MPI_Allgather(&n_bytes, 1, MPI_INT, counts, 1, MPI_INT, s->comm);
  for (int r = 0; r < R; r++) {
    displ[r] = total;
    total += counts[r];
  }
  struct shared_cell *all = malloc(total ? (size_t)total : 1);
  if (!all) goto oom;
  MPI_Allgatherv(mine, n_bytes, MPI_BYTE, all, counts, displ, MPI_BYTE, s->comm);
  const int n_all = total / (int)sizeof *all;
  for (int k = 0; k < n_mine; k++) {
    double m = 0.0, mx[3] = {0, 0, 0}, eps_max = 0.0;
    int first_rank = R;
    for (int j = 0; j < n_all; j++) {
      const struct shared_cell *c = &all[j];
      if (c->key0 != mine[k].key0 || c->level != mine[k].level) continue;
      m += c->mass;
      for (int d = 0; d < 3; d++)
        mx[d] += c->mass * c->com[d];
      if (c->eps_max > eps_max) eps_max = c->eps_max;
      if (c->rank < first_rank) first_rank = c->rank;
    }
    struct tree_grav_node *g = &t->grav[node_of[k]];
    for (int d = 0; d < 3; d++)
      g->com[d] = mx[d] / m;
    /* traceless quadrupole about the common com: the parts' own plus the parallel-axis terms */
    double q[6] = {0, 0, 0, 0, 0, 0};
    for (int j = 0; j < n_all; j++) {
      const struct shared_cell *c = &all[j];
      if (c->key0 != mine[k].key0 || c->level != mine[k].level) continue;
      const double dx = c->com[0] - g->com[0], dy = c->com[1] - g->com[1], dz = c->com[2] - g->com[2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      q[0] += c->quad[0] + c->mass * (3 * dx * dx - r2);
      q[1] += c->quad[1] + c->mass * (3 * dy * dy - r2);
      q[2] += c->quad[2] + c->mass * (3 * dz * dz - r2);
      q[3] += c->quad[3] + c->mass * 3 * dx * dy;
      q[4] += c->quad[4] + c->mass * 3 * dx * dz;
      q[5] += c->quad[5] + c->mass * 3 * dy * dz;
    }
    memcpy(g->quad, q, sizeof q);
    g->mass = m;
    g->ml2 = m * g->l2;
    g->hs_max = TREE_SPLINE_PER_EPS * eps_max;
    g->added_elsewhere = first_rank != s->rank;
  }
  free(all);
  free(mine);
  free(node_of);
  free(counts);
  return 0;
oom:
  free(mine);
  free(node_of);
  free(counts);
  return -1;
}

int domain_build_gravity_tree(struct sim *s, const struct part *p, size_t n, char *err, size_t errlen)
{
  tree_cube(s, p, n, &s->grav_tree);
  if (tree_rebuild(&s->grav_tree, p, NULL, n, NULL, 8) || share_boundary_cells(s, &s->grav_tree)) {
    snprintf(err, errlen, "gravity tree: out of memory (%zu particles)", n);
    return -1;
  }
  return 0;
}

int domain_gravity_forces(struct sim *s, struct part *p, const int *act, size_t n_act, char *err,
                          size_t errlen)
{
  const struct tree *t = &s->grav_tree;
  const int R = s->n_ranks;
  if (R == 1) {
    const double t0 = MPI_Wtime();
    gravity_tree_forces(t, p, act, n_act, &s->grav);
    s->timers.gravity += MPI_Wtime() - t0;
    return 0;
  }
  /* the active targets, in groups, to every other rank (one copy per destination) */
  double t0 = MPI_Wtime();
  const size_t n_copy = n_act * (size_t)(R - 1);
  struct gravity_target *send = malloc((n_copy ? n_copy : 1) * sizeof *send);
  int *order = malloc((n_act ? n_act : 1) * sizeof *order);
  int *cnt = calloc(4 * (size_t)R, sizeof *cnt);
  if (!send || !order || !cnt || gravity_targets(t, p, act, n_act, send, order) < 0) goto oom;
  for (int r = 1; r < R - 1; r++)
    memcpy(send + (size_t)r * n_act, send, n_act * sizeof *send);
  for (int r = 0; r < R; r++)
    cnt[r] = r == s->rank ? 0 : (int)n_act;
  int *n_from = cnt + R, *n_res = cnt + 2 * R;
  size_t n_recv = 0;
  struct gravity_target *recv = exchange_records(s->comm, R, send, cnt, sizeof *send, n_from, &n_recv);
  free(send);
  send = NULL;
  if (!recv) goto oom;
  s->timers.comm += MPI_Wtime() - t0;
  /* own tree on own targets, then own tree on the other ranks' targets, one source at a time (group
   * indices restart with every source) */
  t0 = MPI_Wtime();
  gravity_tree_forces(t, p, act, n_act, &s->grav);
  struct gravity_partial *res = malloc((n_recv ? n_recv : 1) * sizeof *res);
  if (!res) {
    free(recv);
    goto oom;
  }
  for (int r = 0, pos = 0; r < R; pos += n_from[r], r++)
    gravity_partial_forces(t, recv + pos, (size_t)n_from[r], &s->grav, res + pos);
  free(recv);
  /* load-balance weights: this rank's walks for other ranks spread over its own targets in proportion to
   * their own walks, so that the weights sum to the work done here */
  double n_int_own = 0.0, n_int_others = 0.0;
  for (size_t k = 0; k < n_act; k++)
    n_int_own += p[act[k]].work;
  for (size_t k = 0; k < n_recv; k++)
    n_int_others += res[k].n_int;
  const double work_factor = n_int_own > 0.0 ? 1.0 + n_int_others / n_int_own : 1.0;
  s->timers.gravity += MPI_Wtime() - t0;
  t0 = MPI_Wtime();
  size_t n_back = 0;
  struct gravity_partial *back = exchange_records(s->comm, R, res, n_from, sizeof *res, n_res, &n_back);
  free(res);
  if (!back || n_back != n_copy) {
    free(back);
    goto oom;
  }
  s->timers.comm += MPI_Wtime() - t0;
  /* add the other trees' forces in rank order (deterministic sums) */
  for (size_t c = 0; c + 1 < (size_t)R; c++)
    for (size_t m = 0; m < n_act; m++) {
      const struct gravity_partial *q = &back[c * n_act + m];
      struct part *pi = &p[order[m]];
      for (int d = 0; d < 3; d++)
        pi->a_grav[d] += q->a[d];
      pi->pot += q->pot;
    }
  for (size_t k = 0; k < n_act; k++)
    p[act[k]].work *= work_factor;
  free(back);
  free(order);
  free(cnt);
  return 0;
oom:
  free(send);
  free(order);
  free(cnt);
  snprintf(err, errlen, "gravity: out of memory (%zu active particles)", n_act);
  return -1;
}

/* ------------------------------------------------------------------ limiter */

int domain_deliver_wakeups(struct sim *s, void (*apply)(struct sim *, int index, int bin), char *err,
                           size_t errlen)
{
  const int R = s->n_ranks;
  if (R == 1) {
    for (size_t k = 0; k < s->n_wake; k++)
      apply(s, s->wake[k].owner_index, s->wake[k].bin);
    s->n_wake = 0;
    return 0;
  }
  int *cnt = calloc(2 * (size_t)R, sizeof *cnt);
  struct wake_request *buf = malloc((s->n_wake ? s->n_wake : 1) * sizeof *buf);
  if (!cnt || !buf) {
    free(cnt);
    free(buf);
    snprintf(err, errlen, "limiter: out of memory");
    return -1;
  }
  for (size_t k = 0; k < s->n_wake; k++)
    cnt[s->wake[k].owner_rank]++;
  int *pos = cnt + R;
  for (int r = 1; r < R; r++)
    pos[r] = pos[r - 1] + cnt[r - 1];
  for (size_t k = 0; k < s->n_wake; k++)
    buf[pos[s->wake[k].owner_rank]++] = s->wake[k];
  size_t n_recv = 0;
  struct wake_request *recv = exchange_records(s->comm, R, buf, cnt, sizeof *buf, pos, &n_recv);
  free(buf);
  free(cnt);
  if (!recv) {
    snprintf(err, errlen, "limiter: out of memory");
    return -1;
  }
  for (size_t k = 0; k < n_recv; k++)
    apply(s, recv[k].owner_index, recv[k].bin);
  free(recv);
  s->n_wake = 0;
  return 0;
}

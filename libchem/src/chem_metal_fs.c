/* Fine-structure cooling from statistical-equilibrium level populations
 * (see chem_metal_fs.h). */
#include "chem_metal_fs.h"

#include <math.h>
#include <string.h>

#include "chem_constants.h"
#include "chem_generated_support.h" /* chem_exp */

#define NL CHEM_FS_MAX_LEVELS
#define NP (1 + CHEM_FS_N_COLLIDERS) /* derivative parameters: T, then n_c */

/* One fit row: value and d/dT (lnT = ln T precomputed; one exp per row). */
static double row_rate(const chem_fs_rate_row *r, double T, double lnT, double *dq)
{
  const double *p = r->p;
  double q = 0.0, d = 0.0;
  switch (r->form) {
  case CHEM_FS_FORM_POW: /* a (T/T0)^b, p[3] = ln T0 */
    q = p[0] * chem_exp(p[1] * (lnT - p[3]));
    d = p[1] * q / T;
    break;
  case CHEM_FS_FORM_POLYPOW: { /* (c0 + c1 T + c2 T^2) T^b */
    const double poly = p[0] + T * (p[1] + T * p[2]);
    const double tb = chem_exp(p[3] * lnT);
    q = poly * tb;
    d = (p[1] + 2.0 * p[2] * T) * tb + p[3] * q / T;
    break;
  }
  case CHEM_FS_FORM_EXPLOG: { /* a T^b exp(sum c_i lnT^i) */
    const double l = lnT;
    const double e = p[2] + l * (p[3] + l * (p[4] + l * (p[5] + l * p[6])));
    const double de_dl = p[3] + l * (2.0 * p[4] + l * (3.0 * p[5] + l * 4.0 * p[6]));
    q = p[0] * chem_exp(p[1] * l + e);
    d = q * (p[1] + de_dl) / T;
    break;
  }
  case CHEM_FS_FORM_H2EXP: { /* c0 + c1 exp(-T/tau) + c2 exp(-2T/tau) */
    const double e1 = chem_exp(-T / p[3]);
    q = p[0] + e1 * (p[1] + p[2] * e1);
    d = -e1 * (p[1] + 2.0 * p[2] * e1) / p[3];
    break;
  }
  default:
    break;
  }
  if (dq) *dq = d;
  return q;
}

static double transition_rate(int t, double T_K, double lnT, double *dq_dT)
{
  const chem_fs_transition *tr = &chem_fs_transitions[t];
  int r = tr->row_begin;
  for (int k = 1; k < tr->n_rows; k++)
    if (T_K > chem_fs_rate_rows[tr->row_begin + k].Tmin) r = tr->row_begin + k;
  return row_rate(&chem_fs_rate_rows[r], T_K, lnT, dq_dT);
}

/* Collider density index of transition tr and its weight f (ortho- and para-H2 rates both use n(H2), weighted
   by the ortho fraction). */
static inline int transition_collider(const chem_fs_transition *tr, double *f)
{
  *f = 1.0;
  if (tr->collider == CHEM_FS_COLL_OH2 || tr->collider == CHEM_FS_COLL_PH2) {
    *f = tr->collider == CHEM_FS_COLL_OH2 ? CHEM_FS_ORTHO_H2_FRACTION : 1.0 - CHEM_FS_ORTHO_H2_FRACTION;
    return CHEM_FS_H2;
  }
  return tr->collider;
}

double chem_fs_transition_rate(int t, double T_K, double *dq_dT)
{
  return transition_rate(t, T_K, log(T_K), dq_dT);
}

/* LU with partial pivoting of the n x n matrix a (in place); 0 if singular. */
static int lu_factor(int n, double a[NL][NL], int *piv)
{
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(a[i][k]) > fabs(a[p][k])) p = i;
    piv[k] = p;
    if (!(a[p][k] != 0.0)) return 0;
    if (p != k)
      for (int j = 0; j < n; j++) {
        const double t = a[k][j];
        a[k][j] = a[p][j];
        a[p][j] = t;
      }
    for (int i = k + 1; i < n; i++) {
      a[i][k] /= a[k][k];
      for (int j = k + 1; j < n; j++)
        a[i][j] -= a[i][k] * a[k][j];
    }
  }
  return 1;
}

static void lu_solve(int n, double a[NL][NL], const int *piv, double *b)
{
  for (int k = 0; k < n; k++) {
    if (piv[k] != k) {
      const double t = b[k];
      b[k] = b[piv[k]];
      b[piv[k]] = t;
    }
    for (int i = k + 1; i < n; i++)
      b[i] -= a[i][k] * b[k];
  }
  for (int i = n - 1; i >= 0; i--) {
    for (int j = i + 1; j < n; j++)
      b[i] -= a[i][j] * b[j];
    b[i] /= a[i][i];
  }
}

double chem_fs_cooling(int coolant, double T_K, const double *n_coll, double *dL_dT, double *dL_dn,
                       double *x_out)
{
  return chem_fs_cooling_lnT(coolant, T_K, log(T_K), n_coll, dL_dT, dL_dn, x_out);
}

/* Rates of the statistical-equilibrium system at T: R[i][j] (level i -> j, collisions and radiative decay)
   [s^-1], with want_d also dR[p] = dR/dT (p = 0) and dR/dn_c (p = 1 + c), and LE[u] = sum_l A_ul k_B dE_ul
   (dL/dx_u, 0 above nlev).  Only the nlev x nlev entries of R and dR are written. */
static void assemble_rates(const chem_fs_coolant_data *c, double T_K, double lnT, const double *n_coll,
                           int want_d, double R[NL][NL], double dR[NP][NL][NL], double LE[NL])
{
  const int n = c->nlev;
  for (int i = 0; i < NL; i++)
    LE[i] = 0.0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      R[i][j] = 0.0;
  if (want_d)
    for (int p = 0; p < NP; p++)
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
          dR[p][i][j] = 0.0;
  /* Boltzmann factors (g_u/g_l) exp(-(E_u - E_l)/T) of every pair from the n - 1 adjacent-level factors:
     exp(-(E_u - E_l)/T) = prod_{l<k<=u} a_k */
  double B[NL][NL], a[NL];
  const double invT = 1.0 / T_K;
  for (int u = 1; u < n; u++) {
    a[u] = chem_exp(-(c->E_K[u] - c->E_K[u - 1]) * invT);
    double e = 1.0;
    for (int l = u - 1; l >= 0; l--) {
      e *= a[l + 1];
      B[u][l] = c->g[u] / c->g[l] * e;
    }
  }
  for (int t = c->trans_begin; t < c->trans_begin + c->n_trans; t++) {
    const chem_fs_transition *tr = &chem_fs_transitions[t];
    double f;
    const int k = transition_collider(tr, &f);
    const int u = tr->u, l = tr->l;
    double dq;
    const double q = f * transition_rate(t, T_K, lnT, &dq);
    /* detailed balance: q_lu = q_ul (g_u / g_l) exp(-dE/T) */
    const double b = B[u][l];
    const double qu = q * b;
    R[u][l] += n_coll[k] * q;
    R[l][u] += n_coll[k] * qu;
    if (want_d) {
      dq *= f;
      const double dE = c->E_K[u] - c->E_K[l];
      const double dqu = (dq + q * dE * invT * invT) * b;
      dR[0][u][l] += n_coll[k] * dq;
      dR[0][l][u] += n_coll[k] * dqu;
      dR[1 + k][u][l] += q;
      dR[1 + k][l][u] += qu;
    }
  }
  for (int u = 1; u < n; u++)
    for (int l = 0; l < u; l++) {
      R[u][l] += c->A[u][l];
      LE[u] += c->A[u][l] * CHEM_K_B * (c->E_K[u] - c->E_K[l]);
    }
}

/* Any number of levels: Gaussian elimination with partial pivoting. */
static double cooling_general(int n, double R[NL][NL], double dR[NP][NL][NL], const double LE[NL],
                              double *dL_dT, double *dL_dn, double *x_out)
{
  const int want_d = dL_dT || dL_dn;

  /* M x = e_0: row 0 is the normalisation, rows i >= 1 the balance of level i */
  double M[NL][NL];
  int piv[NL] = {0};
  for (int i = 0; i < n; i++) {
    double out = 0.0;
    for (int j = 0; j < n; j++) {
      M[i][j] = i == 0 ? 1.0 : R[j][i];
      if (j != i) out += R[i][j];
    }
    if (i > 0) M[i][i] = -out;
  }
  double x[NL] = {1.0, 0.0, 0.0, 0.0, 0.0};
  if (!lu_factor(n, M, piv)) return NAN;
  lu_solve(n, M, piv, x);

  double L = 0.0;
  for (int u = 1; u < n; u++)
    L += x[u] * LE[u];
  if (x_out) memcpy(x_out, x, (size_t)n * sizeof(double));
  if (!want_d) return L;

  for (int p = 0; p < NP; p++) {
    if (p == 0 && !dL_dT) continue;
    if (p > 0 && !dL_dn) break;
    /* rhs = -(dM/dp) x, rows i >= 1 (row 0 does not depend on p) */
    double r[NL] = {0.0, 0.0, 0.0, 0.0, 0.0};
    for (int i = 1; i < n; i++) {
      double s = 0.0;
      for (int j = 0; j < n; j++)
        if (j != i) s += dR[p][j][i] * x[j] - dR[p][i][j] * x[i];
      r[i] = -s;
    }
    lu_solve(n, M, piv, r);
    double dL = 0.0;
    for (int u = 1; u < n; u++)
      dL += r[u] * LE[u];
    if (p == 0)
      *dL_dT = dL;
    else
      dL_dn[p - 1] = dL;
  }
  return L;
}

/* Up to 3 levels: the statistical-equilibrium populations in closed form.
   For a 3-level system with rates R_ij (i -> j), x_i is proportional to the
   sum over the spanning trees directed to i of their rate products
   (Markov chain tree theorem; Hill 1966, J. Theor. Biol. 10, 442):
     w_0 = R10 R20 + R21 R10 + R12 R20,  w_1 = R01 R21 + R01 R20 + R02 R21,
     w_2 = R02 R12 + R02 R10 + R01 R12,  x_i = w_i / (w_0 + w_1 + w_2);
   2 levels: w_0 = R10, w_1 = R01.  Sums of positive products only: no
   cancellation (the elimination of cooling_general can lose digits when
   the rates span many decades), no pivoting; derivatives by the product rule. */
static double cooling_small(int n, double R[NL][NL], double dR[NP][NL][NL], const double LE[NL],
                            double *dL_dT, double *dL_dn, double *x_out)
{
  const int want_d = dL_dT || dL_dn;
  double w[3];
  if (n == 2) {
    w[0] = R[1][0];
    w[1] = R[0][1];
    w[2] = 0.0;
  } else {
    w[0] = R[1][0] * R[2][0] + R[2][1] * R[1][0] + R[1][2] * R[2][0];
    w[1] = R[0][1] * R[2][1] + R[0][1] * R[2][0] + R[0][2] * R[2][1];
    w[2] = R[0][2] * R[1][2] + R[0][2] * R[1][0] + R[0][1] * R[1][2];
  }
  const double W = w[0] + w[1] + w[2];
  if (!(W > 0.0)) return NAN;
  const double invW = 1.0 / W;
  const double L = (w[1] * LE[1] + w[2] * LE[2]) * invW;
  if (x_out)
    for (int i = 0; i < n; i++)
      x_out[i] = w[i] * invW;
  if (!want_d) return L;
  for (int p = 0; p < NP; p++) {
    if (p == 0 && !dL_dT) continue;
    if (p > 0 && !dL_dn) break;
    const double(*d)[NL] = dR[p];
    double dw[3];
    if (n == 2) {
      dw[0] = d[1][0];
      dw[1] = d[0][1];
      dw[2] = 0.0;
    } else {
      dw[0] = d[1][0] * R[2][0] + R[1][0] * d[2][0] + d[2][1] * R[1][0] + R[2][1] * d[1][0] +
              d[1][2] * R[2][0] + R[1][2] * d[2][0];
      dw[1] = d[0][1] * R[2][1] + R[0][1] * d[2][1] + d[0][1] * R[2][0] + R[0][1] * d[2][0] +
              d[0][2] * R[2][1] + R[0][2] * d[2][1];
      dw[2] = d[0][2] * R[1][2] + R[0][2] * d[1][2] + d[0][2] * R[1][0] + R[0][2] * d[1][0] +
              d[0][1] * R[1][2] + R[0][1] * d[1][2];
    }
    const double dL = (dw[1] * LE[1] + dw[2] * LE[2] - L * (dw[0] + dw[1] + dw[2])) * invW;
    if (p == 0)
      *dL_dT = dL;
    else
      dL_dn[p - 1] = dL;
  }
  return L;
}

double chem_fs_cooling_lnT(int coolant, double T_K, double lnT, const double *n_coll, double *dL_dT,
                           double *dL_dn, double *x_out)
{
  if (coolant < 0 || coolant >= CHEM_FS_N_COOLANTS) return NAN;
  const chem_fs_coolant_data *c = &chem_fs_coolant_table[coolant];
  double R[NL][NL], dR[NP][NL][NL], LE[NL];
  assemble_rates(c, T_K, lnT, n_coll, dL_dT || dL_dn, R, dR, LE);
  if (c->nlev >= 2 && c->nlev <= 3) return cooling_small(c->nlev, R, dR, LE, dL_dT, dL_dn, x_out);
  return cooling_general(c->nlev, R, dR, LE, dL_dT, dL_dn, x_out);
}

int chem_fs_break_temperatures(double *T_K, int max)
{
  int count = 0;
  for (int c = 0; c < CHEM_FS_N_COOLANTS; c++) {
    const chem_fs_coolant_data *cd = &chem_fs_coolant_table[c];
    for (int t = cd->trans_begin; t < cd->trans_begin + cd->n_trans; t++)
      for (int k = 1; k < chem_fs_transitions[t].n_rows; k++) {
        const double Tb = chem_fs_rate_rows[chem_fs_transitions[t].row_begin + k].Tmin;
        int pos = 0, dup = 0;
        while (pos < count && pos < max && T_K[pos] <= Tb) {
          dup |= T_K[pos] == Tb;
          pos++;
        }
        if (dup) continue;
        if (count < max) {
          for (int m = (count < max ? count : max - 1); m > pos; m--)
            T_K[m] = T_K[m - 1];
          if (pos < max) T_K[pos] = Tb;
        }
        count++;
      }
  }
  return count;
}

/* Library-evaluated rates named in KROME networks.  See chem_builtins.h. */
#include "chem_builtins.h"

#include <math.h>

#include "chem_constants.h"
#include "chem_generated_support.h" /* chem_exp */
#include "chem_h2_escape.h"

/* Solomon-process H2 photodissociation from the mean intensity at 12.87 eV
   given in eV s^-1 cm^-2 Hz^-1 sr^-1: R = 1.38e9 J_12.87 s^-1 with J in
   erg s^-1 cm^-2 Hz^-1 sr^-1 (Glover & Jappsen 2007, eq. 20 ff.). */
double chem_fn_H2_solomonLW(const chem_env *env, const double *n, double T_K, const double *args,
                            double *dk_dT)
{
  (void)env;
  (void)n;
  (void)T_K;
  *dk_dT = 0.0;
  return 1.38e9 * args[0] * CHEM_EV;
}

/* Grain-assisted recombination, Weingartner & Draine 2001 (ApJS 134, 263)
   eq. 8 with their Table 3 fit coefficients (R_V = 3.1, b_C = 4e-5 "MW"
   grains; as tabulated by Glover & Jappsen 2007, Table 3):
     alpha = 1e-14 c0 / (1 + c1 psi^c2 (1 + c3 T^c4 psi^(-c5 - c6 ln T))) cm^3/s,
     psi = G0 sqrt(T) / n_e  (G0 in Habing units).
   The process rate alpha D n_H n(X+) is written as k n(X+) n_e, so
   k = alpha (D/D_sun) n_H / n_e.  dk/dT, dk/dn_H and dk/dn_e (through psi
   and the 1/n_e) are returned, so the Jacobian is exact. */
/* ln T and ln psi of the last (T, n_e, G0) seen by this thread: the four
   ions' rates of one evaluation share them (saves 6 log and 3 sqrt calls per
   right-hand side); a pure memo, the results do not depend on it. */
typedef struct {
  double T_K, n_e, G0, lnT, lnpsi;
} wd01_memo;
static _Thread_local wd01_memo wd01_last = {-1.0, -1.0, -1.0, 0.0, 0.0};

static double wd01_alpha(const double c[7], const chem_env *env, double T_K, double *dk_dT, double dk_dn[2])
{
  const double n_e = env->n_e_cgs;
  dk_dn[0] = dk_dn[1] = 0.0;
  if (!(n_e > 0.0) || !(env->dust_to_gas_rel > 0.0)) {
    *dk_dT = 0.0;
    return 0.0;
  }
  const double G0 = env->G0_habing > 1e-30 ? env->G0_habing : 1e-30;
  wd01_memo *mm = &wd01_last;
  if (mm->T_K != T_K || mm->n_e != n_e || mm->G0 != G0) {
    mm->T_K = T_K;
    mm->n_e = n_e;
    mm->G0 = G0;
    mm->lnT = log(T_K);
    mm->lnpsi = log(G0 * sqrt(T_K) / n_e); /* psi = G0 sqrt(T) / n_e */
  }
  const double lnT = mm->lnT, lnpsi = mm->lnpsi;
  const double p = -c[5] - c[6] * lnT;                          /* exponent of psi */
  const double inner = c[3] * chem_exp(c[4] * lnT + p * lnpsi); /* c3 T^c4 psi^p */
  const double a = c[1] * chem_exp(c[2] * lnpsi);
  const double denom = 1.0 + a * (1.0 + inner);
  const double alpha = 1e-14 * c[0] / denom;
  /* d/dT with dpsi/dT = psi / (2T) */
  const double dlnpsi = 0.5 / T_K;
  const double da = a * c[2] * dlnpsi;
  const double dinner = inner * (c[4] / T_K + p * dlnpsi - c[6] / T_K * lnpsi);
  const double ddenom = da * (1.0 + inner) + a * dinner;
  const double scale = env->dust_to_gas_rel * env->n_H_cgs / n_e;
  *dk_dT = -alpha / denom * ddenom * scale;
  /* d/dn_e: d ln psi / d n_e = -1/n_e; the scale contributes -k/n_e */
  const double ddenom_dlnpsi = a * c[2] * (1.0 + inner) + a * p * inner;
  const double k = alpha * scale;
  dk_dn[0] = alpha * env->dust_to_gas_rel / n_e;
  dk_dn[1] = -k / n_e + alpha / denom * ddenom_dlnpsi / n_e * scale;
  return k;
}

static const double wd01_H[7] = {12.25, 8.074e-6, 1.378, 5.087e2, 1.586e-2, 0.4723, 1.102e-5};
static const double wd01_He[7] = {5.572, 3.185e-7, 1.512, 5.115e3, 3.903e-7, 0.4956, 5.494e-7};
static const double wd01_C[7] = {45.58, 6.089e-3, 1.128, 4.331e2, 4.845e-2, 0.8120, 1.333e-4};
static const double wd01_Si[7] = {2.166, 5.678e-8, 1.874, 4.375e4, 1.635e-6, 0.8964, 7.538e-5};

/* One wrapper per ion: k for X+ + e -> X with the ion's WD01 coefficients. */
#define CHEM_DUST_RECOMBINATION(ION, COEFFS)                                                                 \
  double chem_fn_##ION##_recombination_on_dust(const chem_env *env, const double *n, double T_K,             \
                                               const double *args, double *dk_dT, double dk_dn[2])           \
  {                                                                                                          \
    (void)n;                                                                                                 \
    (void)args;                                                                                              \
    return wd01_alpha(COEFFS, env, T_K, dk_dT, dk_dn);                                                       \
  }

CHEM_DUST_RECOMBINATION(H, wd01_H)
CHEM_DUST_RECOMBINATION(He, wd01_He)
CHEM_DUST_RECOMBINATION(C, wd01_C)
CHEM_DUST_RECOMBINATION(Si, wd01_Si)

double chem_fn_H2_lte_escape(double T_K, double N_H2_cm2)
{
  double f, dT, dN;
  chem_h2_lte_escape_eval(T_K, N_H2_cm2, &f, &dT, &dN);
  return f;
}

double chem_fn_H2_lte_escape_d0(double T_K, double N_H2_cm2)
{
  double f, dT, dN;
  chem_h2_lte_escape_eval(T_K, N_H2_cm2, &f, &dT, &dN);
  return dT;
}

double chem_fn_H2_lte_escape_d1(double T_K, double N_H2_cm2)
{
  double f, dT, dN;
  chem_h2_lte_escape_eval(T_K, N_H2_cm2, &f, &dT, &dN);
  return dN;
}

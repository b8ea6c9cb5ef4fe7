/* Rate functions that KROME networks call by name (chemgen/builtins.py).
 * Each returns k for the reaction as written in the network file and
 * stores dk/dT (K^-1 times k's unit) in *dk_dT.  Pure functions of their
 * arguments and of env (the dust recombination rates keep a per-thread memo
 * of ln T and ln psi, which does not change any result); thread safe. */
#ifndef CHEM_BUILTINS_H
#define CHEM_BUILTINS_H

#include "chem_network_desc.h"

double chem_fn_H2_solomonLW(const chem_env *env, const double *n, double T_K, const double *args,
                            double *dk_dT);
/* Grain-assisted recombination k(T, n_H, n_e); also dk_dn[0] = dk/dn_H
   (H nuclei) and dk_dn[1] = dk/dn_e, so the Jacobian is exact. */
double chem_fn_H_recombination_on_dust(const chem_env *env, const double *n, double T_K, const double *args,
                                       double *dk_dT, double dk_dn[2]);
double chem_fn_He_recombination_on_dust(const chem_env *env, const double *n, double T_K, const double *args,
                                        double *dk_dT, double dk_dn[2]);
double chem_fn_C_recombination_on_dust(const chem_env *env, const double *n, double T_K, const double *args,
                                       double *dk_dT, double dk_dn[2]);
double chem_fn_Si_recombination_on_dust(const chem_env *env, const double *n, double T_K, const double *args,
                                        double *dk_dT, double dk_dn[2]);

/* LTE H2 line escape factor f(T, N_H2) and its partials (chem_h2_escape.c). */
double chem_fn_H2_lte_escape(double T_K, double N_H2_cm2);
double chem_fn_H2_lte_escape_d0(double T_K, double N_H2_cm2);
double chem_fn_H2_lte_escape_d1(double T_K, double N_H2_cm2);

#endif

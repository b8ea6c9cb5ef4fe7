# Validation of the h2gal host (issue 3, "Tests"): hydro/src against analytic kernels, exact solutions,
# conservation laws and itself (rank counts, restarts).  Drivers: tests/hydro/host/host_test.py (ICs from
# tests/hydro/reference/make_ics.py, judged by tests/hydro/reference/check_*.py).  Measured numbers and the
# chosen sizes are in tests/hydro/host/README.md.
#   hydro_host_kernel_<part>      Wendland C4: normalisation, dW/dr and dW/dH vs finite differences,
#                                 N_H = (4 pi/3) H^3 n on a lattice (test_kernel.c)
#   hydro_host_sod                3D Sod tube, rectangular periodic box, 2 ranks: L1(rho), shock/contact
#   hydro_host_sedov              Sedov-Taylor blast: shock radius (kernel-corrected density maximum) within
#                                 5 % of xi0 (E t^2/rho)^(1/5), energy conserved
#   hydro_host_evrard             Evrard collapse: E_tot to 1 %, energy curves vs the 1D reference (band 0.1
#                                 before the bounce, 0.3 G M^2/R from it on)
#   hydro_host_equilibrium        Plummer sphere over 100 t_dyn: |dE/E| < 1e-3, Lagrangian radii
#   hydro_host_ranks              1 vs 2 ranks: first densities to 1e-6, conserved quantities after some steps
#   hydro_host_ranks_time         the same with Domain:balance time (decomposition by measured times)
#   hydro_host_restart_np<N>      stop_after_steps + --restart == uninterrupted run, byte for byte
#   hydro_host_sigterm_np<N>      SIGTERM + --restart == uninterrupted run, byte for byte
#   hydro_host_checkpoint_np<N>   SIGUSR1 and Restarts:wall_interval checkpoints leave the run unchanged; a
#                                 restart from the SIGUSR1 one reaches the same end, byte for byte
#   hydro_host_bad_input          unknown key, truncated / incomplete / non-HDF5 ICs refused with a message
if(NOT TARGET h2gal)
  return()
endif()

add_executable(test_kernel ${CMAKE_CURRENT_LIST_DIR}/test_kernel.c)
target_include_directories(test_kernel PRIVATE "${PROJECT_SOURCE_DIR}/hydro/src")
target_link_libraries(test_kernel PRIVATE h2gal_core h2gal_warnings)
foreach(part norm dwdr dwdh ngb)
  add_test(NAME hydro_host_kernel_${part} COMMAND test_kernel ${part})
  set_tests_properties(hydro_host_kernel_${part} PROPERTIES LABELS "hydro;host")
endforeach()

set(host_test_driver "${CMAKE_CURRENT_LIST_DIR}/host/host_test.py")
set(host_test_dir "${CMAKE_CURRENT_BINARY_DIR}/hydro_host")
set(host_test_env "${MPIEXEC_ROOT_ENV};OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1"
                  "MPLBACKEND=Agg;MPLCONFIGDIR=${host_test_dir}/mpl")
set(host_test_common --h2gal $<TARGET_FILE:h2gal> --mpiexec ${MPIEXEC_EXECUTABLE} --np-flag=${MPIEXEC_NUMPROC_FLAG})

# name case timeout [driver options...]
function(h2gal_host_test name case timeout)
  add_test(NAME hydro_host_${name}
           COMMAND ${Python3_EXECUTABLE} "${host_test_driver}" ${case} ${host_test_common}
                   --work "${host_test_dir}/${name}" ${ARGN})
  set_tests_properties(hydro_host_${name} PROPERTIES ENVIRONMENT "${host_test_env}" TIMEOUT ${timeout}
                                                     LABELS "hydro;host")
endfunction()

# Sizes chosen for the CI budget (README.md in host/); larger versions: host_test.py by hand with --cells/--neighbours.
h2gal_host_test(sod sod 900 --np 2 --l1-max 0.029)
# Sedov: 24^3 bcc (27 648 particles) at the production 200 neighbours, H/R = 0.30 in the shell; the shock
# radius is the density maximum corrected for the kernel smoothing of the exact profile (check_sedov.py):
# measured +2.8 % (bound 5 %); 20^3 / 28^3 give +2.7 / +2.2 %.  ~80 s CPU.
h2gal_host_test(sedov sedov 900 --cells 24 --neighbours 200)
# Evrard: 20^3 lattice (4 224 particles), 64 neighbours, the largest size within the CI budget (~100 s CPU;
# 9 328 particles cost 300 s).  E_tot conserved to 1.2e-3 (bound 1 %); curves within 0.1 G M^2/R of the 1D
# reference during the infall (t < 0.9) and 0.3 from the bounce on, where SPH at this N under-resolves the
# central shock: measured 0.20-0.26 at N = 4 224, 0.15-0.20 at N = 9 328 (host/README.md).
h2gal_host_test(evrard evrard 900 --cells 20 --neighbours 64 --curve-tol 0.1 --curve-tol-bounce 0.3)
# eta_grav 0.005: with the default 0.025 the leapfrog drift reaches 5.7e-3 over 100 t_dyn (scales as dt^2)
h2gal_host_test(equilibrium equilibrium 900 --n 4000 --softening 0.05 --eta 0.005)
# measured: E_tot 5.2e-8 (t = 0) and 9.5e-10, momentum 9.2e-10 M v_rms apart (1 and 2 ranks use the same key cube and the cells cut
# by the domain boundary carry the summed multipoles, so both take the same tree decisions)
h2gal_host_test(ranks ranks 900 --ic "${PROJECT_SOURCE_DIR}/bench/data/host_bench_ic.hdf5" --etot-tol 1e-7
                --p-tol 1e-7)
# Domain:balance time, rebalanced at each of the 3 coarse steps: the decomposition follows the
# measured times, so 1 and 2 ranks agree to rounding growth only; measured E_tot <= 1.8e-7, momentum <= 1.7e-8
h2gal_host_test(ranks_time ranks 900 --ic "${PROJECT_SOURCE_DIR}/bench/data/host_bench_ic.hdf5" --t-end 0.021
                --set Domain:balance=time --set Domain:rebalance_fraction=0 --etot-tol 1e-6 --p-tol 1e-6
                --min-rebalances 2)
foreach(np 1 2)
  h2gal_host_test(restart_np${np} restart 600 --np ${np})
  h2gal_host_test(sigterm_np${np} sigterm 600 --np ${np})
  h2gal_host_test(checkpoint_np${np} checkpoint 600 --np ${np})
endforeach()
h2gal_host_test(bad_input bad_input 300)

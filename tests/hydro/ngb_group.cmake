# Group neighbour search of the SPH passes (hydro/src/tree.c tree_ngb_group_leaves / tree_ngb_filter) and the
# neighbour time-step limiter's requests (hydro/src/sph.c sph_limiter_requests) against brute force and the
# single-target searches: open boundaries, a periodic cube and a periodic non-cubic box.
add_executable(test_ngb_group ${CMAKE_CURRENT_LIST_DIR}/test_ngb_group.c)
target_link_libraries(test_ngb_group PRIVATE h2gal_core h2gal_warnings)
add_test(NAME hydro_ngb_group COMMAND test_ngb_group)

# First smoothing lengths from the octree (hydro/src/sph.c sph_guess_h) against the analytic H of a uniform
# random cube, and independence of the converged H from the first guess.
add_executable(test_sph_guess ${CMAKE_CURRENT_LIST_DIR}/test_sph_guess.c)
target_link_libraries(test_sph_guess PRIVATE h2gal_core h2gal_warnings m)
add_test(NAME hydro_sph_guess COMMAND test_sph_guess)

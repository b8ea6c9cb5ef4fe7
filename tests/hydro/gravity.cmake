# Tree gravity and neighbour search (hydro/src/tree.c, gravity.c) against analytic kernels, multipole
# expansions, brute-force neighbour lists and direct summation.
add_executable(test_gravity hydro/test_gravity.c)
target_link_libraries(test_gravity PRIVATE h2gal_core h2gal_warnings)
foreach(section kernel multipole ngb hernquist split)
  add_test(NAME hydro_gravity_${section} COMMAND test_gravity ${section})
endforeach()

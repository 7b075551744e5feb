sp_test(mhp_test
  SOURCES mhp_sweep_test.cc
  DEPS core_mhp core_spherical)

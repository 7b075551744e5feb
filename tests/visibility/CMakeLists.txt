sp_test(visibility_test
  SOURCES accessibility_oracle_test.cc visibility_cone_test.cc ray_caster_test.cc
  DEPS core_visibility core_sampling core_mesh TBB::tbb)

sp_test(spherical_test
  SOURCES spherical_polygon_test.cc exact_predicates_test.cc
  DEPS core_spherical)

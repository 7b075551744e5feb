sp_test(sampling_test
  SOURCES surface_samples_test.cc sphere_directions_test.cc
  DEPS core_sampling core_mesh)

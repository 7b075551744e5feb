sp_test(gauss_image_test
  SOURCES gauss_image_test.cc
  DEPS core_gauss_image core_mesh)

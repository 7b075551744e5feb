sp_test(common_test
  SOURCES compiler_regression_test.cc field_error_test.cc parallel_select_test.cc stop_token_test.cc
  DEPS core_common)

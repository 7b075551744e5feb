# The API library (api/): proto <-> core conversions and the status conversion.
sp_test(api_test
  SOURCES plan_convert_test.cc
  DEPS sp_api core_plan core_mesh)

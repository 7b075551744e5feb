sp_test(client_test
  SOURCES plan_json_test.cc
  DEPS sp_cli nlohmann_json::nlohmann_json)

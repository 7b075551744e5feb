# The exhaustive reference of bench/plan (docs/QUALITY.md) checked against direct computation.
sp_test(plan_reference_test
  SOURCES plan_reference_test.cc
  DEPS plan_reference core_visibility core_mesh)

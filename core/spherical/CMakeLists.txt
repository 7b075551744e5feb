# Convex spherical polygons with exact predicates. The only module that includes CGAL, and only
# in exact_predicates.cc (one slow translation unit).
sp_module(spherical
  SOURCES exact_predicates.cc expansion_sign.cc spherical_polygon.cc
  PUBLIC_DEPS core_common
  PRIVATE_DEPS CGAL::CGAL)
# expansion_sign.cc relies on every product and sum being rounded separately (Dekker's
# two-product and Knuth's two-sum); contraction into FMA would break their exactness.
target_compile_options(core_spherical PRIVATE -ffp-contract=off)

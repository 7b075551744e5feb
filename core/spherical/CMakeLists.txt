# Convex spherical polygons with exact predicates. The only module that includes CGAL, and only
# in exact_predicates.cc (one slow translation unit).
sp_module(spherical
  SOURCES exact_predicates.cc spherical_polygon.cc
  PUBLIC_DEPS core_common
  PRIVATE_DEPS CGAL::CGAL)

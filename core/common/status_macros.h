// Status helpers that Debian's Abseil 20220623 lacks (no ABSL_RETURN_IF_ERROR, no ABSL_CHECK).
#ifndef SETUP_PLANNER_CORE_COMMON_STATUS_MACROS_H_
#define SETUP_PLANNER_CORE_COMMON_STATUS_MACROS_H_

#include <cstdio>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define SP_STATUS_CONCAT_INNER_(a, b) a##b
#define SP_STATUS_CONCAT_(a, b) SP_STATUS_CONCAT_INNER_(a, b)

// Returns from the enclosing function if `expr` (an absl::Status) is not OK.
#define SP_RETURN_IF_ERROR(expr)              \
  do {                                        \
    const ::absl::Status sp_status_ = (expr); \
    if (!sp_status_.ok()) return sp_status_;  \
  } while (false)

// `lhs` = value of `expr` (an absl::StatusOr<T>), or returns its status.
#define SP_ASSIGN_OR_RETURN(lhs, expr) SP_ASSIGN_OR_RETURN_IMPL_(SP_STATUS_CONCAT_(sp_statusor_, __LINE__), lhs, expr)
#define SP_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                              \
  if (!tmp.ok()) return tmp.status();             \
  lhs = std::move(tmp).value()

// Programming-error check: always on (also in Release), aborts with the location.
#define SP_CHECK(cond)                                                              \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                 \
    }                                                                               \
  } while (false)

#endif  // SETUP_PLANNER_CORE_COMMON_STATUS_MACROS_H_

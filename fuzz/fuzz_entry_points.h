// The bodies of the libFuzzer targets (fuzz/*_fuzzer.cc), as plain functions so that the crash
// inputs kept in tests/data/fuzz/ are replayed by an ordinary g++ GoogleTest binary
// (tests/fuzz/fuzz_replay_test.cc) as well as by the clang fuzzers. They cover what a user or a
// client can hand us before the pipeline starts: the mesh readers and loader (Mesh stage,
// core/mesh), the MHP instance JSON (client/mhp_instance_json.h, Tang & Liu 2005, §4) and the
// PlanRequest decoding and validation of the service (api/plan_convert.h, ValidatePlanOptions).
//
// Every function accepts any bytes. It returns normally when the input is rejected with a status
// or accepted with a result that satisfies the invariants the next stage relies on; it aborts
// (SP_CHECK) when a result breaks them, so the fuzzer reports a logic error as a crash.
#ifndef SETUP_PLANNER_FUZZ_FUZZ_ENTRY_POINTS_H_
#define SETUP_PLANNER_FUZZ_FUZZ_ENTRY_POINTS_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/mesh/mesh_reader.h"

namespace sp::fuzz {

// `data` is a whole file in `format`, loaded with the default LoadOptions (weld, triangulate,
// orient, analyse). Checks: indices in range, finite vertices, report counts consistent.
void FuzzMeshFile(MeshFormat format, const uint8_t* data, size_t size);

// `data` is the body of a binary STL (50-byte records); the 84-byte header announcing exactly
// size / 50 triangles is made up here, so every input reaches the binary reader.
void FuzzBinaryStlBody(const uint8_t* data, size_t size);

// `data` is a whole STEP file (or a 3MF package), read with the default options (at most 2 million
// triangles): STEP in a child process as the server does (core/cad/step_subprocess.h; the worker
// setup-planner-step-worker of the same build), 3MF in this process. Checks: every failure is
// InvalidArgument or ResourceExhausted naming the source; an accepted part has finite vertices,
// indices in range and (STEP) one B-rep face label in range per triangle.
void FuzzStepFile(const uint8_t* data, size_t size);
void Fuzz3mfFile(const uint8_t* data, size_t size);

// `data` is an MHP instance JSON document. Accepted instances with at most 6 normals are also
// solved by the sweep and the brute-force reference, which must agree on feasibility and E.
void FuzzMhpJson(const uint8_t* data, size_t size);

// `data` is a serialised setupplanner.v1.PlanRequest, decoded exactly as server::PlanRequest (server/plan_request.cc)
// does up to planning: load options, plan options, the mesh (max 100000 faces), then
// ValidatePlanOptions. The same bytes are also read as a call with credentials: byte 0 is the
// number of `authorization` metadata values (malformed, huge, many), each a 2-byte little-endian
// length and its bytes, and the rest is the request. The values go through the server's token
// check (server/token_auth.h) against a fixed token table, once for Plan and once for SolveMhp;
// the request is decoded only for a call the check admits. Checks: admitted exactly when there is
// one value and it is the known token with the method's right; every refusal UNAUTHENTICATED or
// PERMISSION_DENIED, the latter only for the known token.
void FuzzPlanRequest(const uint8_t* data, size_t size);

}  // namespace sp::fuzz

#endif  // SETUP_PLANNER_FUZZ_FUZZ_ENTRY_POINTS_H_

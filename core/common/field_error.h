// Input errors that say which option is at fault by the core's own name for it: the options struct
// and its member, as in "step.solid" (StepOptions::solid) or "tool.radius" (PlanOptions::tool).
// The message quotes the name where it belongs ("step.solid 5: the file has 4 solids") and the
// status records where, so each front end spells the name its own way (the CLI as its flag
// --solid, the service as its proto field load.step_solid) without searching the message's text.
// A status that passes a front end unspelled still reads well: the core's names are the members'.
#ifndef SETUP_PLANNER_CORE_COMMON_FIELD_ERROR_H_
#define SETUP_PLANNER_CORE_COMMON_FIELD_ERROR_H_

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"

namespace sp {

// One option named in a message: `name` stands at [offset, offset + name.size()).
struct NamedField {
  size_t offset = 0;
  std::string name;
};

// The payload that carries the fields; its value is "offset,name" entries separated by ';'.
inline constexpr char kFieldPayload[] = "type.setup-planner/named-fields";

// A message assembled from text and option names, each name recorded where it stands.
class FieldMessage {
 public:
  FieldMessage& Text(absl::string_view text) {
    absl::StrAppend(&message_, text);
    return *this;
  }
  FieldMessage& Field(absl::string_view name) {
    fields_.push_back({message_.size(), std::string(name)});
    absl::StrAppend(&message_, name);
    return *this;
  }
  absl::Status Status(absl::StatusCode code = absl::StatusCode::kInvalidArgument) const;

 private:
  std::string message_;
  std::vector<NamedField> fields_;
};

// The fields a status's message names, in order; empty for a status without them.
inline std::vector<NamedField> NamedFields(const absl::Status& status) {
  std::vector<NamedField> out;
  const auto payload = status.GetPayload(kFieldPayload);
  if (!payload.has_value()) return out;
  for (absl::string_view entry : absl::StrSplit(std::string(*payload), ';', absl::SkipEmpty())) {
    const size_t comma = entry.find(',');
    NamedField field;
    if (comma == absl::string_view::npos || !absl::SimpleAtoi(entry.substr(0, comma), &field.offset)) continue;
    field.name = std::string(entry.substr(comma + 1));
    if (field.offset + field.name.size() > status.message().size()) continue;
    if (status.message().substr(field.offset, field.name.size()) != field.name) continue;
    out.push_back(std::move(field));
  }
  return out;
}

// `message` with `fields` recorded (names that do not stand at their offsets are dropped).
inline absl::Status WithFields(absl::StatusCode code, absl::string_view message,
                               const std::vector<NamedField>& fields) {
  absl::Status status(code, message);
  std::string payload;
  for (const NamedField& f : fields) {
    if (f.offset + f.name.size() > message.size() || message.substr(f.offset, f.name.size()) != f.name) continue;
    absl::StrAppend(&payload, payload.empty() ? "" : ";", f.offset, ",", f.name);
  }
  if (!payload.empty()) status.SetPayload(kFieldPayload, absl::Cord(payload));
  return status;
}

inline absl::Status FieldMessage::Status(absl::StatusCode code) const { return WithFields(code, message_, fields_); }

// InvalidArgument "<name>: <why>" naming option `name`.
inline absl::Status FieldError(absl::string_view name, absl::string_view why) {
  return FieldMessage().Field(name).Text(": ").Text(why).Status();
}

// The status with "<prefix>" put before its message (for example the file's name and ": "); the
// fields it names keep their identity. OK stays OK.
inline absl::Status PrefixMessage(const absl::Status& status, absl::string_view prefix) {
  if (status.ok()) return status;
  std::vector<NamedField> fields = NamedFields(status);
  for (NamedField& f : fields) f.offset += prefix.size();
  return WithFields(status.code(), absl::StrCat(prefix, status.message()), fields);
}

// The status with every named field spelled as `spell(name)` returns it (the front end's flag or
// field); the spelled status keeps the spelled names recorded. Other statuses are returned as
// they are.
inline absl::Status SpellFields(const absl::Status& status,
                                const std::function<std::string(absl::string_view name)>& spell) {
  const std::vector<NamedField> fields = NamedFields(status);
  if (fields.empty()) return status;
  const absl::string_view message = status.message();
  std::string out;
  std::vector<NamedField> spelled;
  size_t at = 0;
  for (const NamedField& f : fields) {
    if (f.offset < at) continue;  // overlapping entries: keep the first
    absl::StrAppend(&out, message.substr(at, f.offset - at));
    spelled.push_back({out.size(), spell(f.name)});
    absl::StrAppend(&out, spelled.back().name);
    at = f.offset + f.name.size();
  }
  absl::StrAppend(&out, message.substr(at));
  return WithFields(status.code(), out, spelled);
}

// The encoded payload, for carrying a status across a process boundary (core/cad's STEP worker).
inline std::string EncodedFields(const absl::Status& status) {
  const auto payload = status.GetPayload(kFieldPayload);
  return payload.has_value() ? std::string(*payload) : std::string();
}
inline absl::Status WithEncodedFields(absl::Status status, absl::string_view encoded) {
  if (!encoded.empty()) status.SetPayload(kFieldPayload, absl::Cord(encoded));
  return WithFields(status.code(), status.message(), NamedFields(status));
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_FIELD_ERROR_H_

#pragma once
// What a stage made of its input: a kind for code to decide on, and for people a message and the
// name of the node that says it. Code branches on the kind, never on the text; the text is only
// shown (failure reasons, logs, the "<key>:absent" attributes of interval files).
#include <exception>
#include <string>
#include <vector>

namespace zsm {

struct OutcomeStatus {
  enum class Kind {
    kOk,
    kAbsent,    // optional data is not there (a video without audio): the rest goes on, not a failure
    kInvalid,   // the input is there but unusable (damaged, does not fit, lacks a required part)
    kIo,        // reading or writing failed (disk full, permissions)
    kInternal,  // anything else (out of memory, a bug)
  };
  Kind kind = Kind::kOk;
  std::string node;     // the node that decided it (its kName: "raw_audio_mel")
  std::string message;  // for people: what, naming the file, and what to do

  bool ok() const { return kind == Kind::kOk; }
  bool absent() const { return kind == Kind::kAbsent; }
  bool failed() const { return !ok() && !absent(); }
  // "<node>: <message>": how failure reasons and log lines name the node.
  std::string reason() const { return node + ": " + message; }

  static OutcomeStatus absent_because(std::string node, std::string message) {
    return {Kind::kAbsent, std::move(node), std::move(message)};
  }
  static OutcomeStatus failure(Kind kind, std::string node, std::string message) {
    return {kind, std::move(node), std::move(message)};
  }
  // The failure an exception caught at `node`'s boundary stands for (its what() is the message):
  // zsm::Error (InputError, a bad file) kInvalid, a filesystem or stream error kIo, anything else
  // kInternal.
  static OutcomeStatus from_exception(std::string node, const std::exception& e);
};

// The reason for people of a piece of work with these failures: their reasons, "; "-joined
// ("raw_pose: <dir>: does not exist; raw_text: <file>: line 3: ..."); empty when there are none.
std::string failure_reason(const std::vector<OutcomeStatus>& failures);

}  // namespace zsm

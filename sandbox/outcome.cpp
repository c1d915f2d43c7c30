#include "outcome.h"

namespace sandray::sandbox {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Ok: return "ok";
    case Outcome::SetupError: return "setup_error";
    case Outcome::Violation: return "violation";
    case Outcome::Signaled: return "signaled";
    case Outcome::Exited: return "exited";
    case Outcome::Timeout: return "timeout";
  }
  return "?";
}

std::string WorkerFailure::describe() const {
  std::string text = outcomeName(outcome);
  if (!detail.empty()) text += " (" + detail + ")";
  // A library's constructors, as it loaded: no shader, only the library.
  if (shader.empty() && !library.empty()) return text + " in " + entryPoint + ", library " + library;
  if (shader.empty()) return text + " outside shader code";
  text += " in shader \"" + shader + "\"";
  if (!entryPoint.empty() && entryPoint != shader) text += " (entry point " + entryPoint + ")";
  if (!library.empty()) text += ", library " + library;
  return text;
}

}  // namespace sandray::sandbox

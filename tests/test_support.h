// Helpers shared by the unit tests: run a Session over text or files and collect
// every diagnostic.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "base/messages.h"
#include "cmd/session.h"

namespace sandray::test {

// Captures what a FILE* receives (echo output, debug dumps).
class CapturedFile {
 public:
  CapturedFile() : file_(std::tmpfile()) {}
  ~CapturedFile() {
    if (file_) std::fclose(file_);
  }
  std::FILE* get() { return file_; }
  std::string text() {
    std::fflush(file_);
    std::string s;
    std::rewind(file_);
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) s.append(buf, n);
    return s;
  }

 private:
  std::FILE* file_;
};

struct SceneRun {
  CollectingSink sink;
  CapturedFile out, err, echo;
  std::unique_ptr<Session> session;

  explicit SceneRun(SessionOptions options = {}, bool withEcho = false) {
    options.out = out.get();
    options.err = err.get();
    if (withEcho) options.echoTo = echo.get();
    session = std::make_unique<Session>(sink, options);
  }
  SceneRun& text(const std::string& mi, const std::string& name = "t.mi") {
    session->parseText(mi, name);
    return *this;
  }
  std::vector<std::string> errors() const { return sink.errors(); }
  std::vector<std::string> warnings() const {
    std::vector<std::string> w;
    for (const Diagnostic& d : sink.all)
      if (d.severity == Severity::Warning) w.push_back(d.location.str().empty() ? d.text : d.location.str() + ": " + d.text);
    return w;
  }
  db::Database& db() { return session->database(); }
};

// Parses `mi` and returns the -echo output.
inline std::string echoOf(const std::string& mi, std::vector<std::string>* errors = nullptr, SessionOptions options = {}) {
  SceneRun r(options, true);
  r.text(mi);
  if (errors) *errors = r.errors();
  return r.echo.text();
}

// The first error as "file:line:col: text", or "" when there is none.
inline std::string firstError(const std::string& mi) {
  SceneRun r;
  r.text(mi);
  auto e = r.errors();
  return e.empty() ? std::string() : e.front();
}

}  // namespace sandray::test

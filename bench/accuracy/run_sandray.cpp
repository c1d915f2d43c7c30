#include "run_sandray.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <regex>

extern "C" char** environ;

namespace sandray::accuracy {

namespace {

double phase(const std::string& log, const char* name) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(std::string("([0-9.]+) s ") + name))) return 0;
  return std::stod(m[1]);
}

}  // namespace

SandrayCommand::SandrayCommand(std::string sandray, std::vector<std::string> libraryDirs,
                               std::vector<std::string> includeDirs, std::vector<std::string> trustedLibraries)
    : sandray_(std::move(sandray)) {
  for (const std::string& dir : libraryDirs) fixedArgs_.insert(fixedArgs_.end(), {"-L", dir});
  for (const std::string& dir : includeDirs) fixedArgs_.insert(fixedArgs_.end(), {"-I", dir});
  for (const std::string& library : trustedLibraries) fixedArgs_.insert(fixedArgs_.end(), {"-trust", library});
}

RunResult SandrayCommand::run(const std::string& scene, const std::string& image,
                              const std::vector<std::string>& args) const {
  std::vector<std::string> words{sandray_, "-verbose", "4", "-o", image};
  words.insert(words.end(), fixedArgs_.begin(), fixedArgs_.end());
  words.insert(words.end(), args.begin(), args.end());
  words.push_back(scene);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  RunResult result;
  const std::string logFile = image + ".log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  auto start = std::chrono::steady_clock::now();
  pid_t pid = -1;
  int status = 0;
  const bool spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&actions);
  if (spawned && waitpid(pid, &status, 0) == pid && WIFEXITED(status)) result.exitCode = WEXITSTATUS(status);
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ifstream in(logFile);
  result.log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  in.close();
  std::remove(logFile.c_str());
  if (!spawned) result.log = "could not start " + sandray_;
  result.readSeconds = phase(result.log, "reading the scene");
  result.compileSeconds = phase(result.log, "compiling");
  result.renderSeconds = phase(result.log, "rendering");
  return result;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace sandray::accuracy

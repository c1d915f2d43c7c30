#include "cli/command_line.h"

#include <boost/program_options.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <sstream>

#include "base/files.h"

namespace po = boost::program_options;

namespace sandray {
namespace {

bool parseVerbosity(const std::string& v, int& level) {
  if (v == "on") {
    level = 5;
    return true;
  }
  if (v == "off") {
    level = 2;
    return true;
  }
  if (v.size() == 1 && v[0] >= '0' && v[0] <= '7') {
    level = v[0] - '0';
    return true;
  }
  return false;
}

bool isNumber(const std::string& token) {
  char* end = nullptr;
  std::strtod(token.c_str(), &end);
  return !token.empty() && end && *end == 0;
}

// Keeps `tokens[0, first)` and the numbers after them (up to `count` tokens in all);
// returns what follows, which was never the option's.
std::vector<std::string> keepNumbers(std::vector<std::string>& tokens, size_t first, size_t count) {
  size_t keep = std::min(first, tokens.size());
  while (keep < tokens.size() && keep < count && isNumber(tokens[keep])) ++keep;
  std::vector<std::string> rest(tokens.begin() + ptrdiff_t(keep), tokens.end());
  tokens.resize(keep);
  return rest;
}

// Sorts `files` by where each first appears on the command line.
void inArgumentOrder(std::vector<std::string>& files, int argc, const char* const* argv) {
  std::vector<bool> used(size_t(std::max(argc, 0)), false);
  std::vector<std::pair<int, std::string>> placed;
  for (const std::string& f : files) {
    int at = argc;
    for (int i = 1; i < argc; ++i)
      if (!used[size_t(i)] && f == argv[i]) {
        used[size_t(i)] = true;
        at = i;
        break;
      }
    placed.emplace_back(at, f);
  }
  std::stable_sort(placed.begin(), placed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < files.size(); ++i) files[i] = placed[i].second;
}

// A list that takes at most `count` tokens, so that a scene file after `-samples 0 2`
// stays a scene file (plain multitoken values swallow it).
template <class T>
class UpTo final : public po::typed_value<std::vector<T>> {
 public:
  UpTo(std::vector<T>* store, unsigned count) : po::typed_value<std::vector<T>>(store), count_(count) {}
  unsigned min_tokens() const override { return 1; }
  unsigned max_tokens() const override { return count_; }

 private:
  unsigned count_;
};

}  // namespace

bool parseCommandLine(int argc, const char* const* argv, CommandLine& out, std::string& problem) {
  po::options_description desc(
      "usage: sandray [options] [scene.mi ...]\n"
      "Reads .mi scene files (stdin when none is given) and runs their commands.\n"
      "Options may be abbreviated to any unambiguous prefix (-verb 5).\n\noptions");
  std::string verbose;
  std::vector<std::string> includeLong, libraryLong, contrastTokens, texturePathLists;
  desc.add_options()
      ("verbose", po::value<std::string>(&verbose), "message level: on (5), off (2) or 0..7; overrides the scene")
      ("v", po::value<std::string>(&verbose), "same as -verbose")
      ("I", po::value<std::vector<std::string>>(&out.includePaths)->composing(), "add a folder for $include <file> and $include \"file\"")
      ("include_path", po::value<std::vector<std::string>>(&includeLong)->composing(), "same as -I")
      ("L", po::value<std::vector<std::string>>(&out.libraryPaths)->composing(), "add a folder where `link` looks for shader libraries")
      ("library_path", po::value<std::vector<std::string>>(&libraryLong)->composing(), "same as -L")
      ("texture_path", po::value<std::vector<std::string>>(&texturePathLists)->composing(), "folders, separated by colons, where texture files with relative names are looked for first")
      ("echo", po::value<std::string>(&out.echoFile), "write the scene back as canonical .mi to this file (- for stdout)")
      ("resolution", new UpTo<int>(&out.resolution, 2), "image width and height, over the camera's")
      ("window", new UpTo<int>(&out.window, 4), "render only pixels xl..xh-1, yl..yh-1 of the image (xl yl xh yh, from the lower left), over the camera's window")
      ("samples", new UpTo<int>(&out.samples, 2), "minimum and maximum sampling level, over the options'")
      ("contrast", new UpTo<std::string>(&contrastTokens, 4), "the contrast r g b [a] that adaptive sampling refines at, over the options'")
      ("contrast_growth", po::value<float>(&out.contrastGrowth), "what the contrast is multiplied by at each level finer than the minimum (1: mental ray's rule; 4: by a cell's area), over the options'")
      ("jitter", po::value<float>(&out.jitter), "move each sample by up to this share (0 to 1) of the finest sample spacing, over the options'")
      ("filter", new UpTo<std::string>(&out.filter, 3), "the pixel filter: box, triangle, gauss, mitchell or lanczos [width [height]]")
      ("trace_depth", new UpTo<int>(&out.traceDepth, 3), "reflection, refraction and sum trace depth")
      ("file_name", po::value<std::string>(&out.outputPath), "write the image here instead of the camera's outputs")
      ("o", po::value<std::string>(&out.outputPath), "same as -file_name")
      ("file_type", po::value<std::string>(&out.outputType), "the image file type for -file_name (exr, tif, png, ...)")
      ("task_size", po::value<int>(&out.taskSize), "pixels a side of a task: a sandbox worker renders bands of rows that hold as many pixels (0: sandray's choice), over the options' task size")
      ("threads", po::value<int>(&out.threads), "render threads (default: every core); images do not depend on it")
      ("allow_system", po::bool_switch(&out.allowSystem), "let `system` commands in the scene run shell commands")
      ("sandbox", po::value<std::string>(&out.sandbox), "which shader libraries run in locked-down worker processes: off, untrusted (default: all but the base library, the installed ones and -trust ones) or all")
      ("trust", po::value<std::vector<std::string>>(&out.trusted)->composing(), "let this shader library run in the renderer process")
      ("sandbox_timeout", po::value<double>(&out.sandboxTimeout), "seconds a sandbox worker may take for one row of samples of an image band before it is killed (default: from the scene size)")
      ("sandbox_memory", po::value<int>(&out.sandboxMemory), "megabytes of address space a sandbox worker may add once started (default 4096)")
      ("help", po::bool_switch(&out.help), "print this help")
      ("version", po::bool_switch(&out.version), "print sandray's version and the mental ray version it implements");
  po::options_description hidden;
  hidden.add_options()("files", po::value<std::vector<std::string>>(&out.files), "scene files");
  po::options_description all;
  all.add(desc).add(hidden);
  po::positional_options_description positional;
  positional.add("files", -1);

  int style = po::command_line_style::allow_long_disguise | po::command_line_style::allow_guessing |
              po::command_line_style::long_allow_next | po::command_line_style::allow_long |
              po::command_line_style::long_allow_adjacent;
  bool taskSizeGiven = false, jitterGiven = false, growthGiven = false;
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).style(style).run(), vm);
    po::notify(vm);
    taskSizeGiven = vm.count("task_size") > 0;
    jitterGiven = vm.count("jitter") > 0;
    growthGiven = vm.count("contrast_growth") > 0;
  } catch (const po::ambiguous_option& e) {
    std::string list;
    for (const std::string& a : e.alternatives()) list += (list.empty() ? "-" : ", -") + a;
    problem = "option '" + e.get_option_name() + "' is ambiguous: it could be " + list;
    return false;
  } catch (const po::error& e) {
    problem = e.what();
    return false;
  }
  // Options whose last numbers are optional may have taken scene files after them: those
  // go back to the files, in the order they were given.
  std::vector<std::string> returned = keepNumbers(contrastTokens, 0, 4);
  for (const std::string& c : contrastTokens) out.contrast.push_back(std::strtof(c.c_str(), nullptr));
  std::vector<std::string> afterFilter = keepNumbers(out.filter, 1, 3);
  returned.insert(returned.end(), afterFilter.begin(), afterFilter.end());
  if (!returned.empty()) {
    out.files.insert(out.files.end(), returned.begin(), returned.end());
    inArgumentOrder(out.files, argc, argv);
  }
  out.includePaths.insert(out.includePaths.end(), includeLong.begin(), includeLong.end());
  for (const std::string& list : texturePathLists)
    for (std::string& folder : splitFolderList(list)) out.texturePaths.push_back(std::move(folder));
  out.libraryPaths.insert(out.libraryPaths.end(), libraryLong.begin(), libraryLong.end());
  for (const std::string& f : out.files) {
    if (f.size() > 1 && f[0] == '-') {
      problem = "unknown option '" + f + "'";
      return false;
    }
  }
  if (!out.resolution.empty() && (out.resolution.size() != 2 || out.resolution[0] < 1 || out.resolution[1] < 1)) {
    problem = "-resolution takes a width and a height of at least 1";
    return false;
  }
  if (!out.window.empty() && (out.window.size() != 4 || out.window[0] < 0 || out.window[1] < 0 ||
                              out.window[2] <= out.window[0] || out.window[3] <= out.window[1])) {
    problem = "-window takes xl yl xh yh: pixels from xl, yl (at least 0) up to but not including xh, yh";
    return false;
  }
  if (!out.samples.empty() && out.samples.size() != 2) {
    problem = "-samples takes a minimum and a maximum level";
    return false;
  }
  if (!contrastTokens.empty() &&
      (out.contrast.size() < 3 || std::any_of(out.contrast.begin(), out.contrast.end(), [](float c) { return !(c >= 0); }))) {
    problem = "-contrast takes three or four numbers of at least 0: r g b [a]";
    return false;
  }
  if (growthGiven && !(out.contrastGrowth >= 1 && std::isfinite(out.contrastGrowth))) {
    problem = "-contrast_growth takes a number of at least 1 (1: mental ray's rule)";
    return false;
  }
  if (jitterGiven && !(out.jitter >= 0 && out.jitter <= 1)) {
    problem = "-jitter takes a number from 0 (samples on the lattice) to 1";
    return false;
  }
  if (!out.filter.empty()) {
    static const char* const kFilters[] = {"box", "triangle", "gauss", "mitchell", "lanczos"};
    bool known = std::find(std::begin(kFilters), std::end(kFilters), out.filter[0]) != std::end(kFilters);
    bool sizes = true;
    for (size_t i = 1; i < out.filter.size(); ++i) sizes = sizes && std::strtod(out.filter[i].c_str(), nullptr) > 0;
    if (!known || !sizes) {
      problem = "-filter takes box, triangle, gauss, mitchell or lanczos, then an optional width and height above 0";
      return false;
    }
  }
  if (!out.traceDepth.empty() && out.traceDepth.size() != 3) {
    problem = "-trace_depth takes three depths: reflection, refraction and their sum";
    return false;
  }
  if (taskSizeGiven && (out.taskSize < 0 || out.taskSize > 65536)) {
    problem = "-task_size takes the pixels a side of a task, from 0 (sandray's choice) to 65536";
    return false;
  }
  if (out.threads < 0 || out.threads > 1024) {
    problem = "-threads takes a number from 0 (every core) to 1024";
    return false;
  }
  if (out.sandbox != "off" && out.sandbox != "untrusted" && out.sandbox != "all") {
    problem = "-sandbox takes off, untrusted or all, not '" + out.sandbox + "'";
    return false;
  }
  if (!(out.sandboxTimeout >= 0) || out.sandboxTimeout > 1e6) {
    problem = "-sandbox_timeout takes seconds above 0";
    return false;
  }
  if (out.sandboxMemory < 64) {
    problem = "-sandbox_memory takes megabytes, at least 64";
    return false;
  }
  if (!verbose.empty() && !parseVerbosity(verbose, out.verbosity)) {
    problem = "-verbose takes on, off or a level from 0 to 7, not '" + verbose + "'";
    return false;
  }
  std::ostringstream help;
  help << desc;
  out.helpText = help.str();
  return true;
}

}  // namespace sandray

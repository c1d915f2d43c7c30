// Small file-system helpers for search paths.
#pragma once

#include <string>
#include <vector>

namespace sandray {

bool isRegularFile(const std::string& path);
// realpath(3), or the path itself when it cannot be resolved.
std::string canonicalPath(const std::string& path);
// The folder part of a path: "a/b.mi" -> "a", "b.mi" -> ".", "/b.mi" -> "/".
std::string folderOf(const std::string& path);
// The folders of a colon-separated list ("a::b:" -> "a", "b"), in order, empty ones skipped.
std::vector<std::string> splitFolderList(const std::string& list);

}  // namespace sandray

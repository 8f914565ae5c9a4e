#include <algorithm>

#include "cfear/datasets/sources.hpp"
#include "cfear/datasets/stamps.hpp"

namespace cfear::datasets {

std::vector<NamedFile> list_numbered_files(const std::filesystem::path& dir, const std::string& extension) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw SourceError(dir.string() + ": no such folder");
  std::vector<NamedFile> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != extension) continue;
    const auto number = parse_integer(entry.path().stem().string());
    if (!number)
      throw SourceError(entry.path().string() + ": file name is not an integer timestamp");
    files.push_back({*number, entry.path()});
  }
  if (ec) throw SourceError(dir.string() + ": cannot list folder (" + ec.message() + ")");
  if (files.empty()) throw SourceError(dir.string() + ": no " + extension + " files");
  std::sort(files.begin(), files.end(),
            [](const NamedFile& a, const NamedFile& b) { return a.number < b.number; });
  for (std::size_t i = 1; i < files.size(); ++i)
    if (files[i].number == files[i - 1].number)
      throw SourceError(files[i].file.string() + ": same timestamp as " + files[i - 1].file.string());
  return files;
}

}  // namespace cfear::datasets

#include "fit/output_checks.hpp"

#include <filesystem>

#include "rfm/formats/model_io.hpp"
#include "rfm/util/error.hpp"

namespace rfm::detail {

namespace {

void require_folder(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw Error(ErrorKind::Io, path,
                "the folder " + folder.string() + " does not exist; create it first");
}

}  // namespace

void require_writable_model_output(const std::string& path, bool overwrite) {
  format_for_destination(path);
  require_folder(path);
  if (!overwrite && std::filesystem::exists(path))
    throw Error(ErrorKind::Io, ErrorLocation(path).with_remedy("overwrite"),
                "the output exists; refusing to replace it");
}

void require_writable_report(const std::string& path, bool overwrite) {
  require_folder(path);
  if (!overwrite && std::filesystem::exists(path))
    throw Error(ErrorKind::Io, ErrorLocation(path).with_remedy("overwrite"),
                "the report exists; refusing to replace it");
}

void require_distinct_outputs(const std::vector<RoleFile>& inputs,
                              const std::vector<std::string>& outputs,
                              const std::optional<std::string>& report) {
  std::vector<RoleFile> written;
  for (std::size_t i = 0; i < outputs.size(); ++i)
    written.push_back(
        {outputs[i], outputs.size() == 1 ? "the output" : "output " + std::to_string(i + 1)});
  if (report) written.push_back({*report, "the report"});
  require_distinct_files(inputs, written);
}

}  // namespace rfm::detail

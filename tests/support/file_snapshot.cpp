#include "support/file_snapshot.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "support/test_data.hpp"

namespace rfm::test {

FolderSnapshot::FolderSnapshot(std::string folder)
    : folder_(std::move(folder)), entries_(read(folder_)) {}

std::map<std::string, FolderSnapshot::Entry> FolderSnapshot::read(const std::string& folder) {
  std::map<std::string, Entry> entries;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    const std::string path = e.path().string();
    Entry entry;
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0) entry.mode = st.st_mode;
    if (S_ISLNK(st.st_mode)) {
      std::error_code ec;
      entry.link_target = std::filesystem::read_symlink(path, ec).string();
    } else if (S_ISREG(st.st_mode)) {
      entry.bytes = read_all(path);
    }
    entries[e.path().filename().string()] = std::move(entry);
  }
  return entries;
}

std::string FolderSnapshot::differences() const {
  const std::map<std::string, Entry> now = read(folder_);
  std::string out;
  for (const auto& [name, before] : entries_) {
    const auto it = now.find(name);
    if (it == now.end())
      out += name + ": removed\n";
    else if (!(it->second == before))
      out += name + (it->second.mode != before.mode ? ": mode changed\n" : ": content changed\n");
  }
  for (const auto& [name, entry] : now)
    if (!entries_.count(name)) out += name + ": created\n";
  return out;
}

}  // namespace rfm::test

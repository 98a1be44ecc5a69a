// What a folder holds (names, bytes, modes, symlink targets), to check that a
// refused command left every file as it was and created none.
#pragma once

#include <map>
#include <string>

namespace rfm::test {

class FolderSnapshot {
 public:
  /// Records every entry of `folder` (not recursive).
  explicit FolderSnapshot(std::string folder);
  /// "" when the folder holds the same entries with the same bytes, modes
  /// and link targets; otherwise what differs, one line per entry.
  std::string differences() const;

 private:
  struct Entry {
    std::string bytes, link_target;
    unsigned mode = 0;
    bool operator==(const Entry& o) const {
      return bytes == o.bytes && link_target == o.link_target && mode == o.mode;
    }
  };
  static std::map<std::string, Entry> read(const std::string& folder);
  std::string folder_;
  std::map<std::string, Entry> entries_;
};

}  // namespace rfm::test

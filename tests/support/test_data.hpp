// Where the tests' inputs are and how tests read and write files: the
// committed samples, the real vendor data beside the clone, temporary
// directories, whole-file text.
#pragma once

#include <string>

namespace rfm::test {

/// A file of the real data beside the clone (../shared/data), as CI lays it.
std::string shared_data(const std::string& relative);

/// A file of the committed samples (samples/).
std::string sample(const std::string& name);

/// The DigitalGlobe RPB of GDAL's autotest, the model most tests start from.
inline const std::string kDgRpb = shared_data("rpc/gdal_autotest/md_dg.RPB");

/// The bytes of a file as they are; "" when it cannot be read.
std::string read_all(const std::string& path);

/// Writes `text` to `path` as it is (binary), replacing the file.
void write_all(const std::string& path, const std::string& text);

/// A fresh temporary directory, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace rfm::test

#include "rfm/util/atomic_file.hpp"

#include <cpl_vsi.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>

#include "rfm/util/error.hpp"
#include "rfm/util/temporary_files.hpp"
#include "util/gdal_handles.hpp"

namespace rfm {

namespace {

std::string system_error_text(int err) {
  return std::strerror(err);
}

/// The folder part of `path` ("." when there is none), where the temporary
/// file must live so that rename() stays within one file system.
std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string name_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Removes the temporary file unless the write succeeded.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  std::string& path() { return path_; }
  int& fd() { return fd_; }
  void commit() { committed_ = true; }

 private:
  std::string path_;
  int fd_ = -1;
  bool committed_ = false;
};

void fsync_folder(const std::string& folder) {
  // Makes the rename durable; failure here does not lose the content, so it
  // is not an error (some file systems refuse fsync on directories).
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

/// The target exists and the caller did not ask to replace it; the location
/// names the option that would.
Error already_exists(const std::string& path) {
  return Error(ErrorKind::Io, ErrorLocation(path).with_remedy("overwrite"),
               "already exists; refusing to replace it");
}

}  // namespace

std::string replacement_target(const std::string& path) {
  struct stat st {};
  if (path.rfind("/vsi", 0) == 0 || ::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode))
    return path;
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : resolved.string();
}

void give_permissions_of(const std::string& existing, int fd) {
  struct stat st {};
  if (::stat(existing.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    ::fchmod(fd, st.st_mode & 07777);
    return;
  }
  // mkstemp creates 0600; new outputs get the usual permissions (umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
}

void write_file_atomically(const std::string& given, const std::string& content, bool overwrite) {
  if (given.empty()) throw Error(ErrorKind::Usage, {}, "the output path is empty");
  struct stat st {};
  if (::stat(given.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw Error(ErrorKind::Io, given, "is a directory, expected a file name");
    if (!overwrite) throw already_exists(given);
  }
  // Through a symlink: the link stays, its target gets the content.
  const std::string path = overwrite ? replacement_target(given) : given;

  const std::string folder = folder_of(path);
  TempFile tmp(folder + "/." + name_of(path) + ".tmp-XXXXXX");
  tmp.fd() = ::mkstemp(tmp.path().data());
  if (tmp.fd() < 0) {
    const int err = errno;
    tmp.commit();  // nothing was created
    throw Error(ErrorKind::Io, path,
                "cannot create a temporary file in " + folder + ": " + system_error_text(err));
  }
  const TemporaryFileGuard on_signal(tmp.path());
  give_permissions_of(path, tmp.fd());

  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(tmp.fd(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(
          ErrorKind::Io, path,
          "cannot write the temporary file " + tmp.path() + ": " + system_error_text(errno));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(tmp.fd()) != 0)
    throw Error(ErrorKind::Io, path,
                "cannot flush " + tmp.path() + " to disk: " + system_error_text(errno));
  const int fd = tmp.fd();
  tmp.fd() = -1;
  if (::close(fd) != 0)
    throw Error(ErrorKind::Io, path,
                "cannot close " + tmp.path() + ": " + system_error_text(errno));

  if (overwrite) {
    if (::rename(tmp.path().c_str(), path.c_str()) != 0)
      throw Error(ErrorKind::Io, path,
                  "cannot rename the temporary file onto it: " + system_error_text(errno));
  } else {
    // link() fails when the target appeared meanwhile, so a file created by
    // somebody else after the check above is never replaced either.
    if (::link(tmp.path().c_str(), path.c_str()) != 0) {
      const int err = errno;
      if (err == EEXIST) throw already_exists(path);
      // File systems without hard links: fall back to check + rename.
      if (::access(path.c_str(), F_OK) == 0) throw already_exists(path);
      if (::rename(tmp.path().c_str(), path.c_str()) != 0)
        throw Error(ErrorKind::Io, path,
                    "cannot rename the temporary file onto it: " + system_error_text(errno));
    }
    // With link() the temporary name still exists and is removed by ~TempFile;
    // after rename() unlink() simply finds nothing.
  }
  if (overwrite) tmp.commit();
  fsync_folder(folder);
}

std::string read_text_file(const std::string& path) {
  // Through GDAL's virtual file system, so /vsizip/, /vsigzip/, /vsicurl/,
  // /vsis3/ and /vsimem/ paths are read like local files.
  VSIStatBufL st;
  errno = 0;
  if (VSIStatExL(path.c_str(), &st,
                 VSI_STAT_EXISTS_FLAG | VSI_STAT_NATURE_FLAG | VSI_STAT_SIZE_FLAG) != 0) {
    const int err = errno;
    throw Error(ErrorKind::Io, ErrorLocation(path),
                "cannot read the file: " +
                    (err != 0 ? system_error_text(err) : std::string("no such file")));
  }
  if (VSI_ISDIR(st.st_mode))
    throw Error(ErrorKind::Io, ErrorLocation(path), "is a directory, expected a file");
  // Model files are small; refusing huge inputs keeps a mistaken argument
  // (an image instead of its RPC file, /dev/zero) from exhausting memory.
  constexpr std::size_t kMaxBytes = std::size_t{256} * 1024 * 1024;
  const std::string too_large = "is larger than 256 MiB; expected a model file";
  if (VSI_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > kMaxBytes)
    throw Error(ErrorKind::NotAModel, ErrorLocation(path), too_large);
  errno = 0;
  const detail::VsiFilePtr owned(VSIFOpenL(path.c_str(), "rb"));
  VSILFILE* const file = owned.get();
  if (!file) {
    const int err = errno;
    throw Error(ErrorKind::Io, ErrorLocation(path),
                "cannot open the file for reading" +
                    (err != 0 ? ": " + system_error_text(err) : std::string()));
  }
  // Read in pieces rather than by the size stat() gave: pipes, /dev/stdin
  // and some network files have no size.
  std::string content;
  char buffer[65536];
  for (;;) {
    const std::size_t n = VSIFReadL(buffer, 1, sizeof buffer, file);
    content.append(buffer, n);
    if (content.size() > kMaxBytes)
      throw Error(ErrorKind::NotAModel, ErrorLocation(path), too_large);
    if (n < sizeof buffer) break;
  }
  // Some virtual file systems do not flag the end after a short read; the
  // size they reported then tells that nothing is missing.
  const bool complete =
      VSIFEofL(file) != 0 ||
      (VSI_ISREG(st.st_mode) && content.size() == static_cast<std::size_t>(st.st_size));
  if (!complete) throw Error(ErrorKind::Io, ErrorLocation(path), "error while reading the file");
  return content;
}

}  // namespace rfm

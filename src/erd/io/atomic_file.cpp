#include "erd/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <sys/stat.h>

#include "erd/core/error.h"

namespace erd::io {

namespace {

// The rename is durable only once the directory itself is synced (docs/spec/formats.md 1.6 step 6).
// Some file systems cannot sync a directory and say EINVAL; the rename is then as durable
// as that file system makes it, which is not an error of ours.
void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  ERD_CHECK(fd >= 0, ErrorKind::kIo, dir.string(),
            ": cannot open the directory to make the rename durable: ", std::strerror(errno));
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const int sync_errno = errno;
  const bool closed = ::close(fd) == 0;
  ERD_CHECK(synced, ErrorKind::kIo, dir.string(),
            ": fsync of the directory failed: ", std::strerror(sync_errno));
  ERD_CHECK(closed, ErrorKind::kIo, dir.string(),
            ": close of the directory failed: ", std::strerror(errno));
}

// Fault injection for the kill-and-resume test: with ERD_FAULT_KILL_IN_WRITE=n in the
// environment, the process kills itself (SIGKILL, as a power cut or the OOM killer would)
// in its n-th atomic write, after the temporary file is complete and before the rename.
void maybe_kill_in_write() {
  static const long target = [] {
    const char* v = std::getenv("ERD_FAULT_KILL_IN_WRITE");
    return v ? std::strtol(v, nullptr, 10) : 0L;
  }();
  static std::atomic<long> writes{0};
  if (target > 0 && ++writes == target) ::raise(SIGKILL);
}

void rename_durably(const std::string& tmp, const std::filesystem::path& path,
                    const std::filesystem::path& dir) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::kIo,
                detail::concat(path.string(), ": cannot replace: ", std::strerror(err)));
  }
  fsync_directory(dir);
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  ERD_CHECK(!ec, ErrorKind::kIo, dir.string(), ": cannot create directory: ", ec.message());
  std::string tmp = (dir / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  ERD_CHECK(fd >= 0, ErrorKind::kIo, tmp, ": cannot create: ", std::strerror(errno));
  auto fail = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::kIo,
                detail::concat(path.string(), ": ", what, ": ", std::strerror(err)));
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed", errno);
    written += static_cast<std::size_t>(n);
  }
  // mkstemp creates 0600; results and models are ordinary files.
  if (::fchmod(fd, 0644) != 0) fail("fchmod failed", errno);
  if (::fsync(fd) != 0) fail("fsync failed", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::kIo,
                detail::concat(path.string(), ": close failed: ", std::strerror(err)));
  }
  maybe_kill_in_write();
  rename_durably(tmp, path, dir);
}

void commit_file_atomic(const std::filesystem::path& temporary, const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int err = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) {
    ::unlink(temporary.c_str());
    throw Error(ErrorKind::kIo,
                detail::concat(path.string(), ": fsync failed: ", std::strerror(err)));
  }
  rename_durably(temporary.string(), path, dir);
}

std::string read_file_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  // status() reports a missing file as type not_found (libstdc++ also sets ec then); any
  // other failure to look, say EACCES, is an I/O error.
  ERD_CHECK(status.type() != std::filesystem::file_type::not_found, ErrorKind::kNotFound,
            path.string(), ": no such file");
  ERD_CHECK(!ec, ErrorKind::kIo, path.string(), ": ", ec.message());
  ERD_CHECK(std::filesystem::is_regular_file(status), ErrorKind::kIo, path.string(),
            ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  ERD_CHECK(in.good(), ErrorKind::kIo, path.string(), ": cannot open: ", std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  ERD_CHECK(size >= 0 && in.good(), ErrorKind::kIo, path.string(), ": cannot determine its size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), size);
  ERD_CHECK(in.gcount() == size, ErrorKind::kIo, path.string(), ": read ", in.gcount(), " of ",
            size, " bytes");
  return bytes;
}

}  // namespace erd::io

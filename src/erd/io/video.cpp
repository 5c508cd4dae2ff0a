#include "erd/io/video.h"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <sys/wait.h>

#include "erd/core/error.h"
#include "erd/io/atomic_file.h"

extern char** environ;

namespace erd::io {
namespace {

std::string tail_of_file(const std::string& path, std::size_t n) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  return text.size() > n ? text.substr(text.size() - n) : text;
}

}  // namespace

void write_mp4(const std::filesystem::path& path, const std::vector<Image>& frames, double fps) {
  ERD_CHECK(!frames.empty(), ErrorKind::kInvalidArgument, path.string(), ": no frames to write");
  ERD_CHECK(fps > 0, ErrorKind::kInvalidArgument, path.string(), ": fps must be positive");
  const Index w = frames[0].width(), h = frames[0].height();
  for (const Image& f : frames)
    ERD_CHECK(f.width() == w && f.height() == h, ErrorKind::kInvalidArgument, path.string(),
              ": frames of different sizes (", f.width(), "x", f.height(), " and ", w, "x", h, ")");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::string tmp =
      (dir / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) + ".mp4"))
          .string();
  const std::string log = tmp + ".log";
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  const std::string rate = std::to_string(fps);
  std::vector<std::string> args = {"ffmpeg",
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   size,
                                   "-r",
                                   rate,
                                   "-i",
                                   "-",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-crf",
                                   "18",
                                   "-movflags",
                                   "+faststart",
                                   "-f",
                                   "mp4",
                                   tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  ERD_CHECK(::pipe2(fds, O_CLOEXEC) == 0, ErrorKind::kIo, "pipe: ", std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    ::unlink(log.c_str());
    throw Error(spawned == ENOENT ? ErrorKind::kNotFound : ErrorKind::kIo,
                path.string() + ": cannot run ffmpeg (" + std::strerror(spawned) +
                    "); MP4 needs the Debian package ffmpeg (apt install ffmpeg)");
  }
  // A dead ffmpeg must give an error, not kill us with SIGPIPE.
  struct sigaction ignore {
  }, previous{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  bool written = true;
  std::vector<unsigned char> row(static_cast<std::size_t>(w) * 3);
  for (const Image& f : frames) {
    for (Index y = 0; y < h && written; ++y) {
      for (Index x = 0; x < w; ++x) {
        const Rgb c = f.at(x, y);
        row[static_cast<std::size_t>(3 * x)] = c.r;
        row[static_cast<std::size_t>(3 * x + 1)] = c.g;
        row[static_cast<std::size_t>(3 * x + 2)] = c.b;
      }
      std::size_t done = 0;
      while (done < row.size()) {
        const ssize_t n = ::write(fds[1], row.data() + done, row.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          written = false;
          break;
        }
        done += static_cast<std::size_t>(n);
      }
    }
  }
  ::close(fds[1]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::sigaction(SIGPIPE, &previous, nullptr);
  const bool ok = written && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const std::string message = tail_of_file(log, 600);
  ::unlink(log.c_str());
  if (!ok) {
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::kIo, path.string() + ": ffmpeg failed: " + message);
  }
  commit_file_atomic(tmp, path);
}

}  // namespace erd::io

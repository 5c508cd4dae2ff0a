#include "erd/io/video.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "erd/io/image.h"

#include "tests/test_util.h"

namespace erd::io {
namespace {

std::string run_capture(const std::string& cmd) {
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[256];
  while (pipe && std::fgets(buf, sizeof buf, pipe)) out += buf;
  if (pipe) ::pclose(pipe);
  return out;
}

bool have_ffmpeg() { return std::system("ffmpeg -version > /dev/null 2>&1") == 0; }

TEST(Mp4, WritesEveryFrameAtTheRateGivenAndPadsOddSizes) {
  if (!have_ffmpeg()) GTEST_SKIP() << "ffmpeg not installed (apt install ffmpeg)";
  erd::testing::TempDir tmp;
  std::vector<Image> frames;
  for (int k = 0; k < 12; ++k)
    frames.emplace_back(33, 21, Rgb{static_cast<std::uint8_t>(20 * k), 200, 40});
  const auto file = tmp.path() / "v.mp4";
  write_mp4(file, frames, 25.0);
  const std::string info = run_capture(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,codec_name,r_frame_rate -of csv=p=0 " +
      file.string());
  EXPECT_EQ(info, "h264,34,22,25/1,12\n");
  // The middle of frame 5 decodes to (about) its colour: H.264 is lossy, so a tolerance.
  const auto png = tmp.path() / "f.png";
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i " + file.string() +
                         " -vf 'select=eq(n\\,5)' -vframes 1 " + png.string())
                            .c_str()),
            0);
  const Rgb c = read_png(png).at(16, 10);
  EXPECT_NEAR(c.r, 100, 12);
  EXPECT_NEAR(c.g, 200, 12);
  EXPECT_NEAR(c.b, 40, 12);
  for (const auto& e : std::filesystem::directory_iterator(tmp.path()))
    EXPECT_FALSE(e.path().filename().string().starts_with(".v.mp4")) << e.path();
}

TEST(Mp4, RejectsBadFramesAndSaysWhatIsMissing) {
  erd::testing::TempDir tmp;
  EXPECT_TRUE(testing::throws_error([&] { write_mp4(tmp.path() / "a.mp4", {}, 25.0); },
                                    ErrorKind::kInvalidArgument, "no frames"));
  EXPECT_TRUE(testing::throws_error(
      [&] {
        write_mp4(tmp.path() / "a.mp4", {Image(4, 4), Image(6, 4)}, 25.0);
      },
      ErrorKind::kInvalidArgument, "frames of different sizes"));
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", "/nonexistent", 1);
  EXPECT_TRUE(testing::throws_error([&] { write_mp4(tmp.path() / "a.mp4", {Image(4, 4)}, 25.0); },
                                    ErrorKind::kNotFound, "apt install ffmpeg"));
  ::setenv("PATH", saved.c_str(), 1);
}

}  // namespace
}  // namespace erd::io

// Reads a video file back with ffprobe (Debian package ffmpeg): codec, frame size, pixel format and
// the number of frames it decodes (-count_frames), for the video tests of the CLI and the GUI.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

namespace implab::test {

inline bool onPath(const std::string& program) {
  return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

inline bool haveFfmpeg() { return onPath("ffmpeg") && onPath("ffprobe"); }

struct Probe {
  std::string codec, pix_fmt;
  int width = 0, height = 0;
  long frames = -1;  // decoded, not read from the header
};

inline Probe probeVideo(const std::string& file) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,pix_fmt,nb_read_frames -of json '" +
      file + "'";
  Probe p;
  FILE* f = ::popen(cmd.c_str(), "r");
  if (!f) return p;
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
  ::pclose(f);
  const auto j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_discarded() || !j.contains("streams") || j["streams"].empty()) return p;
  const auto& s = j["streams"][0];
  p.codec = s.value("codec_name", "");
  p.pix_fmt = s.value("pix_fmt", "");
  p.width = s.value("width", 0);
  p.height = s.value("height", 0);
  p.frames = std::atol(s.value("nb_read_frames", "-1").c_str());
  return p;
}

}  // namespace implab::test

#define IMPLAB_REQUIRE_FFMPEG()                                                              \
  if (!implab::test::haveFfmpeg())                                                           \
  GTEST_SKIP() << "ffmpeg and ffprobe are not installed (Debian package ffmpeg): the video " \
                  "files cannot be made or read back"

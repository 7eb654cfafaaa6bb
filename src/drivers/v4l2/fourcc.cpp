#include "fourcc.hpp"

#include <linux/videodev2.h>

#include <cstdio>

namespace firetrack::drivers::v4l2_detail {

std::vector<std::uint32_t> fourccs_for(V4l2PixelFormat format) {
  switch (format) {
    case V4l2PixelFormat::yuyv:
      return {V4L2_PIX_FMT_YUYV};
    case V4l2PixelFormat::mjpeg:
      return {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_JPEG};
    case V4l2PixelFormat::grey:
      return {V4L2_PIX_FMT_GREY};
  }
  return {};
}

std::string fourcc_text(std::uint32_t fourcc) {
  std::string text;
  for (int shift = 0; shift < 32; shift += 8) {
    const char character = static_cast<char>((fourcc >> shift) & 0xffU);
    if (character < ' ' || character > '~') {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%08x", fourcc);
      return hex;
    }
    text += character;
  }
  // Trailing spaces pad short names ("Y16 ").
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace firetrack::drivers::v4l2_detail

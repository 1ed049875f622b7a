// png_ink.cc — How much of a PNG screenshot is not blank: prints the fraction of pixels
// that differ from the most common colour (the page background), and the number of
// distinct colours. For the report's browser test; reads 8-bit RGB/RGBA PNGs without
// interlacing (what Chromium writes).
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace {

std::uint32_t Be32(const unsigned char* p) { return (p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }

int Fail(const std::string& why) {
  std::fprintf(stderr, "png_ink: %s\n", why.c_str());
  return 2;
}

int Paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return Fail("usage: png_ink FILE.png");
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const unsigned char kSig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (data.size() < 33 || std::memcmp(data.data(), kSig, 8) != 0) return Fail(std::string(argv[1]) + ": not a PNG");
  std::uint32_t width = 0, height = 0;
  int channels = 0;
  std::vector<unsigned char> idat;
  for (std::size_t at = 8; at + 12 <= data.size();) {
    const std::uint32_t len = Be32(&data[at]);
    const std::string type(reinterpret_cast<const char*>(&data[at + 4]), 4);
    if (at + 12 + len > data.size()) return Fail("truncated chunk " + type);
    const unsigned char* body = &data[at + 8];
    if (type == "IHDR") {
      width = Be32(body);
      height = Be32(body + 4);
      if (body[8] != 8 || body[12] != 0) return Fail("only 8-bit, non-interlaced PNGs");
      channels = body[9] == 6 ? 4 : body[9] == 2 ? 3 : 0;
      if (!channels) return Fail("only RGB and RGBA PNGs");
    } else if (type == "IDAT") {
      idat.insert(idat.end(), body, body + len);
    }
    at += 12 + len;
  }
  const std::size_t stride = static_cast<std::size_t>(width) * channels;
  std::vector<unsigned char> raw((stride + 1) * height);
  uLongf raw_len = raw.size();
  if (width == 0 || uncompress(raw.data(), &raw_len, idat.data(), idat.size()) != Z_OK || raw_len != raw.size())
    return Fail("cannot inflate the image data");
  std::vector<unsigned char> img(stride * height), prev(stride, 0);
  for (std::uint32_t y = 0; y < height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* src = &raw[y * (stride + 1) + 1];
    unsigned char* row = &img[y * stride];
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<std::size_t>(channels) ? row[x - channels] : 0, b = prev[x];
      const int c = x >= static_cast<std::size_t>(channels) ? prev[x - channels] : 0;
      int v = src[x];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += Paeth(a, b, c); break;
        default: return Fail("bad filter type");
      }
      row[x] = static_cast<unsigned char>(v);
    }
    std::memcpy(prev.data(), row, stride);
  }
  std::map<std::uint32_t, std::size_t> colours;
  for (std::size_t i = 0; i < img.size(); i += channels)
    ++colours[(img[i] << 16) | (img[i + 1] << 8) | img[i + 2]];
  std::size_t background = 0;
  for (const auto& [c, n] : colours) background = std::max(background, n);
  const double pixels = static_cast<double>(width) * height;
  std::printf("%ux%u ink %.4f colours %zu\n", width, height, 1.0 - background / pixels, colours.size());
  return 0;
}
